/*
 * integrate-internal.h - what the integrator's modules share (not part of the API).
 *
 * integrate.c holds the names, the workspace and the driver of a run of
 * intervals (run_range: the fast loops where they apply, the general
 * interval elsewhere); integrate-step.c the general right-hand side and its
 * RK4 step, the event functions, the event locator and the step's cubic
 * Hermite interpolants (grazing, peaks); integrate-mode.c the mode machine
 * (transitions, switching impacts, the bookkeeping at step ends);
 * integrate-general.c the general interval (any method, events located) and
 * the graded sub-steps at the ends of an impact episode; integrate-fast.c
 * rk4's loops per mode.  integrate.h states the contracts; the functions
 * declared here are the modules' own (prefix ig_).
 */
#ifndef SD_INTEGRATE_INTERNAL_H
#define SD_INTEGRATE_INTERNAL_H

#include <float.h>
#include <math.h>
#include <string.h>
#include <time.h>
#include "integrate.h"
#include "pow109.h"

#define IG_DIM INTEG_DIM_MAX  /* components of the general path's packed state */

#ifndef SD_USE_POW109
#define SD_USE_POW109 1       /* 0: pow() for every contact index (for comparisons) */
#endif

/* Event functions.  Each is >= 0 while the mode's invariant holds and the
 * event fires when it turns negative; EVF_CAPTURE is a direction event (it
 * fires only when it was >= 0 at the start of the step). */
enum {
    EVF_UP,                   /* GAP: D - x            (x crosses +D upward) */
    EVF_DOWN,                 /* GAP: x + D            (x crosses -D downward) */
    EVF_LEAVE_D,              /* MESH_D: x - D */
    EVF_LEAVE_K,              /* MESH_K: -(x + D) */
    EVF_SEP,                  /* IMPACT: d             (bounce) */
    EVF_CAPTURE,              /* IMPACT: -d'           (d' turns positive: capture) */
    EVF_CLAMP,                /* IMPACT: bracket, or -bracket while clamped */
    EVF_PULSE                 /* EVF_PULSE + p: Delta of pulse p */
};

/* ===== Small helpers ===== */

/* integ_mode_side and integ_mode_is_impact, inline for the modules. */
static inline int
ig_side(int mode)
{
    return mode == INTEG_MESH_D || mode == INTEG_IMPACT_D   ? MODEL_DRIVE
           : mode == INTEG_MESH_K || mode == INTEG_IMPACT_K ? MODEL_BACK
                                                            : -1;
}

static inline int
ig_is_impact(int mode)
{
    return mode == INTEG_IMPACT_D || mode == INTEG_IMPACT_K;
}

static inline double
powpos(double d, double n)
{
    return d > 0.0 ? pow(d, n) : 0.0;
}

/* d^n of the contact law, 0 for d <= 0: sd_pow109 for the default n = 10/9
 * (within 0.6 ulp, against pow's 0.51; the impact cases of bench-dyn
 * spent about half their time in pow, see pow109.h), pow otherwise. */
static inline double
contact_pow_eval(const model *m, double d)
{
    return SD_USE_POW109 && m->n == SD_N109 ? sd_pow109(d) : powpos(d, m->n);
}

/* The general path asks for d^n of the same state many times: the end of a
 * step is evaluated by the event functions, the peak search (step_peaks),
 * the sample (after_step), and again as the start of the next step (its
 * first stage, the sub-step length).  The workspace's two-entry memo
 * (integ_pow_memo), keyed on the exact (d, n), returns the same double as
 * the evaluation (it is one), so results are unchanged; it removes about
 * half of the powers of the graded sub-steps.  pw NULL: no memo.  (The fast
 * loops keep their own d^n.) */
static inline double
contact_pow(integ_pow_memo *pw, const model *m, double d)
{
    if (!(d > 0.0))
        return 0.0;   /* both evaluations give 0 for d <= 0 and NaN */
    if (pw == NULL)
        return contact_pow_eval(m, d);
    const double n = m->n;
    if (d == pw->d[0] && n == pw->n[0])
        return pw->r[0];
    if (d == pw->d[1] && n == pw->n[1])
        return pw->r[1];
    const double r = contact_pow_eval(m, d);
    const int j = pw->next;
    pw->d[j] = d;
    pw->n[j] = n;
    pw->r[j] = r;
    pw->next = j ^ 1;
    return r;
}

/* Deformation d and rate d' of an impact mode. */
static inline void
impact_deformation(const model *m, int mode, double x, double v, double *d, double *dd)
{
    if (mode == INTEG_IMPACT_D) {
        *d = x - m->D;
        *dd = v;
    } else {
        *d = -(x + m->D);
        *dd = -v;
    }
}

/* The unclamped contact-law bracket k d^n + lam d^n d' + c_v c d'. */
static inline double
impact_bracket(integ_pow_memo *pw, const model *m, const integ_state *st, const model_stage *s,
               double x, double v)
{
    double d, dd;
    impact_deformation(m, st->mode, x, v, &d, &dd);
    double k = st->mode == INTEG_IMPACT_D ? s->kd : s->kk;
    double dn = contact_pow(pw, m, d);
    return k * dn + st->lam * dn * dd + m->cv * m->c * dd;
}

