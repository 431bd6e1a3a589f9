/* cmd-plot.c - plot: a figure of a kept result, drawn by gnuplot, or the
 * gnuplot script that draws it. */
#include <config.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "dyn.h"
#include "gnuplot.h"
#include "session.h"
#include "table.h"
#include "util.h"

/* How the series are drawn. */
enum {
    PS_LINES,                 /* lines */
    PS_LINESPOINTS,           /* lines through marked points (few, measured points) */
    PS_POINTS,                /* points only (Poincare sections) */
    PS_DOTS,                  /* single dots (bifurcation clouds) */
    PS_BARS,                  /* clustered bars: categories from the tags, one bar per x value */
    PS_MAP                    /* categorical heat map: x, y = the first two columns, colour
                                 by the y column (a class index), legend from the tags */
};

/* Options of a spec. */
enum {
    PF_BREAK_X = 1 << 0,      /* break lines where x repeats or goes back (switch instants) */
    PF_BY_TAG = 1 << 1,       /* one series per distinct row tag (event names) */
    PF_LOGX = 1 << 2,         /* logarithmic x axis */
    PF_LOGY = 1 << 3,         /* logarithmic y axis */
    PF_LOGY2 = 1 << 4         /* logarithmic right-hand y axis */
};

/*
 * The plot specs: one entry per WHAT is all the drawing needs (its name
 * also goes in plot_words below, for completion, and in the help texts).
 * An entry names the kept table it draws and the command that computes
 * that table (for the error when it has not run), the x column and the y
 * columns by name (those the table holds are drawn, so one entry covers
 * the variants of a command's options), labels without units (the table
 * supplies them), a style, flags and the parameters for the second title
 * line.  The title parameters are the current ones: `set` after computing
 * a table is not reflected in the table itself.
 * For example, a bifurcation diagram of the sweep's table (first column
 * the swept parameter, then x) would be
 *
 *   {.what = "bifurcation", .table = "bifurcation", .command = "sweep",
 *    .x = NULL, .y = "x", .style = PS_DOTS, .params = DYN_PARAMS},
 *
 * (x = NULL takes the first column; vars lets `plot history force` choose
 * the y column among those listed.)
 */
struct plot_spec {
    const char *what;         /* the word after `plot` */
    const char *table;        /* the kept table drawn */
    const char *command;      /* the command that computes that table */
    const char *x;            /* x column, "a|b" the first present; NULL: the first column */
    const char *y;            /* y columns, space separated; those present are drawn */
    const char *thin;         /* more y columns, drawn as thinner lines (NULL: none) */
    const char *y2;           /* y columns on the right-hand axis (NULL: none) */
    const char *vars;         /* columns `plot WHAT VAR` may pick as the only y (NULL: none) */
    const char *xlabel;       /* quantity on x (NULL: the column name) */
    const char *ylabel;       /* quantity on y (NULL: the first y column's name) */
    const char *y2label;      /* quantity on the right-hand axis */
    int style;                /* PS_* */
    int flags;                /* PF_* */
    const char *skip_tag;     /* rows whose tag starts with this are left out (totals) */
    const char *params;       /* title parameters: "z1 z2 kappa=coupling" (label=name) */
};

/* The parameters that name a dynamic state. */
#define DYN_PARAMS "Fm omega xi eps D impacts"

