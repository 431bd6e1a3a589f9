/* plot-figure.c - a figure as gnuplot commands: axes and key, the title,
 * the data blocks and the plot commands of each figure type. */
#include <config.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "contui.h"
#include "plot-int.h"
#include "sweepui.h"
#include "util.h"

/* ===================== Axes and key ===================== */

/* The power of ten an axis of unit unit is divided by: values of 10^4 and
 * more, or all below 10^-2, read better as a few digits times a power in
 * the label (N/m as "(10^8 N/m)") than as 7e+08 on every tick. */
static double
axis_scale(const struct figure *f, int y2, int lambda)
{
    double m = 0.0;
    for (int i = 0; i < f->n; i++)
        if (f->sr[i].y2 == y2 && f->sr[i].lambda == lambda)
            for (size_t j = 0; j < f->sr[i].n; j++)
                if (isfinite(f->sr[i].y[j]))
                    m = fmax(m, fabs(f->sr[i].y[j]));
    if (!(m > 0) || (m < 1e4 && m >= 1e-2))
        return 1.0;
    return pow(10.0, floor(log10(m)));
}

/* The extents of the panel's series: x, and y per axis (impulses from 0). */
struct extent {
    double xlo, xhi, ylo[2], yhi[2];
};

static void
panel_extent(const struct figure *f, int lambda, struct extent *e)
{
    e->xlo = e->ylo[0] = e->ylo[1] = INFINITY;
    e->xhi = e->yhi[0] = e->yhi[1] = -INFINITY;
    for (int i = 0; i < f->n; i++) {
        const struct series *sr = &f->sr[i];
        if (sr->lambda != lambda)
            continue;
        for (size_t j = 0; j < sr->n; j++) {
            if (!isfinite(sr->x[j]) || !isfinite(sr->y[j]))
                continue;
            e->xlo = fmin(e->xlo, sr->x[j]);
            e->xhi = fmax(e->xhi, sr->x[j]);
            e->ylo[sr->y2] = fmin(e->ylo[sr->y2], sr->impulses ? fmin(0.0, sr->y[j]) : sr->y[j]);
            e->yhi[sr->y2] = fmax(e->yhi[sr->y2], sr->y[j]);
        }
    }
}

/* How much of the panel's data a key box of kw x kh (frame fractions)
 * covers in each corner (top right, top left, bottom right, bottom left):
 * points, and lines and impulses sampled every 1 % of the frame. */
static void
corner_counts(const struct figure *f, int lambda, const struct extent *e, double kw, double kh,
              size_t count[4])
{
    count[0] = count[1] = count[2] = count[3] = 0;
    for (int i = 0; i < f->n; i++) {
        const struct series *sr = &f->sr[i];
        if (sr->lambda != lambda)
            continue;
        double dy = e->yhi[sr->y2] - e->ylo[sr->y2], dx = e->xhi - e->xlo;
        double pu = NAN, pv = NAN;
        for (size_t j = 0; j < sr->n; j++) {
            if (!isfinite(sr->x[j]) || !isfinite(sr->y[j])) {
                pu = pv = NAN;
                continue;
            }
            double u = dx > 0 ? (sr->x[j] - e->xlo) / dx : 0.5;
            double v = dy > 0 ? (sr->y[j] - e->ylo[sr->y2]) / dy : 0.5;
            double v0 = dy > 0 ? (0.0 - e->ylo[sr->y2]) / dy : 0.5;
            double du = 0, dv = 0;
            if (sr->impulses)
                dv = v - v0;
            else if (!sr->points && isfinite(pu)) {
                du = u - pu;
                dv = v - pv;
            }
            int steps = 1 + (int)fmin(1000.0, 100.0 * fmax(fabs(du), fabs(dv)));
            for (int k = 0; k < steps; k++) {
                double q = steps > 1 ? (double)k / (steps - 1) : 1.0;
                double uu = sr->impulses ? u : u - du * (1.0 - q);
                double vv = sr->impulses ? v0 + dv * q : v - dv * (1.0 - q);
                int right = uu > 1 - kw, left = uu < kw, top = vv > 1 - kh, bottom = vv < kh;
                count[0] += right && top;
                count[1] += left && top;
                count[2] += right && bottom;
                count[3] += left && bottom;
            }
            pu = u;
            pv = v;
        }
    }
}

/* Place the key of a panel inside the frame where it covers no data: a
 * corner, in one column or (more than three entries) two; when every
 * choice covers some, the top right with room made above the data on
 * each y axis.  Writes the `set key` line (and any ranges). */
static void
place_key(struct gp *g, const struct gp_target *tg, const struct figure *f, int lambda,
          int entries, const int *log_axis)
{
    static const char *const pos[] = {"top right", "top left", "bottom right", "bottom left"};
    struct extent e;
    panel_extent(f, lambda, &e);
    size_t longest = 0;
    for (int i = 0; i < f->n; i++) {
        const struct series *sr = &f->sr[i];
        if (sr->lambda != lambda)
            continue;
        size_t l = 0;
        for (const char *p = sr->title; *p; p++) {
            if (p[0] == '{' && p[1] == '/') {
                while (p[1] != '\0' && p[1] != ' ')
                    p++;
                continue;
            }
            l += ((unsigned char)*p & 0xc0) != 0x80 && strchr("{}~_^", *p) == NULL;
        }
        longest = l > longest ? l : longest;
    }
    /* The key's share of the frame: the text (0.55 em a character) and
     * its sample (3 em with the gaps) across a frame of about 75 % of the
     * width; a line of 1.25 em per entry (spacing 1.1 and the line gap)
     * down a frame of about 60 % of the height (measured on 800x600 paper
     * figures: six entries take 57 % of the frame).  On svg the text's
     * width and the lines' height by gp_text_scale. */
    double w = tg->width > 0 ? tg->width : GP_PIXELS_W;
    double h = tg->height > 0 ? tg->height : GP_PIXELS_H;
    double em = gp_font_points(tg) * (tg->term == GP_TERM_PNG ? 4.0 / 3.0 : 1.0);
    /* Above an exponent panel the diagram has 66 % of the frame less the
     * gap (1.2 em; plot_figure's layout), not the whole: keys measured
     * against the whole frame there covered the points. */
    int two = 0;
    for (int i = 0; i < f->n; i++)
        two |= f->sr[i].lambda;
    double frame_h = (lambda ? 0.3 : 0.6) * h;
    if (two && !lambda)
        frame_h = fmax(0.1 * h, 0.66 * frame_h - 0.6 * em);
    size_t count[4];
    double kw = 0, kh = 0, hs, vs;
    gp_text_scale(tg, &hs, &vs);
    for (int cols = 1; cols <= (entries > 3 ? 2 : 1); cols++) {
        int rows = (entries + cols - 1) / cols;
        kw = fmin(0.95, cols * (0.55 * hs * (double)longest + 3.0) * em / (0.75 * w));
        kh = fmin(0.9, (1.25 * rows * vs + 0.5) * em / frame_h);
        corner_counts(f, lambda, &e, kw, kh, count);
        for (int c = 0; c < 4; c++)
            if (count[c] == 0) {
                const char *at = pos[c];
                gp_printf(g, "set key %s %s maxrows %d\n", at,
                          strstr(at, "left") ? "reverse Left" : "noreverse Right", rows);
                return;
            }
    }
    if (!lambda)
        for (int ax = 0; ax < 2; ax++)
            if (isfinite(e.yhi[ax])) {
                double sc = f->scale[ax], lo = e.ylo[ax] / sc, hi = e.yhi[ax] / sc;
                double room = kh / (1.0 - kh) + 0.1;
                double top = log_axis[ax] && lo > 0 ? hi * pow(hi / lo, room)
                                                    : hi + (hi - lo) * room;
                gp_printf(g, "set %srange [*:%.6g]\n", ax ? "y2" : "y", top);
            }
    gp_printf(g, "set key top right noreverse Right maxrows %d\n",
              entries > 3 ? (entries + 1) / 2 : entries);
}

