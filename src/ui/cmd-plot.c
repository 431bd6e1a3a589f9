/* cmd-plot.c - plot: a figure of a kept result, drawn by gnuplot, or the
 * gnuplot script that draws it. */
#include <config.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "core/integrate.h"
#include "core/trajectory.h"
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
    PS_DOTS,                  /* small points sized for the density (bifurcation clouds) */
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
    PF_LOGY2 = 1 << 4,        /* logarithmic right-hand y axis */
    PF_HIST = 1 << 5,         /* the time history over a window of periods (--periods, --from) */
    PF_POINCARE = 1 << 6,     /* Poincare points over a window (--periods, --from, --all) */
    PF_PHASE = 1 << 7,        /* overlay the window's Poincare points and the backlash x = +-D */
    PF_SWITCHES = 1 << 8,     /* force history: the switching-impact peaks of the window */
    PF_LAMBDA = 1 << 9,       /* bifurcation: the top exponent in a panel beneath */
    PF_EPISODE = 1 << 10      /* one boundary-impact episode of the window */
};

/*
 * The plot specs: one entry per WHAT is all the drawing needs (its name
 * also goes in plot_words below, for completion, and in the help texts).
 * An entry names the kept table it draws and the command that computes
 * that table (for the error when it has not run), the x column and the y
 * columns by name (those the table holds are drawn, so one entry covers
 * the variants of a command's options), the axis labels as enhanced text
 * without units (the table supplies them), a style, flags and the
 * parameters of the compact key in the title line.  The key's parameters
 * are the current ones: `set` after computing a table is not reflected in
 * the table itself.  For example, a bifurcation diagram of the sweep's
 * table (first column the swept parameter, then x) is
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
    const char *xlabel;       /* quantity on x, enhanced text (NULL: the column's symbol) */
    const char *ylabel;       /* quantity on y (NULL: the first y column's symbol) */
    const char *y2label;      /* quantity on the right-hand axis */
    int style;                /* PS_* */
    int flags;                /* PF_* */
    const char *skip_tag;     /* rows whose tag starts with this are left out (totals) */
    const char *params;       /* key parameters: "z1 z2 kappa=coupling" (label=name) */
};

/* The parameters that name a dynamic state. */
#define DYN_PARAMS "Fm omega xi eps D impacts"

/* The paper's symbols as enhanced text (UTF-8): x-bar is x with a
 * combining macron; its derivative puts a dot above the bar (overprint,
 * as a second combining mark lands on the bar in common fonts). */
#define SYM_X "{/:Italic x\xcc\x84}"
#define SYM_V "~{/:Italic x\xcc\x84}{.45\xcb\x99}"
#define SYM_F "{/:Italic F\xcc\x84}"
#define SYM_TAU "{/:Italic \xcf\x84}"
#define SYM_PHI "{/:Italic \xcf\x86}"

static const struct plot_spec plot_specs[] = {
    {.what = "stiffness", .table = "stiffness", .command = "stiffness", .x = "phi|phi_k",
     .y = "k k_uncoupled k_coupled", .thin = "k1 k2",
     .xlabel = "mesh-cycle phase " SYM_PHI, .ylabel = "mesh stiffness {/:Italic k}",
     .style = PS_LINES, .flags = PF_BREAK_X,
     .params = "z1 z2 module kappa=coupling hub_ratio"},
    {.what = "loadshare", .table = "loadshare", .command = "loadshare", .x = "phi|phi_k",
     .y = "L1 L2 L1_linear L1_stiffness L1_coupled L2_linear L2_stiffness L2_coupled",
     .xlabel = "mesh-cycle phase " SYM_PHI, .ylabel = "load share {/:Italic L}",
     .style = PS_LINES, .flags = PF_BREAK_X, .params = "z1 z2 lsr kappa=coupling"},
    {.what = "friction", .table = "friction", .command = "friction", .x = "phi|phi_k",
     .y = "mu1 mu2", .xlabel = "mesh-cycle phase " SYM_PHI,
     .ylabel = "friction coefficient {/:Italic \xce\xbc}",
     .style = PS_LINES, .flags = PF_BREAK_X,
     .params = "speed power viscosity roughness"},
    {.what = "impact", .table = "impact", .command = "impact", .x = "v",
     .y = "F_energy F_impulse F_ode", .y2 = "T_imp t_impulse T_ode",
     .xlabel = "approach velocity {/:Italic v}", .ylabel = "peak force {/:Italic F}",
     .y2label = "duration {/:Italic T}",
     .style = PS_LINESPOINTS, .flags = PF_BREAK_X,
     .params = "restitution damping_law contact_index impact_damping"},
    {.what = "meshforce", .table = "meshforce", .command = "meshforce", .x = "speed",
     .y = "duration", .ylabel = "phase duration", .style = PS_BARS, .flags = PF_LOGY,
     .skip_tag = "total", .params = "z1 z2 preload impact_k"},
    {.what = "meshforce-events", .table = "meshforce-events", .command = "meshforce",
     .x = "speed", .y = "F_peak", .xlabel = "pinion speed {/:Italic n}_1",
     .ylabel = "switching-impact peak {/:Italic F}",
     .style = PS_LINESPOINTS, .flags = PF_BY_TAG, .params = "power preload impact_k"},
    {.what = "phase", .table = "trajectory", .command = "run", .x = "x", .y = "v",
     .xlabel = "displacement " SYM_X, .ylabel = "velocity " SYM_V, .style = PS_LINES,
     .flags = PF_HIST | PF_PHASE, .params = DYN_PARAMS},
    {.what = "history", .table = "trajectory", .command = "run", .x = "tau", .y = "x",
     .vars = "x v force k mode", .xlabel = "time " SYM_TAU, .style = PS_LINES,
     .flags = PF_HIST | PF_SWITCHES, .params = DYN_PARAMS},
    {.what = "poincare", .table = "poincare", .command = "run", .x = "x", .y = "v",
     .xlabel = "displacement " SYM_X, .ylabel = "velocity " SYM_V, .style = PS_POINTS,
     .flags = PF_POINCARE, .params = DYN_PARAMS},
    {.what = "bifurcation", .table = "bifurcation", .command = "sweep", .x = NULL, .y = "x",
     .ylabel = "Poincar\xc3\xa9 " SYM_X, .style = PS_DOTS, .flags = PF_LAMBDA,
     .params = DYN_PARAMS},
    {.what = "episode", .table = "trajectory", .command = "run", .x = "tau", .y = "force",
     .xlabel = "time " SYM_TAU, .ylabel = "contact force " SYM_F, .style = PS_LINES,
     .flags = PF_HIST | PF_EPISODE, .params = DYN_PARAMS},
    {.what = "map", .table = "map", .command = "map", .x = NULL, .y = "code",
     .style = PS_MAP},
};

