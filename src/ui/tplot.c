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

char *
tplot_render(const tplot_opts *o, const tplot_series *s, size_t ns)
{
    int width = o->width < 30 ? 30 : o->width;
    int W = width - YLAB_W - 2;           /* cells inside the frame */
    int H = o->height;
    if (H <= 0) {
        /* Cells are about twice as tall as wide: W/2 rows would be square;
         * 0.4 W keeps a landscape frame, capped for the screen. */
        H = (int)(0.4 * W + 0.5);
        if (H > 24)
            H = 24;
    }
    if (H < 4)
        H = 4;
    int braille = o->charset == TPLOT_BRAILLE;
    int dx = braille ? 2 : 1, dy = braille ? 4 : 1;
    int DW = W * dx, DH = H * dy;         /* dot resolution */

    double x0 = o->xmin, x1 = o->xmax, y0 = o->ymin, y1 = o->ymax;
    double lo, hi;
    data_range(s, ns, 0, &lo, &hi);
    int xauto0 = isnan(x0), xauto1 = isnan(x1);
    if (xauto0)
        x0 = lo;
    if (xauto1)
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
        double sx = (x1 - x0) / W, sy = (y1 - y0) / (2.0 * H);
        if (sx > sy) {
            double c = 0.5 * (y0 + y1), h = sx * 2.0 * H;
            y0 = c - h / 2;
            y1 = c + h / 2;
        } else {
            double c = 0.5 * (x0 + x1), w = sy * W;
            x0 = c - w / 2;
            x1 = c + w / 2;
        }
    }

    unsigned char *dots = calloc((size_t)DW * DH, 1);
    unsigned *hits = calloc((size_t)W * H, sizeof *hits);
    char *cells = calloc((size_t)W * H, 1);
    char *dmark = calloc((size_t)W * H, 1);
    if (dots == NULL || hits == NULL || cells == NULL || dmark == NULL) {
        free(dots);
        free(hits);
        free(cells);
        free(dmark);
        return NULL;
    }
    size_t npts = 0;
#define PX(v) ((v - x0) / (x1 - x0) * DW)
#define PY(v) ((y1 - v) / (y1 - y0) * DH)
    for (size_t k = 0; k < ns; k++) {
        const tplot_series *sr = &s[k];
        double px_prev = NAN, py_prev = NAN;
        for (size_t i = 0; i < sr->n; i++) {
            double X = sr->x[i], Y = sr->y[i];
            if (!isfinite(X) || !isfinite(Y)) {
                px_prev = NAN;
                continue;
            }
            double px = PX(X), py = PY(Y);
            int ix = (int)floor(px), iy = (int)floor(py);
            if (ix == DW && px <= DW + 1e-9)
                ix = DW - 1;
            if (iy == DH && py <= DH + 1e-9)
                iy = DH - 1;
            int inside = ix >= 0 && ix < DW && iy >= 0 && iy < DH;
            if (inside)
                npts++;
            if (sr->cellmark) {
                if (inside)
                    cells[(iy / dy) * W + ix / dx] = sr->cellmark;
                continue;
            }
            if (sr->style == TPLOT_DENSITY) {
                if (inside)
                    hits[(iy / dy) * W + ix / dx]++;
                continue;
            }
            if (sr->style == TPLOT_LINE && !isnan(px_prev)) {
                /* Segment from the previous point, one dot per dot step. */
                double ddx = px - px_prev, ddy = py - py_prev;
                int nstep = (int)ceil(fmax(fabs(ddx), fabs(ddy)));
                if (nstep > 4 * (DW + DH))
                    nstep = 4 * (DW + DH);
                for (int t = 1; t < nstep; t++) {
                    int jx = (int)floor(px_prev + ddx * t / nstep);
                    int jy = (int)floor(py_prev + ddy * t / nstep);
                    if (jx >= 0 && jx < DW && jy >= 0 && jy < DH) {
                        dots[jy * DW + jx] = 1;
                        dmark[(jy / dy) * W + jx / dx] = sr->mark ? sr->mark : '*';
                    }
                }
            }
            if (inside) {
                dots[iy * DW + ix] = 1;
                dmark[(iy / dy) * W + ix / dx] = sr->mark ? sr->mark : '*';
            }
            px_prev = px;
            py_prev = py;
        }
    }
    /* Vertical rules. */
    int *vcol = calloc((size_t)W, sizeof *vcol);
    for (size_t k = 0; vcol != NULL && k < o->nv; k++) {
        double px = PX(o->vlines[k]);
        int c = (int)floor(px / dx);
        if (c >= 0 && c < W)
            vcol[c] = 1;
    }
