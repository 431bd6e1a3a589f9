/* tplot.c - text plots: braille or ASCII cells, frame, ticks (see tplot.h). */
#include <config.h>
#include "tplot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/sd.h"

#define YLAB_W 10             /* width of the y tick label column */

void
tplot_opts_init(tplot_opts *o)
{
    memset(o, 0, sizeof *o);
    o->width = 80;
    o->xmin = o->xmax = o->ymin = o->ymax = NAN;
}

double
tplot_tick_step(double lo, double hi, int nticks)
{
    double span = hi - lo;
    if (!(span > 0) || nticks < 1)
        return 1.0;
    double raw = span / nticks;
    double p = pow(10.0, floor(log10(raw)));
    double f = raw / p;
    double nice = f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10;
    return nice * p;
}

/* The text grows in the core's sd_buf. */
static void
tb_str(sd_buf *b, const char *str)
{
    sd_buf_put(b, str, strlen(str));
}

static void
tb_rep(sd_buf *b, const char *str, int k)
{
    for (int i = 0; i < k; i++)
        tb_str(b, str);
}

/* Format a tick value compactly in at most w characters. */
static void
fmt_tick(double v, double step, char *buf, size_t n)
{
    if (fabs(v) < step * 1e-9)
        v = 0.0;
    int dec = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);
    if (fabs(v) >= 1e5 || (fabs(v) < 1e-3 && v != 0.0))
        snprintf(buf, n, "%.3g", v);
    else
        snprintf(buf, n, "%.*f", dec > 6 ? 6 : dec, v);
}

static void
data_range(const tplot_series *s, size_t ns, int axis, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t k = 0; k < ns; k++)
        for (size_t i = 0; i < s[k].n; i++) {
            double v = axis ? s[k].y[i] : s[k].x[i];
            double w = axis ? s[k].x[i] : s[k].y[i];
            if (!isfinite(v) || !isfinite(w))
                continue;
            if (v < *lo)
                *lo = v;
            if (v > *hi)
                *hi = v;
        }
}

static void
fix_range(double *lo, double *hi, int pad)
{
    if (!isfinite(*lo) || !isfinite(*hi)) {
        *lo = 0;
        *hi = 1;
        return;
    }
    if (*hi - *lo <= 1e-12 * (fabs(*lo) + fabs(*hi)) || *hi == *lo) {
        double d = fabs(*lo) > 0 ? 0.05 * fabs(*lo) : 0.5;
        *lo -= d;
        *hi += d;
        return;
    }
    if (pad) {
        double d = 0.03 * (*hi - *lo);
        *lo -= d;
        *hi += d;
    }
}

/* ===================== Rendering: raster, then text =====================
 *
 * tplot_render in its phases: the frame's size and ranges (raster_frame),
 * the series drawn into the raster (raster_draw), then the text: the top,
 * each row of cells (cell_glyph), the x axis and its labels. */

/* The raster of one plot: W x H cells inside the frame, each dx x dy dots
 * (braille: 2 x 4), over the data ranges x0..x1, y0..y1. */
typedef struct raster {
    int width, W, H, dx, dy, DW, DH, braille;
    double x0, x1, y0, y1;
    unsigned char *dots;      /* DW x DH: a line or point through the dot */
    unsigned *hits;           /* W x H: density counts */
    char *cells;              /* W x H: a cell mark (overrides the rest) */
    char *dmark;              /* W x H: the ASCII mark of the last series in the cell */
    int *vcol;                /* W: a vertical rule in the column */
    size_t npts;              /* points inside the frame */
    unsigned hmax;            /* the busiest density cell */
} raster;

static void
raster_free(raster *R)
{
    free(R->dots);
    free(R->hits);
    free(R->cells);
    free(R->dmark);
    free(R->vcol);
}

/* The frame's size (cells, dots) and the ranges, from the options and the
 * data (automatic ranges, equal aspect); the raster allocated.  -1 when
 * out of memory. */