#define NSPECS (sizeof plot_specs / sizeof plot_specs[0])
#define PLOT_MAX_SERIES 64    /* drawn columns times tags */

/* Symbols of columns (legend entries and default axis labels); a column
 * not listed is shown by its name, escaped. */
static const char *const col_symbols[][2] = {
    {"k", "{/:Italic k}"}, {"k1", "{/:Italic k}_1"}, {"k2", "{/:Italic k}_2"},
    {"k_uncoupled", "uncoupled"}, {"k_coupled", "coupled"},
    {"L1", "{/:Italic L}_1"}, {"L2", "{/:Italic L}_2"},
    {"L1_linear", "{/:Italic L}_1 linear"}, {"L1_stiffness", "{/:Italic L}_1 stiffness"},
    {"L1_coupled", "{/:Italic L}_1 coupled"}, {"L2_linear", "{/:Italic L}_2 linear"},
    {"L2_stiffness", "{/:Italic L}_2 stiffness"}, {"L2_coupled", "{/:Italic L}_2 coupled"},
    {"mu1", "{/:Italic \xce\xbc}_1"}, {"mu2", "{/:Italic \xce\xbc}_2"},
    {"F_energy", "{/:Italic F} energy"}, {"F_impulse", "{/:Italic F} impulse"},
    {"F_ode", "{/:Italic F} contact ODE"}, {"T_imp", "{/:Italic T} energy"},
    {"t_impulse", "{/:Italic T} impulse"}, {"T_ode", "{/:Italic T} contact ODE"},
    {"x", SYM_X}, {"v", SYM_V}, {"force", "force " SYM_F}, {"tau", SYM_TAU},
    {"mode", "contact mode"}, {"omega", "{/:Italic \xcf\x89}"}, {"xi", "{/:Italic \xce\xbe}"},
    {"eps", "{/:Italic \xce\xb5}"}, {"Fm", "{/:Italic F}_m"}, {"D", "{/:Italic D\xcc\x84}"},
    {"lambda", "{/:Italic \xce\xbb}_1"}, {"speed", "{/:Italic n}_1"},
};

/* Symbols of the key parameters. */
static const char *const par_symbols[][2] = {
    {"Fm", "{/:Italic F}_m"}, {"omega", "{/:Italic \xcf\x89}"}, {"xi", "{/:Italic \xce\xbe}"},
    {"eps", "{/:Italic \xce\xb5}"}, {"D", "{/:Italic D\xcc\x84}"}, {"z1", "{/:Italic z}_1"},
    {"z2", "{/:Italic z}_2"}, {"module", "{/:Italic m}"}, {"kappa", "{/:Italic \xce\xba}"},
    {"speed", "{/:Italic n}_1"}, {"power", "{/:Italic P}"},
    {"viscosity", "{/:Italic \xce\xb7}"}, {"roughness", "{/:Italic R}_a"},
    {"restitution", "{/:Italic e}"}, {"contact_index", "{/:Italic n}"},
};

/* The columns and rows chosen for one figure. */
struct plot_cols {
    int x;                    /* x column index */
    int y[TABLE_MAX_COLS];    /* drawn columns: main, then thin, then right-hand axis */
    int kind[TABLE_MAX_COLS]; /* 0 main, 1 thin, 2 right-hand axis */
    int n;                    /* drawn columns */
};

/* The words after `plot WHAT`. */
struct plot_args {
    const char *to;           /* figure file, or NULL */
    const char *script;       /* script file or "-", or NULL */
    const char *size;         /* "WxH", or NULL */
    const char *var;          /* the y column chosen (specs with vars), or NULL */
    const char *title;        /* --title (markup; "" none), or NULL */
    const char *font;         /* --font, or NULL */
    long periods, from;       /* --periods, --from (0: not given) */
    long episode;             /* `plot episode N` (0: the largest peak) */
    int all;                  /* --all */
};

/* One drawn series: points (NaN x: a break in the line), how it is drawn
 * and its legend entry (markup; "" none). */
struct series {
    double *x, *y;
    size_t n, cap;
    char title[200];
    char with[120];
    int y2;                   /* on the right-hand axis */
    int points;               /* drawn as points: counted as points, not as a curve */
    int lambda;               /* the exponent panel of a bifurcation diagram */
    int impulses;             /* drawn as impulses from 0 (the key must miss them whole) */
};

struct figure {
    struct series sr[PLOT_MAX_SERIES];
    int n;
    double scale[2];          /* the y and y2 values are divided by these (powers of ten) */
    int curves;               /* drawn as lines */
    size_t points;            /* drawn as points */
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

/* The symbol of a name in a two-column list, or NULL. */
static const char *
symbol_of(const char *const (*list)[2], size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(list[i][0], name) == 0)
            return list[i][1];
    return NULL;
}

/* Append s to buf escaped as enhanced text (a table's own words). */
static void
append_plain(char *buf, size_t n, const char *s)
{
    size_t len = strlen(buf);
    for (; *s && len + 3 < n; s++) {
        if (strchr("^_@&~{}", *s) != NULL)
            buf[len++] = '\\';
        buf[len++] = *s;
    }
    buf[len] = '\0';
}

/* A column's legend entry or default label: its symbol, else its name. */
static void
col_markup(char *buf, size_t n, const char *col)
{
    const char *sym = symbol_of(col_symbols, sizeof col_symbols / sizeof col_symbols[0], col);
    buf[0] = '\0';
    if (sym != NULL)
        snprintf(buf, n, "%s", sym);
    else
        append_plain(buf, n, col);
}