/* Values lo <= hi that a figure cannot tell apart: the Poincare points
 * of a periodic orbit differ in their last bits, 1e-14 of their size,
 * and gnuplot takes such a range for an empty one (and asks for 1e12
 * ticks over it); 1e-9 is far below a pixel of any figure. */
static int
flat(double lo, double hi)
{
    return hi - lo <= 1e-9 * fmax(fabs(lo), fabs(hi));
}

/* When every value on an axis is the same (meshforce at one speed, impact
 * at one velocity), give gnuplot a range around it: it would widen the
 * empty range itself, with a warning.  axis 0 x, 1 y, 2 y2 (lambda panel
 * or main). */
static void
fixed_range(struct gp *g, const struct figure *f, int axis, int lambda, double scale)
{
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < f->n; i++) {
        const struct series *sr = &f->sr[i];
        if (sr->lambda != lambda || (axis > 0 && sr->y2 != (axis == 2)))
            continue;
        for (size_t j = 0; j < sr->n; j++) {
            double v = axis == 0 ? sr->x[j] : sr->y[j] / scale;
            if (isfinite(v)) {
                lo = fmin(lo, v);
                hi = fmax(hi, v);
            }
        }
    }
    if (isfinite(lo) && flat(lo, hi)) {
        static const char *const name[] = {"x", "y", "y2"};
        double c = 0.5 * (lo + hi), d = c != 0.0 ? 0.1 * fabs(c) : 1.0;
        gp_printf(g, "set %srange [%.10g:%.10g]\n", name[axis], c - d, c + d);
    }
}

/* Few enough ticks over lo..hi that their labels do not run into each
 * other, on x (y 0) or y (y 1): on x a label of its digits and a space of
 * 2 more at 0.55 em a character, on y a label of 1 em and a gap of 1 em,
 * along the frame (frame: its share of the width or height; about 70 % of
 * the width, less with long y tick labels or a key beside the plot); the
 * step 1, 2 or 5 times a power of ten. */
static void
tics_range(struct gp *g, const struct gp_target *tg, int y, double lo, double hi, double frame)
{
    if (!(hi > lo) || !isfinite(lo) || !isfinite(hi) || flat(lo, hi))
        return;
    double w = tg->width > 0 ? tg->width : GP_PIXELS_W;
    double h = tg->height > 0 ? tg->height : GP_PIXELS_H;
    double em = gp_font_points(tg) * (tg->term == GP_TERM_PNG ? 4.0 / 3.0 : 1.0);
    double range = hi - lo, step = pow(10.0, floor(log10(range / 8.0)));
    static const double mult[] = {1, 2, 5};
    for (int k = 0; k < 30; k++) {
        double st = step * mult[k % 3] * pow(10.0, k / 3);
        /* The widest of the tick labels, and a gap of 2 characters. */
        size_t chars = 0;
        double t0 = floor(lo / st), t1 = ceil(hi / st);
        for (double q = t0; !y && q <= t1 && q - t0 < 1000; q++) {
            char lab[40];
            double v = q * st;
            snprintf(lab, sizeof lab, "%.6g", fabs(v) < 1e-12 * st ? 0.0 : v);
            chars = strlen(lab) > chars ? strlen(lab) : chars;
        }
        double nmax = y ? frame * h / (2.0 * em) : frame * w / ((double)(chars + 2) * 0.55 * em);
        if (range / st + 1 <= nmax) {
            gp_printf(g, "set %ctics %.6g\n", y ? 'y' : 'x', st);
            return;
        }
    }
}

/* tics_range over the x values of the figure's series (or the user's
 * --xrange). */
static void
x_tics(struct gp *g, const struct gp_target *tg, const struct figure *f,
       const struct plot_args *a, double frame)
{
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < f->n; i++)
        for (size_t j = 0; j < f->sr[i].n; j++)
            if (isfinite(f->sr[i].x[j])) {
                lo = fmin(lo, f->sr[i].x[j]);
                hi = fmax(hi, f->sr[i].x[j]);
            }
    if (a->have_xrange) {
        lo = a->xrange[0];
        hi = a->xrange[1];
    }
    tics_range(g, tg, 0, lo, hi, frame);
}

/* ===================== Writing the figure ===================== */

static void
write_blocks(struct gp *g, const struct figure *f)
{
    for (int i = 0; i < f->n; i++) {
        char name[16];
        snprintf(name, sizeof name, "d%d", i + 1);
        gp_data_begin(g, name);
        const struct series *sr = &f->sr[i];
        for (size_t j = 0; j < sr->n; j++) {
            if (!isfinite(sr->x[j])) {
                gp_data_break(g);
                continue;
            }
            double xy[2] = {sr->x[j], sr->y[j]};
            gp_data_row(g, xy, 2);
        }
        gp_data_end(g);
    }
}

/* The plot command of the series of one panel. */
static void
write_plot(struct gp *g, struct figure *f, int lambda)
{
    int first = 1;
    gp_printf(g, "plot ");
    for (int i = 0; i < f->n; i++) {
        struct series *sr = &f->sr[i];
        if (sr->lambda != lambda)
            continue;
        double sc = lambda ? f->lscale : f->scale[sr->y2];
        char using[48];
        if (sc != 1.0)
            snprintf(using, sizeof using, "1:($2/%.0e)", sc);
        else
            snprintf(using, sizeof using, "1:2");
        gp_printf(g, "%s$d%d using %s %s%s title ", first ? "" : ", \\\n     ", i + 1, using,
                  sr->with, sr->y2 ? " axes x1y2" : "");
        gp_quote(g, sr->title);
        first = 0;
        if (sr->points)
            f->points += series_count(sr);
        else
            f->curves++;
    }
    gp_printf(g, "\n");
}

/* Count the titled series of a panel. */
static int
titled(const struct figure *f, int lambda)
{
    int k = 0;
    for (int i = 0; i < f->n; i++)
        k += f->sr[i].lambda == lambda && f->sr[i].title[0] != '\0';
    return k;
}

static void
key_for(struct gp *g, const struct gp_target *tg, const struct plot_spec *sp,
        const struct figure *f, int lambda)
{
    int logs[2] = {(sp->flags & PF_LOGY) != 0, (sp->flags & PF_LOGY2) != 0};
    int k = titled(f, lambda);
    if (k <= 1)
        gp_printf(g, "unset key\n");
    else
        place_key(g, tg, f, lambda, k, logs);   /* on the left: samples first, text after */
}