static int
raster_frame(const tplot_opts *o, const tplot_series *s, size_t ns, raster *R)
{
    memset(R, 0, sizeof *R);
    R->width = o->width < 30 ? 30 : o->width;
    R->W = R->width - YLAB_W - 2;         /* cells inside the frame */
    R->H = o->height;
    if (R->H <= 0) {
        /* Cells are about twice as tall as wide: W/2 rows would be square;
         * 0.4 W keeps a landscape frame, capped for the screen. */
        R->H = (int)(0.4 * R->W + 0.5);
        if (R->H > 24)
            R->H = 24;
    }
    if (R->H < 4)
        R->H = 4;
    R->braille = o->charset == TPLOT_BRAILLE;
    R->dx = R->braille ? 2 : 1;
    R->dy = R->braille ? 4 : 1;
    R->DW = R->W * R->dx;
    R->DH = R->H * R->dy;                 /* dot resolution */

    double x0 = o->xmin, x1 = o->xmax, y0 = o->ymin, y1 = o->ymax;
    double lo, hi;
    data_range(s, ns, 0, &lo, &hi);
    if (isnan(x0))
        x0 = lo;
    if (isnan(x1))
        x1 = hi;
    fix_range(&x0, &x1, 0);
    data_range(s, ns, 1, &lo, &hi);
    int yauto = isnan(y0) || isnan(y1);
    if (isnan(y0))
        y0 = lo;
    if (isnan(y1))
        y1 = hi;
    fix_range(&y0, &y1, yauto);
    if (o->equal_aspect) {
        /* One data unit spans the same screen length on both axes: a cell is
         * about twice as tall as wide, so W cells across match 2H rows. */
        double sx = (x1 - x0) / R->W, sy = (y1 - y0) / (2.0 * R->H);
        if (sx > sy) {
            double c = 0.5 * (y0 + y1), h = sx * 2.0 * R->H;
            y0 = c - h / 2;
            y1 = c + h / 2;
        } else {
            double c = 0.5 * (x0 + x1), w = sy * R->W;
            x0 = c - w / 2;
            x1 = c + w / 2;
        }
    }
    R->x0 = x0;
    R->x1 = x1;
    R->y0 = y0;
    R->y1 = y1;
    size_t nc = (size_t)R->W * (size_t)R->H;
    R->dots = calloc((size_t)R->DW * (size_t)R->DH, 1);
    R->hits = calloc(nc, sizeof *R->hits);
    R->cells = calloc(nc, 1);
    R->dmark = calloc(nc, 1);
    R->vcol = calloc((size_t)R->W, sizeof *R->vcol);
    if (R->dots == NULL || R->hits == NULL || R->cells == NULL || R->dmark == NULL
        || R->vcol == NULL) {
        raster_free(R);
        return -1;
    }
    return 0;
}

/* The dot of the data value on the raster's axes. */
static double
raster_px(const raster *R, double v)
{
    return (v - R->x0) / (R->x1 - R->x0) * R->DW;
}

static double
raster_py(const raster *R, double v)
{
    return (R->y1 - v) / (R->y1 - R->y0) * R->DH;
}

/* Dot (jx, jy) of series sr set, and its cell's ASCII mark. */
static void
raster_dot(raster *R, const tplot_series *sr, int jx, int jy)
{
    R->dots[jy * R->DW + jx] = 1;
    R->dmark[(jy / R->dy) * R->W + jx / R->dx] = sr->mark ? sr->mark : '*';
}

/* Every series into the raster: cell marks, density counts, points and
 * the lines between them (one dot per dot step); the vertical rules. */
