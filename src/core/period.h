/*
 * period.h - motion type from the Poincare points (MODEL.md 7): period
 * P-n (n up to PERIOD_PMAX), otherwise quasi-periodic or chaos by the top
 * Lyapunov exponent, and the transient length.
 *
 * Distances between Poincare points are max(|dx|, |dx'|); tolerances are in
 * units of D (absolute when D = 0, see period_tol_abs).
 */
#ifndef SD_PERIOD_H
#define SD_PERIOD_H

#include <stddef.h>
#include <stdint.h>
#include "model.h"
#include "trajectory.h"

#define PERIOD_PMAX 64        /* longest period looked for */
#define PERIOD_WINDOW 50      /* periods that must confirm a settled transient */

/* The values are stored in sweep files: append, never renumber. */
enum { PERIOD_NONE, PERIOD_PERIODIC, PERIOD_QUASI, PERIOD_CHAOS, PERIOD_CONVERGING };

/* Absolute period tolerance of the model: m->period_tol D, or m->period_tol
 * when D = 0 (m->tol is the adaptive integrators' tolerance, not this). */
double period_tol_abs(const model *m);
/*
 * The period of n Poincare points, tested for convergence.  A lag p is a
 * candidate when max_m |P_{m+p} - P_m| < tol over the n points (at least
 * 2p points are needed).  The smallest candidate is the period unless the
 * points are still converging, which shows in one of three ways:
 *  - the recurrence fails at 2p (when the points cover 3p periods): the
 *    residual at lag 2p reaches tol;
 *  - the residual at a proper divisor d of p (which is >= tol, p being the
 *    smallest candidate) falls systematically across the points: the max
 *    over their second half is below half the max over the first half.
 *    The points then spiral into a P-d and return near themselves after p
 *    periods only by chance (issue 10, item 3: a spurious P-14);
 *  - the residual at lag p itself falls systematically, and extrapolated
 *    geometrically its remaining sum r2 / (1 - rho^p) (rho: the decay per
 *    period between the halves, r2: the second half's max) reaches tol:
 *    the points are not yet within tol of their limit.
 * A candidate that fails is not a period: `converging` is set (with the
 * lag found and the evidence) when a residual falls, and the search goes
 * on to larger lags only when none does (a recurrence that fails at 2p
 * without any trend is noise at the tolerance).
 */
typedef struct period_fit {
    int p;                    /* the period, 0 when none */
    double resid;             /* max |P_{m+p} - P_m| for p, or the smallest over all p */
    double resid2;            /* max |P_{m+2p} - P_m| of the period or candidate (NaN if unchecked) */
    int cand;                 /* the candidate that failed as converging, 0 if none */
    int toward;               /* converging: the lag whose residual falls (divisor of cand, or cand) */
    double r_first, r_last;   /* converging: that residual's max over the first, last half */
    int converging;           /* 1: the points are converging (no period reported) */
} period_fit;
void period_fit_points(const traj_point *pts, size_t n, int pmax, double tol, period_fit *out);
/* period_fit_points' period (0 when none or converging); resid (NULL
 * allowed) as period_fit.resid. */
int period_detect(const traj_point *pts, size_t n, int pmax, double tol, double *resid);
/* The first index m such that |P_{m'+p} - P_{m'}| < tol for every m' >= m,
 * confirmed by at least `window` comparisons; -1 when the points never
 * settle (or settle too late to be confirmed). */
int64_t period_transient(const traj_point *pts, size_t n, int p, double tol, int window);
/* Motion type (PERIOD_CONVERGING is set by the callers from period_fit):
 * PERIOD_PERIODIC when p > 0, else PERIOD_CHAOS when the
 * exponent exceeds lyap_tol, PERIOD_QUASI when |lambda| <= lyap_tol (or a
 * long transient), PERIOD_NONE when no exponent is known (have_lambda 0)
 * or it is clearly negative without a period within PERIOD_PMAX. */
int period_classify(int p, int have_lambda, double lambda, double lyap_tol);
/* "periodic", "quasi-periodic", "chaos", "converging" or "unresolved". */
const char *period_class_name(int cls);

/* The period of a trajectory's last `keep` Poincare points (m->keep, or
 * all when fewer) with the model's tolerance, and the transient length
 * over all points since the reset. */
typedef struct period_info {
    int p;                    /* period found, 0 when none within PERIOD_PMAX */
    double resid;             /* max |P_{m+p} - P_m| for p, or the smallest over all p */
    double tol;               /* absolute tolerance used */
    period_fit fit;           /* the detection's details (converging and why) */
    size_t npts;              /* points examined */
    int64_t transient;        /* periods from the reset to steady state, -1 if unknown */
} period_info;

/* SD_EINVAL when the trajectory has fewer than 2 Poincare points. */
int period_analyse(const traj *t, const model *m, period_info *out, sd_err *err);

/* Steady state by a physical criterion (MODEL.md 7.5), independent of
 * period_tol.  The attractor is what the trajectory does in its reference
 * window, the last min(keep, npoints/2) periods: its Poincare points and
 * the extents ax, av of x and x' over the window's history (the motion's
 * peak-to-peak size, not that of its Poincare set, which is 0 for a P-1).
 * A Poincare point before the window is in steady state when it lies
 * within band of one of the window's points in the norm
 * max(|dx|/ax, |dv|/av); the trajectory settles at the first period from
 * which every later point before the window is.  m is -1 when the last
 * point before the window is not within the band (not settled). */
#define PERIOD_SETTLE_BAND 0.02   /* the 2 % settling band of control engineering */
typedef struct period_settle_info {
    int64_t m;                /* period of steady state from the trajectory's start, -1: not settled */
    double band;              /* the band used */
    double ax, av;            /* extents of x and x' in the reference window */
    size_t nref;              /* Poincare points of the reference window */
    double dlast;             /* scaled distance of the last point before the window */
} period_settle_info;
int period_settle(const traj *t, const model *m, double band, period_settle_info *out,
                  sd_err *err);

#endif /* SD_PERIOD_H */
