/*
 * continue.h - pseudo-arclength continuation of periodic orbits in one
 * parameter, with the bifurcations on the branch located (MODEL.md 7.4).
 *
 * The unknowns are y = (x, x', q): the orbit's state at its section (see
 * orbit.h) and the scaled parameter q = p / pscale (pscale the length of
 * the range asked for, so that a unit of arclength is comparable in state
 * and parameter).  A point of the branch solves G(z, p) = P^N(z; p) - z = 0;
 * from a point y_k with unit tangent t_k the predictor is y_k + h t_k and
 * the corrector is Newton on
 *     G(z, p) = 0,   t_k . (y - y_k) - h = 0
 * with the Jacobian [M - I, dG/dq; t_k], M the monodromy (orbit_monodromy:
 * variational with impacts off at the period start, else central
 * differences) and dG/dq a central difference in the parameter, the model
 * rebuilt at p +- dp.  Each corrected point is polished and analysed by
 * orbit_shoot (multipliers, contact sequence, margins), which also moves
 * the section when the orbit at the old one has entered an impact episode.
 * The tangent at a point is the null vector of [M - I, dG/dq] (the cross
 * product of its two rows), oriented along the secant from the point
 * before.
 *
 * Step control: h halves when the corrector fails (no convergence in
 * CONT_MAXIT steps, a runaway trial, the tangent turning by more than
 * about 70 degrees in one step), grows by 1.5 after a corrector that took
 * at most 3 steps, within [hmin, hmax]; below hmin the branch stops.  The
 * branch also stops at either end of its range (the last point solved at
 * the end value exactly), after maxpts points, when cancelled (the points
 * found kept) and, for a branch switched on at a period doubling, when it
 * falls back onto the orbit of half its period.
 *
 * Test functions, at every point:
 *   period doubling   det(M + I) = (1 + mu1)(1 + mu2)   (a real mu through -1)
 *   fold / branch pt  det(M - I) = (1 - mu1)(1 - mu2)   (a real mu through +1);
 *                     a fold when the tangent's dp changes sign there
 *   Neimark-Sacker    det M - 1 = |mu|^2 - 1 while the pair is complex
 *   grazing           the signed margin of each boundary (orbit.h graze_sdist)
 *   contact sequence  the cyclic sequence of contact modes over the orbit
 *   period halving    N even: x_1 - x_(N/2+1) of the Poincare points, which
 *                     changes sign where a P-N meets the P-N/2 it doubled
 *                     from (the two arms of the pitchfork of P^N are one
 *                     orbit, its points swapped) and the branch turns in p:
 *                     located as the P-N/2's own period doubling, det(M + I)
 *                     of P^(N/2) by regula falsi in p at fixed p
 * A sign change between neighbours is located by the Illinois variant of
 * regula falsi in the arclength from the earlier point (each trial a
 * converged orbit), a change of the contact sequence by bisection, until
 * the parameter bracket is below tolp (default 1e-8) and the arclength
 * bracket below sqrt(tolp)/100 (so a fold, where p is quadratic in s, is placed
 * as well).  The core prints nothing.
 */
#ifndef SD_CONTINUE_H
#define SD_CONTINUE_H

#include <stddef.h>
#include "sd.h"
#include "params.h"
#include "geometry.h"
#include "mesh.h"
#include "model.h"
#include "orbit.h"

#define CONT_MAXIT 10         /* corrector iterations */
#define CONT_TOLP 1e-8        /* default location tolerance in the parameter */
#define CONT_MAXPTS 2000      /* default and largest points of a branch */
#define CONT_SEQ_MAX 96       /* characters of a contact-sequence text */

/* Test functions (cont_point.tf). */
enum {
    CONT_TF_PD, CONT_TF_FOLD, CONT_TF_NS, CONT_TF_GRAZE_D, CONT_TF_GRAZE_K,
    CONT_TF_HALF,             /* N even: x of point 1 minus x of point N/2 + 1 */
    CONT_NTF
};

/* Bifurcation types. */
enum {
    CONT_EV_PD,               /* period doubling: a real multiplier through -1 */
    CONT_EV_FOLD,             /* fold (saddle-node): +1, the branch turns in p */
    CONT_EV_BP,               /* +1 without a turn: a branch point */
    CONT_EV_NS,               /* Neimark-Sacker: a complex pair through |mu| = 1 */
    CONT_EV_GRAZE,            /* a grazing margin through 0 */
    CONT_EV_SEQ,              /* the contact sequence changes (no grazing located) */
    CONT_EV_HALVE,            /* a P-2M merges into the P-M it doubled from (that
                                 P-M's period doubling, met from the P-2M side) */
    CONT_EV_NTYPES
};

/* What a family does at a grazing (MODEL.md 7.4). */
enum {
    CONT_GK_PERSIST,          /* goes on past it with the changed contact sequence */
    CONT_GK_FOLD,             /* turns there (the tangent's q component changes sign) */
    CONT_GK_END               /* no orbit of it past it: the map jumps there */
};

