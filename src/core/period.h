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

enum { PERIOD_NONE, PERIOD_PERIODIC, PERIOD_QUASI, PERIOD_CHAOS };

/* Absolute tolerance of the model: m->tol D, or m->tol when D = 0. */
double period_tol_abs(const model *m);
/* The smallest p <= pmax with max_m |P_{m+p} - P_m| < tol over the n
 * points (at least 2p points are needed); 0 when none.  resid (NULL
 * allowed) gets that maximum for the p found, or the smallest maximum over
 * all p tried when none was found. */
int period_detect(const traj_point *pts, size_t n, int pmax, double tol, double *resid);
/* The first index m such that |P_{m'+p} - P_{m'}| < tol for every m' >= m,
 * confirmed by at least `window` comparisons; -1 when the points never
 * settle (or settle too late to be confirmed). */
int64_t period_transient(const traj_point *pts, size_t n, int p, double tol, int window);
/* Motion type: PERIOD_PERIODIC when p > 0, else PERIOD_CHAOS when the
 * exponent exceeds lyap_tol, PERIOD_QUASI when |lambda| <= lyap_tol (or a
 * long transient), PERIOD_NONE when no exponent is known (have_lambda 0)
 * or it is clearly negative without a period within PERIOD_PMAX. */
int period_classify(int p, int have_lambda, double lambda, double lyap_tol);
/* "periodic", "quasi-periodic", "chaos" or "unresolved". */
const char *period_class_name(int cls);

/* The period of a trajectory's last `keep` Poincare points (m->keep, or
 * all when fewer) with the model's tolerance, and the transient length
 * over all points since the reset. */
typedef struct period_info {
    int p;                    /* period found, 0 when none within PERIOD_PMAX */
    double resid;             /* max |P_{m+p} - P_m| for p, or the smallest over all p */
    double tol;               /* absolute tolerance used */
    size_t npts;              /* points examined */
    int64_t transient;        /* periods from the reset to steady state, -1 if unknown */
} period_info;

/* SD_EINVAL when the trajectory has fewer than 2 Poincare points. */
int period_analyse(const traj *t, const model *m, period_info *out, sd_err *err);

#endif /* SD_PERIOD_H */