#undef PX
#undef PY

    unsigned hmax = 0;
    for (int i = 0; i < W * H; i++)
        if (hits[i] > hmax)
            hmax = hits[i];

    /* Tick positions. */
    double xs = tplot_tick_step(x0, x1, W / 12 > 2 ? W / 12 : 2);
    double ys = tplot_tick_step(y0, y1, H / 4 > 2 ? H / 4 : 2);
    const char *h_line = braille ? "\xe2\x94\x80" : "-";
    const char *v_line = braille ? "\xe2\x94\x82" : "|";
    const char *tl = braille ? "\xe2\x94\x8c" : "+", *tr = braille ? "\xe2\x94\x90" : "+";
    const char *bl = braille ? "\xe2\x94\x94" : "+", *br = braille ? "\xe2\x94\x98" : "+";
    const char *xtick = braille ? "\xe2\x94\xac" : "+";
    const char *ytick = braille ? "\xe2\x94\xa4" : "+";
    const char *rule = braille ? "\xe2\x94\x8a" : ":";
    static const char shades[] = " .:-=+*#%@";

    /* Which rows and columns carry a tick. */
    int *yt = calloc((size_t)H, sizeof *yt);
    char (*ylab)[YLAB_W + 1] = calloc((size_t)H, sizeof *ylab);
    int *xt = calloc((size_t)W + 1, sizeof *xt);
    sd_buf b = {0};
    if (yt == NULL || ylab == NULL || xt == NULL || vcol == NULL)
        b.bad = 1;
    for (double v = ceil(y0 / ys) * ys; !b.bad && v <= y1 + 1e-9 * ys; v += ys) {
        int r = (int)floor((y1 - v) / (y1 - y0) * H);
        if (r == H)
            r = H - 1;
        if (r >= 0 && r < H && !yt[r]) {
            yt[r] = 1;
            fmt_tick(v, ys, ylab[r], YLAB_W + 1);
        }
    }

    if (o->title != NULL)
        tb_str(&b, o->title), tb_str(&b, "\n");
    if (o->ylabel != NULL) {
        tb_rep(&b, " ", YLAB_W - 1 > 0 ? 0 : 0);
        tb_str(&b, o->ylabel);
        tb_str(&b, "\n");
    }
    tb_rep(&b, " ", YLAB_W);
    tb_str(&b, tl);
    tb_rep(&b, h_line, W);
    tb_str(&b, tr);
    tb_str(&b, "\n");
    for (int r = 0; r < H && !b.bad; r++) {
        char lab[YLAB_W + 2];
        snprintf(lab, sizeof lab, "%*s", YLAB_W, yt[r] ? ylab[r] : "");
        tb_str(&b, lab);
        tb_str(&b, yt[r] ? ytick : v_line);
        for (int c = 0; c < W; c++) {
            int i = r * W + c;
            char one[8];
            if (cells[i]) {
                one[0] = cells[i];
                one[1] = '\0';
            } else if (hits[i]) {
                /* Shade by the fraction of the busiest cell (log scale). */
                double f = log1p((double)hits[i]) / log1p((double)hmax);
                int k = 1 + (int)(f * 8.999);
                one[0] = shades[k > 9 ? 9 : k];
                one[1] = '\0';
            } else if (braille) {
                unsigned bits = 0;
                static const unsigned bit[4][2] = {
                    {0x01, 0x08}, {0x02, 0x10}, {0x04, 0x20}, {0x40, 0x80}};
                for (int yy = 0; yy < 4; yy++)
                    for (int xx = 0; xx < 2; xx++)
                        if (dots[(r * 4 + yy) * DW + c * 2 + xx])
                            bits |= bit[yy][xx];
                if (bits) {
                    unsigned cp = 0x2800 + bits;
                    one[0] = (char)(0xe0 | (cp >> 12));
                    one[1] = (char)(0x80 | ((cp >> 6) & 0x3f));
                    one[2] = (char)(0x80 | (cp & 0x3f));
                    one[3] = '\0';
                } else if (vcol[c]) {
                    strcpy(one, rule);
                } else {
                    strcpy(one, " ");
                }
            } else if (dmark[i]) {
                one[0] = dmark[i];
                one[1] = '\0';
            } else if (vcol[c]) {
                strcpy(one, rule);
            } else {
                strcpy(one, " ");
            }
            tb_str(&b, one);
        }
        tb_str(&b, v_line);
        tb_str(&b, "\n");
    }
    /* Bottom frame with x ticks, then their labels without overlaps. */
    char *labline = calloc((size_t)width + 32, 1);
    if (labline == NULL)
        b.bad = 1;
    else
        memset(labline, ' ', (size_t)width + 30);
    int last_end = -1;
    for (double v = ceil(x0 / xs) * xs; labline != NULL && v <= x1 + 1e-9 * xs; v += xs) {
        int c = (int)floor((v - x0) / (x1 - x0) * W);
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
    tb_rep(&b, " ", YLAB_W);
    tb_str(&b, bl);
    for (int c = 0; c < W; c++)
        tb_str(&b, xt[c] ? xtick : h_line);
    tb_str(&b, br);
    tb_str(&b, "\n");
    if (labline != NULL) {
        int end = (int)strlen(labline);
        while (end > 0 && labline[end - 1] == ' ')
            end--;
        labline[end] = '\0';
        tb_str(&b, labline);
        tb_str(&b, "\n");
    }
    if (o->xlabel != NULL) {
        int pad = YLAB_W + 1 + (W - (int)strlen(o->xlabel)) / 2;
        tb_rep(&b, " ", pad > 0 ? pad : 0);
        tb_str(&b, o->xlabel);
        tb_str(&b, "\n");
    }
    if (npts == 0)
        tb_str(&b, "(no points inside the plotted range)\n");
    free(labline);
    free(yt);
    free(ylab);
    free(xt);
    free(vcol);
    free(dots);
    free(hits);
    free(cells);
    free(dmark);
    if (b.bad) {
        free(b.s);
        return NULL;
    }
    return b.s;
}