static const struct plot_spec plot_specs[] = {
    {.what = "stiffness", .table = "stiffness", .command = "stiffness", .x = "phi|phi_k",
     .y = "k k_uncoupled k_coupled", .thin = "k1 k2",
     .xlabel = "phase in the mesh cycle", .ylabel = "mesh stiffness",
     .style = PS_LINES, .flags = PF_BREAK_X,
     .params = "z1 z2 module kappa=coupling hub_ratio"},
    {.what = "loadshare", .table = "loadshare", .command = "loadshare", .x = "phi|phi_k",
     .y = "L1 L2 L1_linear L1_stiffness L1_coupled L2_linear L2_stiffness L2_coupled",
     .xlabel = "phase in the mesh cycle", .ylabel = "load share",
     .style = PS_LINES, .flags = PF_BREAK_X, .params = "z1 z2 lsr kappa=coupling"},
    {.what = "friction", .table = "friction", .command = "friction", .x = "phi|phi_k",
     .y = "mu1 mu2", .xlabel = "phase in the mesh cycle", .ylabel = "friction coefficient",
     .style = PS_LINES, .flags = PF_BREAK_X,
     .params = "z1 z2 speed power viscosity roughness"},
    {.what = "impact", .table = "impact", .command = "impact", .x = "v",
     .y = "F_energy F_impulse F_ode", .y2 = "T_imp t_impulse T_ode",
     .xlabel = "approach velocity", .ylabel = "peak force", .y2label = "duration",
     .style = PS_LINESPOINTS, .flags = PF_BREAK_X,
     .params = "restitution damping_law contact_index impact_damping"},
    {.what = "meshforce", .table = "meshforce", .command = "meshforce", .x = "speed",
     .y = "duration", .ylabel = "phase duration", .style = PS_BARS, .flags = PF_LOGY,
     .skip_tag = "total", .params = "z1 z2 preload impact_k"},
    {.what = "meshforce-events", .table = "meshforce-events", .command = "meshforce",
     .x = "speed", .y = "F_peak", .xlabel = "pinion speed", .ylabel = "switching-impact peak",
     .style = PS_LINESPOINTS, .flags = PF_BY_TAG, .params = "z1 z2 power preload impact_k"},
    {.what = "phase", .table = "trajectory", .command = "run", .x = "x", .y = "v",
     .xlabel = "displacement x", .ylabel = "velocity v", .style = PS_LINES,
     .params = DYN_PARAMS},
    {.what = "history", .table = "trajectory", .command = "run", .x = "tau", .y = "x",
     .vars = "x v force k mode", .xlabel = "time tau", .style = PS_LINES,
     .params = DYN_PARAMS},
    {.what = "poincare", .table = "poincare", .command = "run", .x = "x", .y = "v",
     .xlabel = "displacement x", .ylabel = "velocity v", .style = PS_POINTS,
     .params = DYN_PARAMS},
    {.what = "bifurcation", .table = "bifurcation", .command = "sweep", .x = NULL, .y = "x",
     .ylabel = "Poincare x", .style = PS_DOTS},
    {.what = "map", .table = "map", .command = "map", .x = NULL, .y = "code",
     .style = PS_MAP},
};

#define NSPECS (sizeof plot_specs / sizeof plot_specs[0])
#define PLOT_MAX_SERIES 64    /* drawn columns times tags */

/* The columns and rows chosen for one figure. */
struct plot_cols {
    int x;                    /* x column index */
    int y[TABLE_MAX_COLS];    /* drawn columns: main, then thin, then right-hand axis */
    int kind[TABLE_MAX_COLS]; /* 0 main, 1 thin, 2 right-hand axis */
    int n;                    /* drawn columns */
};

/* ===================== Columns ===================== */

static int
col_index(const struct table *t, const char *name, size_t len)
{
    for (int c = 0; c < t->ncols; c++)
        if (strlen(t->col[c]) == len && strncmp(t->col[c], name, len) == 0)
            return c;
    return -1;
}

/* The first column of "a|b|..." that t holds, or -1. */
static int
col_alt(const struct table *t, const char *alts)
{
    for (const char *p = alts; *p;) {
        size_t len = strcspn(p, "|");
        int c = col_index(t, p, len);
        if (c >= 0)
            return c;
        p += len + (p[len] == '|');
    }
    return -1;
}

static int
col_has_data(const struct table *t, int c)
{
    for (size_t r = 0; r < t->nrows; r++)
        if (isfinite(t->v[r * (size_t)t->ncols + c]))
            return 1;
    return 0;
}

/* Add the columns of a space-separated list that t holds with data. */
static void
add_cols(struct plot_cols *pc, const struct table *t, const char *list, int kind)
{
    for (const char *p = list; p != NULL && *p;) {
        p += strspn(p, " ");
        size_t len = strcspn(p, " ");
        int c = len > 0 ? col_index(t, p, len) : -1;
        if (c >= 0 && c != pc->x && pc->n < TABLE_MAX_COLS && col_has_data(t, c)) {
            pc->y[pc->n] = c;
            pc->kind[pc->n++] = kind;
        }
        p += len;
    }
}

/* Is word one of the space-separated list? */
static int
in_list(const char *list, const char *word)
{
    size_t len = strlen(word);
    for (const char *p = list; p != NULL && *p;) {
        p += strspn(p, " ");
        size_t l = strcspn(p, " ");
        if (l == len && strncmp(p, word, len) == 0)
            return 1;
        p += l;
    }
    return 0;
}