/* Why a branch stopped. */
enum {
    CONT_STOP_NONE,           /* still running */
    CONT_STOP_END,            /* reached the target */
    CONT_STOP_RANGE,          /* left the range at its other end (turned back) */
    CONT_STOP_MAXPTS,         /* maxpts points */
    CONT_STOP_HMIN,           /* the step fell below hmin */
    CONT_STOP_MERGE,          /* a switched branch fell back onto half its period */
    CONT_STOP_INTR,           /* cancelled */
    CONT_STOP_ERROR           /* an error (message kept) */
};

typedef struct cont_opts {
    double h0;                /* first step, as a parameter change (storage unit);
                                 <= 0: the range / 100 */
    double hmax;              /* largest step; <= 0: 4 h0 */
    double hmin;              /* smallest step; <= 0: h0 / 4096 */
    int maxpts;               /* <= 0: CONT_MAXPTS */
    double tolp;              /* <= 0: CONT_TOLP */
    double tol;               /* Newton tolerance on max |G|; <= 0: ORBIT_TOL */
} cont_opts;

/* One point of a branch. */
typedef struct cont_point {
    double p;                 /* parameter, storage unit */
    double z[2];              /* (x, x') at the section */
    double t[3];              /* unit tangent in (x, x', q) */
    int sec;                  /* the section's interval */
    double mu_re[2], mu_im[2];/* multipliers, largest modulus first */
    int stable;
    double tf[CONT_NTF];      /* test functions (NaN where undefined) */
    int nseq;                 /* cyclic contact segments over the orbit */
    unsigned long seq;        /* hash of the cyclic mode sequence */
    int iters;                /* corrector steps it took */
} cont_point;

/* A located bifurcation. */
typedef struct cont_event {
    int type;                 /* CONT_EV_* */
    int side;                 /* GRAZE: MODEL_DRIVE or MODEL_BACK */
    size_t k;                 /* between points k and k + 1 */
    int located;              /* 1: to tolp; 0: detected only (bracket [p_k, p_k+1]) */
    double p;                 /* located value */
    double width;             /* final parameter bracket */
    double resid;             /* the test function at the located point */
    int graze_kind;           /* GRAZE: CONT_GK_* (what the family does there) */
    double gres;              /* an end at a grazing: max |G| of its orbit (else 0) */
    double jump;              /* an end at a grazing: max |G| of that orbit's state just
                                 past it (a finite value as dp -> 0: the map jumps
                                 there); NaN when not measured */
    double mu_re, mu_im;      /* the critical multiplier (GRAZE, SEQ: the largest) */
    int trials;               /* orbits computed to locate it */
    char why[96];             /* not located: why */
    char seq_before[CONT_SEQ_MAX], seq_after[CONT_SEQ_MAX]; /* GRAZE, SEQ */
    /* The orbit there, for branch switching. */
    double z[2];
    int sec;
    integ_state tmpl;         /* the section state */
    double evec[2];           /* PD: the eigenvector of the multiplier -1 */
} cont_event;

typedef struct cont_branch {
    int id;                   /* set by the caller */
    const param_desc *pd;     /* the parameter */
    int N;                    /* forcing periods of the orbit */
    double p0, target;        /* start and target values */
    double plo, phi;          /* the range it stays in */
    int parent;               /* switched from branch `parent` (0: none) */
    size_t n, cap;
    cont_point *pt;
    double *px, *pv;          /* N Poincare points (at the period starts) per point */
    size_t nev, capev;
    cont_event *ev;
    int stop;                 /* CONT_STOP_* */
    char msg[200];            /* why it stopped, in words */
    integ_state tmpl;         /* the section state of the last point */
    double h;                 /* the step the next point would take (q units) */
    long orbits;              /* orbits solved (points, trials, rejected steps) */
} cont_branch;

/* The models of one continuation: the base parameters with pd varied;
 * geom and tables borrowed (tables NULL: h = 1). */
typedef struct cont_ctx {
    sd_params base;
    const param_desc *pd;
    const geom_pair *geom;
    const mesh_tables *tables;
    model m[3];               /* at p, p + dp, p - dp */
    double mp[3];             /* their values (NaN: not built) */
    double pscale;            /* q = p / pscale */
    double tol;               /* Newton tolerance */
    const sd_cancel *cancel;
} cont_ctx;

/* The parameter of a continuation: a real number read by the dimensionless
 * model only (not the geometry or the mesh tables, which it would have to
 * rebuild at every step).  NULL with err set otherwise. */
const param_desc *cont_find_param(const char *name, sd_err *err);

void cont_opts_default(cont_opts *o);
/* Set up the models for base with pd varied; release with cont_ctx_free. */
int cont_ctx_init(cont_ctx *c, const sd_params *base, const param_desc *pd,
                  const geom_pair *g, const mesh_tables *t, sd_err *err);