/* A category as a tick label short enough to slant under a column-wide
 * figure: the trailing " impact" or " zone" left out (the bar's height
 * tells an impact of microseconds from a zone), "-to-" as an arrow,
 * "first double" and "second double" as "double I" and "double II". */
static void
short_category(char *buf, size_t n, const char *tag)
{
    char t[120];
    snprintf(t, sizeof t, "%s", tag);
    size_t l = strlen(t);
    static const char *const tails[] = {" impact", " zone"};
    for (int i = 0; i < 2; i++) {
        size_t tl = strlen(tails[i]);
        if (l > tl && strcmp(t + l - tl, tails[i]) == 0)
            t[l - tl] = '\0';
    }
    const char *ord = "";
    char *rest = t;
    if (strncmp(t, "first ", 6) == 0) {
        ord = " I";
        rest = t + 6;
    } else if (strncmp(t, "second ", 7) == 0) {
        ord = " II";
        rest = t + 7;
    }
    char *to = strstr(rest, "-to-");
    if (to != NULL) {
        *to = '\0';
        snprintf(buf, n, "%s\xe2\x86\x92%s%s", rest, to + 4, ord);
    } else {
        snprintf(buf, n, "%s%s", rest, ord);
    }
}

/* Clustered bars: a row per category (tag), a column per x value. */
static int
write_bars(struct session *s, struct gp *g, const struct gp_target *tg,
           const struct plot_spec *sp, const struct table *t, const struct plot_cols *pc,
           struct figure *f)
{
    const char *tags[PLOT_MAX_SERIES];
    double groups[PLOT_MAX_SERIES];
    int ntags = distinct_tags(sp, t, tags, PLOT_MAX_SERIES), ng = 0;
    for (size_t r = 0; r < t->nrows && ntags >= 0; r++) {
        if (skip_row(sp, t, r))
            continue;
        double x = cell(t, r, pc->x);
        int k = 0;
        while (k < ng && groups[k] != x)
            k++;
        if (k == ng) {
            if (ng == PLOT_MAX_SERIES) {
                ntags = -1;
                break;
            }
            groups[ng++] = x;
        }
    }
    if (ntags < 0) {
        sess_error(s, "plot: too many bars (more than %d categories or groups)",
                   PLOT_MAX_SERIES);
        return -1;
    }
    double *v = xmalloc((size_t)ng * sizeof *v);
    gp_data_begin(g, "d1");
    for (int k = 0; k < ntags; k++) {
        for (int j = 0; j < ng; j++)
            v[j] = NAN;
        for (size_t r = 0; r < t->nrows; r++) {
            if (skip_row(sp, t, r) || strcmp(tag_of(t, r), tags[k]) != 0)
                continue;
            for (int j = 0; j < ng; j++)
                if (cell(t, r, pc->x) == groups[j])
                    v[j] = cell(t, r, pc->y[0]);
        }
        char cat[256];   /* room for both halves of the tag around the arrow */
        short_category(cat, sizeof cat, tags[k]);
        gp_text(g, cat);
        gp_printf(g, " ");
        gp_data_row(g, v, (size_t)ng);
    }
    gp_data_end(g);
    free(v);
    /* Room above the tallest bar for the key (a decade and a half of the
     * logarithmic axis, a third of a linear one). */
    double top = -INFINITY, bottom = INFINITY;
    for (size_t r = 0; r < t->nrows; r++)
        if (!skip_row(sp, t, r) && isfinite(cell(t, r, pc->y[0]))) {
            top = fmax(top, cell(t, r, pc->y[0]));
            bottom = fmin(bottom, cell(t, r, pc->y[0]));
        }
    gp_printf(g, "set style data histograms\n"
                 "set style histogram clustered gap 1\n"
                 "set style fill solid 0.85 border lc rgb \"#000000\"\n"
                 "set xtics rotate by 35 right nomirror font \",%.3g\"\n"
                 "unset mxtics\n"
                 "set grid noxtics\n", 0.8 * gp_font_points(tg));
    if (isfinite(top) && top > 0 && (sp->flags & PF_LOGY))
        gp_printf(g, "set yrange [*:%.6g]\n", top * pow(10.0, 2.0));
    else if (isfinite(top))
        gp_printf(g, "set yrange [*:%.6g]\n", top + 0.5 * (top - fmin(0.0, bottom)));
    if (ng > 1)
        gp_printf(g, "set key top left reverse Left\n");
    else
        gp_printf(g, "unset key\n");
    gp_printf(g, "plot ");
    for (int j = 0; j < ng; j++) {
        char title[120], unit[24];
        unit_text(unit, sizeof unit, t->unit[pc->x]);
        col_markup(title, sizeof title, t->col[pc->x]);
        snprintf(title + strlen(title), sizeof title - strlen(title), " = %.6g%s%s", groups[j],
                 unit[0] ? " " : "", unit);
        gp_printf(g, "%s$d1 using %d%s lt %d dt 1 title ", j ? ", \\\n     " : "", j + 2,
                  j ? "" : ":xtic(1)", j + 2);
        gp_quote(g, title);
        f->curves++;
    }
    gp_printf(g, "\n");
    return 0;
}

/* Characters of the title's font that fit across a share frac of the
 * target: a character is about 0.55 em wide, the title's em 0.85 of the
 * labels'.  Also on svg: the title is centred, so its width is the
 * viewer's font's, not svg.trm's guess (gp_text_scale). */
static int
title_chars(const struct gp_target *tg, double frac)
{
    double w = tg->width > 0 ? tg->width : GP_PIXELS_W;
    double em = 0.85 * gp_font_points(tg) * (tg->term == GP_TERM_PNG ? 4.0 / 3.0 : 1.0);
    return (int)(frac * w / (0.55 * em));
}

/* Break the key into lines at ", " or "; " so that no line is longer than
 * maxc characters of text (markup does not count). */
static void
wrap_key(char *key, int maxc)
{
    int col = 0;
    char *last = NULL;
    for (char *p = key; *p; p++) {
        if (p[0] == '{' && p[1] == '/') {
            /* A font switch "{/:Italic ": up to the space, no text. */
            while (p[1] != '\0' && p[1] != ' ')
                p++;
            continue;
        }
        if (strchr("{}~_^", *p) != NULL)
            continue;
        if ((p[0] == ',' || p[0] == ';') && p[1] == ' ')
            last = p + 1;
        if (((unsigned char)*p & 0xc0) != 0x80)
            col++;
        if (col > maxc && last != NULL) {
            *last = '\n';
            col = (int)(p - last);
            last = NULL;
        }
    }
}

/* The title line: --title, else the compact key (and the window of a
 * trajectory figure), in a smaller font than the labels. */
