/*
 * contui.h - the session's periodic orbit and continuation branches: the
 * state (contui.c: the last `orbit` as the start of `continue`, the
 * branches `continue` computed, the loci of `continue2`), their export
 * tables and the overlays of the bifurcation diagrams (cmd-continue.c,
 * cmd-continue2.c) and the refinement of a sweep's transitions
 * (contui-refine.c).  The numerics are src/core/continue.c; none is here.
 */
#ifndef SD_CONTUI_H
#define SD_CONTUI_H

#include <stddef.h>
#include "core/continue.h"
#include "core/orbit.h"
#include "core/params.h"
#include "core/sweep.h"
#include "session.h"

struct table;
struct figure;

#define CONTUI_MAX_BRANCHES 64 /* branches kept (the oldest dropped past it) */

struct ui_branch {
    cont_branch b;
    sd_params base;           /* the parameters it was computed at (its own varied) */
};

struct sess_cont {
    int have_orbit;
    orbit_result orb;
    uint64_t orb_key;         /* the model key it was found with */
    struct ui_branch *br[CONTUI_MAX_BRANCHES];
    int nbr;
    int next_id;
    cont_locus *loc[CONTUI_MAX_BRANCHES];   /* the loci of continue2 */
    int nloc;
    int next_locus;
};

/* The session's state, made on first use (never NULL). */
struct sess_cont *contui_state(struct session *s);
/* Branch id (0: the latest), or NULL. */
struct ui_branch *contui_find_branch(struct session *s, long id);
/* Keep u (the session owns it now); the oldest goes past CONTUI_MAX_BRANCHES. */
void contui_keep_branch(struct session *s, struct ui_branch *u);

/* A multiplier as "-1.0000000012" or "0.310000-0.520000i (|mu| 0.61...)". */
void contui_mu_text(double re, double im, char *buf, size_t n);

/* Release the session's orbit and branches (sess_free). */
void contui_free(struct session *s);

/* Remember r, found by `orbit` at the session's current model, as the
 * orbit `continue` starts from. */
void contui_set_orbit(struct session *s, const orbit_result *r);

/* The display unit's factor of pd (storage = display x factor). */
double contui_unit_of(const param_desc *pd);

/* Branch id (0: the latest), and the parameters it was computed at
 * (base, NULL allowed), or NULL. */
const cont_branch *contui_branch(struct session *s, long id, const sd_params **base);

/* Keep the locus L in the session (its points move there; L is left
 * empty); returns its id.  The oldest goes past CONTUI_MAX_BRANCHES. */
int contui_keep_locus(struct session *s, cont_locus *L);
/* The session's loci, oldest first. */
size_t contui_loci(struct session *s, const cont_locus *const **out);
/* The table of locus id (0: the latest) as `export locus` writes it, or
 * NULL after reporting an error (cmd-continue2.c). */
struct table *contui_locus_table(struct session *s, long id);
/* The loci whose parameters are a map's (px, py, in either order) as
 * series of the map's figure, in display units (cmd-continue2.c). */
void contui_loci_series(struct session *s, const param_desc *px, const param_desc *py,
                        struct figure *f);

/* Where the loci cross the current sweep's base (the other parameter at
 * the sweep's value), vertical lines over the bifurcation diagram
 * (plot bifurcation --branches; cmd-continue2.c). */
void contui_loci_crossings(struct session *s, struct figure *f);

/* The table of branch id (0: the latest) as `export branch` writes it, or
 * NULL after reporting an error. */
struct table *contui_branch_table(struct session *s, long id);

/* The branches in parameter pd as lines over the bifurcation diagram:
 * per branch one line of its stable and one of its unstable points (the
 * Poincare x, or v with use_v, against the parameter in the display
 * unit divided by unit), NaN between runs; and the located bifurcations
 * as points.  The arrays are malloc'd (contui_lines_free). */
struct contui_line {
    double *x, *y;
    size_t n;
    int id, N;                /* branch and period */
    int stable;               /* 1 stable, 0 unstable, -1 the bifurcation points */
};
size_t contui_lines(struct session *s, const param_desc *pd, double unit, int use_v,
                    struct contui_line **out);
void contui_lines_free(struct contui_line *l, size_t n);
/* The same drawn into a gnuplot figure of the current sweep (plot-figure.c):
 * the branches in colour and thick, the bifurcation points marked, the
 * loci's crossings; returns the number of branch lines added (0: the
 * session has no branch in the sweep's parameter). */
int contui_figure_series(struct session *s, struct figure *f);

/* `sweep transitions --refine orbit` (contui-refine.c): each transition of
 * sw refined by continuation from the periodic point beside it; prints the
 * report.  0, or -1 after reporting an error. */
int contui_refine(struct session *s, const sweep *sw, const sweep_transition *tr, size_t n);

#endif /* SD_CONTUI_H */
