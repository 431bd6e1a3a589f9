/*
 * dyn.h - glue between the dynamics commands and the core: the motion type
 * of the current trajectory (period, else the exponent), the exponent kept
 * for reuse, names of modes, and the tables `export` and `plot` build from
 * the trajectory on demand (trajectory, poincare, impacts).
 */
#ifndef SD_DYN_H
#define SD_DYN_H

#include <stddef.h>
#include "core/lyapunov.h"
#include "core/period.h"
#include "core/trajectory.h"

struct session;
struct table;

/* The top exponent of the current trajectory over n periods from its end
 * state (n <= 0: keep), reused when nothing changed.  method 1 Benettin, 2
 * variational.  0 or -1 after reporting. */
int dyn_lyap(struct session *s, int method, int64_t n, lyap_result *out);

/* Motion type of the current trajectory: period over the kept points,
 * else the exponent decides (computed when needed).  0 or -1. */
typedef struct dyn_motion {
    period_info pi;           /* period and transient */
    int cls;                  /* PERIOD_* */
    int have_lambda;          /* 1 when lambda was needed and computed */
    double lambda;            /* top exponent per unit tau */
    size_t need;              /* > 0: too few Poincare points to classify an aperiodic
                                 motion (cls PERIOD_NONE): the points it needs */
} dyn_motion;
int dyn_motion_of(struct session *s, dyn_motion *out);
/* "P-3", "chaos", "quasi-periodic", "converging", "unresolved", "too few
 * periods". */
void dyn_motion_name(const dyn_motion *d, char *buf, size_t n);

/* Modes visited (bit mask of INTEG_*) as words: "gap, drive mesh, ...". */
void dyn_modes(unsigned modes, char *buf, size_t n);

/* The named counts of consecutive boundary impacts (MODEL.md 7.1) of the
 * current trajectory over the periods [m_from, now), as text: one line per
 * count, its name (one word), what it counts, and the drive and back
 * values ("12", "12+" when still open at the end, "-" not applicable).
 * The pair counts as staying in mesh after `keep` periods of contact. */
#define DYN_NCOUNT_LINES 6
typedef struct dyn_count_line {
    const char *name;         /* "episode_startup", ... */
    const char *what;         /* a few words */
    char val[2][24];          /* drive, back */
} dyn_count_line;
void dyn_counts(struct session *s, int64_t m_from, traj_ncounts *nc,
                dyn_count_line out[DYN_NCOUNT_LINES]);
/* The heading of the block, and the sentence saying where entries stopped. */
extern const char dyn_counts_title[];
void dyn_counts_settle(struct session *s, const traj_ncounts *nc, char *buf, size_t n);

/*
 * A window of forcing periods from..to (1-based and inclusive): period m
 * spans tau in [(m-1)T, mT] and ends with the Poincare point m.  The kept
 * window is the last `keep` periods (what `poincare`, `period` and the
 * history ring hold); `all` is every Poincare point since the start (the
 * history ring cannot hold more than it keeps).
 */
struct dyn_window {
    int64_t from, to;         /* periods, 1-based, inclusive (to < from: empty) */
};
/* The periods the history ring holds now (from > to when it holds none). */
void dyn_hist_periods(struct session *s, struct dyn_window *w);
/* Choose a window: every period (all), else FROM and/or the last PERIODS
 * (0: not given; with both, PERIODS periods from FROM), else the kept one.
 * hist: the window must lie in the history ring (samples), else among the
 * Poincare points.  0, or -1 with msg saying what is there. */
int dyn_window_choose(struct session *s, int hist, int all, int64_t from, int64_t periods,
                      struct dyn_window *w, char *msg, size_t n);

/* Build a table of the trajectory over the kept window (NULL when not a
 * dynamic name or no trajectory yet), or over window w (NULL: the kept
 * one) with dyn_table_window. */
struct table *dyn_table(struct session *s, const char *name);
struct table *dyn_table_window(struct session *s, const char *name, const struct dyn_window *w);
/* With results in engineering units and a backlash (sess_units_eng): the
 * factors from tau, x-bar, x-bar' and a force P-bar to ms, um, m/s and N
 * (MODEL.md 6.7), and 1; else 0 and the factors 1 (the dimensionless
 * values unchanged, so that a caller multiplies either way).  The trajectory and
 * Poincare tables carry the columns t, dte, vel and F exactly then. */
int dyn_eng_scales(const struct session *s, double sc[4]);

/* The latest result named name, for `export` and `plot`: a trajectory
 * table built now (and kept by the session), else the session's kept
 * table of that name; NULL if none. */
struct table *dyn_find_table(struct session *s, const char *name);
/* The same with every Poincare point when all is nonzero (`export --all`). */
struct table *dyn_find_table_all(struct session *s, const char *name, int all);

#endif /* SD_DYN_H */