static void
write_title(struct session *s, struct gp *g, const struct gp_target *tg,
            const struct plot_spec *sp, const struct table *t, const struct plot_args *a,
            const char *window)
{
    char key[600];
    if (a->title != NULL) {
        if (a->title[0] == '\0')
            return;
        snprintf(key, sizeof key, "%s", a->title);
    } else {
        /* The swept parameter, or a map's two, are on the axes. */
        char skip[200] = "";
        if ((sp->flags & PF_LAMBDA) && t->ncols > 0)
            snprintf(skip, sizeof skip, "%s", t->col[0]);
        else if (sp->style == PS_MAP && t->ncols > 1)
            snprintf(skip, sizeof skip, "%s %s", t->col[0], t->col[1]);
        param_key(s, sp, skip[0] ? skip : NULL, key, sizeof key);
        if (window[0])
            snprintf(key + strlen(key), sizeof key - strlen(key), "%s%s", key[0] ? "; " : "",
                     window);
    }
    if (key[0] == '\0')
        return;
    /* gnuplot centres the title over the plot area: the contact mode's
     * tick names ("drive impact") push that area right, so its lines are
     * kept to 0.75 of the width instead of 0.92. */
    if (a->title == NULL)
        wrap_key(key, title_chars(tg, a->var != NULL && strcmp(a->var, "mode") == 0 ? 0.75
                                                                                     : 0.92));
    gp_printf(g, "set title ");
    gp_quote(g, key);
    gp_printf(g, " font \",%.3g\"\n", 0.85 * gp_font_points(tg));
}

/* --xrange and --yrange must leave some of the figure's data inside: an
 * empty window is refused, saying where the data are, instead of an empty
 * frame or gnuplot's "all points y value undefined".  The points (x, y),
 * n of them; 0, or -1 after reporting the error. */
static int
zoom_holds(struct session *s, const struct plot_args *a, const double *x, const double *y,
           size_t n)
{
    if (!a->have_xrange && !a->have_yrange)
        return 0;
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    for (size_t j = 0; j < n; j++) {
        double u = x[j], v = y[j];
        if (!isfinite(u) || !isfinite(v))
            continue;
        if ((!a->have_xrange || (u >= a->xrange[0] && u <= a->xrange[1]))
            && (!a->have_yrange || (v >= a->yrange[0] && v <= a->yrange[1])))
            return 0;
        xlo = fmin(xlo, u);
        xhi = fmax(xhi, u);
        ylo = fmin(ylo, v);
        yhi = fmax(yhi, v);
    }
    if (!isfinite(xlo)) {
        sess_error(s, "plot: the figure has no data to zoom into");
        return -1;
    }
    sess_error(s, "plot: %s%s%s hold%s none of the figure's data (x over %.6g..%.6g, y over "
               "%.6g..%.6g)", a->have_xrange ? "--xrange" : "",
               a->have_xrange && a->have_yrange ? " and " : "",
               a->have_yrange ? "--yrange" : "", a->have_xrange && a->have_yrange ? "" : "s",
               xlo, xhi, ylo, yhi);
    return -1;
}

/* Categorical colours of PS_MAP: the Okabe-Ito set, then five more of
 * Tol's muted set, twelve that differ from each other also for the common
 * colour deficiencies.  Past twelve classes a class is not given a colour
 * again: its cells are a light neutral with the class's symbol in each. */
static const char *const map_colours[] = {
    "#56B4E9", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#0072B2", "#F0E442", "#999999",
    "#882255", "#44AA99", "#117733", "#AA4499"
};
#define MAP_NCOLOURS ((int)(sizeof map_colours / sizeof map_colours[0]))
#define MAP_NEUTRAL "#f4f4f4"
#define MAP_MAX_CLASSES 256

static int
dbl_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The smallest positive gap between the values of column c (1 if none). */
static double
grid_step(const struct table *t, int c)
{
    double *v = xcalloc(t->nrows + 1, sizeof *v), h = HUGE_VAL;
    for (size_t r = 0; r < t->nrows; r++)
        v[r] = cell(t, r, c);
    qsort(v, t->nrows, sizeof *v, dbl_cmp);
    for (size_t r = 1; r < t->nrows; r++)
        if (v[r] > v[r - 1])
            h = fmin(h, v[r] - v[r - 1]);
    free(v);
    return isfinite(h) ? h : 1.0;
}

/* Characters of text in an enhanced-text string (markup left out). */
static size_t
text_chars(const char *s)
{
    size_t l = 0;
    for (const char *p = s; *p; p++) {
        if (p[0] == '{' && p[1] == '/') {
            while (p[1] != '\0' && p[1] != ' ')
                p++;
            continue;
        }
        l += ((unsigned char)*p & 0xc0) != 0x80 && strchr("{}~_^", *p) == NULL;
    }
    return l;
}

/* The symbol drawn in the cells of a class past the colours: the period
 * of a P-N class, else the first letter of its name, else a letter not
 * yet taken; distinct from those already in used (n of them). */
static void
class_symbol(const char *label, char used[][8], int n, char *out, size_t size)
{
    const char *spare = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";
    char want[8] = "";
    if (label[0] != '\0' && label[1] == ' ')   /* a basins tag, "A P-2": its letter */
        snprintf(want, sizeof want, "%c", label[0]);
    else if (strncmp(label, "P-", 2) == 0 && label[2] >= '0' && label[2] <= '9')
        snprintf(want, sizeof want, "%.5s", label + 2);
    else if (label[0] >= 'a' && label[0] <= 'z')
        snprintf(want, sizeof want, "%c", label[0] - 'a' + 'A');
    else if (label[0] != '\0' && strchr(spare, label[0]) != NULL)
        snprintf(want, sizeof want, "%c", label[0]);
    for (const char *p = spare;; p++) {
        int taken = want[0] == '\0';
        for (int k = 0; k < n && !taken; k++)
            taken = strcmp(used[k], want) == 0;
        if (!taken || *p == '\0')
            break;
        snprintf(want, sizeof want, "%c", *p);
    }
    snprintf(out, size, "%s", want);
}

/* A class's key entry: its label, the exponent's classes ("lambda <= 0.01")
 * with the symbol and the relation typeset. */
static void
class_title(char *out, size_t n, const char *label)
{
    static const char *const subst[][2] = {
        {"lambda", "{/:Italic \xce\xbb}_1"}, {"<=", "\xe2\x89\xa4"}, {">=", "\xe2\x89\xa5"},
    };
    size_t len = 0;
    out[0] = '\0';
    for (const char *p = label; *p && len + 1 < n;) {
        size_t k = 0, nsub = sizeof subst / sizeof subst[0];
        while (k < nsub && strncmp(p, subst[k][0], strlen(subst[k][0])) != 0)
            k++;
        if (k < nsub) {
            len += (size_t)snprintf(out + len, n - len, "%s", subst[k][1]);
            p += strlen(subst[k][0]);
        } else {
            out[len++] = *p++;
            out[len] = '\0';
        }
        if (len >= n)
            len = n - 1;
    }
}

/* The classes of a map's cells: each one's label (the table's tag), cell
 * count, colour (-1: a symbol in a neutral cell) or symbol, and key entry. */
struct map_classes {
    int n;                    /* classes 0..n-1 (some may have no cell) */
    const char *lab[MAP_MAX_CLASSES];
    long count[MAP_MAX_CLASSES];
    int colour[MAP_MAX_CLASSES];
    char sym[MAP_MAX_CLASSES][8];
    char title[MAP_MAX_CLASSES][300];
};

/* The classes of column cc: the colours go to the classes of the most
 * cells (ties: the first), the others get distinct symbols; a key entry
 * names a symbol the label does not begin with. */