static int
skip_row(const struct plot_spec *sp, const struct table *t, size_t r)
{
    return sp->skip_tag != NULL && t->tag != NULL && t->tag[r] != NULL
           && strncmp(t->tag[r], sp->skip_tag, strlen(sp->skip_tag)) == 0;
}

static double
cell(const struct table *t, size_t r, int c)
{
    return t->v[r * (size_t)t->ncols + c];
}

/* The tag of row r ("" for none). */
static const char *
tag_of(const struct table *t, size_t r)
{
    return t->tag != NULL && t->tag[r] != NULL ? t->tag[r] : "";
}

/* ===================== Text ===================== */

/* "quantity (unit)", or the column name when there is no quantity. */
static void
axis_label(char *buf, size_t n, const char *quantity, const struct table *t, int c)
{
    const char *q = quantity != NULL ? quantity : t->col[c];
    if (t->unit[c][0])
        snprintf(buf, n, "%s (%s)", q, t->unit[c]);
    else
        snprintf(buf, n, "%s", q);
}

/* Append text to buf, breaking lines at spaces so that none is longer than
 * maxc characters (a longer word gets a line of its own). */
static void
wrap_append(char *buf, size_t n, const char *text, int maxc)
{
    size_t len = strlen(buf);
    const char *nl = strrchr(buf, '\n');
    int col = (int)(len - (nl != NULL ? (size_t)(nl - buf) + 1 : 0));
    for (const char *p = text + strspn(text, " "); *p && len + 2 < n;) {
        size_t l = strcspn(p, " ");
        if (col > 0 && col + 1 + (int)l > maxc) {
            buf[len++] = '\n';
            col = 0;
        } else if (col > 0) {
            buf[len++] = ' ';
            col++;
        }
        len += (size_t)snprintf(buf + len, n - len, "%.*s", (int)l, p);
        if (len >= n)
            len = n - 1;
        col += (int)l;
        p += l;
        p += strspn(p, " ");
    }
    buf[len] = '\0';
}

/* The table title, then "name=value" for the spec's parameters, wrapped to
 * lines of at most maxc characters. */
static char *
plot_title(const struct session *s, const struct plot_spec *sp, const struct table *t,
           int maxc)
{
    char line[400] = "";
    size_t len = 0;
    for (const char *p = sp->params; p != NULL && *p && len + 1 < sizeof line;) {
        p += strspn(p, " ");
        size_t l = strcspn(p, " ");
        if (l == 0)
            break;
        char word[64], val[48];
        snprintf(word, sizeof word, "%.*s", (int)l, p);
        p += l;
        char *eq = strchr(word, '=');
        const char *label = word, *name = word;
        if (eq != NULL) {
            *eq = '\0';
            name = eq + 1;
        }
        const param_desc *d = params_lookup(name, NULL);
        if (d == NULL)
            continue;         /* a spec naming no parameter: leave it out */
        params_format(&s->params, d, val, sizeof val);
        /* A unit follows numbers only (not "event", "derived", ...). */
        int numeric = strchr("0123456789+-.", val[0]) != NULL;
        len += (size_t)snprintf(line + len, sizeof line - len, "%s%s=%s%s", len ? " " : "",
                                label, val,
                                numeric && d->dim != SD_DIM_NONE ? d->unit : "");
    }
    char out[1000] = "";
    wrap_append(out, sizeof out, t->title[0] ? t->title : t->name, maxc);
    if (line[0] && strlen(out) + 2 < sizeof out) {
        strcat(out, "\n");
        wrap_append(out, sizeof out, line, maxc);
    }
    return xstrdup(out);
}

/* Title characters that fit across a target, for the terminals' default
 * fonts (about 10 pixels or 8 points a character, with margins). */
static int
title_width(const struct gp_target *tg)
{
    if (tg->term == GP_TERM_PDF)
        return (int)(tg->width / 8.0);
    if (tg->term == GP_TERM_PNG || tg->term == GP_TERM_SVG)
        return (int)(tg->width / 10.0);
    return 90;
}

/* ===================== The figure ===================== */

/* The "with ..." clause of drawn column kind (0 main, 1 thin, 2 right-hand
 * axis) as series number k; marked points change shape from series to
 * series, so that coinciding curves stay distinguishable. */