/* The Jacobian of an unclamped impact mode's x'' = F - h P: ax = h dP/dx,
 * av = h dP/dx', al = h dP/dlambda-bar.  With d the deformation and d' its
 * rate, P = +-(k d^n + lam d^n d' + c_v c d') gives on either side
 * dP/dx = n d^(n-1) (k + lam d'), dP/dx' = lam d^n + c_v c and
 * dP/dlam = d^n x'.  d^(n-1) is d^n / d (the memo's d^n; n >= 1, so it
 * tends to 0 as d -> 0 for n > 1 and is 1 for the linear law n = 1). */
static inline void
impact_jacobian(integ_pow_memo *pw, const model *m, const integ_state *st, const model_stage *s,
                double x, double v, double *ax, double *av, double *al)
{
    double d, dd;
    impact_deformation(m, st->mode, x, v, &d, &dd);
    const double k = st->mode == INTEG_IMPACT_D ? s->kd : s->kk;
    const double h = st->mode == INTEG_IMPACT_D ? s->hd : s->hk;
    const double dn = contact_pow(pw, m, d);
    const double dn1 = d > 0.0 ? dn / d : m->n == 1.0 ? 1.0 : 0.0;
    *ax = h * m->n * dn1 * (k + st->lam * dd);
    *av = h * (st->lam * dn + m->cv * m->c);
    *al = h * dn * v;
}

/* The contact force P of the state's mode at (x, v) (integ_force). */
static inline double
force_xv(integ_pow_memo *pw, const model *m, const integ_state *st, const model_stage *s,
         double x, double v)
{
    switch (st->mode) {
    case INTEG_MESH_D: return s->kd * (x - m->D) + m->c * v;
    case INTEG_MESH_K: return s->kk * (x + m->D) + m->c * v;
    case INTEG_IMPACT_D: return st->clamped ? 0.0 : impact_bracket(pw, m, st, s, x, v);
    case INTEG_IMPACT_K: return st->clamped ? 0.0 : -impact_bracket(pw, m, st, s, x, v);
    default: return 0.0;
    }
}

static inline double
mode_h(int mode, const model_stage *s)
{
    int side = ig_side(mode);
    return side == MODEL_DRIVE ? s->hd : side == MODEL_BACK ? s->hk : 0.0;
}

static inline double
mode_k(int mode, const model_stage *s)
{
    return ig_side(mode) == MODEL_BACK ? s->kk : s->kd;
}

static inline void
ring_put(integ_ring *r, double tau, double x, double v, double P, double k, int mode)
{
    integ_sample *s = &r->buf[r->head];
    s->tau = tau;
    s->x = x;
    s->v = v;
    s->P = P;
    s->k = k;
    s->mode = mode;
    if (++r->head == r->cap)
        r->head = 0;
    if (r->count < r->cap)
        r->count++;
    r->total++;
}

static inline double
now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ===== The general right-hand side's context (integrate-step.c) ===== */

/* ===== General right-hand side (events, impacts, pulses, tangent) ===== */

/* The stages at the last few local times of one interval (the trials of
 * the general path start again and again from the same time, and a step's
 * end is the next one's start): model_eval is a pure function of (m, iv, u),
 * so a hit is the same stage bit for bit. */
#define STC_N 4
typedef struct stage_cache {
    double u[STC_N];
    model_stage s[STC_N];
    int n, next;
} stage_cache;

typedef struct gctx {
    const model *m;
    const model_ivl *iv;
    const integ_state *st;    /* mode, clamp, episode, pulse parameters */
    int np;                   /* pulses carried in y[2 + 2p], y[3 + 2p] */
    int tan;                  /* index of the tangent in y, 0 if none */
    int dim;                  /* components in use */
    stage_cache *sc;          /* stages of iv already evaluated, or NULL */
    integ_pow_memo *pw;       /* the workspace's d^n memo, or NULL */
} gctx;
/* With a side for rk4_gen_side's stages: every field (model_eval). */
#define STAGE_ALL (-2)

static inline int
is_adaptive(const integ_ws *ws, const gctx *g)
{
    return ws->method != SD_METHOD_RK4 && g->tan == 0;
}

/* ===== Graded sub-steps at the ends of an impact episode (integrate-general.c) ===== */

#define EP_SPAN (1.0 / 32.0)  /* graded span H, as a fraction of the forcing period */
#define EP_TINY 1e-3          /* sub-steps shorter than 1e-3 h/N^2 are merged */

static inline int
ep_graded(const model *m)
{
    return m->impacts != SD_IMPACTS_OFF && m->method == SD_METHOD_RK4 && m->n != floor(m->n)
           && m->impact_steps == SD_ISTEP_GRADED;
}

static inline double
ep_span(const model *m)
{
    return EP_SPAN * m->T;
}

