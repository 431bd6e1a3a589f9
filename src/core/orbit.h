/*
 * orbit.h - periodic orbits as objects (MODEL.md 7.2): Newton shooting on
 * the stroboscopic (Poincare) map for a fixed point of P^N, the monodromy
 * matrix and its Floquet multipliers, and the orbit's contact sequence,
 * grazing margins and peak force.
 *
 * The unknown is z = (x, x') at the start of a forcing period; the map P
 * integrates one forcing period from it with the model's method.  Newton
 * solves G(z) = P^N(z) - z = 0 with the Jacobian M - I, M = dP^N/dz the
 * monodromy; a step that does not lower max |G| is halved (at most
 * ORBIT_MAXHALF times).  Nothing requires the orbit to be stable.
 *
 * The monodromy: from the variational equation with the saltation matrices
 * at every event (lyap_monodromy, the tangent of `lyap --variational`; RK4
 * on the model's grid whatever the method), impact episodes included: the
 * contact law's Jacobian inside an episode, and the variation of the
 * episode's lambda-bar(v-, k_j(tau0)) set at its entry (MODEL.md 7.2).
 * Central finite differences of P^N (steps h_j = fd_h max(1, |z_j|)) are
 * a check (`orbit --check-fd`), and the method with impacts full, whose
 * switching-impact pulses carry states of their own with no tangent.
 *
 * The section.  The map acts on (x, x') alone only where no impact
 * episode is running (an episode's force depends on its entry through
 * lambda-bar(v-), and switching-impact pulses carry states of their own).
 * When the start is inside an episode or carries pulses, the trajectory is
 * followed interval by interval (at most N periods) to the first interval
 * start where neither holds, and the map runs from that local time u_s to
 * u_s + N T: the same orbit and the same multipliers (the monodromies at
 * two sections are similar matrices).  The Poincare points reported are at
 * the period starts all the same.  The section state's mode is kept while
 * x agrees with it, else taken from x (x > D drive contact, x < -D back
 * contact, else the gap).
 *
 * The result keeps the state on the orbit (res->st), so continuation in a
 * parameter can take it as the next predictor: rebuild the model, call
 * orbit_shoot from res->st, read res->M and the margins as test functions.
 */
#ifndef SD_ORBIT_H
#define SD_ORBIT_H

#include <stddef.h>
#include "sd.h"
#include "model.h"
#include "integrate.h"

#define ORBIT_NMAX 64         /* longest period shot for (PERIOD_PMAX) */
#define ORBIT_TOL 1e-10       /* default Newton tolerance on max |P^N(z) - z| */
#define ORBIT_MAXIT 40        /* default Newton iterations */
#define ORBIT_MAXHALF 12      /* step halvings per iteration */
#define ORBIT_FD_H 1e-5       /* default relative finite-difference step */
#define ORBIT_SEG_MAX 64      /* contact segments kept (the count goes on) */

/* How the monodromy is computed. */
enum { ORBIT_JAC_AUTO, ORBIT_JAC_VAR, ORBIT_JAC_FD };

typedef struct orbit_opts {
    double tol;               /* <= 0: ORBIT_TOL */
    int maxit;                /* <= 0: ORBIT_MAXIT */
    double fd_h;              /* <= 0: ORBIT_FD_H */
    int jac;                  /* ORBIT_JAC_*; VAR with impacts full is refused */
} orbit_opts;

/* One contact segment of the orbit: a mode held over [t0, t1), times from
 * the orbit's start (0 .. N T). */
typedef struct orbit_seg {
    int mode;                 /* INTEG_* */
    double t0, t1;
} orbit_seg;