static void
style_of(char *buf, size_t n, const struct plot_spec *sp, int kind, int k)
{
    static const int shapes[] = {7, 5, 9, 11, 13, 15};
    int pt = shapes[k % (int)(sizeof shapes / sizeof shapes[0])];
    if (kind == 1) {
        snprintf(buf, n, "with lines lw 1 dt 2");
        return;
    }
    switch (sp->style) {
    case PS_LINESPOINTS:
        if (kind == 2)
            snprintf(buf, n, "with linespoints lw 1.5 dt 2 pt %d ps 0.9", pt - 1);
        else
            snprintf(buf, n, "with linespoints lw 2 pt %d ps 0.9", pt);
        break;
    case PS_POINTS:
        snprintf(buf, n, "with points pt 7 ps 0.4");
        break;
    case PS_DOTS:
        snprintf(buf, n, "with dots");
        break;
    default:
        snprintf(buf, n, kind == 2 ? "with lines lw 2 dt 2" : "with lines lw 2");
        break;
    }
}

/* Distinct tags of the rows (in order of first appearance); "" for none. */
static int
distinct_tags(const struct plot_spec *sp, const struct table *t, const char **tags, int max)
{
    int n = 0;
    for (size_t r = 0; r < t->nrows; r++) {
        if (skip_row(sp, t, r))
            continue;
        const char *tg = tag_of(t, r);
        int k = 0;
        while (k < n && strcmp(tags[k], tg) != 0)
            k++;
        if (k == n) {
            if (n == max)
                return -1;
            tags[n++] = tg;
        }
    }
    return n;
}

/*
 * Lines, points or dots: one data block of "x y" points per series (a drawn
 * column, times each tag with PF_BY_TAG).  Absent values (NaN, a pair not
 * in contact) are left out and the line breaks across them with an empty
 * line; with PF_BREAK_X it also breaks where x repeats or goes back, as at
 * a switch instant, whose left and right limits are rows of their own.
 */
static int
write_xy(struct session *s, struct gp *g, const struct plot_spec *sp, const struct table *t,
         const struct plot_cols *pc)
{
    const char *tags[PLOT_MAX_SERIES];
    int ntags = 1;
    tags[0] = "";
    if (sp->flags & PF_BY_TAG) {
        ntags = distinct_tags(sp, t, tags, PLOT_MAX_SERIES);
        if (ntags < 0 || ntags * pc->n > PLOT_MAX_SERIES) {
            sess_error(s, "plot: too many series (more than %d)", PLOT_MAX_SERIES);
            return -1;
        }
    }
    for (int k = 0; k < ntags; k++)
        for (int i = 0; i < pc->n; i++) {
            char name[16];
            snprintf(name, sizeof name, "d%d", k * pc->n + i + 1);
            gp_data_begin(g, name);
            double xprev = NAN;
            int any = 0, gap = 0;
            for (size_t r = 0; r < t->nrows; r++) {
                if (skip_row(sp, t, r)
                    || ((sp->flags & PF_BY_TAG) && strcmp(tag_of(t, r), tags[k]) != 0))
                    continue;
                double xy[2] = {cell(t, r, pc->x), cell(t, r, pc->y[i])};
                int jump = (sp->flags & PF_BREAK_X) && xy[0] <= xprev;
                xprev = xy[0];
                if (!isfinite(xy[0]) || !isfinite(xy[1])) {
                    gap = 1;
                    continue;
                }
                if (any && (gap || jump))
                    gp_data_break(g);
                gp_data_row(g, xy, 2);
                any = 1;
                gap = 0;
            }
            gp_data_end(g);
        }
    gp_printf(g, "plot ");
    for (int k = 0; k < ntags; k++)
        for (int i = 0; i < pc->n; i++) {
            char title[200], with[80];
            const char *col = t->col[pc->y[i]];
            int n = k * pc->n + i;
            if (!(sp->flags & PF_BY_TAG))
                snprintf(title, sizeof title, "%s", col);
            else if (pc->n == 1)
                snprintf(title, sizeof title, "%s", tags[k][0] ? tags[k] : col);
            else
                snprintf(title, sizeof title, "%s %s", col, tags[k]);
            style_of(with, sizeof with, sp, pc->kind[i], n);
            gp_printf(g, "%s$d%d using 1:2 %s%s title ", n ? ", \\\n     " : "", n + 1, with,
                      pc->kind[i] == 2 ? " axes x1y2" : "");
            gp_quote(g, title);
        }
    gp_printf(g, "\n");
    return 0;
}