static void
map_classes_make(const struct table *t, int cc, struct map_classes *mc)
{
    memset(mc, 0, sizeof *mc);
    for (size_t r = 0; r < t->nrows; r++) {
        double c = cell(t, r, cc);
        if (!(c >= 0.0 && c < MAP_MAX_CLASSES))
            continue;
        mc->lab[(int)c] = tag_of(t, r);
        mc->count[(int)c]++;
        if ((int)c + 1 > mc->n)
            mc->n = (int)c + 1;
    }
    for (int k = 0; k < mc->n; k++) {
        int rank = 0;
        for (int q = 0; q < mc->n; q++)
            rank += mc->count[q] > mc->count[k] || (mc->count[q] == mc->count[k] && q < k);
        mc->colour[k] = mc->count[k] > 0 && rank < MAP_NCOLOURS ? rank : -1;
    }
    char used[MAP_MAX_CLASSES][8];
    int nused = 0;
    for (int k = 0; k < mc->n; k++)
        if (mc->count[k] > 0 && mc->colour[k] < 0) {
            class_symbol(mc->lab[k] != NULL ? mc->lab[k] : "", used, nused, mc->sym[k],
                         sizeof mc->sym[k]);
            snprintf(used[nused++], sizeof used[0], "%s", mc->sym[k]);
        }
    for (int k = 0; k < mc->n; k++) {
        const char *l = mc->lab[k] != NULL ? mc->lab[k] : "";
        int named = strncmp(l, "P-", 2) == 0 || (l[0] != '\0' && l[1] == ' ');
        if (mc->count[k] > 0 && mc->colour[k] < 0 && !named)
            snprintf(mc->title[k], sizeof mc->title[k], "%s = %s", mc->sym[k], l);
        else
            class_title(mc->title[k], sizeof mc->title[k], l);
    }
}

/* The map's x and y ranges: the cells' centres a half step out (hx, hy
 * the grid steps), or the user's --xrange and --yrange, which must hold
 * some cells (-1 after reporting). */
static int
map_ranges(struct session *s, const struct table *t, const struct plot_args *a, double hx,
           double hy, double xr[2], double yr[2])
{
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
    for (size_t r = 0; r < t->nrows; r++) {
        x0 = fmin(x0, cell(t, r, 0));
        x1 = fmax(x1, cell(t, r, 0));
        y0 = fmin(y0, cell(t, r, 1));
        y1 = fmax(y1, cell(t, r, 1));
    }
    xr[0] = a->have_xrange ? a->xrange[0] : x0 - hx / 2;
    xr[1] = a->have_xrange ? a->xrange[1] : x1 + hx / 2;
    yr[0] = a->have_yrange ? a->yrange[0] : y0 - hy / 2;
    yr[1] = a->have_yrange ? a->yrange[1] : y1 + hy / 2;
    if (!a->have_xrange && !a->have_yrange)
        return 0;
    double *xs = xcalloc(t->nrows, sizeof *xs), *ys = xcalloc(t->nrows, sizeof *ys);
    for (size_t r = 0; r < t->nrows; r++) {
        xs[r] = cell(t, r, 0);
        ys[r] = cell(t, r, 1);
    }
    int rc = zoom_holds(s, a, xs, ys, t->nrows);
    free(xs);
    free(ys);
    return rc;
}

/* The key: in the key's font (0.85 of the labels', down to 0.55 for
 * many entries), an entry is its sample (4 em with the gaps) and its text
 * (0.6 em a character), a line 1.25 em of the labels' font (gnuplot
 * spaces the key's lines by the terminal's font, not the key's; measured
 * on 800x600 paper figures), the title, tick labels and axis labels
 * 6.5 em of the height.  Those are pngcairo's, which measures the font;
 * on svg every width in characters and every height in lines is scaled
 * by gp_text_scale (gnuplot.c).  With pngcairo's sizes, a key of ten
 * classes that fits in a PNG was too tall for the same SVG: gnuplot split
 * it into two columns, the columns took the frame's width and gnuplot
 * refused the figure ("canvas area too small").  Beside the plot when one or two
 * columns of it fit in 40 % of the width and the height of the frame;
 * beneath otherwise, in as many columns as fit across and no more than
 * 30 % of the height.  The frame's share of the width and height left:
 * *frame, *frame_h. */
static void
map_key(struct gp *g, const struct gp_target *tg, const struct map_classes *mc,
        const struct figure *f, double *frame, double *frame_h)
{
    double w = tg->width > 0 ? tg->width : GP_PIXELS_W;
    double h = tg->height > 0 ? tg->height : GP_PIXELS_H;
    double em = gp_font_points(tg) * (tg->term == GP_TERM_PNG ? 4.0 / 3.0 : 1.0);
    int entries = 0;
    size_t longest = 0;
    for (int k = 0; k < mc->n; k++)
        if (mc->count[k] > 0) {
            longest = text_chars(mc->title[k]) > longest ? text_chars(mc->title[k]) : longest;
            entries++;
        }
    for (int i = 0; i < f->n; i++) {
        longest = text_chars(f->sr[i].title) > longest ? text_chars(f->sr[i].title) : longest;
        entries += f->sr[i].title[0] != '\0';
    }
    /* svg: every line (the key's, the title's, the tick labels' and the
     * axis labels') vs times pngcairo's height, every character hs times
     * its width. */
    const int svg = tg->term == GP_TERM_SVG;
    double hs, vs;
    gp_text_scale(tg, &hs, &vs);
    const double cw = 0.6 * hs, lh = 1.25 * vs;
    *frame = 0.7;
    *frame_h = 0.7;
    for (double ks = 0.85; ks > 0.5; ks -= 0.05) {
        double kem = ks * em, colw = (cw * (double)longest + 4.0) * kem;
        /* svg: one line more of slack, as these are svg.trm's sizes
         * scaled, not measured (700x350 with four classes was refused
         * without it). */
        int rows_fit = (int)((h - 6.5 * vs * em - (svg ? lh * em : 0.0)) / (lh * em));
        rows_fit = rows_fit < 1 ? 1 : rows_fit;
        int cols = (entries + rows_fit - 1) / rows_fit;
        int across = (int)(0.95 * w / colw);
        across = across < 1 ? 1 : across;
        int below = (entries + across - 1) / across;
        int last = ks - 0.05 <= 0.5;
        if (cols <= 2 && cols * colw <= 0.4 * w) {
            gp_printf(g, "set key outside right top vertical Left reverse noopaque nobox "
                         "samplen 1.5 spacing 1.1 maxrows %d font \",%.3g\"\n",
                      (entries + cols - 1) / cols, ks * gp_font_points(tg));
            *frame = 1.0 - (6.5 * hs * em + cols * colw) / w;
            *frame_h = 1.0 - 6.0 * vs * em / h;
            return;
        }
        if (below * lh * em <= 0.3 * h || last) {
            gp_printf(g, "set key outside bottom center vertical Left reverse noopaque nobox "
                         "samplen 1.5 spacing 1.1 maxrows %d font \",%.3g\"\n", below,
                      ks * gp_font_points(tg));
            *frame = 1.0 - 7.5 * hs * em / w;
            *frame_h = 1.0 - (6.0 * vs * em + below * lh * em) / h;
            return;
        }
    }
}

/* The data blocks (one per class, and the figure's series) and the plot
 * command: the boxes of each class, the symbols of those past the colours
 * (as large as the labels' font, smaller when a cell is small: 0.7 of its
 * height, 0.8 of its width over the characters), the series. */
