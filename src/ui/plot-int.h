/*
 * plot-int.h - what the parts of `plot` share: the figure specs' types, the
 * symbols, the series of a figure, and the functions of plot-text.c
 * (columns, labels, series, style) and plot-figure.c (axes, key, writing)
 * that cmd-plot.c (the specs and the command) calls.  Not an interface.
 */
#ifndef SD_PLOT_INT_H
#define SD_PLOT_INT_H

#include <stddef.h>
#include "core/integrate.h"
#include "core/trajectory.h"
#include "dyn.h"
#include "gnuplot.h"
#include "session.h"
#include "table.h"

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
    PF_EPISODE = 1 << 10,     /* one boundary-impact episode of the window */
    PF_ENG = 1 << 11,         /* in engineering units: the columns t, dte, vel, F (dyn_eng_scales) */
    PF_TAG_GAPS = 1 << 12     /* with PF_BY_TAG: a row of another tag breaks the line */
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
/* The same quantities in engineering units: x and its rate without the
 * bar (one combining mark, the dot above, which common fonts place), and
 * the time t. */
#define SYM_XE "{/:Italic x}"
#define SYM_VE "{/:Italic x\xcc\x87}"
#define SYM_FE "{/:Italic F}"
#define SYM_T "{/:Italic t}"


#define PLOT_MAX_SERIES 64    /* drawn columns times tags */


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
    int branches;             /* --branches: the continuation branches (bifurcation) */
    int loci;                 /* --loci: the two-parameter loci (map) */
    int have_xrange, have_yrange;   /* --xrange, --yrange given */
    double xrange[2], yrange[2];    /* their A and B (A < B) */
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
    double lscale;            /* and the exponent panel's (write_figure sets all three) */
    int curves;               /* drawn as lines */
    size_t points;            /* drawn as points */
};

int col_alt(const struct table *t, const char *alts);
void add_cols(struct plot_cols *pc, const struct table *t, const char *list, int kind);
int in_list(const char *list, const char *word);
int skip_row(const struct plot_spec *sp, const struct table *t, size_t r);
double cell(const struct table *t, size_t r, int c);
const char *tag_of(const struct table *t, size_t r);
void col_markup(char *buf, size_t n, const char *col);
void figure_merge_equal(struct figure *f);
const char *var_label(const char *var);
void unit_text(char *buf, size_t n, const char *unit);
void axis_label(char *buf, size_t n, const char *quantity, const struct table *t, int c, double scale);
void param_key(const struct session *s, const struct plot_spec *sp, const char *skip, char *out, size_t n);
struct series *series_add(struct figure *f, const char *title, const char *with);
void series_point(struct series *sr, double x, double y);
void figure_free(struct figure *f);
size_t series_count(const struct series *sr);
int distinct_tags(const struct plot_spec *sp, const struct table *t, const char **tags, int max);
int pick_episode(struct session *s, const struct table *t, long which, size_t *lo, size_t *hi, size_t *e0, size_t *e1);
int table_series(struct session *s, struct figure *f, const struct gp_target *tg, const struct plot_spec *sp, const struct table *t, const struct plot_cols *pc, size_t r0, size_t r1);
void traj_extras(struct session *s, struct figure *f, const struct plot_spec *sp, const struct dyn_window *w, const char *var, double tau_lo, double tau_hi);
void lambda_series(struct figure *f, const struct table *t, int cx);
int write_figure(struct session *s, struct gp *g, const struct gp_target *tg, const struct plot_spec *sp, const struct table *t, const struct plot_cols *pc, const struct plot_args *a, const struct dyn_window *w, struct figure *f);

#endif /* SD_PLOT_INT_H */