/* Clustered bars: a row per category (tag), a column per x value. */
static int
write_bars(struct session *s, struct gp *g, const struct plot_spec *sp, const struct table *t,
           const struct plot_cols *pc)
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
        gp_quote(g, tags[k]);
        gp_printf(g, " ");
        gp_data_row(g, v, (size_t)ng);
    }
    gp_data_end(g);
    free(v);
    gp_printf(g, "set style data histograms\n"
                 "set style histogram clustered gap 1\n"
                 "set style fill solid 0.8 border -1\n"
                 "set xtics rotate by 30 right nomirror\n");
    gp_printf(g, "plot ");
    for (int j = 0; j < ng; j++) {
        char title[80];
        const char *unit = t->unit[pc->x];
        snprintf(title, sizeof title, "%s %.6g%s%s", t->col[pc->x], groups[j],
                 unit[0] ? " " : "", unit);
        gp_printf(g, "%s$d1 using %d%s title ", j ? ", \\\n     " : "", j + 2,
                  j ? "" : ":xtic(1)");
        gp_quote(g, title);
    }
    gp_printf(g, "\n");
    return 0;
}

/* When every value on an axis is the same (meshforce at one speed, impact
 * at one velocity), give gnuplot a range around it: it would widen the
 * empty range itself, with a warning.  The axis shows columns cols[i] with
 * kind[i] == want (want < 0: all of them). */
static void
fixed_range(struct gp *g, const char *axis, const struct plot_spec *sp, const struct table *t,
            const int *cols, const int *kind, int n, int want)
{
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < n; i++) {
        if (want >= 0 && kind[i] != want && !(want == 0 && kind[i] == 1))
            continue;
        for (size_t r = 0; r < t->nrows; r++) {
            double x = cell(t, r, cols[i]);
            if (skip_row(sp, t, r) || !isfinite(x))
                continue;
            lo = fmin(lo, x);
            hi = fmax(hi, x);
        }
    }
    if (lo == hi) {
        double d = lo != 0.0 ? 0.1 * fabs(lo) : 1.0;
        gp_printf(g, "set %srange [%.10g:%.10g]\n", axis, lo - d, lo + d);
    }
}

/* Everything after the header: labels, axes, data, the plot command. */
/* Categorical colours of PS_MAP (the Okabe-Ito set, then four more), one
 * per class in turn. */
static const char *const map_colours[] = {
    "#56B4E9", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#0072B2", "#F0E442", "#999999",
    "#882255", "#44AA99", "#117733", "#AA4499"
};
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

/* PS_MAP: a box per row at (x, y), one step wide and high, coloured by the
 * class index in pc's column; the colour box is the legend, its tics the
 * class names (the rows' tags). */
static int
write_map(struct session *s, struct gp *g, const struct gp_target *tg,
          const struct plot_spec *sp, const struct table *t, const struct plot_cols *pc)
{
    const char *lab[MAP_MAX_CLASSES] = {NULL};
    int ncls = 0, cc = pc->y[0];
    if (t->ncols < 3 || t->nrows == 0) {
        sess_error(s, "plot: the %s table has no cells", t->name);
        return -1;
    }
    for (size_t r = 0; r < t->nrows; r++) {
        double c = cell(t, r, cc);
        if (!(c >= 0.0 && c < MAP_MAX_CLASSES))
            continue;
        lab[(int)c] = tag_of(t, r);
        if ((int)c + 1 > ncls)
            ncls = (int)c + 1;
    }
    char label[200];
    /* The title is centred over the cells, left of the legend: two thirds
     * of the width. */
    char *title = plot_title(s, sp, t, 2 * title_width(tg) / 3);
    gp_printf(g, "set title ");
    gp_quote(g, title);
    free(title);
    axis_label(label, sizeof label, NULL, t, 0);
    gp_printf(g, "\nset xlabel ");
    gp_quote(g, label);
    axis_label(label, sizeof label, NULL, t, 1);
    gp_printf(g, "\nset ylabel ");
    gp_quote(g, label);
    double hx = grid_step(t, 0), hy = grid_step(t, 1);
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
    for (size_t r = 0; r < t->nrows; r++) {
        x0 = fmin(x0, cell(t, r, 0));
        x1 = fmax(x1, cell(t, r, 0));
        y0 = fmin(y0, cell(t, r, 1));
        y1 = fmax(y1, cell(t, r, 1));
    }
    gp_printf(g, "\nset xrange [%.10g:%.10g]\nset yrange [%.10g:%.10g]\n", x0 - hx / 2,
              x1 + hx / 2, y0 - hy / 2, y1 + hy / 2);
    int n = ncls > 0 ? ncls : 1;
    gp_printf(g, "set cbrange [-0.5:%g]\nset palette maxcolors %d\nset palette defined (", n - 0.5,
              n);
    int nc = (int)(sizeof map_colours / sizeof map_colours[0]);
    for (int k = 0; k < n; k++)
        gp_printf(g, "%s%d \"%s\"", k ? ", " : "", k, map_colours[k % nc]);
    if (n == 1)
        gp_printf(g, ", 1 \"%s\"", map_colours[0]);
    gp_printf(g, ")\nset cbtics scale 0 (");
    for (int k = 0; k < n; k++) {
        gp_printf(g, "%s", k ? ", " : "");
        gp_quote(g, lab[k] != NULL ? lab[k] : "");
        gp_printf(g, " %d", k);
    }
    /* Room on the right for the longest class name beside the colour box. */
    size_t wide = 0;
    for (int k = 0; k < n; k++)
        if (lab[k] != NULL && strlen(lab[k]) > wide)
            wide = strlen(lab[k]);
    gp_printf(g, ")\nset rmargin %d\nset style fill solid 1.0 noborder\nunset key\n",
              (int)(0.8 * (double)(wide < 60 ? wide : 60)) + 4);
    gp_data_begin(g, "map");
    for (size_t r = 0; r < t->nrows; r++) {
        double v[3] = {cell(t, r, 0), cell(t, r, 1), cell(t, r, cc)};
        gp_data_row(g, v, 3);
    }
    gp_data_end(g);
    gp_printf(g, "plot $map using 1:2:(%.10g):(%.10g):3 with boxxyerror fillcolor palette "
              "notitle\n", hx / 2, hy / 2);
    return 0;
}

