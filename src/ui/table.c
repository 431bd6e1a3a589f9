/* table.c - result tables, text view and export (see table.h). */
#include <config.h>
#include "table.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include "util.h"
#include "core/params.h"
#include "core/reading.h"

struct table *
table_new(const char *name, const char *title)
{
    struct table *t = xcalloc(1, sizeof *t);
    t->name = xstrdup(name);
    t->title = xstrdup(title != NULL ? title : "");
    return t;
}

void
table_free(struct table *t)
{
    if (t == NULL)
        return;
    for (int i = 0; i < t->ncols; i++) {
        free(t->col[i]);
        free(t->unit[i]);
    }
    for (size_t r = 0; r < t->nrows; r++)
        free(t->tag[r]);
    free(t->tag);
    free(t->v);
    free(t->tagname);
    free(t->notes);
    free(t->header);
    free(t->title);
    free(t->name);
    free(t);
}

void
table_col(struct table *t, const char *name, const char *unit, const char *fmt)
{
    if (t->ncols >= TABLE_MAX_COLS || t->nrows > 0)
        return;               /* programming error: columns come first */
    t->col[t->ncols] = xstrdup(name);
    t->unit[t->ncols] = xstrdup(unit != NULL ? unit : "");
    t->fmt[t->ncols] = fmt != NULL ? fmt : "%.6g";
    t->ncols++;
}

void
table_cols(struct table *t, const struct table_coldef *defs)
{
    for (const struct table_coldef *d = defs; d->name != NULL; d++)
        table_col(t, d->name, d->unit, d->fmt);
}

int
table_column(const struct table *t, const char *name)
{
    for (int c = 0; c < t->ncols; c++)
        if (strcmp(t->col[c], name) == 0)
            return c;
    return -1;
}

void
table_tagcol(struct table *t, const char *name)
{
    free(t->tagname);
    t->tagname = xstrdup(name);
}

void
table_row(struct table *t, const double *vals, const char *tag)
{
    if (t->nrows == t->cap) {
        t->cap = t->cap ? 2 * t->cap : 64;
        t->v = xrealloc(t->v, t->cap * (size_t)t->ncols * sizeof *t->v);
        t->tag = xrealloc(t->tag, t->cap * sizeof *t->tag);
    }
    memcpy(t->v + t->nrows * (size_t)t->ncols, vals, (size_t)t->ncols * sizeof *vals);
    t->tag[t->nrows] = tag != NULL ? xstrdup(tag) : NULL;
    t->nrows++;
}

/* Append one formatted line (with its newline) to *buf. */
static void
append_line(char **buf, const char *fmt, va_list ap)
{
    va_list aq;
    va_copy(aq, ap);
    int n = vsnprintf(NULL, 0, fmt, aq);
    va_end(aq);
    size_t old = *buf ? strlen(*buf) : 0;
    *buf = xrealloc(*buf, old + (size_t)n + 2);
    vsnprintf(*buf + old, (size_t)n + 1, fmt, ap);
    strcat(*buf, "\n");
}

void
table_note(struct table *t, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    append_line(&t->notes, fmt, ap);
    va_end(ap);
}

void
table_header_line(struct table *t, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    append_line(&t->header, fmt, ap);
    va_end(ap);
}

void
table_print(FILE *out, const struct table *t)
{
    int w[TABLE_MAX_COLS];
    char cell[64];
    if (t->title[0])
        fprintf(out, "%s\n", t->title);
    for (int c = 0; c < t->ncols; c++) {
        w[c] = (int)strlen(t->col[c]);
        if (t->unit[c][0] && (int)strlen(t->unit[c]) + 2 > w[c])
            w[c] = (int)strlen(t->unit[c]) + 2;
        for (size_t r = 0; r < t->nrows; r++) {
            double x = t->v[r * (size_t)t->ncols + c];
            int n = isnan(x) ? 1 : snprintf(cell, sizeof cell, t->fmt[c], x);
            if (n > w[c])
                w[c] = n;
        }
    }
    for (int c = 0; c < t->ncols; c++)
        fprintf(out, "%s%*s", c ? "  " : "", w[c], t->col[c]);
    if (t->tagname)
        fprintf(out, "  %s", t->tagname);
    fputc('\n', out);
    int any_unit = 0;
    for (int c = 0; c < t->ncols; c++)
        any_unit |= t->unit[c][0] != '\0';
    if (any_unit) {
        for (int c = 0; c < t->ncols; c++) {
            char u[40];
            snprintf(u, sizeof u, t->unit[c][0] ? "(%s)" : "-", t->unit[c]);
            fprintf(out, "%s%*s", c ? "  " : "", w[c], u);
        }
        fputc('\n', out);
    }
    for (size_t r = 0; r < t->nrows; r++) {
        for (int c = 0; c < t->ncols; c++) {
            double x = t->v[r * (size_t)t->ncols + c];
            /* An absent value (a pair not in contact) prints as '-'. */
            if (isnan(x))
                strcpy(cell, "-");
            else
                snprintf(cell, sizeof cell, t->fmt[c], x);
            fprintf(out, "%s%*s", c ? "  " : "", w[c], cell);
        }
        if (t->tagname)
            fprintf(out, "  %s", t->tag[r] ? t->tag[r] : "");
        fputc('\n', out);
    }
    if (t->notes)
        fputs(t->notes, out);
}