static void
map_plot(struct gp *g, const struct gp_target *tg, const struct table *t, int cc,
         const struct map_classes *mc, struct figure *f, double cellw, double cellh, double hx,
         double hy)
{
    for (int k = 0; k < mc->n; k++) {
        if (mc->count[k] == 0)
            continue;
        char name[16];
        snprintf(name, sizeof name, "c%d", k);
        gp_data_begin(g, name);
        for (size_t r = 0; r < t->nrows; r++)
            if (cell(t, r, cc) == k) {
                double v[2] = {cell(t, r, 0), cell(t, r, 1)};
                gp_data_row(g, v, 2);
            }
        gp_data_end(g);
    }
    if (f->n > 0)
        write_blocks(g, f);
    double px_pt = tg->term == GP_TERM_PNG ? 4.0 / 3.0 : 1.0;
    /* The success line counts the cells as the figure's points. */
    f->points += t->nrows;
    int first = 1;
    gp_printf(g, "plot ");
    for (int k = 0; k < mc->n; k++) {
        if (mc->count[k] == 0)
            continue;
        /* A border of the fill's colour: no seams between the cells. */
        const char *fill = mc->colour[k] >= 0 ? map_colours[mc->colour[k]] : MAP_NEUTRAL;
        gp_printf(g, "%s$c%d using 1:2:(%.10g):(%.10g) with boxxyerror lw 0.5 dt solid "
                  "fc rgb \"%s\" fs solid 1.0 border lc rgb \"%s\" title ",
                  first ? "" : ", \\\n     ", k, hx / 2, hy / 2, fill, fill);
        gp_quote(g, mc->title[k]);
        first = 0;
    }
    for (int k = 0; k < mc->n; k++) {
        if (mc->count[k] == 0 || mc->colour[k] >= 0)
            continue;
        double fs = fmin(gp_font_points(tg), fmin(0.7 * cellh,
                         0.8 * cellw / (0.6 * (double)strlen(mc->sym[k]))) / px_pt);
        gp_printf(g, ", \\\n     $c%d using 1:2:(", k);
        gp_quote(g, mc->sym[k]);
        gp_printf(g, ") with labels center font \",%.3g\" tc rgb \"#000000\" notitle",
                  fmax(3.0, fs));
    }
    for (int i = 0; i < f->n; i++) {
        gp_printf(g, ", \\\n     $d%d using 1:2 %s title ", i + 1, f->sr[i].with);
        gp_quote(g, f->sr[i].title);
        f->curves++;
    }
    gp_printf(g, "\n");
}

/* PS_MAP: a box per row at (x, y), one step wide and high, filled by the
 * class index in pc's column: a colour each for the twelve largest
 * classes, a symbol in a neutral cell for the others; the key, one entry
 * per class in the class order (the period's), beside the plot or, when
 * it is too wide for that, beneath. */
static int
write_map(struct session *s, struct gp *g, const struct gp_target *tg,
          const struct plot_spec *sp, const struct table *t, const struct plot_cols *pc,
          const struct plot_args *a, struct figure *f)
{
    if (t->ncols < 3 || t->nrows == 0) {
        sess_error(s, "plot: the %s table has no cells", t->name);
        return -1;
    }
    struct map_classes *mc = xcalloc(1, sizeof *mc);
    map_classes_make(t, pc->y[0], mc);
    char label[300];
    write_title(s, g, tg, sp, t, a, "");
    axis_label(label, sizeof label, sp->xlabel, t, 0, 1.0);
    gp_printf(g, "set xlabel ");
    gp_quote(g, label);
    axis_label(label, sizeof label, sp->ylabel, t, 1, 1.0);
    gp_printf(g, "\nset ylabel ");
    gp_quote(g, label);
    gp_printf(g, "\n");
    double hx = grid_step(t, 0), hy = grid_step(t, 1), xr[2], yr[2];
    if (map_ranges(s, t, a, hx, hy, xr, yr) != 0) {
        free(mc);
        return -1;
    }
    gp_printf(g, "set xrange [%.10g:%.10g]\nset yrange [%.10g:%.10g]\n", xr[0], xr[1], yr[0],
              yr[1]);
    /* --loci: the loci of continue2 in the map's two parameters. */
    if (a->loci) {
        sd_err e;
        const param_desc *px = params_lookup(t->col[0], &e);
        const param_desc *py = params_lookup(t->col[1], &e);
        if (px != NULL && py != NULL)
            contui_loci_series(s, px, py, f);
        if (f->n == 0) {
            sess_error(s, "plot: --loci: no locus in (%s, %s) yet: `continue2 pd|fold|grazing "
                          "%s TO` from a branch in %s traces one", t->col[0],
                       t->col[1], t->col[1], t->col[0]);
            free(mc);
            return -1;
        }
    }
    double frame, frame_h;
    map_key(g, tg, mc, f, &frame, &frame_h);
    tics_range(g, tg, 0, xr[0], xr[1], fmax(0.15, frame));
    tics_range(g, tg, 1, yr[0], yr[1], fmax(0.1, frame_h));
    gp_printf(g, "unset colorbox\nunset grid\nset style fill solid 1.0 noborder\n");
    double w = tg->width > 0 ? tg->width : GP_PIXELS_W;
    double h = tg->height > 0 ? tg->height : GP_PIXELS_H;
    double cellw = fmax(1.0, frame * w * hx / (xr[1] - xr[0]));
    double cellh = fmax(1.0, frame_h * h * hy / (yr[1] - yr[0]));
    map_plot(g, tg, t, pc->y[0], mc, f, cellw, cellh, hx, hy);
    free(mc);
    return 0;
}

/* The figure's series: the table's columns (coinciding ones merged), the
 * episode over its context, the trajectory's extras, --branches over the
 * grey sweep, the exponent panel's series; *lambda 1 when there is one.
 * -1 after reporting. */