static int
write_figure(struct session *s, struct gp *g, const struct gp_target *tg,
             const struct plot_spec *sp, const struct table *t, const struct plot_cols *pc,
             const char *var)
{
    if (sp->style == PS_MAP)
        return write_map(s, g, tg, sp, t, pc);
    char label[200];
    char *title = plot_title(s, sp, t, title_width(tg));
    gp_printf(g, "set title ");
    gp_quote(g, title);
    free(title);
    if (sp->style != PS_BARS) {
        axis_label(label, sizeof label, sp->xlabel, t, pc->x);
        gp_printf(g, "\nset xlabel ");
        gp_quote(g, label);
    }
    axis_label(label, sizeof label, var != NULL ? var : sp->ylabel, t, pc->y[0]);
    gp_printf(g, "\nset ylabel ");
    gp_quote(g, label);
    gp_printf(g, "\n");
    for (int i = 0; i < pc->n; i++)
        if (pc->kind[i] == 2) {
            axis_label(label, sizeof label, sp->y2label, t, pc->y[i]);
            gp_printf(g, "set y2label ");
            gp_quote(g, label);
            gp_printf(g, "\nset y2tics\nset ytics nomirror\n");
            if (sp->flags & PF_LOGY2)
                gp_printf(g, "set logscale y2\n");
            break;
        }
    if (sp->style != PS_BARS) {
        fixed_range(g, "x", sp, t, &pc->x, NULL, 1, -1);
        fixed_range(g, "y", sp, t, pc->y, pc->kind, pc->n, 0);
        fixed_range(g, "y2", sp, t, pc->y, pc->kind, pc->n, 2);
    }
    if (sp->flags & PF_LOGX)
        gp_printf(g, "set logscale x\n");
    if (sp->flags & PF_LOGY)
        gp_printf(g, "set logscale y\n");
    gp_printf(g, "set grid\nset key below\n");
    return sp->style == PS_BARS ? write_bars(s, g, sp, t, pc) : write_xy(s, g, sp, t, pc);
}

/* ===================== The command ===================== */

/* The spec named what, exactly or by a unique prefix (like command names);
 * NULL when none or several match (*ambiguous says which). */
static const struct plot_spec *
find_spec(const char *what, int *ambiguous)
{
    const struct plot_spec *hit = NULL;
    size_t len = strlen(what);
    int nhits = 0;
    *ambiguous = 0;
    for (size_t i = 0; i < NSPECS; i++)
        if (strcmp(plot_specs[i].what, what) == 0)
            return &plot_specs[i];
    for (size_t i = 0; len > 0 && i < NSPECS; i++)
        if (strncmp(plot_specs[i].what, what, len) == 0) {
            hit = &plot_specs[i];
            nhits++;
        }
    *ambiguous = nhits > 1;
    return nhits == 1 ? hit : NULL;
}

