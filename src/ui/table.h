/*
 * table.h - a result table: named numeric columns with units, an optional
 * text tag per row (zone, event), and notes.  Commands build a table, print
 * it (aligned text on s->out) and keep it in the session so `export WHAT
 * FILE` can write it as .csv, .tsv or .dat with a header that records the
 * program version, every parameter and the damping convention.
 */
#ifndef SD_TABLE_H
#define SD_TABLE_H

#include <stddef.h>
#include <stdio.h>
#include "core/params.h"

#define TABLE_MAX_COLS 32

struct table {
    char *name;               /* what `export` calls it ("stiffness"), owned */
    char *title;              /* one line printed above, owned */
    int ncols;                /* numeric columns */
    char *col[TABLE_MAX_COLS];    /* column names, owned */
    char *unit[TABLE_MAX_COLS];   /* units ("" none), owned */
    const char *fmt[TABLE_MAX_COLS]; /* printf format of the text view (static) */
    char *tagname;            /* name of the text column, or NULL; owned */
    size_t nrows, cap;        /* rows stored, allocated */
    double *v;                /* nrows x ncols, row-major, owned */
    char **tag;               /* nrows tags (NULL allowed), owned */
    char *notes;              /* lines printed below, owned (may be NULL) */
    char *header;             /* extra export header lines, each written after "# "
                                 (not printed in the text view), owned (may be NULL) */
};

struct table *table_new(const char *name, const char *title);
void table_free(struct table *t);
/* A numeric column as declared: its name, unit ("" none) and the printf
 * format of the text view.  A table's columns are a static array of these,
 * ended by a {NULL} entry, added by table_cols; table_col adds one whose
 * name is known only at run time (the swept parameter's). */
struct table_coldef {
    const char *name, *unit, *fmt;
};
void table_cols(struct table *t, const struct table_coldef *defs);
/* Add a numeric column; fmt is the text-view format ("%.6g" if NULL). */
void table_col(struct table *t, const char *name, const char *unit, const char *fmt);
/* The index of numeric column name, or -1. */
int table_column(const struct table *t, const char *name);
void table_tagcol(struct table *t, const char *name);
/* Append a row of ncols values and an optional tag. */
void table_row(struct table *t, const double *vals, const char *tag);
void table_note(struct table *t, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* An extra line for the export header (written as "# " and the text). */
void table_header_line(struct table *t, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Aligned text view. */
void table_print(FILE *out, const struct table *t);
/* Write as csv, tsv or dat atomically (see afile in util.h: "-" is standard
 * output, a device or FIFO is written in place), with the header of the
 * parameters p.  format is "csv", "tsv" or "dat", or NULL to take it from
 * the extension of path (.csv, .tsv, .dat or .txt; "-" is dat).  0 or -1
 * with msg. */
int table_export(const sd_params *p, const struct table *t, const char *path,
                 const char *format, char *msg, size_t n);
/* The export header lines ("# ...") of the parameters p, shared with other
 * exporters. */
void table_header(FILE *f, const sd_params *p, const char *what);

#endif /* SD_TABLE_H */