void cont_ctx_free(cont_ctx *c);
/* The model at parameter value p (built at most once per value). */
int cont_model(cont_ctx *c, double p, const model **m, sd_err *err);

void cont_branch_init(cont_branch *b);
void cont_branch_free(cont_branch *b);

/* Start a branch from the orbit orb found at the base parameters (the
 * parameter's value there p0 = the base's) towards target (!= p0): the
 * first point and its tangent, pointing towards target. */
int cont_start(cont_ctx *c, const orbit_result *orb, double target, const cont_opts *o,
               cont_branch *b, sd_err *err);
/* Start the period-2N branch at the period doubling ev of parent: from the
 * PD point displaced along the eigenvector of -1, the corrector constrained
 * to the hyperplane through the displaced point normal to it; the branch
 * runs away from the PD point and stays in [min, max] of the parent's range
 * and target. */
int cont_start_pd(cont_ctx *c, const cont_branch *parent, const cont_event *ev,
                  double target, const cont_opts *o, cont_branch *b, sd_err *err);
/* Continue b (started by cont_start or cont_start_pd) until it stops;
 * b->stop and b->msg say why.  SD_OK when it ran (whatever stopped it),
 * SD_EINTR when cancelled (points kept), SD_ENOMEM. */
int cont_run(cont_ctx *c, cont_branch *b, const cont_opts *o, sd_progress *progress,
             sd_err *err);

/* The orbit of branch b at parameter value p (inside the points' range):
 * solved at p exactly from the branch points around it (the first such
 * pair of points in branch order), res filled by orbit_shoot. */
int cont_orbit_at(cont_ctx *c, const cont_branch *b, double p, orbit_result *res,
                  sd_err *err);

/* ===== Two-parameter loci (continue2.c) =====
 * The locus of a bifurcation located on a branch in p1 (a period doubling,
 * a fold or a grazing) as a second parameter p2 changes: a point at p2 is
 * the bifurcation of the same kind located on a short branch in p1 at that
 * p2 (cont_run's locator, so the same tolerances: 1e-8 in p1, a grazing's
 * margin below 1e-10), across a window about the p1 the last two points
 * predict; p2 advances by natural steps (halved when the bifurcation is not
 * found in the window, the locus stopping below 1/256 of the first). */
typedef struct cont_locus_pt {
    double p1, p2;            /* the bifurcation's parameters (storage units) */
    double z[2];              /* its orbit's state at the section */
    int sec;
    double resid;             /* the test function there */
    double width;             /* its final bracket in p1 */
    double mu_re, mu_im;      /* the critical multiplier */
} cont_locus_pt;

typedef struct cont_locus {
    int id;                   /* set by the caller */
    int from;                 /* the branch it started from (set by the caller) */
    int type;                 /* CONT_EV_PD, CONT_EV_FOLD or CONT_EV_GRAZE */
    int side;                 /* GRAZE: MODEL_DRIVE or MODEL_BACK */
    double side1;             /* +1: the branch reaches it from below in p1, -1 above */
    const param_desc *pd1, *pd2;
    int N;                    /* forcing periods of the orbit */
    double p2_0, target;      /* p2's start and target */
    size_t n, cap;
    cont_locus_pt *pt;
    int stop;                 /* CONT_STOP_* */
    char msg[200];
    long orbits;              /* orbits solved */
} cont_locus;

void cont_locus_init(cont_locus *L);
void cont_locus_free(cont_locus *L);
/* The ranges of the points' p1 and p2 (HUGE_VAL, -HUGE_VAL when empty). */
void cont_locus_range(const cont_locus *L, double *lo1, double *hi1, double *lo2, double *hi2);
/* The locus of the located event ev of branch `from` (in pd1, at the base
 * parameters) as pd2 goes from its base value to target.  o: h0 the first
 * step in p2 (<= 0: |target - p2|/20), maxpts (<= 0: 200).  SD_OK when it
 * ran (L->stop says why it stopped), SD_EINTR when cancelled (points
 * kept), SD_EINVAL for an event of another kind, unlocated, or a bad pd2. */
int cont_locus_run(const sd_params *base, const param_desc *pd1, const param_desc *pd2,
                   const geom_pair *g, const mesh_tables *t, const cont_branch *from,
                   const cont_event *ev, double target, const cont_opts *o,
                   const sd_cancel *cancel, sd_progress *progress, cont_locus *L,
                   sd_err *err);

/* The cyclic contact sequence of an orbit as "gap impact_d" (the segment
 * holding the orbit's start merged with the last when they agree), its
 * segment count and a hash of it independent of where the cycle starts. */
void cont_seq(const orbit_result *r, char *buf, size_t n, int *nseq, unsigned long *hash);
/* "period doubling", "fold", "branch point", "Neimark-Sacker", "grazing",
 * "contact sequence"; short words "pd", "fold", "bp", "ns", "graze", "seq". */
const char *cont_event_name(int type);
const char *cont_event_word(int type);
const char *cont_stop_name(int stop);

#endif /* SD_CONTINUE_H */