/* The spec names beginning with prefix ("" for all), comma separated. */
static void
spec_names(char *buf, size_t n, const char *prefix)
{
    buf[0] = '\0';
    for (size_t i = 0; i < NSPECS; i++)
        if (strncmp(plot_specs[i].what, prefix, strlen(prefix)) == 0)
            snprintf(buf + strlen(buf), n - strlen(buf), "%s%s", buf[0] ? ", " : "",
                     plot_specs[i].what);
}

/* Choose x and the drawn columns; reports its own errors. */
static int
choose_cols(struct session *s, const struct plot_spec *sp, const struct table *t,
            const char *var, struct plot_cols *pc)
{
    memset(pc, 0, sizeof *pc);
    pc->x = sp->x != NULL ? col_alt(t, sp->x) : 0;
    if (pc->x < 0 || pc->x >= t->ncols) {
        sess_error(s, "plot: the %s table has no column %s", t->name,
                   sp->x != NULL ? sp->x : "at all");
        return -1;
    }
    if (var != NULL) {
        add_cols(pc, t, var, 0);
    } else {
        add_cols(pc, t, sp->y, 0);
        if (pc->n > 0) {
            add_cols(pc, t, sp->thin, 1);
            add_cols(pc, t, sp->y2, 2);
        }
    }
    if (pc->n == 0) {
        sess_error(s, "plot: the %s table has no data in %s", t->name, var != NULL ? var : sp->y);
        return -1;
    }
    return 0;
}

static int
script_name_ok(const char *path)
{
    if (strcmp(path, "-") == 0)
        return 1;
    const char *dot = strrchr(path, '.');
    return dot != NULL && strchr(dot, '/') == NULL
           && (strcmp(dot, ".gp") == 0 || strcmp(dot, ".gnuplot") == 0
               || strcmp(dot, ".plt") == 0);
}

/* The words after `plot WHAT`. */
struct plot_args {
    const char *to;           /* figure file, or NULL */
    const char *script;       /* script file or "-", or NULL */
    const char *size;         /* "WxH", or NULL */
    const char *var;          /* the y column chosen (specs with vars), or NULL */
};

static int
parse_args(struct session *s, const struct plot_spec *sp, const struct cmd_args *ca,
           struct plot_args *a)
{
    memset(a, 0, sizeof *a);
    a->to = cmd_opt(ca, "to");
    a->script = cmd_opt(ca, "script");
    a->size = cmd_opt(ca, "--size");
    if (ca->argc > 2) {
        const char *w = ca->argv[2];
        if (sp->vars == NULL) {
            sess_error(s, "plot: %s draws no VAR, got '%s'", sp->what, w);
            return -1;
        }
        if (!in_list(sp->vars, w)) {
            sess_error(s, "plot: %s draws one of %s, got '%s'", sp->what, sp->vars, w);
            return -1;
        }
        a->var = w;
    }
    if (a->script != NULL && !script_name_ok(a->script)) {
        sess_error(s, "plot: a script file ends in .gp (or .gnuplot, .plt), got '%s'; "
                      "`script -` writes it to standard output", a->script);
        return -1;
    }
    return 0;
}

/* Where the figure goes, and the handle that writes it (NULL after
 * reporting an error). */
static struct gp *
open_target(struct session *s, const struct plot_args *a, struct gp_target *tg)
{
    char msg[600];
    if (gp_target_init(tg, a->to, a->size, msg, sizeof msg) != 0) {
        sess_error(s, "plot: %s", msg);
        return NULL;
    }
    if (a->script == NULL && a->to == NULL && !gp_have_display()) {
        sess_error(s, "plot: no display to draw on (DISPLAY is not set): give `to FILE.png`, "
                      "`to FILE.svg` or `to FILE.pdf`, or `script FILE.gp`");
        return NULL;
    }
    struct gp *g;
    if (a->script != NULL && a->to == NULL)
        tg->term = GP_TERM_NONE;
    if (a->script != NULL && strcmp(a->script, "-") == 0)
        g = gp_open_stream(s->out, tg);
    else if (a->script != NULL)
        g = gp_open_script(a->script, tg, msg, sizeof msg);
    else
        g = gp_open_pipe(tg, msg, sizeof msg);
    if (g == NULL)
        sess_error(s, "plot: %s", msg);
    return g;
}