/* The quantity of `plot history VAR` on its axis. */
static const char *
var_label(const char *var)
{
    static const char *const labels[][2] = {
        {"x", "displacement " SYM_X}, {"v", "velocity " SYM_V}, {"force", "force " SYM_F},
        {"k", "mesh stiffness {/:Italic k}/{/:Italic k}_{av}"}, {"mode", "contact mode"},
    };
    const char *l = symbol_of(labels, sizeof labels / sizeof labels[0], var);
    return l;
}

/* A table's unit as printed: micro as the sign, not 'u'. */
static void
unit_text(char *buf, size_t n, const char *unit)
{
    if (unit[0] == 'u' && unit[1] != '\0' && strchr("smgmN", unit[1]) != NULL)
        snprintf(buf, n, "\xc2\xb5%s", unit + 1);
    else
        snprintf(buf, n, "%s", unit);
}

/* "quantity (10^{e} unit)": the unit, and the power of ten the axis is
 * divided by (scale 1: none; a dimensionless axis shows only the power). */
static void
axis_label(char *buf, size_t n, const char *quantity, const struct table *t, int c,
           double scale)
{
    char q[200], u[48], sc[32] = "";
    if (quantity != NULL)
        snprintf(q, sizeof q, "%s", quantity);
    else
        col_markup(q, sizeof q, t->col[c]);
    unit_text(u, sizeof u, t->unit[c]);
    if (scale != 1.0)
        snprintf(sc, sizeof sc, "10^{%.0f}%s", log10(scale), u[0] ? " " : "");
    if (u[0] || sc[0])
        snprintf(buf, n, "%s (%s%s)", q, sc, u);
    else
        snprintf(buf, n, "%s", q);
}

/* The compact key: "z_1 = 21, z_2 = 26, m = 5 mm" for the spec's
 * parameters (those named in skip left out; a mode such as impacts only
 * when it is not the default), as enhanced text. */
static void
param_key(const struct session *s, const struct plot_spec *sp, const char *skip, char *out,
          size_t n)
{
    size_t len = 0;
    out[0] = '\0';
    for (const char *p = sp->params; p != NULL && *p && len + 1 < n;) {
        p += strspn(p, " ");
        size_t l = strcspn(p, " ");
        if (l == 0)
            break;
        char word[64], val[48], unit[24];
        snprintf(word, sizeof word, "%.*s", (int)l, p);
        p += l;
        char *eq = strchr(word, '=');
        const char *label = word, *name = word;
        if (eq != NULL) {
            *eq = '\0';
            name = eq + 1;
        }
        if (skip != NULL && strcmp(name, skip) == 0)
            continue;
        const param_desc *d = params_lookup(name, NULL);
        if (d == NULL)
            continue;         /* a spec naming no parameter: leave it out */
        params_format(&s->params, d, val, sizeof val);
        /* A unit follows numbers only (not "event", "derived", ...); four
         * digits are enough for a key (the script's comments have all). */
        int numeric = strchr("0123456789+-.", val[0]) != NULL;
        char *end;
        double x = strtod(val, &end);
        if (numeric && end != val && isfinite(x))
            snprintf(val, sizeof val, "%.4g%s", x, end);
        unit_text(unit, sizeof unit, numeric && d->dim != SD_DIM_NONE ? d->unit : "");
        const char *sym = symbol_of(par_symbols, sizeof par_symbols / sizeof par_symbols[0],
                                    label);
        char lab[80] = "";
        if (sym != NULL)
            snprintf(lab, sizeof lab, "%s", sym);
        else
            append_plain(lab, sizeof lab, label);
        char dflt[48];
        params_format_default(d, dflt, sizeof dflt);
        if (numeric)
            len += (size_t)snprintf(out + len, n - len, "%s%s = %s%s%s", len ? ", " : "", lab,
                                    val, unit[0] ? " " : "", unit);
        else if (strcmp(val, dflt) != 0)   /* a mode: named when not the default */
            len += (size_t)snprintf(out + len, n - len, "%s%s %s", len ? ", " : "", lab, val);
        if (len >= n)
            len = n - 1;
    }
}

/* ===================== Series ===================== */

static struct series *
series_add(struct figure *f, const char *title, const char *with)
{
    if (f->n == PLOT_MAX_SERIES)
        return NULL;
    struct series *sr = &f->sr[f->n++];
    memset(sr, 0, sizeof *sr);
    snprintf(sr->title, sizeof sr->title, "%s", title);
    snprintf(sr->with, sizeof sr->with, "%s", with);
    return sr;
}

static void
series_point(struct series *sr, double x, double y)
{
    if (sr->n == sr->cap) {
        sr->cap = sr->cap ? 2 * sr->cap : 256;
        sr->x = xrealloc(sr->x, sr->cap * sizeof *sr->x);
        sr->y = xrealloc(sr->y, sr->cap * sizeof *sr->y);
    }
    sr->x[sr->n] = x;
    sr->y[sr->n++] = y;
}

/* A break in the line (an empty line in the data block). */
static void
series_break(struct series *sr)
{
    if (sr->n > 0 && isfinite(sr->x[sr->n - 1]))
        series_point(sr, NAN, NAN);
}

static void
figure_free(struct figure *f)
{
    for (int i = 0; i < f->n; i++) {
        free(f->sr[i].x);
        free(f->sr[i].y);
    }
}

/* Real points of a series (not breaks). */
static size_t
series_count(const struct series *sr)
{
    size_t k = 0;
    for (size_t i = 0; i < sr->n; i++)
        k += isfinite(sr->x[i]) != 0;
    return k;
}

/* ===================== Style ===================== */

/* The "with ..." clause of drawn column kind (0 main, 1 thin, 2 right-hand
 * axis) as series number k, line type k + 1 of the house palette; marked
 * points change shape from series to series (the line type's own), so
 * that coinciding curves stay distinguishable. */