void
table_header(FILE *f, const sd_params *p, const char *what)
{
    fprintf(f, "# spurdyn %s: %s\n", PACKAGE_VERSION, what);
    fprintf(f, "# damping convention: x'' + c_xi*xi*x', c_xi = %d (%s)\n", p->xi_factor,
            p->xi_factor == 1 ? "as printed in the paper" : "textbook 2 xi");
    char rd[1024];
    reading_describe(p, rd, sizeof rd);
    fprintf(f, "# reading %s\n", rd);
    fprintf(f, "# parameters:");
    int col = 13;
    for (size_t i = 0; i < params_count; i++) {
        char val[48], item[96];
        params_format(p, &params_table[i], val, sizeof val);
        /* The unit after a number, not after a word (derived, unset, ratio). */
        snprintf(item, sizeof item, " %s=%s%s", params_table[i].name, val,
                 params_table[i].dim != SD_DIM_NONE && val[0] != '\0'
                         && strchr("0123456789-.", val[0]) != NULL
                     ? params_table[i].unit
                     : "");
        if (col + (int)strlen(item) > 78) {
            fprintf(f, "\n#");
            col = 1;
        }
        fputs(item, f);
        col += (int)strlen(item);
    }
    fputc('\n', f);
}

static const char *
ext_of(const char *path)
{
    const char *dot = strrchr(path, '.');
    const char *slash = strrchr(path, '/');
    return (dot != NULL && (slash == NULL || dot > slash)) ? dot + 1 : "";
}

int
table_export(const sd_params *p, const struct table *t, const char *path, const char *format,
             char *msg, size_t n)
{
    const char *ext = format != NULL ? format : strcmp(path, "-") == 0 ? "dat" : ext_of(path);
    char sep;
    if (strcmp(ext, "csv") == 0)
        sep = ',';
    else if (strcmp(ext, "tsv") == 0)
        sep = '\t';
    else if (strcmp(ext, "dat") == 0 || strcmp(ext, "txt") == 0)
        sep = ' ';
    else {
        snprintf(msg, n, "cannot tell the format of '%s': use .csv, .tsv or .dat, or "
                 "--format csv|tsv|dat", path);
        return -1;
    }
    afile a;
    if (afile_open(&a, path, msg, n) != 0)
        return -1;
    table_header(a.f, p, t->title[0] ? t->title : t->name);
    for (const char *l = t->header; l != NULL && *l != '\0';) {
        const char *nl = strchr(l, '\n');
        int len = nl != NULL ? (int)(nl - l) : (int)strlen(l);
        fprintf(a.f, "# %.*s\n", len, l);
        l += len + (nl != NULL);
    }
    if (sep == ' ')
        fputs("# ", a.f);
    for (int c = 0; c < t->ncols; c++) {
        if (c)
            fputc(sep, a.f);
        if (t->unit[c][0])
            fprintf(a.f, "%s[%s]", t->col[c], t->unit[c]);
        else
            fputs(t->col[c], a.f);
    }
    if (t->tagname)
        fprintf(a.f, "%c%s", sep, t->tagname);
    fputc('\n', a.f);
    for (size_t r = 0; r < t->nrows; r++) {
        for (int c = 0; c < t->ncols; c++)
            fprintf(a.f, "%s%.17g", c ? (char[2]){sep, 0} : "", t->v[r * (size_t)t->ncols + c]);
        if (t->tagname) {
            /* One field per tag: no separators inside it. */
            const char *tg = t->tag[r] && t->tag[r][0] ? t->tag[r] : "-";
            fputc(sep, a.f);
            for (const char *c = tg; *c; c++)
                fputc(*c == sep || (sep != ',' && *c == ' ') ? '_' : *c, a.f);
        }
        fputc('\n', a.f);
    }
    return afile_commit(&a, msg, n);
}
