/*
 * tplot.h - a pure text-plot rasteriser: series in, lines of text out.
 *
 * The plot is a frame with tick labels in data units around a grid of
 * character cells.  In braille mode each cell holds 2 x 4 dots (Unicode
 * U+2800..U+28FF, UTF-8 encoded), in ASCII mode one mark per cell.  Styles:
 * scatter (dots), line (segments between consecutive points), density
 * (hit counts per cell shown as shades, for bifurcation clouds).  A series
 * may instead mark whole cells with a character (Poincare points over a
 * trajectory).  Vertical rules mark instants (switches, harmonics).
 * Nothing here reads the terminal or computes physics: the caller passes
 * sizes and data.
 */
#ifndef SD_TPLOT_H
#define SD_TPLOT_H

#include <stddef.h>

enum { TPLOT_ASCII = 0, TPLOT_BRAILLE = 1 };
enum { TPLOT_SCATTER = 0, TPLOT_LINE = 1, TPLOT_DENSITY = 2 };

typedef struct tplot_series {
    const double *x, *y;      /* n points (NaN points are skipped; a NaN breaks a line) */
    size_t n;
    int style;                /* TPLOT_SCATTER, TPLOT_LINE, TPLOT_DENSITY */
    char cellmark;            /* nonzero: mark whole cells with this character */
    char mark;                /* ASCII-mode mark for dots ('*' if 0) */
} tplot_series;

typedef struct tplot_opts {
    int width;                /* total width in columns, labels included (>= 30) */
    int height;               /* plot rows inside the frame (0: from width, aspect-corrected) */
    int charset;              /* TPLOT_ASCII or TPLOT_BRAILLE */
    const char *title;        /* first line, or NULL */
    const char *xlabel;       /* under the x ticks, or NULL */
    const char *ylabel;       /* above the frame on the left, or NULL */
    double xmin, xmax, ymin, ymax;  /* NaN: from the data */
    const double *vlines;     /* vertical rules at these x, or NULL */
    size_t nv;
    int equal_aspect;         /* 1: same data scale on both axes (phase portraits) */
} tplot_opts;

/* Defaults: width 80, height 0 (auto), ASCII, no labels, automatic ranges. */
void tplot_opts_init(tplot_opts *o);

/* Render; returns a malloc'd NUL-terminated text of whole lines, or NULL when
 * out of memory.  A plot with no finite point says so inside the frame. */
char *tplot_render(const tplot_opts *o, const tplot_series *s, size_t ns);

/* Nice tick step for a range and a wanted number of ticks (1, 2, 5 x 10^k). */
double tplot_tick_step(double lo, double hi, int nticks);

#endif /* SD_TPLOT_H */