static void
style_of(char *buf, size_t n, const struct plot_spec *sp, int kind, int k, double dot_ps)
{
    int lt = k + 1;
    if (kind == 1) {
        snprintf(buf, n, "with lines lt %d lw 1 dt 2", lt);
        return;
    }
    switch (sp->style) {
    case PS_LINESPOINTS:
        snprintf(buf, n, "with linespoints lt %d lw 1.5%s ps 0.8", lt, kind == 2 ? " dt 2" : "");
        break;
    case PS_POINTS:
        snprintf(buf, n, "with points lt %d pt 7 ps 0.5", lt);
        break;
    case PS_DOTS:
        snprintf(buf, n, "with points lt %d pt 7 ps %.3g", lt, dot_ps);
        break;
    default:
        snprintf(buf, n, "with lines lt %d lw %s%s", lt, k == 0 ? "1.5" : "1.25",
                 kind == 2 ? " dt 2" : "");
        break;
    }
}

/* The point size of a bifurcation cloud: a point about as wide as the
 * spacing of the nparam parameter values across the plot (about 80 % of
 * the figure's width; 0.6 of it, as the outline adds a line width), so
 * that 201 values read as separate columns and 2001 as a dense band;
 * between 1.2 device units (a pixel or a point, no smaller: it would
 * vanish) and 2.4.  A filled circle at ps 1 is about 6
 * units across on the cairo and svg terminals (measured: 61 pixels at ps
 * 10). */