typedef struct orbit_result {
    int N;                    /* forcing periods of the orbit */
    integ_state st;           /* on the orbit at the start's phase of it (a period
                                 start; N periods later than start when the
                                 section is not the period start) */
    int sec;                  /* the section: interval index (0: the period start) */
    double sec_u;             /* its local time in the period */
    integ_state sec_st;       /* on the orbit at the section */
    double x[ORBIT_NMAX], v[ORBIT_NMAX]; /* the N Poincare points, from st */
    double M[2][2];           /* monodromy dP^N/dz at the orbit */
    double mu_re[2], mu_im[2];/* Floquet multipliers, largest modulus first */
    double lambda;            /* ln max |mu| / (N T), per unit tau */
    int stable;               /* 1: both |mu| < 1 */
    int jac;                  /* ORBIT_JAC_VAR or ORBIT_JAC_FD: how M was computed */
    int iters;                /* Newton iterations taken */
    double resid;             /* max |P^N(z) - z| at the orbit */
    double dz;                /* max(|dx|, |dx'|) from the start to st */
    /* Over the orbit (orbit_analyse). */
    int nseg;                 /* segments stored (<= ORBIT_SEG_MAX) */
    int nseg_total;           /* segments in all (mode changes + 1) */
    orbit_seg seg[ORBIT_SEG_MAX];
    /* Grazing margins of the boundaries x = +D (j = MODEL_DRIVE) and x = -D
     * (MODEL_BACK): the smallest distance |x - b_j| at a turning point
     * (x' = 0) of the orbit, and the smallest speed |x'| at a crossing of
     * b_j (HUGE_VAL when there is none).  Either reaching 0 is a grazing. */
    double graze_dist[2];
    double graze_speed[2];
    int ncross[2];            /* crossings of each boundary over the orbit */
    /* The nearest turning point's distance with a sign: + when it lies on
     * the gap side of b_j (|x| < D), - inside the contact.  It passes
     * through 0 where graze_dist does: continuation's grazing test. */
    double graze_sdist[2];
    double pmax, pmin;        /* extremes of the contact force P over the orbit */
} orbit_result;

/* Set o to the defaults. */
void orbit_opts_default(orbit_opts *o);
/* The monodromy method of ORBIT_JAC_AUTO under m: VAR, or FD with impacts full. */
int orbit_jac_auto(const model *m);

/* The Newton shooting described above, from `start` (at a period start),
 * for N in [1, ORBIT_NMAX]; on success res holds the orbit, its monodromy
 * and multipliers and its analysis.  SD_EMAXITER when Newton does not
 * converge (res->resid the last residual), SD_EFAILED on a singular
 * Jacobian (a multiplier at +1), SD_EINVAL on bad input (N out of range,
 * no section within N periods), SD_EINTR when cancelled; the integrator's
 * errors pass through. */
int orbit_shoot(const model *m, const integ_state *start, int N, const orbit_opts *o,
                const sd_cancel *cancel, orbit_result *res, sd_err *err);

/* P^N of (x, v) from the state st0 at the start of interval sec of a
 * period (its mode, phase, period counter): out is the state N periods
 * later at the same section; pts_x, pts_v (NULL allowed) receive the N
 * points at the section from the start.  From sec 0 each period is one
 * integ_period, the doubles of a `run`. */
int orbit_map(const model *m, const integ_state *st0, int sec, double x, double v, int N,
              integ_state *out, double *pts_x, double *pts_v, sd_err *err);

/* The state st0 (at a section) moved to (x, v), the map's start: the mode
 * kept while it agrees with x (an impact mode always), else taken from x
 * (x > D drive contact, x < -D back contact, else the gap). */
void orbit_state_at(const model *m, const integ_state *st0, double x, double v,
                    integ_state *st);

/* The monodromy of P^N at st (at section sec) by the method jac
 * (ORBIT_JAC_VAR or ORBIT_JAC_FD, step fd_h as in orbit_opts). */
int orbit_monodromy(const model *m, const integ_state *st, int sec, int N, int jac,
                    double fd_h, double M[2][2], sd_err *err);

/* The samples of N periods from st (every step end and event), allocated
 * into *out (free()), with the events' contact sequence, the grazing
 * margins and the force extremes filled into res (its other fields kept).
 * Sample tau values are from the start of st's period. */
/* The least period of the orbit r: the smallest divisor d of r->N whose
 * shift maps its Poincare points onto themselves within tol (max of |dx|
 * and |dx'|); r->N when none does.  `orbit 64` on a P-1 finds the P-1
 * traversed 64 times. */
int orbit_least_period(const orbit_result *r, double tol);
int orbit_trace(const model *m, const integ_state *st, int N, orbit_result *res,
                integ_sample **out, size_t *nout, sd_err *err);

/* st (at the start of interval sec of a period) moved on through the
 * rest of that period and `more` whole periods after it, to a period
 * start; with sec 0 st is there already and stays. */
int orbit_to_start(const model *m, integ_state *st, int sec, int more, sd_err *err);

/* The end of orbit_shoot, from res->st (on the orbit at a period start)
 * and res->M (the monodromy): the N Poincare points from res->st, the
 * multipliers, lambda and stability, and the trace's fields. */
int orbit_finish(const model *m, int N, orbit_result *res, sd_err *err);

#endif /* SD_ORBIT_H */