static void
raster_draw(raster *R, const tplot_opts *o, const tplot_series *s, size_t ns)
{
    int DW = R->DW, DH = R->DH, W = R->W;
    for (size_t k = 0; k < ns; k++) {
        const tplot_series *sr = &s[k];
        double px_prev = NAN, py_prev = NAN;
        for (size_t i = 0; i < sr->n; i++) {
            double X = sr->x[i], Y = sr->y[i];
            if (!isfinite(X) || !isfinite(Y)) {
                px_prev = NAN;
                continue;
            }
            double px = raster_px(R, X), py = raster_py(R, Y);
            int ix = (int)floor(px), iy = (int)floor(py);
            if (ix == DW && px <= DW + 1e-9)
                ix = DW - 1;
            if (iy == DH && py <= DH + 1e-9)
                iy = DH - 1;
            int inside = ix >= 0 && ix < DW && iy >= 0 && iy < DH;
            if (inside)
                R->npts++;
            if (sr->cellmark) {
                if (inside)
                    R->cells[(iy / R->dy) * W + ix / R->dx] = sr->cellmark;
                continue;
            }
            if (sr->style == TPLOT_DENSITY) {
                if (inside)
                    R->hits[(iy / R->dy) * W + ix / R->dx]++;
                continue;
            }
            if (sr->style == TPLOT_LINE && !isnan(px_prev)) {
                double ddx = px - px_prev, ddy = py - py_prev;
                int nstep = (int)ceil(fmax(fabs(ddx), fabs(ddy)));
                if (nstep > 4 * (DW + DH))
                    nstep = 4 * (DW + DH);
                for (int t = 1; t < nstep; t++) {
                    int jx = (int)floor(px_prev + ddx * t / nstep);
                    int jy = (int)floor(py_prev + ddy * t / nstep);
                    if (jx >= 0 && jx < DW && jy >= 0 && jy < DH)
                        raster_dot(R, sr, jx, jy);
                }
            }
            if (inside)
                raster_dot(R, sr, ix, iy);
            px_prev = px;
            py_prev = py;
        }
    }
    for (size_t k = 0; k < o->nv; k++) {
        int c = (int)floor(raster_px(R, o->vlines[k]) / R->dx);
        if (c >= 0 && c < W)
            R->vcol[c] = 1;
    }
    for (int i = 0; i < W * R->H; i++)
        if (R->hits[i] > R->hmax)
            R->hmax = R->hits[i];
}

/* The text of cell (r, c): a cell mark, a density shade (by the fraction
 * of the busiest cell, log scale), the braille pattern of its dots or its
 * ASCII mark, a rule, or a space. */
static void
cell_glyph(const raster *R, int r, int c, const char *rule, char one[8])
{
    static const char shades[] = " .:-=+*#%@";
    int i = r * R->W + c;
    if (R->cells[i]) {
        one[0] = R->cells[i];
        one[1] = '\0';
    } else if (R->hits[i]) {
        double f = log1p((double)R->hits[i]) / log1p((double)R->hmax);
        int k = 1 + (int)(f * 8.999);
        one[0] = shades[k > 9 ? 9 : k];
        one[1] = '\0';
    } else if (R->braille) {
        unsigned bits = 0;
        static const unsigned bit[4][2] = {
            {0x01, 0x08}, {0x02, 0x10}, {0x04, 0x20}, {0x40, 0x80}};
        for (int yy = 0; yy < 4; yy++)
            for (int xx = 0; xx < 2; xx++)
                if (R->dots[(r * 4 + yy) * R->DW + c * 2 + xx])
                    bits |= bit[yy][xx];
        if (bits) {
            unsigned cp = 0x2800 + bits;
            one[0] = (char)(0xe0 | (cp >> 12));
            one[1] = (char)(0x80 | ((cp >> 6) & 0x3f));
            one[2] = (char)(0x80 | (cp & 0x3f));
            one[3] = '\0';
        } else {
            strcpy(one, R->vcol[c] ? rule : " ");
        }
    } else if (R->dmark[i]) {
        one[0] = R->dmark[i];
        one[1] = '\0';
    } else {
        strcpy(one, R->vcol[c] ? rule : " ");
    }
}

/* The frame's glyphs: box drawing with braille, ASCII otherwise. */
typedef struct frame_glyphs {
    const char *h_line, *v_line, *tl, *tr, *bl, *br, *xtick, *ytick, *rule;
} frame_glyphs;

static frame_glyphs
glyphs_of(int braille)
{
    frame_glyphs g = {"-", "|", "+", "+", "+", "+", "+", "+", ":"};
    if (braille) {
        frame_glyphs u = {"\xe2\x94\x80", "\xe2\x94\x82", "\xe2\x94\x8c", "\xe2\x94\x90",
                          "\xe2\x94\x94", "\xe2\x94\x98", "\xe2\x94\xac", "\xe2\x94\xa4",
                          "\xe2\x94\x8a"};
        g = u;
    }
    return g;
}

/* The title, the y label, the top of the frame and the rows, each with its
 * y tick label where a tick falls. */