static double
dot_size(const struct gp_target *tg, size_t nparam)
{
    double w = tg->width > 0 ? tg->width : GP_PIXELS_W;
    double spacing = 0.8 * w / (double)(nparam > 0 ? nparam : 1);
    double d = fmin(2.4, fmax(1.2, 0.6 * spacing));
    return floor(1000.0 * d / 6.0 + 0.5) / 1000.0;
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

/* ===================== The series of each figure ===================== */

/* The window's rows of the impact episode chosen (rows lo..hi of the
 * history table, contiguous samples in an impact mode), with as many rows
 * of context on each side (at least 3).  0, or -1 when there is none. */
static int
pick_episode(struct session *s, const struct table *t, long which, size_t *lo, size_t *hi,
             size_t *e0, size_t *e1)
{
    int cm = col_index(t, "mode", 4), cf = col_index(t, "force", 5);
    long k = 0;
    double best = -1.0;
    int found = 0;
    for (size_t r = 0; r < t->nrows;) {
        int m = (int)cell(t, r, cm);
        if (m != INTEG_IMPACT_D && m != INTEG_IMPACT_K) {
            r++;
            continue;
        }
        size_t a = r;
        double peak = 0.0;
        while (r < t->nrows && ((int)cell(t, r, cm) == INTEG_IMPACT_D
                                || (int)cell(t, r, cm) == INTEG_IMPACT_K)) {
            peak = fmax(peak, fabs(cell(t, r, cf)));
            r++;
        }
        k++;
        if ((which > 0 && k == which) || (which == 0 && peak > best)) {
            best = peak;
            *lo = a;
            *hi = r - 1;
            found = 1;
        }
    }
    if (!found) {
        if (which > 0 && k > 0)
            sess_error(s, "plot: episode %ld: the window holds %ld impact episodes", which, k);
        else
            sess_error(s, "plot: no boundary-impact episode in the window: choose one with "
                          "--from and --periods, `set keep N` to keep more, or `run "
                          "--from-rest` to see the start-up");
        return -1;
    }
    *e0 = *lo;
    *e1 = *hi;
    size_t w = *hi - *lo + 1, pad = w > 3 ? w : 3;
    *lo = *lo > pad ? *lo - pad : 0;
    *hi = *hi + pad < t->nrows ? *hi + pad : t->nrows - 1;
    return 0;
}

/*
 * Lines, points: one series per drawn column (times each tag with
 * PF_BY_TAG).  Absent values (NaN, a pair not in contact) are left out and
 * the line breaks across them; with PF_BREAK_X it also breaks where x
 * repeats or goes back, as at a switch instant, whose left and right
 * limits are rows of their own.
 */
static int
table_series(struct session *s, struct figure *f, const struct gp_target *tg,
             const struct plot_spec *sp, const struct table *t, const struct plot_cols *pc,
             size_t r0, size_t r1)
{
    const char *tags[PLOT_MAX_SERIES];
    int ntags = 1;
    tags[0] = "";
    if (sp->flags & PF_BY_TAG) {
        ntags = distinct_tags(sp, t, tags, PLOT_MAX_SERIES);
        if (ntags < 0 || ntags * pc->n > PLOT_MAX_SERIES - 4) {
            sess_error(s, "plot: too many series (more than %d)", PLOT_MAX_SERIES - 4);
            return -1;
        }
    }
    /* Bifurcation: the sweep directions apart, and the number of
     * parameter values for the point size. */
    int cdir = (sp->flags & PF_LAMBDA) ? col_index(t, "dir", 3) : -1;
    size_t nparam = 0;
    for (size_t r = r0; r <= r1 && r < t->nrows; r++)
        if (r == r0 || cell(t, r, pc->x) != cell(t, r - 1, pc->x))
            nparam++;
    int ndir = 1;
    if (cdir >= 0)
        for (size_t r = r0; r <= r1 && r < t->nrows; r++)
            if (cell(t, r, cdir) != cell(t, r0, cdir))
                ndir = 2;
    if (ndir == 2)
        nparam /= 2;
    double dps = dot_size(tg, nparam);
    for (int k = 0; k < ntags; k++)
        for (int d = 0; d < ndir; d++)
            for (int i = 0; i < pc->n; i++) {
                char title[200] = "", with[120], sym[120];
                col_markup(sym, sizeof sym, t->col[pc->y[i]]);
                if (ndir == 2)
                    snprintf(title, sizeof title, "%s", d == 0 ? "up" : "down");
                else if (sp->flags & PF_PHASE)
                    snprintf(title, sizeof title, "orbit");
                else if (!(sp->flags & PF_BY_TAG))
                    snprintf(title, sizeof title, "%s", sym);
                else if (pc->n == 1 && tags[k][0])
                    append_plain(title, sizeof title, tags[k]);
                else if (pc->n == 1)
                    snprintf(title, sizeof title, "%s", sym);
                else {
                    snprintf(title, sizeof title, "%s ", sym);
                    append_plain(title, sizeof title, tags[k]);
                }
                style_of(with, sizeof with, sp, pc->kind[i], f->n, dps);
                struct series *sr = series_add(f, title, with);
                sr->y2 = pc->kind[i] == 2;
                sr->points = sp->style == PS_POINTS || sp->style == PS_DOTS;
                double xprev = NAN, dir0 = cdir >= 0 ? cell(t, r0, cdir) : 0;
                int gap = 0;
                for (size_t r = r0; r <= r1 && r < t->nrows; r++) {
                    if (skip_row(sp, t, r)
                        || ((sp->flags & PF_BY_TAG) && strcmp(tag_of(t, r), tags[k]) != 0))
                        continue;
                    if (ndir == 2 && (cell(t, r, cdir) == dir0) != (d == 0))
                        continue;
                    double x = cell(t, r, pc->x), y = cell(t, r, pc->y[i]);
                    int jump = (sp->flags & PF_BREAK_X) && x <= xprev;
                    xprev = x;
                    if (!isfinite(x) || !isfinite(y)) {
                        gap = 1;
                        continue;
                    }
                    if (gap || jump)
                        series_break(sr);
                    series_point(sr, x, y);
                    gap = 0;
                }
            }
    return 0;
}

/* The extras of the trajectory figures, over the window w. */
static void
traj_extras(struct session *s, struct figure *f, const struct plot_spec *sp,
            const struct dyn_window *w, const char *var, double tau_lo, double tau_hi)
{
    const traj *tr = &s->tr;
    char with[120];
    if (sp->flags & PF_PHASE) {
        /* The Poincare points of the window on the orbit. */
        snprintf(with, sizeof with, "with points lt 3 pt 7 ps 0.9");
        struct series *pcs = series_add(f, "Poincar\xc3\xa9 points", with);
        const traj_point *pt = traj_points(tr);
        for (size_t i = 0; pcs != NULL && i < traj_npoints(tr); i++)
            if (pt[i].m >= w->from && pt[i].m <= w->to)
                series_point(pcs, pt[i].x, pt[i].v);
        if (pcs != NULL)
            pcs->points = 1;
        /* The backlash boundaries x = -D and x = D across the velocities. */
        double vlo = INFINITY, vhi = -INFINITY;
        for (int i = 0; i < f->n; i++)
            for (size_t j = 0; j < f->sr[i].n; j++)
                if (isfinite(f->sr[i].y[j])) {
                    vlo = fmin(vlo, f->sr[i].y[j]);
                    vhi = fmax(vhi, f->sr[i].y[j]);
                }
        if (isfinite(vlo)) {
            snprintf(with, sizeof with, "with lines lc rgb \"#808080\" lw 1 dt 3");
            struct series *b = series_add(f, "backlash \xc2\xb1{/:Italic D\xcc\x84}", with);
            if (b != NULL) {
                double D = s->params.D;
                series_point(b, -D, vlo);
                series_point(b, -D, vhi);
                series_break(b);
                series_point(b, D, vlo);
                series_point(b, D, vhi);
            }
        }
    }
    if ((sp->flags & PF_SWITCHES) && var != NULL && strcmp(var, "force") == 0) {
        /* The switching-impact peaks (S0 diagnostics) of the window, as
         * impulses at their instants. */
        snprintf(with, sizeof with, "with impulses lt 3 lw 1.25 dt 1");
        struct series *e = series_add(f, "switching impacts {/:Italic f}_{sw}", with);
        if (e != NULL)
            e->impulses = 1;
        for (size_t i = 0; e != NULL && i < traj_nevents(tr); i++) {
            const integ_event *ev = traj_event_at(tr, i);
            if (ev->type == INTEG_EV_SWITCH && ev->tau >= tau_lo && ev->tau <= tau_hi
                && isfinite(ev->f_sw))
                series_point(e, ev->tau, ev->f_sw);
        }
        if (e != NULL && e->n == 0)
            f->n--;
    }
}

/* The exponent panel of a bifurcation diagram: one value per parameter
 * value and direction (the table repeats it on each point's row). */
static void
lambda_series(struct figure *f, const struct table *t, int cx)
{
    int cl = col_index(t, "lambda", 6), cdir = col_index(t, "dir", 3);
    if (cl < 0 || !col_has_data(t, cl))
        return;
    int ndir = 0;
    double dirs[2];
    for (size_t r = 0; r < t->nrows && ndir < 2; r++) {
        double d = cdir >= 0 ? cell(t, r, cdir) : 0;
        if (ndir == 0 || d != dirs[0])
            dirs[ndir++] = d;
    }
    for (int k = 0; k < ndir; k++) {
        char with[80];
        snprintf(with, sizeof with, "with lines lt %d lw 1.25", k + 1);
        struct series *sr = series_add(f, ndir == 2 ? (k == 0 ? "up" : "down") : "", with);
        if (sr == NULL)
            return;
        sr->lambda = 1;
        double xprev = NAN;
        for (size_t r = 0; r < t->nrows; r++) {
            if (cdir >= 0 && cell(t, r, cdir) != dirs[k])
                continue;
            double x = cell(t, r, cx), l = cell(t, r, cl);
            if (x == xprev)
                continue;
            xprev = x;
            if (isfinite(x) && isfinite(l))
                series_point(sr, x, l);
            else
                series_break(sr);
        }
    }
}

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
     * figures: six entries take 57 % of the frame). */
    double w = tg->width > 0 ? tg->width : GP_PIXELS_W;
    double h = tg->height > 0 ? tg->height : GP_PIXELS_H;
    double em = gp_font_points(tg) * (tg->term == GP_TERM_PNG ? 4.0 / 3.0 : 1.0);
    double frame_h = (lambda ? 0.3 : 0.6) * h;
    size_t count[4];
    double kw = 0, kh = 0;
    for (int cols = 1; cols <= (entries > 3 ? 2 : 1); cols++) {
        int rows = (entries + cols - 1) / cols;
        kw = fmin(0.95, cols * (0.55 * (double)longest + 3.0) * em / (0.75 * w));
        kh = fmin(0.9, (1.25 * rows + 0.5) * em / frame_h);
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
    if (lo == hi) {
        static const char *const name[] = {"x", "y", "y2"};
        double d = lo != 0.0 ? 0.1 * fabs(lo) : 1.0;
        gp_printf(g, "set %srange [%.10g:%.10g]\n", name[axis], lo - d, lo + d);
    }
}