static int
figure_series(struct session *s, const struct gp_target *tg, const struct plot_spec *sp,
              const struct table *t, const struct plot_cols *pc, const struct plot_args *a,
              const struct dyn_window *w, size_t r0, size_t r1, size_t e0, size_t e1,
              struct figure *f, int *lambda)
{
    if (table_series(s, f, tg, sp, t, pc, r0, r1) != 0)
        return -1;
    figure_merge_equal(f);
    if ((sp->flags & PF_EPISODE) && f->n == 1) {
        /* The episode itself over its context (mesh or gap before and
         * after), each sample of it marked. */
        snprintf(f->sr[0].title, sizeof f->sr[0].title, "mesh or gap");
        snprintf(f->sr[0].with, sizeof f->sr[0].with, "with lines lc rgb \"#808080\" lw 1");
        struct series *ep = series_add(f, "impact episode",
                                       "with lines lt 3 lw 2 dt 1");
        for (size_t r = e0; r <= e1; r++)
            series_point(ep, cell(t, r, pc->x), cell(t, r, pc->y[0]));
    }
    double tau_lo = t->nrows ? cell(t, r0, pc->x) : 0, tau_hi = t->nrows ? cell(t, r1, pc->x) : 0;
    traj_extras(s, f, sp, w, a->var, tau_lo, tau_hi);
    int nsweep = f->n;
    if (a->branches) {
        if (contui_figure_series(s, f) == 0) {
            const char *pn = t->ncols > 0 ? t->col[0] : "P";
            sess_error(s, "plot: --branches: no branch of `continue` in %s yet: `set %s X; "
                          "run; orbit` finds a periodic orbit at X, then `continue %s TO` "
                          "traces its branch", pn, pn, pn);
            return -1;
        }
        /* The branches (and their bifurcations and the loci's crossings)
         * are in x-bar: in engineering units scaled as the sweep's points,
         * by the sweep's D_c in um (the bifurcation table's dte). */
        const sweep *sw = sweepui_current(s);
        const double ke = (sp->flags & PF_ENG) && sw != NULL ? sweepui_eng_factor(s, sw, 0) : 0.0;
        const double kx = ke > 0.0 ? ke : 1.0;
        for (int i = nsweep; kx != 1.0 && i < f->n; i++)
            for (size_t j = 0; j < f->sr[i].n; j++)
                f->sr[i].y[j] *= kx;
        /* The sweep's points grey beneath the coloured branches. */
        for (int i = 0; i < nsweep; i++) {
            char *lt = strstr(f->sr[i].with, "lt ");
            if (lt != NULL && f->sr[i].points) {
                char rest[120];
                size_t skip = 3 + strspn(lt + 3, "0123456789");
                snprintf(rest, sizeof rest, "%s", lt + skip);
                snprintf(lt, sizeof f->sr[i].with - (size_t)(lt - f->sr[i].with),
                         "lc rgb \"#a8a8a8\"%s", rest);
            }
        }
    }
    *lambda = 0;
    if (sp->flags & PF_LAMBDA) {
        lambda_series(f, t, pc->x);
        for (int i = 0; i < f->n; i++)
            *lambda |= f->sr[i].lambda;
    }
    return 0;
}

/* --xrange and --yrange must hold some of the main panel's points, on its
 * left axis (0, or -1 after reporting). */
static int
figure_zoom_holds(struct session *s, const struct plot_args *a, const struct figure *f)
{
    if (a->have_xrange || a->have_yrange) {
        size_t tot = 0, k = 0;
        for (int i = 0; i < f->n; i++)
            if (!f->sr[i].lambda && !f->sr[i].y2)
                tot += f->sr[i].n;
        double *xs = xcalloc(tot + 1, sizeof *xs), *ys = xcalloc(tot + 1, sizeof *ys);
        for (int i = 0; i < f->n; i++)
            if (!f->sr[i].lambda && !f->sr[i].y2)
                for (size_t j = 0; j < f->sr[i].n; j++, k++) {
                    xs[k] = f->sr[i].x[j];
                    ys[k] = f->sr[i].y[j] / f->scale[0];   /* as on the axis */
                }
        int rc = zoom_holds(s, a, xs, ys, tot);
        free(xs);
        free(ys);
        return rc;
    }
    return 0;
}

/* The axes: labels (x, y, y2 and its tics), the contact mode's names, the
 * x tick density, fixed ranges of flat data, log scales, the phase
 * portrait's zero axis and offsets, time edge to edge. */
static void
figure_axes(struct gp *g, const struct gp_target *tg, const struct plot_spec *sp,
            const struct table *t, const struct plot_cols *pc, const struct plot_args *a,
            struct figure *f)
{
    char label[300];
    axis_label(label, sizeof label, sp->xlabel, t, pc->x, 1.0);
    gp_printf(g, "set xlabel ");
    gp_quote(g, label);
    axis_label(label, sizeof label, a->var != NULL ? var_label(a->var) : sp->ylabel, t,
               pc->y[0], f->scale[0]);
    gp_printf(g, "\nset ylabel ");
    gp_quote(g, label);
    gp_printf(g, "\n");
    for (int i = 0; i < pc->n; i++)
        if (pc->kind[i] == 2) {
            axis_label(label, sizeof label, sp->y2label, t, pc->y[i], f->scale[1]);
            gp_printf(g, "set y2label ");
            gp_quote(g, label);
            gp_printf(g, "\nset y2tics out nomirror\nset my2tics\nset border 11\n"
                         "set ytics nomirror\n");
            if (sp->flags & PF_LOGY2)
                gp_printf(g, "set logscale y2\n");
            break;
        }
    if (a->var != NULL && strcmp(a->var, "mode") == 0)
        gp_printf(g, "set ytics (\"gap\" 0, \"drive mesh\" 1, \"back mesh\" 2, "
                     "\"drive impact\" 3, \"back impact\" 4)\nunset mytics\n");
    x_tics(g, tg, f, a, a->var != NULL && strcmp(a->var, "mode") == 0 ? 0.55
                        : a->branches ? 0.5 : 0.7);
    fixed_range(g, f, 0, 0, 1.0);
    fixed_range(g, f, 1, 0, f->scale[0]);
    fixed_range(g, f, 2, 0, f->scale[1]);
    if (sp->flags & PF_LOGX)
        gp_printf(g, "set logscale x\n");
    if (sp->flags & PF_LOGY)
        gp_printf(g, "set logscale y\n");
    if (sp->flags & PF_PHASE)   /* the offsets keep a backlash line off the frame */
        gp_printf(g, "set xzeroaxis lt 0 lc rgb \"#808080\"\n"
                     "set offsets graph 0.02, graph 0.02, 0, 0\n");
    else if (sp->flags & PF_HIST)
        gp_printf(g, "set autoscale xfix\n");   /* time runs edge to edge */
}

/* The key, and the right and top margins (screen fractions) the panels
 * share: with --branches outside the data on the right, else where the
 * data leave room (key_for). */
static void
figure_key(struct gp *g, const struct gp_target *tg, const struct plot_spec *sp,
           const struct plot_args *a, const struct figure *f, double *rm_out, double *tm_out)
{
    double fw = tg->width > 0 ? tg->width : GP_PIXELS_W;
    double h = tg->height > 0 ? tg->height : GP_PIXELS_H;
    double em = gp_font_points(tg) * (tg->term == GP_TERM_PNG ? 4.0 / 3.0 : 1.0);
    double rm = 1.0 - fmin(0.1, 1.2 * em / fw), tm = 1.0 - fmin(0.3, 2.4 * em / h);
    if (a->branches) {
        /* The key outside the data, on the right of the frame (of both
         * panels, which keep their x axes aligned): its widest entry, in
         * the key's font of 0.85 of the labels', 0.6 em a character and
         * 4 em of sample and gaps. */
        size_t longest = 0;
        for (int i = 0; i < f->n; i++)
            if (!f->sr[i].lambda && text_chars(f->sr[i].title) > longest)
                longest = text_chars(f->sr[i].title);
        double kw = (0.6 * (double)longest + 4.0) * 0.85 * em;
        rm = fmax(0.45, 1.0 - (kw + 0.5 * em) / fw);
        gp_printf(g, "set rmargin at screen %.4f\n"
                     "set key at screen %.4f,%.4f left top vertical Left reverse noopaque "
                     "nobox samplen 2 spacing 1.1 font \",%.3g\"\n", rm,
                  rm + 0.5 * em / fw, tm, 0.85 * gp_font_points(tg));
    } else {
        key_for(g, tg, sp, f, 0);
    }
    *rm_out = rm;
    *tm_out = tm;
}