static void
emit_rows(sd_buf *b, const raster *R, const tplot_opts *o, const frame_glyphs *g)
{
    int H = R->H, W = R->W;
    double ys = tplot_tick_step(R->y0, R->y1, H / 4 > 2 ? H / 4 : 2);
    int *yt = calloc((size_t)H, sizeof *yt);
    char (*ylab)[YLAB_W + 1] = calloc((size_t)H, sizeof *ylab);
    if (yt == NULL || ylab == NULL)
        b->bad = 1;
    for (double v = ceil(R->y0 / ys) * ys; !b->bad && v <= R->y1 + 1e-9 * ys; v += ys) {
        int r = (int)floor((R->y1 - v) / (R->y1 - R->y0) * H);
        if (r == H)
            r = H - 1;
        if (r >= 0 && r < H && !yt[r]) {
            yt[r] = 1;
            fmt_tick(v, ys, ylab[r], YLAB_W + 1);
        }
    }
    if (o->title != NULL)
        tb_str(b, o->title), tb_str(b, "\n");
    if (o->ylabel != NULL) {
        tb_str(b, o->ylabel);
        tb_str(b, "\n");
    }
    tb_rep(b, " ", YLAB_W);
    tb_str(b, g->tl);
    tb_rep(b, g->h_line, W);
    tb_str(b, g->tr);
    tb_str(b, "\n");
    for (int r = 0; r < H && !b->bad; r++) {
        char lab[YLAB_W + 2], one[8];
        snprintf(lab, sizeof lab, "%*s", YLAB_W, yt[r] ? ylab[r] : "");
        tb_str(b, lab);
        tb_str(b, yt[r] ? g->ytick : g->v_line);
        for (int c = 0; c < W; c++) {
            cell_glyph(R, r, c, g->rule, one);
            tb_str(b, one);
        }
        tb_str(b, g->v_line);
        tb_str(b, "\n");
    }
    free(yt);
    free(ylab);
}

/* The bottom of the frame with the x ticks, their labels without
 * overlaps, and the x label. */
static void
emit_xaxis(sd_buf *b, const raster *R, const tplot_opts *o, const frame_glyphs *g)
{
    int W = R->W, width = R->width;
    double xs = tplot_tick_step(R->x0, R->x1, W / 12 > 2 ? W / 12 : 2);
    int *xt = calloc((size_t)W + 1, sizeof *xt);
    char *labline = calloc((size_t)width + 32, 1);
    if (xt == NULL || labline == NULL) {
        b->bad = 1;
        free(xt);
        free(labline);
        return;
    }
    memset(labline, ' ', (size_t)width + 30);
    int last_end = -1;
    for (double v = ceil(R->x0 / xs) * xs; v <= R->x1 + 1e-9 * xs; v += xs) {
        int c = (int)floor((v - R->x0) / (R->x1 - R->x0) * W);
        if (c == W)
            c = W - 1;
        if (c < 0 || c >= W)
            continue;
        char t[32];
        fmt_tick(v, xs, t, sizeof t);
        int len = (int)strlen(t);
        int start = YLAB_W + 1 + c - len / 2;
        if (start <= last_end + 1 || start + len > width + 28)
            continue;
        xt[c] = 1;
        memcpy(labline + start, t, (size_t)len);
        last_end = start + len - 1;
    }
    tb_rep(b, " ", YLAB_W);
    tb_str(b, g->bl);
    for (int c = 0; c < W; c++)
        tb_str(b, xt[c] ? g->xtick : g->h_line);
    tb_str(b, g->br);
    tb_str(b, "\n");
    int end = (int)strlen(labline);
    while (end > 0 && labline[end - 1] == ' ')
        end--;
    labline[end] = '\0';
    tb_str(b, labline);
    tb_str(b, "\n");
    if (o->xlabel != NULL) {
        int pad = YLAB_W + 1 + (W - (int)strlen(o->xlabel)) / 2;
        tb_rep(b, " ", pad > 0 ? pad : 0);
        tb_str(b, o->xlabel);
        tb_str(b, "\n");
    }
    free(xt);
    free(labline);
}

char *
tplot_render(const tplot_opts *o, const tplot_series *s, size_t ns)
{
    raster R;
    if (raster_frame(o, s, ns, &R) != 0)
        return NULL;
    raster_draw(&R, o, s, ns);
    frame_glyphs g = glyphs_of(R.braille);
    sd_buf b = {0};
    emit_rows(&b, &R, o, &g);
    emit_xaxis(&b, &R, o, &g);
    if (R.npts == 0)
        tb_str(&b, "(no points inside the plotted range)\n");
    raster_free(&R);
    if (b.bad) {
        free(b.s);
        return NULL;
    }
    return b.s;
}