/* The tangent's grading (integrate-general.c, "Graded sub-steps"): points
 * at H (j/N)^4 instead of H (j/N)^2, for the Jacobian's d^(n-1).  A
 * tangent is always RK4, so it is graded whatever the method, unless
 * `impact_steps plain` turns grading off (then its error is O(h^(2n))). */
static inline int
ep_graded_tangent(const model *m)
{
    return m->impacts != SD_IMPACTS_OFF && m->n != floor(m->n)
           && m->impact_steps == SD_ISTEP_GRADED;
}

/* N = p H / h sub-steps over the span (at least 2) for the grading power p
 * (2 for the state, 4 for the tangent). */
static inline int
ep_nsub(const model *m, int p)
{
    int n = (int)ceil((double)p * EP_SPAN * (double)m->steps);
    return n > 2 ? n : 2;
}

/* Time since the entry of the current episode at local time u: from the
 * entry's period and local time, not from the tau labels, so that a run
 * continued and a new run from the same state take the same sub-steps. */
static inline double
ep_since_entry(const model *m, const integ_state *st, double u)
{
    return (double)(st->m - st->m_in) * m->T + (u - st->u_in);
}

/* Within the graded span after the entry of the current episode? */
static inline int
ep_near_entry(const model *m, const integ_state *st, double u)
{
    return ig_is_impact(st->mode) && ep_since_entry(m, st, u) < ep_span(m);
}

/* ===== The fast loops (integrate-fast.c) ===== */

enum { FAST_DONE, FAST_EVENT, FAST_TIME };

/* rk4 in the state's mode over intervals [*pi, iend) with the precomputed
 * stages (st without pulses, an impact state consistent with its clamp):
 * FAST_DONE at iend, FAST_TIME after an interval with a time event, FAST_EVENT
 * before an interval the general path must take; p109: n is SD_N109. */
int ig_fast_range(integ_ws *ws, const model *m, integ_state *st, int *pi, int iend, int p109,
                  double tau0);

/* ===== Shared between the modules (each is described at its definition) ===== */

/* integrate.c: the adaptive steppers of the workspace; an impact state
 * whose clamp agrees with its bracket at the start of interval i (the fast
 * loops' condition to start, run_range and the lanes). */
int ig_impact_consistent(const model *m, const integ_state *st, int i);
int ig_ws_stepper(integ_ws *ws, int np, sd_err *err);
void ig_ws_evolve_reset(integ_ws *ws);

/* integrate-step.c: the right-hand side, the RK4 step and its trials, the event functions,
 * the locator, the interpolants. */
void ig_stage_eval(const gctx *g, double u, model_stage *s);
void ig_grhs(const gctx *g, const model_stage *s, const double *y, double *dy);
int ig_gsl_rhs(double t, const double y[], double dydt[], void *params);   /* for GSL */
void ig_trial(integ_ws *ws, const gctx *g, double u, double s, const double *y0, double *y1,
              model_stage *cend);
void ig_pack(const integ_state *st, const double *w, gctx *g, double *y);
void ig_unpack(integ_state *st, double *w, const gctx *g, const double *y);
double ig_evf(const gctx *g, int k, const double *y, const model_stage *s);
int ig_active_events(const integ_state *st, int *list);
double ig_hermite_guess(const model *m, int k, const double *y0, const double *y1, double s);
double ig_locate(integ_ws *ws, const gctx *g, int k, double u, const double *y0, double fa,
                 double b, double fb, double t0, double *yb, model_stage *cb);
double ig_herm_ext(double y0, double m0, double y1, double m1);
double ig_graze_time(double sg, double c, double x0, double v0, double a0, double x1, double v1,
                     double a1, double s);
void ig_force_rate(integ_pow_memo *pw, const model *m, const integ_state *st,
                   const model_stage *c, const double *y, double a, double kdot, double *P,
                   double *dP);
double ig_imp_peak(integ_ws *ws, const gctx *g, double u, double s, const double *y0, double P0,
                   double m0, double P1, double m1);
void ig_step_peaks(integ_ws *ws, const gctx *g, double u, const model_stage *c0,
                   const double *y0, const model_stage *c1, const double *y1, double s);
int ig_graze_step(integ_ws *ws, const gctx *g, const int *list, int nl, double u,
                  const double *y0, const model_stage *c0, const double *y1,
                  const model_stage *c1, double s, double *b, double *yb, model_stage *cb);

/* integrate-mode.c: transitions and the bookkeeping at step ends and time events. */
void ig_resolve(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv, double u,
                const model_stage *c, double *w, double tau0);
void ig_transition(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv, int k,
                   double u, const model_stage *c, double *w, double tau0);
void ig_after_step(integ_ws *ws, const model *m, integ_state *st, const model_stage *c,
                   double tau);
void ig_time_event(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv,
                   double tau0);

/* integrate-general.c: the general interval. */
int ig_slow_interval(integ_ws *ws, const model *m, integ_state *st, int i, double *w,
                     double tau0, sd_err *err);

#endif /* SD_INTEGRATE_INTERNAL_H */