/* The diagram over its exponent panel, on one parameter axis. */
static void
figure_two_panels(struct gp *g, const struct gp_target *tg, const struct plot_spec *sp,
                  const struct table *t, const struct plot_cols *pc, const struct plot_args *a,
                  struct figure *f, double rm, double tm)
{
    char label[300];
    double fw = tg->width > 0 ? tg->width : GP_PIXELS_W;
    double h = tg->height > 0 ? tg->height : GP_PIXELS_H;
    double em = gp_font_points(tg) * (tg->term == GP_TERM_PNG ? 4.0 / 3.0 : 1.0);
    /* Two panels on one parameter axis: the diagram over the exponent,
     * with the same x range and the same left and right margins so that
     * the axes line up.  Margins in screen fractions from the text size:
     * the y label and five-character tick labels on the left (5.6 em),
     * the tick labels and the x label below (4.2 em), the title above. */
    struct extent e;
    panel_extent(f, 0, &e);
    /* On svg wider and taller, as svg.trm lays text out (gp_text_scale):
     * with pngcairo's margins gnuplot's svg terminal left out the x label
     * and the exponent's y label, which fell off the canvas. */
    double hs, vs;
    gp_text_scale(tg, &hs, &vs);
    double lm = fmin(0.3, 5.6 * hs * em / fw);
    double bm = fmin(0.3, 4.2 * vs * em / h);
    double gap = 0.6 * vs * em / h, split = bm + 0.34 * (tm - bm);
    if (a->have_xrange)
        gp_printf(g, "set xrange [%.10g:%.10g]\n", a->xrange[0], a->xrange[1]);
    else
        gp_printf(g, "set xrange [%.10g:%.10g]\n", e.xlo, e.xhi);
    gp_printf(g, "set multiplot\n"
                 "set lmargin at screen %.4f\nset rmargin at screen %.4f\n"
                 "set tmargin at screen %.4f\nset bmargin at screen %.4f\n"
                 "set format x \"\"\nset xlabel \"\"\n", lm, rm, tm, split + gap);
    write_plot(g, f, 0);
    /* The key's room may have set the diagram's y range: not the exponent's. */
    gp_printf(g, "unset title\nset tmargin at screen %.4f\nset bmargin at screen %.4f\n"
                 "set format x \"%%h\"\nset autoscale y\n", split - gap, bm);
    axis_label(label, sizeof label, sp->xlabel, t, pc->x, 1.0);
    gp_printf(g, "set xlabel ");
    gp_quote(g, label);
    /* The exponent is a rate per unit of the dimensionless time tau; below
     * 0.01 (or from 10^4) in a power of ten, as the diagram's axis is, so
     * that its tick labels leave the label room. */
    const double ls = f->lscale;
    char unit[40] = "1";
    if (ls != 1.0)
        snprintf(unit, sizeof unit, "10^{%d}", (int)lround(log10(ls)));
    gp_printf(g, "\nset ylabel \"{/:Italic \xce\xbb}_1 (%s/{/:Italic \xcf\x84})\"\n"
                 "set xzeroaxis lt 0 lc rgb \"#606060\" lw 1\n", unit);
    /* Three or four ticks on the short panel. */
    struct extent le;
    panel_extent(f, 1, &le);
    le.ylo[0] /= ls;
    le.yhi[0] /= ls;
    double lr = fmax(le.yhi[0], 0.0) - fmin(le.ylo[0], 0.0);
    if (isfinite(le.ylo[0]) && flat(le.ylo[0], le.yhi[0])) {
        /* One value (or one for all): its range from 0, whose line is
         * drawn, as gnuplot cannot scale to a range of no height. */
        double c = le.yhi[0], pad = 0.15 * (lr > 0 ? lr : 1.0);
        gp_printf(g, "set yrange [%.6g:%.6g]\n", fmin(c, 0.0) - pad, fmax(c, 0.0) + pad);
        if (lr == 0)
            lr = 2.0 * pad;
    }
    if (lr > 0) {
        double raw = lr / 3.0, p = pow(10.0, floor(log10(raw)));
        double st = raw / p < 1.5 ? p : raw / p < 3.5 ? 2 * p : raw / p < 7.5 ? 5 * p : 10 * p;
        gp_printf(g, "set ytics %.6g\nset mytics 2\n", st);
    }
    key_for(g, tg, sp, f, 1);
    write_plot(g, f, 1);
    gp_printf(g, "unset multiplot\n");
}

/* Everything after the header: labels, axes, data, the plot command(s). */
int
write_figure(struct session *s, struct gp *g, const struct gp_target *tg,
             const struct plot_spec *sp, const struct table *t, const struct plot_cols *pc,
             const struct plot_args *a, const struct dyn_window *w, struct figure *f)
{
    if (sp->style == PS_MAP)
        return write_map(s, g, tg, sp, t, pc, a, f);
    char label[300], window[120] = "";
    int lambda;
    size_t r0 = 0, r1 = t->nrows ? t->nrows - 1 : 0, e0 = 0, e1 = 0;
    if (sp->flags & PF_EPISODE) {
        if (pick_episode(s, t, a->episode, &r0, &r1, &e0, &e1) != 0)
            return -1;
        /* The period from tau (the table's first column), the instants
         * in the x axis's units. */
        const int eng = (sp->flags & PF_ENG) != 0;
        snprintf(window, sizeof window, "impact episode at %s = %.5g\xe2\x80\x93%.5g%s (period "
                 "%lld)", eng ? SYM_T : SYM_TAU, cell(t, e0, pc->x), cell(t, e1, pc->x),
                 eng ? " ms" : "", (long long)floor(cell(t, e0, 0) / s->mdl.T) + 1);
    } else if (sp->flags & (PF_HIST | PF_POINCARE)) {
        snprintf(window, sizeof window, "periods %lld\xe2\x80\x93%lld", (long long)w->from,
                 (long long)w->to);
    }
    write_title(s, g, tg, sp, t, a, window);
    if (sp->style == PS_BARS) {
        axis_label(label, sizeof label, sp->ylabel, t, pc->y[0], 1.0);
        gp_printf(g, "set ylabel ");
        gp_quote(g, label);
        gp_printf(g, "\n");
        if (sp->flags & PF_LOGY)
            gp_printf(g, "set logscale y\nset format y \"10^{%%L}\"\n");
        return write_bars(s, g, tg, sp, t, pc, f);
    }
    if (figure_series(s, tg, sp, t, pc, a, w, r0, r1, e0, e1, f, &lambda) != 0)
        return -1;
    f->scale[0] = axis_scale(f, 0, 0);
    f->scale[1] = axis_scale(f, 1, 0);
    f->lscale = axis_scale(f, 0, 1);
    if (figure_zoom_holds(s, a, f) != 0)
        return -1;
    write_blocks(g, f);
    figure_axes(g, tg, sp, t, pc, a, f);
    double rm, tm;
    figure_key(g, tg, sp, a, f, &rm, &tm);
    if (a->have_xrange && !lambda)   /* two panels: set with their layout below */
        gp_printf(g, "set xrange [%.10g:%.10g]\n", a->xrange[0], a->xrange[1]);
    if (a->have_yrange)
        gp_printf(g, "set yrange [%.10g:%.10g]\n", a->yrange[0], a->yrange[1]);
    if (!lambda) {
        write_plot(g, f, 0);
        return 0;
    }
    figure_two_panels(g, tg, sp, t, pc, a, f, rm, tm);
    return 0;
}