/* Few enough x ticks that their labels do not run into each other: a
 * label of its digits and a space of 2 more, at 0.55 em a character, along
 * the frame (a share of the width: about 70 %, less with long y tick
 * labels); the step 1, 2 or 5 times a power of ten. */
static void
x_tics(struct gp *g, const struct gp_target *tg, const struct figure *f, double frame)
{
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < f->n; i++)
        for (size_t j = 0; j < f->sr[i].n; j++)
            if (isfinite(f->sr[i].x[j])) {
                lo = fmin(lo, f->sr[i].x[j]);
                hi = fmax(hi, f->sr[i].x[j]);
            }
    if (!(hi > lo))
        return;
    double w = tg->width > 0 ? tg->width : GP_PIXELS_W;
    double em = gp_font_points(tg) * (tg->term == GP_TERM_PNG ? 4.0 / 3.0 : 1.0);
    double range = hi - lo, step = pow(10.0, floor(log10(range / 8.0)));
    static const double mult[] = {1, 2, 5};
    for (int k = 0; k < 30; k++) {
        double st = step * mult[k % 3] * pow(10.0, k / 3);
        /* The widest of the tick labels, and a gap of 2 characters. */
        size_t chars = 0;
        double t0 = floor(lo / st), t1 = ceil(hi / st);
        for (double q = t0; q <= t1 && q - t0 < 1000; q++) {
            char lab[40];
            double v = q * st;
            snprintf(lab, sizeof lab, "%.6g", fabs(v) < 1e-12 * st ? 0.0 : v);
            chars = strlen(lab) > chars ? strlen(lab) : chars;
        }
        chars += 2;
        double nmax = frame * w / ((double)chars * 0.55 * em);
        if (range / st + 1 <= nmax) {
            gp_printf(g, "set xtics %.6g\n", st);
            return;
        }
    }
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
        double sc = f->scale[sr->y2];
        char using[48];
        if (sc != 1.0 && !lambda)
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

/* Characters of the title's font that fit across the target: a character
 * is about 0.55 em wide, the title's em 0.85 of the labels'. */
static int
title_chars(const struct gp_target *tg)
{
    double w = tg->width > 0 ? tg->width : GP_PIXELS_W;
    double em = 0.85 * gp_font_points(tg) * (tg->term == GP_TERM_PNG ? 4.0 / 3.0 : 1.0);
    return (int)(0.92 * w / (0.55 * em));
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
        param_key(s, sp, (sp->flags & PF_LAMBDA) && t->ncols > 0 ? t->col[0] : NULL, key,
                  sizeof key);
        if (window[0])
            snprintf(key + strlen(key), sizeof key - strlen(key), "%s%s", key[0] ? "; " : "",
                     window);
    }
    if (key[0] == '\0')
        return;
    if (a->title == NULL)
        wrap_key(key, title_chars(tg));
    gp_printf(g, "set title ");
    gp_quote(g, key);
    gp_printf(g, " font \",%.3g\"\n", 0.85 * gp_font_points(tg));
}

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
          const struct plot_spec *sp, const struct table *t, const struct plot_cols *pc,
          const struct plot_args *a)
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
    write_title(s, g, tg, sp, t, a, "");
    axis_label(label, sizeof label, NULL, t, 0, 1.0);
    gp_printf(g, "\nset xlabel ");
    gp_quote(g, label);
    axis_label(label, sizeof label, NULL, t, 1, 1.0);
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

