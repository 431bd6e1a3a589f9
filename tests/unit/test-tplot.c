/* test-tplot.c - the text-plot rasteriser against small expected grids.
 * tplot is pure (src/ui/tplot.c links alone), so it is tested like the core. */
#include <config.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "tplot.h"
#include "tap.h"

static int
same(const char *got, const char *want, const char *what)
{
    int pass = got != NULL && strcmp(got, want) == 0;
    ok(pass, "%s", what);
    if (!pass)
        printf("# got:\n%s# want:\n%s", got ? got : "(null)\n", want);
    return pass;
}

int
main(void)
{
    double x[3] = {0, 1, 2}, y[3] = {0, 1, 0};
    tplot_opts o;
    char *t;

    tplot_opts_init(&o);
    o.width = 30;
    o.height = 4;
    o.charset = TPLOT_ASCII;
    o.ymin = 0;
    o.ymax = 1;
    o.title = "t";
    tplot_series sc = {x, y, 3, TPLOT_SCATTER, 0, '*'};
    t = tplot_render(&o, &sc, 1);
    same(t,
         "t\n"
         "          +------------------+\n"
         "       1.0+         *        |\n"
         "          |                  |\n"
         "       0.5+                  |\n"
         "       0.0+*                *|\n"
         "          ++--------+-------++\n"
         "           0        1       2\n",
         "ASCII scatter: corners and the apex in the right cells, ticks in data units");
    free(t);

    tplot_series ln = {x, y, 3, TPLOT_LINE, 0, '#'};
    t = tplot_render(&o, &ln, 1);
    same(t,
         "t\n"
         "          +------------------+\n"
         "       1.0+       #####      |\n"
         "          |     ##     ##    |\n"
         "       0.5+   ##         ##  |\n"
         "       0.0+###             ##|\n"
         "          ++--------+-------++\n"
         "           0        1       2\n",
         "ASCII line: segments between the points");
    free(t);

    /* Braille: the point (0, 1) is the top-left dot of the first cell
     * (U+2801), (2, 0) the bottom-right dot of the last cell (U+2880). */
    double bx[2] = {0, 2}, by[2] = {1, 0};
    tplot_series bs = {bx, by, 2, TPLOT_SCATTER, 0, 0};
    o.charset = TPLOT_BRAILLE;
    o.title = NULL;
    t = tplot_render(&o, &bs, 1);
    ok(t != NULL && strstr(t, "\xe2\xa0\x81") != NULL, "braille top-left dot U+2801");
    ok(t != NULL && strstr(t, "\xe2\xa2\x80") != NULL, "braille bottom-right dot U+2880");
    ok(t != NULL && strstr(t, "\xe2\x94\x8c") != NULL, "braille mode frames with box drawing");
    free(t);

    /* A NaN breaks a line. */
    double lx[4] = {0, 1, 1, 2}, ly[4] = {0, 0, NAN, 1};
    tplot_series br = {lx, ly, 4, TPLOT_LINE, 0, '#'};
    o.charset = TPLOT_ASCII;
    o.ymin = o.ymax = NAN;
    t = tplot_render(&o, &br, 1);
    ok(t != NULL && strstr(t, "##########") != NULL && strstr(t, "#|") != NULL,
       "a NaN point breaks the line and the last point still shows");
    free(t);

    /* Density: more hits give a darker shade. */
    double dx[11], dy[11];
    for (int i = 0; i < 10; i++) {
        dx[i] = 0.0;
        dy[i] = 0.0;
    }
    dx[10] = 1.0;
    dy[10] = 1.0;
    tplot_series de = {dx, dy, 11, TPLOT_DENSITY, 0, 0};
    o.ymin = 0;
    o.ymax = 1;
    t = tplot_render(&o, &de, 1);
    /* The whole grid: the single hit's shade '-' is also the frame's
     * character, so a search for it anywhere (as once here) always matched. */
    same(t,
         "          +------------------+\n"
         "       1.0+                 -|\n"
         "          |                  |\n"
         "       0.5+                  |\n"
         "       0.0+@                 |\n"
         "          ++--------+-------++\n"
         "          0.0      0.5     1.0\n",
         "density: the busy cell is '@', the single hit lighter ('-')");
    free(t);

    /* Cell marks override dots; vertical rules. */
    double mx[1] = {1}, my[1] = {0.5}, vl[1] = {0.5};
    tplot_series mk[2] = {{x, y, 3, TPLOT_LINE, 0, '.'}, {mx, my, 1, TPLOT_SCATTER, 'o', 0}};
    o.vlines = vl;
    o.nv = 1;
    t = tplot_render(&o, mk, 2);
    ok(t != NULL && strchr(t, 'o') != NULL && strchr(t, ':') != NULL,
       "a cell mark and a vertical rule");
    free(t);
    o.vlines = NULL;
    o.nv = 0;

    /* Nothing to draw says so; the width is respected. */
    double nx[1] = {NAN}, ny[1] = {NAN};
    tplot_series no = {nx, ny, 1, TPLOT_SCATTER, 0, 0};
    t = tplot_render(&o, &no, 1);
    ok(t != NULL && strstr(t, "no points") != NULL, "an empty plot says so");
    free(t);
    o.width = 50;
    o.height = 0;
    t = tplot_render(&o, &sc, 1);
    int maxw = 0, w = 0;
    for (const char *c = t; c && *c; c++) {
        if (*c == '\n') {
            if (w > maxw)
                maxw = w;
            w = 0;
        } else
            w++;
    }
    /* (A failed render once passed as 0 <= 50.)  The frame fills the width. */
    ok(t != NULL && maxw == 50, "ASCII lines fill the width and no more (%d = 50)", maxw);
    free(t);

    /* Equal aspect: a circle spans about twice as many columns as rows. */
    double cx[200], cy[200];
    for (int i = 0; i < 200; i++) {
        cx[i] = cos(2 * M_PI * i / 199);
        cy[i] = sin(2 * M_PI * i / 199);
    }
    tplot_series ci = {cx, cy, 200, TPLOT_LINE, 0, '*'};
    o.width = 70;
    o.height = 20;
    o.equal_aspect = 1;
    o.xmin = o.xmax = o.ymin = o.ymax = NAN;
    t = tplot_render(&o, &ci, 1);
    int rows = 0, cmin = 1000, cmax = -1, r = -1;
    for (const char *c = t, *line = t; c && *c; c++) {
        if (*c == '\n') {
            const char *s = line;
            int col = 0, any = 0;
            for (const char *q = s; q < c; q++, col++)
                if (*q == '*') {
                    any = 1;
                    if (col < cmin)
                        cmin = col;
                    if (col > cmax)
                        cmax = col;
                }
            rows += any;
            r++;
            line = c + 1;
        }
    }
    double ratio = (double)(cmax - cmin + 1) / rows;
    ok(ratio > 1.7 && ratio < 2.4, "equal aspect: a circle is %.2f columns per row", ratio);
    free(t);

    is_rel(tplot_tick_step(0, 1, 5), 0.2, 1e-15, "tick step 0.2 over [0,1]");
    is_rel(tplot_tick_step(0, 37, 4), 10, 1e-15, "tick step 10 over [0,37]");
    is_rel(tplot_tick_step(-3e-4, 3e-4, 6), 1e-4, 1e-12, "tick step 1e-4");
    return tap_done();
}