static enum cmd_retval
cmd_plot_exec(struct session *s, const struct cmd_args *a)
{
    char **argv = a->argv;
    char msg[2400];
    int ambiguous;
    const struct plot_spec *sp = find_spec(argv[1], &ambiguous);
    if (sp == NULL) {
        spec_names(msg, sizeof msg, ambiguous ? argv[1] : "");
        if (ambiguous)
            sess_error(s, "plot: ambiguous '%s', could be: %s", argv[1], msg);
        else
            sess_error(s, "plot: cannot plot '%s': choose %s", argv[1], msg);
        return CMD_ERROR;
    }
    struct plot_args pa;
    if (parse_args(s, sp, a, &pa) != 0)
        return CMD_ERROR;
    struct table *t = dyn_find_table(s, sp->table);
    if (t == NULL) {
        sess_error(s, "plot: no %s result yet: run `%s` first", sp->table, sp->command);
        return CMD_ERROR;
    }
    struct plot_cols pc;
    struct gp_target tg;
    struct gp *g;
    if (choose_cols(s, sp, t, pa.var, &pc) != 0 || (g = open_target(s, &pa, &tg)) == NULL)
        return CMD_ERROR;

    /* The same text goes to gnuplot and into scripts: provenance first. */
    table_header(gp_file(g), &s->params, t->title[0] ? t->title : t->name);
    if (tg.term == GP_TERM_NONE)
        gp_printf(g, "# No terminal is set: run `gnuplot -persist FILE` for a window, or\n"
                     "# gnuplot -e \"set terminal pngcairo; set output 'x.png'\" FILE\n");
    gp_output(g);
    if (write_figure(s, g, &tg, sp, t, &pc, pa.var) != 0) {
        gp_abort(g);
        return CMD_ERROR;
    }
    if (gp_close(g, msg, sizeof msg) != 0) {
        sess_error(s, "plot: %s", msg);
        return CMD_ERROR;
    }
    if (msg[0])
        sess_warn(s, "plot: gnuplot said: %s", msg);
    return CMD_OK;
}

static const char *const plot_words[] = {
    "stiffness", "loadshare", "friction", "impact", "meshforce", "meshforce-events",
    "phase", "history", "poincare", "bifurcation", "map", NULL
};
static const struct cmd_opt plot_opts[] = {
    {"to", OPT_FILE, "FILE.png|FILE.svg|FILE.pdf", "write a figure (the extension picks the "
     "terminal)", 0, 0, 0},
    {"--size", OPT_TEXT, "WxH", "figure size: pixels (png, svg) or points (pdf)", 0, 0, 0},
    {"script", OPT_FILE, "FILE.gp|-", "write the gnuplot commands with the data instead", 0, 0,
     0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_plot_entry = {
    .name = "plot",
    .args = "WHAT [VAR]",
    .help = "draw the last result of a command (WHAT) with gnuplot",
    .longhelp =
        "Draws the latest result of the command WHAT (stiffness, loadshare,\n"
        "friction, impact, meshforce, meshforce-events) or of `run` (phase:\n"
        "the phase portrait v over x; history [x|v|force|k|mode]: a variable\n"
        "over tau; poincare: the Poincare points) or of `sweep` (bifurcation:\n"
        "the Poincare x over the swept parameter) or of `map` (map: the cells\n"
        "coloured by class, the colour box the legend) with gnuplot: axes\n"
        "labelled with units, a title with the key parameters. `to FILE`\n"
        "writes a figure whose extension picks the terminal: .png (pngcairo),\n"
        ".svg or .pdf (pdfcairo); --size WxH is in pixels for png and svg\n"
        "(default 800x600) and in points, 1/72 inch, for pdf (default\n"
        "504x360). Without `to` the plot opens in a window when DISPLAY is\n"
        "set. `script FILE.gp` writes the gnuplot commands with the data\n"
        "inline instead of running gnuplot (`script -`: to standard output);\n"
        "with `to` as well, the script sets that terminal and output.\n"
        "Figures and scripts are written to a temporary name and renamed, so\n"
        "a failing gnuplot never leaves half a file. The program is $GNUPLOT,\n"
        "else the gnuplot found by configure.",
    .min_args = 1, .max_args = 2,
    .complete = CMPL_WORDS,
    .words = plot_words,
    .opts = plot_opts,
    .exec = cmd_plot_exec
};