/* Everything after the header: labels, axes, data, the plot command(s). */
static int
write_figure(struct session *s, struct gp *g, const struct gp_target *tg,
             const struct plot_spec *sp, const struct table *t, const struct plot_cols *pc,
             const struct plot_args *a, const struct dyn_window *w, struct figure *f)
{
    if (sp->style == PS_MAP)
        return write_map(s, g, tg, sp, t, pc, a);
    char label[300], window[120] = "";
    size_t r0 = 0, r1 = t->nrows ? t->nrows - 1 : 0, e0 = 0, e1 = 0;
    if (sp->flags & PF_EPISODE) {
        if (pick_episode(s, t, a->episode, &r0, &r1, &e0, &e1) != 0)
            return -1;
        snprintf(window, sizeof window, "impact episode at %s = %.5g\xe2\x80\x93%.5g (period "
                 "%lld)", SYM_TAU, cell(t, e0, pc->x), cell(t, e1, pc->x),
                 (long long)floor(cell(t, e0, pc->x) / s->mdl.T) + 1);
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
    if (table_series(s, f, tg, sp, t, pc, r0, r1) != 0)
        return -1;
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
    int lambda = 0;
    if (sp->flags & PF_LAMBDA) {
        lambda_series(f, t, pc->x);
        for (int i = 0; i < f->n; i++)
            lambda |= f->sr[i].lambda;
    }
    f->scale[0] = axis_scale(f, 0, 0);
    f->scale[1] = axis_scale(f, 1, 0);
    write_blocks(g, f);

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
    x_tics(g, tg, f, a->var != NULL && strcmp(a->var, "mode") == 0 ? 0.55 : 0.7);
    fixed_range(g, f, 0, 0, 1.0);
    fixed_range(g, f, 1, 0, f->scale[0]);
    fixed_range(g, f, 2, 0, f->scale[1]);
    if (sp->flags & PF_LOGX)
        gp_printf(g, "set logscale x\n");
    if (sp->flags & PF_LOGY)
        gp_printf(g, "set logscale y\n");
    if (sp->flags & PF_PHASE)
        gp_printf(g, "set xzeroaxis lt 0 lc rgb \"#808080\"\n");
    else if (sp->flags & PF_HIST)
        gp_printf(g, "set autoscale xfix\n");   /* time runs edge to edge */
    key_for(g, tg, sp, f, 0);
    if (!lambda) {
        write_plot(g, f, 0);
        return 0;
    }
    /* Two panels on one parameter axis: the diagram over the exponent,
     * with the same x range and the same left and right margins so that
     * the axes line up.  Margins in screen fractions from the text size:
     * the y label and five-character tick labels on the left (5.6 em),
     * the tick labels and the x label below (4.2 em), the title above. */
    struct extent e;
    panel_extent(f, 0, &e);
    double fw = tg->width > 0 ? tg->width : GP_PIXELS_W;
    double h = tg->height > 0 ? tg->height : GP_PIXELS_H;
    double em = gp_font_points(tg) * (tg->term == GP_TERM_PNG ? 4.0 / 3.0 : 1.0);
    double lm = fmin(0.3, 5.6 * em / fw), rm = 1.0 - fmin(0.1, 1.2 * em / fw);
    double bm = fmin(0.3, 4.2 * em / h), tm = 1.0 - fmin(0.3, 2.4 * em / h);
    double gap = 0.6 * em / h, split = bm + 0.34 * (tm - bm);
    gp_printf(g, "set xrange [%.10g:%.10g]\n", e.xlo, e.xhi);
    gp_printf(g, "set multiplot\n"
                 "set lmargin at screen %.4f\nset rmargin at screen %.4f\n"
                 "set tmargin at screen %.4f\nset bmargin at screen %.4f\n"
                 "set format x \"\"\nset xlabel \"\"\n", lm, rm, tm, split + gap);
    write_plot(g, f, 0);
    gp_printf(g, "unset title\nset tmargin at screen %.4f\nset bmargin at screen %.4f\n"
                 "set format x \"%%h\"\n", split - gap, bm);
    axis_label(label, sizeof label, sp->xlabel, t, pc->x, 1.0);
    gp_printf(g, "set xlabel ");
    gp_quote(g, label);
    gp_printf(g, "\nset ylabel \"{/:Italic \xce\xbb}_1\"\n"
                 "set xzeroaxis lt 0 lc rgb \"#606060\" lw 1\n");
    /* Three or four ticks on the short panel. */
    struct extent le;
    panel_extent(f, 1, &le);
    double lr = fmax(le.yhi[0], 0.0) - fmin(le.ylo[0], 0.0);
    if (lr > 0) {
        double raw = lr / 3.0, p = pow(10.0, floor(log10(raw)));
        double st = raw / p < 1.5 ? p : raw / p < 3.5 ? 2 * p : raw / p < 7.5 ? 5 * p : 10 * p;
        gp_printf(g, "set ytics %.6g\nset mytics 2\n", st);
    }
    key_for(g, tg, sp, f, 1);
    write_plot(g, f, 1);
    gp_printf(g, "unset multiplot\n");
    return 0;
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
        sess_error(s, "plot: the %s table has no data in %s%s", t->name,
                   var != NULL ? var : sp->y,
                   (sp->flags & (PF_HIST | PF_POINCARE)) ? " over the window" : "");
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

static int
parse_args(struct session *s, const struct plot_spec *sp, const struct cmd_args *ca,
           struct plot_args *a)
{
    memset(a, 0, sizeof *a);
    a->to = cmd_opt(ca, "to");
    a->script = cmd_opt(ca, "script");
    a->size = cmd_opt(ca, "--size");
    a->title = cmd_opt(ca, "--title");
    a->font = cmd_opt(ca, "--font");
    a->periods = cmd_opt_long(ca, "--periods", 0);
    a->from = cmd_opt_long(ca, "--from", 0);
    a->all = cmd_flag(ca, "--all");
    if (ca->argc > 2) {
        const char *w = ca->argv[2];
        if (sp->flags & PF_EPISODE) {
            if (cmd_arg_int(s, w, "plot episode: the episode's number in the window", 1,
                            1000000, &a->episode) != 0)
                return -1;
        } else if (sp->vars == NULL) {
            sess_error(s, "plot: %s draws no VAR, got '%s'", sp->what, w);
            return -1;
        } else if (!in_list(sp->vars, w)) {
            sess_error(s, "plot: %s draws one of %s, got '%s'", sp->what, sp->vars, w);
            return -1;
        } else {
            a->var = w;
        }
    }
    if (!(sp->flags & (PF_HIST | PF_POINCARE)) && (a->periods || a->from || a->all)) {
        sess_error(s, "plot: --periods, --from and --all choose periods of a trajectory; "
                      "%s has none", sp->what);
        return -1;
    }
    if (a->all && (a->periods || a->from)) {
        sess_error(s, "plot: --all takes every period: give it without --periods and --from");
        return -1;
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
    if (gp_target_init(tg, a->to, a->size, msg, sizeof msg) != 0
        || gp_target_style(tg, s->params.figure_style == SD_FIGSTYLE_SCREEN ? GP_STYLE_SCREEN
                                                                             : GP_STYLE_PAPER,
                           a->font, msg, sizeof msg) != 0) {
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

/* "3 curves", "1 curve, 200 points", "no data". */
static void
drawn_text(char *buf, size_t n, const struct figure *f)
{
    buf[0] = '\0';
    if (f->curves > 0)
        snprintf(buf, n, "%d curve%s", f->curves, f->curves == 1 ? "" : "s");
    if (f->points > 0)
        snprintf(buf + strlen(buf), n - strlen(buf), "%s%zu point%s", buf[0] ? ", " : "",
                 f->points, f->points == 1 ? "" : "s");
    if (buf[0] == '\0')
        snprintf(buf, n, "no data");
}

/* The line that says what was written: the figure with its size, or the
 * script (nothing for a script on standard output, nor for a window). */
static void
report_written(struct session *s, const struct plot_args *a, const struct gp_target *tg,
               const struct figure *f)
{
    char what[80];
    drawn_text(what, sizeof what, f);
    if (a->script != NULL) {
        if (strcmp(a->script, "-") != 0)
            fprintf(s->out, "wrote %s (gnuplot script%s%s, %s)\n", a->script,
                    a->to != NULL ? " for " : "", a->to != NULL ? a->to : "", what);
        return;
    }
    if (a->to != NULL)
        fprintf(s->out, "wrote %s (%.0fx%.0f%s, %s)\n", a->to, tg->width, tg->height,
                tg->term == GP_TERM_PDF ? " pt" : "", what);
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
    struct table *t = NULL;
    struct dyn_window w = {0, -1};
    if ((sp->flags & (PF_HIST | PF_POINCARE)) && s->tr.started) {
        if (dyn_window_choose(s, (sp->flags & PF_HIST) != 0, pa.all, pa.from, pa.periods, &w,
                              msg, sizeof msg) != 0) {
            sess_error(s, "plot: %s", msg);
            return CMD_ERROR;
        }
        t = dyn_table_window(s, sp->table, &w);
        if (t != NULL)
            sess_keep_table(s, t);
    } else {
        t = dyn_find_table(s, sp->table);
    }
    if (t == NULL) {
        sess_error(s, "plot: no %s result yet: run `%s` first", sp->table, sp->command);
        return CMD_ERROR;
    }
    if ((sp->flags & PF_HIST) && sess_model(s) != 0)
        return CMD_ERROR;
    struct plot_cols pc;
    struct gp_target tg;
    struct gp *g;
    if (choose_cols(s, sp, t, pa.var, &pc) != 0 || (g = open_target(s, &pa, &tg)) == NULL)
        return CMD_ERROR;

    /* The same text goes to gnuplot and into scripts: provenance first
     * (the full metadata; the figure shows only the compact key). */
    table_header(gp_file(g), &s->params, t->title[0] ? t->title : t->name);
    if (tg.term == GP_TERM_NONE)
        gp_printf(g, "# No terminal is set: run `gnuplot -persist FILE` for a window, or\n"
                     "# gnuplot -e \"set terminal pngcairo; set output 'x.png'\" FILE\n");
    gp_output(g);
    struct figure *f = xcalloc(1, sizeof *f);
    if (write_figure(s, g, &tg, sp, t, &pc, &pa, &w, f) != 0) {
        gp_abort(g);
        figure_free(f);
        free(f);
        return CMD_ERROR;
    }
    if (gp_close(g, msg, sizeof msg) != 0) {
        sess_error(s, "plot: %s", msg);
        figure_free(f);
        free(f);
        return CMD_ERROR;
    }
    if (msg[0])
        sess_warn(s, "plot: gnuplot said: %s", msg);
    report_written(s, &pa, &tg, f);
    figure_free(f);
    free(f);
    return CMD_OK;
}

static const char *const plot_words[] = {
    "stiffness", "loadshare", "friction", "impact", "meshforce", "meshforce-events",
    "phase", "history", "poincare", "bifurcation", "episode", "map", NULL
};
static const struct cmd_opt plot_opts[] = {
    {"to", OPT_FILE, "FILE.png|FILE.svg|FILE.pdf", "write a figure (the extension picks the "
     "terminal)", 0, 0, 0},
    {"--size", OPT_TEXT, "WxH", "figure size: pixels (png, svg) or points (pdf)", 0, 0, 0},
    {"--title", OPT_TEXT, "TEXT", "the title line instead of the parameters (enhanced text; "
     "'' for none)", 0, 0, 0},
    {"--font", OPT_TEXT, "NAME[,SIZE]", "font family and size in points (default: DejaVu Sans "
     "sized by figure_style)", 0, 0, 0},
    {"--periods", OPT_INT, "N", "trajectory figures: N periods (the last N, or from --from)",
     1, 100000000, 0},
    {"--from", OPT_INT, "M", "trajectory figures: from period M (1 is the first)", 1,
     1000000000, 0},
    {"--all", OPT_FLAG, NULL, "trajectory figures: every period held, not the kept window", 0,
     0, 0},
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
        "the phase portrait with its Poincare points and the backlash x = +-D;\n"
        "history [x|v|force|k|mode]: a variable over tau, force with the\n"
        "switching-impact peaks; poincare: the Poincare points; episode [N]:\n"
        "the contact force of one boundary-impact episode, the Nth of the\n"
        "window or else the one of the largest peak) or of `sweep`\n"
        "(bifurcation: the Poincare x over the swept parameter, the top\n"
        "exponent in a panel beneath) or of `map` (map: the cells coloured by\n"
        "class, the colour box the legend) with gnuplot, in the house style of\n"
        "`set figure_style` (paper: text and lines for a figure printed one\n"
        "85 mm journal column wide; screen): the paper's symbols, units, a\n"
        "colour-blind-safe palette, the key inside, a compact parameter line\n"
        "(--title replaces it; the full metadata is in the script's comments).\n"
        "Trajectory figures show the kept window, the last `keep` periods;\n"
        "--periods N and --from M choose others, --all every period held.\n"
        "`to FILE` writes a figure whose extension picks the terminal: .png\n"
        "(pngcairo), .svg or .pdf (pdfcairo), and says `wrote FILE (WxH, N\n"
        "curves)`; --size WxH is in pixels for png and svg (default 800x600)\n"
        "and in points, 1/72 inch, for pdf (default 504x360). Without `to`\n"
        "the plot opens in a window when DISPLAY is set. `script FILE.gp`\n"
        "writes the gnuplot commands with the data inline instead of running\n"
        "gnuplot (`script -`: to standard output); with `to` as well, the\n"
        "script sets that terminal and output. Figures and scripts are\n"
        "written to a temporary name and renamed, so a failing gnuplot never\n"
        "leaves half a file. The program is $GNUPLOT, else the gnuplot found\n"
        "by configure.",
    .min_args = 1, .max_args = 2,
    .complete = CMPL_WORDS,
    .words = plot_words,
    .opts = plot_opts,
    .exec = cmd_plot_exec
};
