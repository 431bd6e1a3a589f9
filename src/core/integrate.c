/* integrate.c - event-accurate integration with the mode machine (see integrate.h). */
#include <config.h>
#include "integrate.h"
#include "pow109.h"

#include <float.h>
#include <math.h>
#include <string.h>
#include <time.h>

#define DIM INTEG_DIM_MAX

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

/* ===== Names and small helpers ===== */

int
integ_mode_side(int mode)
{
    switch (mode) {
    case INTEG_MESH_D:
    case INTEG_IMPACT_D: return MODEL_DRIVE;
    case INTEG_MESH_K:
    case INTEG_IMPACT_K: return MODEL_BACK;
    default: return -1;
    }
}

int
integ_mode_is_impact(int mode)
{
    return mode == INTEG_IMPACT_D || mode == INTEG_IMPACT_K;
}

const char *
integ_mode_name(int mode)
{
    static const char *const names[INTEG_NMODES] = {"gap", "mesh_d", "mesh_k", "impact_d",
                                                    "impact_k"};
    return mode >= 0 && mode < INTEG_NMODES ? names[mode] : "?";
}

double
integ_tau(const integ_state *st, const model *m)
{
    (void)m;
    return st->tau_org + (double)(st->m - st->m_org) * st->T_org;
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
 * first stage, the sub-step length).  A two-entry memo per thread, keyed on
 * the exact (d, n), returns the same double as the evaluation (it is one),
 * so results are unchanged; it removes about half of the powers of the
 * graded sub-steps.  (The fast loops keep their own d^n.) */
static __thread double pw_d[2] = {-1.0, -1.0}, pw_n[2], pw_r[2];
static __thread int pw_next;

static inline double
contact_pow(const model *m, double d)
{
    if (!(d > 0.0))
        return 0.0;   /* both evaluations give 0 for d <= 0 and NaN */
    const double n = m->n;
    if (d == pw_d[0] && n == pw_n[0])
        return pw_r[0];
    if (d == pw_d[1] && n == pw_n[1])
        return pw_r[1];
    const double r = contact_pow_eval(m, d);
    const int j = pw_next;
    pw_d[j] = d;
    pw_n[j] = n;
    pw_r[j] = r;
    pw_next = j ^ 1;
    return r;
}

/* Deformation d and rate d' of an impact mode. */
static inline void
imp_def(const model *m, int mode, double x, double v, double *d, double *dd)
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
imp_bracket(const model *m, const integ_state *st, const model_stage *s, double x, double v)
{
    double d, dd;
    imp_def(m, st->mode, x, v, &d, &dd);
    double k = st->mode == INTEG_IMPACT_D ? s->kd : s->kk;
    double dn = contact_pow(m, d);
    return k * dn + st->lam * dn * dd + m->cv * m->c * dd;
}

static inline double
force_xv(const model *m, const integ_state *st, const model_stage *s, double x, double v)
{
    switch (st->mode) {
    case INTEG_MESH_D: return s->kd * (x - m->D) + m->c * v;
    case INTEG_MESH_K: return s->kk * (x + m->D) + m->c * v;
    case INTEG_IMPACT_D: return st->clamped ? 0.0 : imp_bracket(m, st, s, x, v);
    case INTEG_IMPACT_K: return st->clamped ? 0.0 : -imp_bracket(m, st, s, x, v);
    default: return 0.0;
    }
}

double
integ_force(const model *m, const integ_state *st, const model_stage *s)
{
    return force_xv(m, st, s, st->x, st->v);
}

static inline double
mode_h(int mode, const model_stage *s)
{
    int side = integ_mode_side(mode);
    return side == MODEL_DRIVE ? s->hd : side == MODEL_BACK ? s->hk : 0.0;
}

static inline double
mode_k(int mode, const model_stage *s)
{
    return integ_mode_side(mode) == MODEL_BACK ? s->kk : s->kd;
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

static double
now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ===== Workspace and state ===== */

void
integ_ws_init(integ_ws *ws)
{
    memset(ws, 0, sizeof *ws);
    ws->method = -1;
    ws->pmax = -HUGE_VAL;
    ws->pmin = HUGE_VAL;
}

void
integ_ws_clear_counters(integ_ws *ws)
{
    ws->n_step = ws->n_sub = ws->n_loc = ws->n_adapt = 0;
    ws->modes = 0;
    ws->pmax = -HUGE_VAL;
    ws->pmin = HUGE_VAL;
    ws->t_loc = 0.0;
}

/* Free the steppers and evolutions of every dimension. */
static void
ws_free_steppers(integ_ws *ws)
{
    for (int p = 0; p <= INTEG_MAX_PULSE; p++) {
        if (ws->ge[p] != NULL)
            gsl_odeiv2_evolve_free(ws->ge[p]);
        if (ws->gs[p] != NULL)
            gsl_odeiv2_step_free(ws->gs[p]);
        ws->ge[p] = NULL;
        ws->gs[p] = NULL;
    }
}

void
integ_ws_free(integ_ws *ws)
{
    if (ws == NULL)
        return;
    ws_free_steppers(ws);
    if (ws->gc != NULL)
        gsl_odeiv2_control_free(ws->gc);
    ws->gc = NULL;
    ws->method = -1;
}

/* The stepper and evolution of the adaptive method for a state with np
 * pulses (2 + 2 np components), allocated on first use.  A component that
 * is not there changes nothing in GSL's step (the components are
 * independent) nor in its control (the largest error ratio over the
 * components, to which an identically zero component adds 0), so the
 * steps are those of the one stepper of dimension INTEG_DIM_MAX this
 * replaces, without its work on 18 zeros. */
static int
ws_stepper(integ_ws *ws, int np, sd_err *err)
{
    if (ws->gs[np] != NULL && ws->ge[np] != NULL)
        return SD_OK;
    const gsl_odeiv2_step_type *type =
        ws->method == SD_METHOD_RKF45 ? gsl_odeiv2_step_rkf45 : gsl_odeiv2_step_rk8pd;
    const size_t dim = 2 + 2 * (size_t)np;
    if (ws->gs[np] == NULL && (ws->gs[np] = gsl_odeiv2_step_alloc(type, dim)) == NULL)
        return sd_err_set(err, SD_ENOMEM, "out of memory for the %s stepper",
                          model_method_name(ws->method));
    if (ws->ge[np] == NULL && (ws->ge[np] = gsl_odeiv2_evolve_alloc(dim)) == NULL)
        return sd_err_set(err, SD_ENOMEM, "out of memory for the evolution");
    return SD_OK;
}

/* Forget the last derivative of every evolution (GSL reuses it as the
 * first stage of its next step). */
static void
ws_evolve_reset(integ_ws *ws)
{
    for (int p = 0; p <= INTEG_MAX_PULSE; p++)
        if (ws->ge[p] != NULL)
            gsl_odeiv2_evolve_reset(ws->ge[p]);
}

int
integ_ws_setup(integ_ws *ws, int method, double tol, sd_err *err)
{
    if (method == SD_METHOD_RK4) {
        ws->method = method;
        return SD_OK;
    }
    if (method != SD_METHOD_RKF45 && method != SD_METHOD_RK8PD)
        return sd_err_set(err, SD_EINVAL, "unknown integration method %d", method);
    if (!(tol > 0.0))
        return sd_err_set(err, SD_EINVAL, "integration tolerance must be positive");
    const gsl_odeiv2_step_type *type =
        method == SD_METHOD_RKF45 ? gsl_odeiv2_step_rkf45 : gsl_odeiv2_step_rk8pd;
    if (ws->gs[0] != NULL && ws->gs[0]->type != type)
        ws_free_steppers(ws);
    if (ws->gc == NULL) {
        ws->gc = gsl_odeiv2_control_y_new(tol, tol);
        if (ws->gc == NULL)
            return sd_err_set(err, SD_ENOMEM, "out of memory for the step control");
    } else if (ws->tol != tol) {
        gsl_odeiv2_control_init(ws->gc, tol, tol, 1.0, 0.0);
    }
    ws->method = method;
    ws->tol = tol;
    return ws_stepper(ws, 0, err);
}

void
integ_state_init(integ_state *st, const model *m, double x, double v)
{
    memset(st, 0, sizeof *st);
    st->x = x;
    st->v = v;
    st->T_org = m->T;
    st->mode = x > m->D ? INTEG_MESH_D : x < -m->D ? INTEG_MESH_K : INTEG_GAP;
}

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
} gctx;

/* model_eval on the context's interval, through its stage cache. */
static void
stage_eval(const gctx *g, double u, model_stage *s)
{
    stage_cache *c = g->sc;
    if (c == NULL) {
        model_eval(g->m, g->iv, u, s);
        return;
    }
    for (int j = 0; j < c->n; j++)
        if (c->u[j] == u) {
            *s = c->s[j];
            return;
        }
    model_eval(g->m, g->iv, u, s);
    const int j = c->next;
    c->u[j] = u;
    c->s[j] = *s;
    c->next = (j + 1) % STC_N;
    if (c->n < STC_N)
        c->n++;
}

static void
grhs(const gctx *g, const model_stage *s, const double *y, double *dy)
{
    const model *m = g->m;
    const integ_state *st = g->st;
    double x = y[0], v = y[1];
    double a = s->F - mode_h(st->mode, s) * force_xv(m, st, s, x, v);
    for (int p = 0; p < g->np; p++) {
        const integ_pulse *q = &st->pulse[p];
        double d = y[2 + 2 * p], dv = y[3 + 2 * p];
        double dn = contact_pow(m, d);
        double f = q->k * dn + q->lam * dn * dv;
        dy[2 + 2 * p] = dv;
        dy[3 + 2 * p] = -f;
        a -= q->g * (f > 0.0 ? f : 0.0);
    }
    dy[0] = v;
    dy[1] = a;
    if (g->tan) {
        /* Variational equation w' = Df w; only the mesh modes have a
         * state-dependent force (the tangent is used with impacts off). */
        double ax = 0.0, av = 0.0;
        if (st->mode == INTEG_MESH_D) {
            ax = s->Ad;
            av = s->Bd;
        } else if (st->mode == INTEG_MESH_K) {
            ax = s->Ak;
            av = s->Bk;
        }
        double w0 = y[g->tan], w1 = y[g->tan + 1];
        dy[g->tan] = w1;
        dy[g->tan + 1] = -ax * w0 - av * w1;
    }
}

static int
gsl_rhs(double t, const double y[], double dydt[], void *params)
{
    const gctx *g = params;
    model_stage s;
    model_eval(g->m, g->iv, t, &s);
    grhs(g, &s, y, dydt);   /* g->dim components, the system's dimension */
    return GSL_SUCCESS;
}

/* The classical RK4 step of length s from y0 with its first stage k1 =
 * f(u, y0) given and the stages p1 at u + s/2 and p2 at u + s: the one RK4
 * of the general path (the fast loops of "The fast path" are this step
 * written out for one mode; tests/unit/test-integrate checks they agree).
 * The event locator's trials all start from the same (u, y0) and so share
 * k1. */
static void
rk4_from(const gctx *g, double s, const double *y0, const double *k1, const model_stage *p1,
         const model_stage *p2, double *y1)
{
    double k2[DIM], k3[DIM], k4[DIM], yt[DIM] = {0.0};
    const int n = g->dim;
    const double s2 = 0.5 * s, s6 = s / 6.0;
    for (int j = 0; j < n; j++)
        yt[j] = y0[j] + s2 * k1[j];
    grhs(g, p1, yt, k2);
    for (int j = 0; j < n; j++)
        yt[j] = y0[j] + s2 * k2[j];
    grhs(g, p1, yt, k3);
    for (int j = 0; j < n; j++)
        yt[j] = y0[j] + s * k3[j];
    grhs(g, p2, yt, k4);
    for (int j = 0; j < n; j++)
        y1[j] = y0[j] + s6 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
    for (int j = n; j < DIM; j++)
        y1[j] = 0.0;
}

/* One classical RK4 step of length s from local time u; the stage
 * coefficients come from the interval's table when the step is the whole
 * interval.  cend receives the coefficients at u + s.  With side a
 * MODEL_* side (or -1: F alone) the stages inside the step are evaluated
 * for that side only (model_eval_side), enough for the right-hand side of
 * an impact mode (or of the gap); rk4_gen evaluates them whole. */
#define STAGE_ALL (-2)
static __attribute__((noinline)) void
rk4_gen_side(const gctx *g, double u, double s, const double *y0, double *y1,
             model_stage *cend, int side)
{
    const model_ivl *iv = g->iv;
    model_stage c0, c1, c2;
    const model_stage *p0, *p1, *p2;
    if (u == iv->u0) {
        p0 = &iv->s[0];
    } else {
        stage_eval(g, u, &c0);
        p0 = &c0;
    }
    if (u == iv->u0 && s == iv->h) {
        p1 = &iv->s[1];
        p2 = &iv->s[2];
    } else if (side == STAGE_ALL) {
        stage_eval(g, u + 0.5 * s, &c1);
        stage_eval(g, u + s, &c2);
        p1 = &c1;
        p2 = &c2;
    } else {
        memset(&c1, 0, sizeof c1);   /* the fields of the other side: defined */
        memset(&c2, 0, sizeof c2);
        model_eval_side(g->m, iv, u + 0.5 * s, side, &c1);
        model_eval_side(g->m, iv, u + s, side, &c2);
        p1 = &c1;
        p2 = &c2;
    }
    double k1[DIM];
    grhs(g, p0, y0, k1);
    rk4_from(g, s, y0, k1, p1, p2, y1);
    *cend = *p2;
}

static void
rk4_gen(const gctx *g, double u, double s, const double *y0, double *y1, model_stage *cend)
{
    rk4_gen_side(g, u, s, y0, y1, cend, STAGE_ALL);
}

static int
is_adaptive(const integ_ws *ws, const gctx *g)
{
    return ws->method != SD_METHOD_RK4 && g->tan == 0;
}

/* One step of length s from (u, y0) without error control: the trial of
 * the event locator (re-integration from the saved state). */
static void
trial(integ_ws *ws, const gctx *g, double u, double s, const double *y0, double *y1,
      model_stage *cend)
{
    ws->n_sub++;
    if (!is_adaptive(ws, g)) {
        rk4_gen(g, u, s, y0, y1, cend);
        return;
    }
    double yerr[DIM];
    gsl_odeiv2_system sys = {gsl_rhs, NULL, (size_t)g->dim, (void *)g};
    memcpy(y1, y0, sizeof(double) * DIM);
    gsl_odeiv2_step_apply(ws->gs[g->np], u, s, y1, yerr, NULL, NULL, &sys);
    model_eval(g->m, g->iv, u + s, cend);
}

static void
pack(const integ_state *st, const double *w, gctx *g, double *y)
{
    y[0] = st->x;
    y[1] = st->v;
    g->np = st->npulse;
    for (int p = 0; p < st->npulse; p++) {
        y[2 + 2 * p] = st->pulse[p].d;
        y[3 + 2 * p] = st->pulse[p].dv;
    }
    g->dim = 2 + 2 * st->npulse;
    g->tan = 0;
    if (w != NULL) {
        g->tan = g->dim;
        y[g->dim] = w[0];
        y[g->dim + 1] = w[1];
        g->dim += 2;
    }
    for (int j = g->dim; j < DIM; j++)
        y[j] = 0.0;
}

static void
unpack(integ_state *st, double *w, const gctx *g, const double *y)
{
    st->x = y[0];
    st->v = y[1];
    for (int p = 0; p < g->np; p++) {
        st->pulse[p].d = y[2 + 2 * p];
        st->pulse[p].dv = y[3 + 2 * p];
    }
    if (w != NULL) {
        w[0] = y[g->tan];
        w[1] = y[g->tan + 1];
    }
}

/* ===== Events ===== */

static double
evf(const gctx *g, int k, const double *y, const model_stage *s)
{
    const model *m = g->m;
    const integ_state *st = g->st;
    double x = y[0], v = y[1], d, dd;
    switch (k) {
    case EVF_UP: return m->D - x;
    case EVF_DOWN: return x + m->D;
    case EVF_LEAVE_D: return x - m->D;
    case EVF_LEAVE_K: return -(x + m->D);
    case EVF_SEP:
        imp_def(m, st->mode, x, v, &d, &dd);
        return d;
    case EVF_CAPTURE:
        imp_def(m, st->mode, x, v, &d, &dd);
        return -dd;
    case EVF_CLAMP: {
        double b = imp_bracket(m, st, s, x, v);
        return st->clamped ? -b : b;
    }
    default:
        return y[2 + 2 * (k - EVF_PULSE)];
    }
}

static int
active_events(const integ_state *st, int *list)
{
    int n = 0;
    switch (st->mode) {
    case INTEG_GAP:
        list[n++] = EVF_UP;
        list[n++] = EVF_DOWN;
        break;
    case INTEG_MESH_D: list[n++] = EVF_LEAVE_D; break;
    case INTEG_MESH_K: list[n++] = EVF_LEAVE_K; break;
    default:
        list[n++] = EVF_SEP;
        if (!st->no_capture)
            list[n++] = EVF_CAPTURE;
        list[n++] = EVF_CLAMP;
        break;
    }
    for (int p = 0; p < st->npulse; p++)
        list[n++] = EVF_PULSE + p;
    return n;
}

/* For the boundary crossings (events on x alone): the root of the cubic
 * Hermite interpolant of x through the step, from x and x' at both ends.
 * The interpolant is O(s^4) accurate, so the true root is usually within
 * one or two trials of it.  Safeguarded Newton on [0, 1]; -1 when the event
 * is not a crossing. */
static double
hermite_guess(const model *m, int k, const double *y0, const double *y1, double s)
{
    double c;
    switch (k) {
    case EVF_UP:
    case EVF_LEAVE_D: c = m->D; break;
    case EVF_DOWN:
    case EVF_LEAVE_K: c = -m->D; break;
    default: return -1.0;
    }
    /* p(th) - c = a3 th^3 + a2 th^2 + a1 th + a0 on [0, 1]. */
    double x0 = y0[0], x1 = y1[0], m0 = s * y0[1], m1 = s * y1[1];
    double a3 = 2.0 * (x0 - x1) + m0 + m1, a2 = 3.0 * (x1 - x0) - 2.0 * m0 - m1;
    double a1 = m0, a0 = x0 - c;
    double lo = 0.0, hi = 1.0, flo = a0, th;
    if (!((x0 - c) * (x1 - c) <= 0.0))
        return -1.0;
    th = a0 / (a0 - (x1 - c));
    for (int it = 0; it < 30; it++) {
        double f = ((a3 * th + a2) * th + a1) * th + a0;
        double df = (3.0 * a3 * th + 2.0 * a2) * th + a1;
        if ((f < 0.0) == (flo < 0.0)) {
            lo = th;
            flo = f;
        } else {
            hi = th;
        }
        double tn = df != 0.0 ? th - f / df : -1.0;
        if (!(tn > lo && tn < hi))
            tn = 0.5 * (lo + hi);
        if (fabs(tn - th) < 1e-14)
            return tn * s;
        th = tn;
    }
    return th * s;
}

/* ===== Inside a step: grazing and peaks from the cubic Hermite interpolant =====
 *
 * Over a step of length s write th = (t - u)/s in [0, 1] and let p(th) be
 * the cubic Hermite interpolant of a quantity y from its end values y0, y1
 * and its end slopes m0 = s y'(u), m1 = s y'(u + s):
 *     p = y0 + m0 th + a2 th^2 + a3 th^3,
 *     a2 = 3 (y1 - y0) - 2 m0 - m1,  a3 = 2 (y0 - y1) + m0 + m1.
 * Its error is |y - p| <= s^4 max|y^(4)| th^2 (1 - th)^2 / 24, at most
 * s^4 max|y^(4)| / 384.  y^(4) is not at hand but y'' is: for a quartic y
 * the interpolant's second derivatives at the ends, p''(0) = 2 a2 and
 * p''(1) = 6 a3 + 2 a2, miss s^2 y'' there by s^4 y^(4) / 12 each, so
 *     bound = (|2 a2 - s^2 y''(u)| + |6 a3 + 2 a2 - s^2 y''(u + s)|) / 16
 * is four times the largest interpolation error (s^4 y^(4) / 384) of a
 * quartic.  That is the margin of the grazing test below.  An interior
 * extremum exists when m0 and m1 have opposite signs; p' then has exactly
 * one root in (0, 1). */

/* The root in [0, 1] of p'(th) = 3 a3 th^2 + 2 a2 th + m0 (m0 m1 < 0). */
static double
herm_ext_theta(double m0, double a2, double a3)
{
    double A = 3.0 * a3, B = 2.0 * a2, C = m0, th;
    if (fabs(A) <= 1e-12 * (fabs(B) + fabs(C))) {
        th = -C / B;
    } else {
        /* The stable pair of roots q/A, C/q; the one inside (0, 1). */
        double disc = B * B - 4.0 * A * C;
        double q = -0.5 * (B + copysign(sqrt(disc > 0.0 ? disc : 0.0), B));
        double r1 = q / A, r2 = q != 0.0 ? C / q : -1.0;
        th = r1 > 0.0 && r1 < 1.0 ? r1 : r2;
    }
    if (!(th > 0.0))   /* rounding, or a double root at an end */
        th = 0.0;
    if (th > 1.0)
        th = 1.0;
    return th;
}

/* The interior extremum value of the interpolant (m0 m1 < 0 assumed). */
static __attribute__((noinline)) double
herm_ext(double y0, double m0, double y1, double m1)
{
    double a2 = 3.0 * (y1 - y0) - 2.0 * m0 - m1, a3 = 2.0 * (y0 - y1) + m0 + m1;
    double t = herm_ext_theta(m0, a2, a3);
    return y0 + t * (m0 + t * (a2 + t * a3));
}

/* Grazing of a boundary event function f = sg (x - c) (>= 0 while the mode
 * holds) inside a step with f >= 0 at both ends: when f' goes from negative
 * to positive and the interpolant's minimum of f is below the bound above,
 * the time (in (0, s)) of that minimum, else -1.  x0, v0, a0 and x1, v1, a1
 * are x, x', x'' at the two ends.  The caller integrates to that time and
 * decides by the sign of f there: a dip deeper than the bound is never
 * missed; a shallower one may be seen or not. */
static __attribute__((noinline)) double
graze_time(double sg, double c, double x0, double v0, double a0, double x1, double v1,
           double a1, double s)
{
    double f0 = sg * (x0 - c), f1 = sg * (x1 - c), m0 = sg * s * v0, m1 = sg * s * v1;
    if (!(m0 < 0.0 && m1 > 0.0 && f0 >= 0.0 && f1 >= 0.0))
        return -1.0;
    double a2 = 3.0 * (f1 - f0) - 2.0 * m0 - m1, a3 = 2.0 * (f0 - f1) + m0 + m1;
    double s2 = s * s;
    double bound = (fabs(2.0 * a2 - s2 * sg * a0) + fabs(6.0 * a3 + 2.0 * a2 - s2 * sg * a1))
                   / 16.0 + 4.0 * DBL_EPSILON * (fabs(x0) + fabs(c));
    double th = herm_ext_theta(m0, a2, a3);
    double fmin = f0 + th * (m0 + th * (a2 + th * a3));
    if (!(fmin < bound) || !(th > 0.0 && th < 1.0))
        return -1.0;
    return th * s;
}

/* The boundary event functions (on x alone) as sg (x - c); 0 for the others. */
static int
evf_linear(const model *m, const integ_state *st, int k, double *sg, double *c)
{
    switch (k) {
    case EVF_UP: *sg = -1.0; *c = m->D; return 1;
    case EVF_DOWN: *sg = 1.0; *c = -m->D; return 1;
    case EVF_LEAVE_D: *sg = 1.0; *c = m->D; return 1;
    case EVF_LEAVE_K: *sg = -1.0; *c = -m->D; return 1;
    case EVF_SEP:
        *sg = st->mode == INTEG_IMPACT_D ? 1.0 : -1.0;
        *c = st->mode == INTEG_IMPACT_D ? m->D : -m->D;
        return 1;
    default: return 0;
    }
}

/* Locate the root of event function k in (0, b] by re-integration from
 * (u, y0): fa = evf(0) >= 0, fb = evf(b) < 0, and yb, cb hold the trial at
 * b on entry.  Regula falsi with the Illinois modification, a bisection
 * whenever two iterations did not halve the bracket, and trial points kept
 * 0.4 tol inside the bracket so that it closes from both sides.
 * A first trial t0 in (0, b) (the Hermite estimate; <= 0 for none) replaces
 * the first secant point.  Returns the right end of the final bracket (the
 * event has happened there) with its state in yb, cb. */
static double
locate(integ_ws *ws, const gctx *g, int k, double u, const double *y0, double fa,
       double b, double fb, double t0, double *yb, model_stage *cb)
{
    double a = 0.0, yt[DIM], w1 = 2.0 * b, w2 = 4.0 * b;
    double tol = fmax(INTEG_TLOC, 8.0 * DBL_EPSILON * b);
    model_stage ct;
    int side = 0, cb_part = 0;
    /* The trials of rk4 in the gap or an impact mode without pulses or
     * tangent need only F (gap) or the mode's side of the stages, and the
     * event functions read no more; the stage at the final bracket end is
     * made whole below (the same doubles model_eval gives there). */
    const int st_side = !is_adaptive(ws, g) && g->tan == 0 && g->np == 0
                                ? (g->st->mode == INTEG_GAP ? -1
                                   : integ_mode_is_impact(g->st->mode)
                                       ? integ_mode_side(g->st->mode)
                                       : STAGE_ALL)
                                : STAGE_ALL;
    /* rk4's trials share the first stage at (u, y0). */
    const int fixed = !is_adaptive(ws, g);
    model_stage c0, c1, c2;
    const model_stage *p0 = &g->iv->s[0];
    double k1[DIM];
    if (fixed) {
        if (u != g->iv->u0) {
            stage_eval(g, u, &c0);
            p0 = &c0;
        }
        grhs(g, p0, y0, k1);
        c1 = c2 = *p0;   /* the other side's fields of a side's stage: defined */
    }
    for (int it = 0; it < 200 && b - a > tol; it++) {
        double width = b - a, t;
        if (it == 0 && t0 > 0.0 && t0 < b)
            t = t0;
        else if (width > 0.5 * w2 || !(fa - fb > 0.0))
            t = 0.5 * (a + b);
        else
            t = a + fa * (b - a) / (fa - fb);
        if (t < a + 0.4 * tol)
            t = a + 0.4 * tol;
        if (t > b - 0.4 * tol)
            t = b - 0.4 * tol;
        if (fixed) {
            /* rk4_gen_side from (u, y0): t < b <= the interval's rest. */
            ws->n_sub++;
            if (st_side != STAGE_ALL) {
                model_eval_side(g->m, g->iv, u + 0.5 * t, st_side, &c1);
                model_eval_side(g->m, g->iv, u + t, st_side, &c2);
            } else {
                stage_eval(g, u + 0.5 * t, &c1);
                stage_eval(g, u + t, &c2);
            }
            rk4_from(g, t, y0, k1, &c1, &c2, yt);
            ct = c2;
        } else {
            trial(ws, g, u, t, y0, yt, &ct);
        }
        double ft = evf(g, k, yt, &ct);
        if (ft >= 0.0) {
            a = t;
            fa = ft;
            if (side == -1)
                fb *= 0.5;
            side = -1;
        } else {
            b = t;
            fb = ft;
            memcpy(yb, yt, sizeof yt);
            *cb = ct;
            cb_part = st_side != STAGE_ALL;
            if (side == 1)
                fa *= 0.5;
            side = 1;
        }
        w2 = w1;
        w1 = width;
    }
    if (cb_part) {
        /* rk4_gen's stage at u + b (b < the interval here). */
        if (u == g->iv->u0 && b == g->iv->h)
            *cb = g->iv->s[2];
        else
            stage_eval(g, u + b, cb);
    }
    return b;
}

static void
ev_fill(integ_event *e, const model *m, const integ_state *st, const model_ivl *iv, int type,
        int side, double u, double tau0)
{
    memset(e, 0, sizeof *e);
    e->type = type;
    e->side = side;
    e->zone = side == MODEL_BACK ? iv->zk : iv->zd;
    e->m = st->m;
    e->tau = tau0 + u;
    e->phi = model_phase(m, side, u);
    e->x = st->x;
    e->v = st->v;
}

static void
ev_episode(integ_event *e, const integ_state *st)
{
    e->tau_in = st->tau_in;
    e->phi_in = st->phi_in;
    e->zone_in = st->zone_in;
    e->v_in = st->v_in;
    e->lam = st->lam;
    e->f_peak = st->f_peak;
    e->d_max = st->d_max;
    e->dur = e->tau - st->tau_in;
    e->no_capture = st->no_capture;
}

static void
emit(integ_ws *ws, const integ_event *e)
{
    if (ws->sink != NULL)
        ws->sink(ws->sink_ctx, e);
}

/* Remove pulse p (order of the others kept: determinism). */
static void
pulse_remove(integ_state *st, int p)
{
    for (int q = p; q + 1 < st->npulse; q++)
        st->pulse[q] = st->pulse[q + 1];
    st->npulse--;
}

static void
pulses_drop_side(integ_state *st, int side)
{
    for (int p = st->npulse - 1; p >= 0; p--)
        if (st->pulse[p].side == side)
            pulse_remove(st, p);
}

static void end_impact(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv,
                       double u, int capture, double tau0);

/* Transitions.  The saltation matrices of MODEL.md 7 act on the tangent
 * w at the contact changes: entering contact S = [[1,0],[-c h_j,1]],
 * leaving S = [[1,0],[+c h_j,1]], h_j at the event. */
static void
enter_contact(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv, int side,
              double u, const model_stage *c, double *w, double tau0)
{
    integ_event e;
    double k0 = side == MODEL_DRIVE ? c->kd : c->kk;
    double h0 = side == MODEL_DRIVE ? c->hd : c->hk;
    int cap_now = 0;
    if (m->impacts == SD_IMPACTS_OFF) {
        st->mode = side == MODEL_DRIVE ? INTEG_MESH_D : INTEG_MESH_K;
        if (w != NULL)
            w[1] -= m->c * h0 * w[0];
        ev_fill(&e, m, st, iv, INTEG_EV_CONTACT, side, u, tau0);
        e.v_in = fabs(st->v);
    } else {
        st->mode = side == MODEL_DRIVE ? INTEG_IMPACT_D : INTEG_IMPACT_K;
        st->clamped = 0;
        st->v_in = fabs(st->v);
        /* restitution_law viscous: the episode's restitution is that of the
         * linear spring-dashpot of the mesh law at this stiffness (6.4);
         * none (overdamped) makes the episode a capture at once. */
        double e_ep = m->rlaw == SD_RL_VISCOUS ? model_visc_restitution(m, k0, h0) : m->e;
        cap_now = !(e_ep > 0.0);
        if (m->rlaw == SD_RL_VISCOUS)
            st->lam = cap_now ? 0.0 : model_lambda_e(m, e_ep, k0, st->v_in);
        else
            st->lam = model_lambda(m, k0, st->v_in);
        st->tau_in = tau0 + u;
        st->u_in = u;
        st->m_in = st->m;
        st->phi_in = model_phase(m, side, u);
        st->zone_in = side == MODEL_BACK ? iv->zk : iv->zd;
        st->f_peak = 0.0;
        st->d_max = 0.0;
        /* Rule 5: closed-form impact peak against the linear-law peak. */
        double n = m->n, vv = st->v_in;
        double f_ik = k0 * pow((n + 1.0) * vv * vv / (2.0 * k0), n / (n + 1.0));
        double f_k = vv * sqrt(k0);
        st->no_capture = side == MODEL_BACK && m->backside == SD_BACKSIDE_LITERAL && f_ik < f_k;
        /* capture_rule load: the impact maintains disengagement (no capture
         * in this episode) while its closed-form peak, as a force in the
         * EOM (h f_ik), exceeds the load the side carries at this instant:
         * the external force F on the drive side, -F on the back side. */
        if (m->caprule == SD_CAP_LOAD) {
            double load = side == MODEL_DRIVE ? c->F : -c->F;
            if (h0 * f_ik > load)
                st->no_capture = 1;
        }
        if (cap_now)
            st->no_capture = 0;
        ev_fill(&e, m, st, iv, INTEG_EV_IMPACT, side, u, tau0);
        ev_episode(&e, st);
        e.dur = 0.0;
        e.f_ikmax = f_ik;
        e.f_k = f_k;
    }
    ws->modes |= 1u << st->mode;
    emit(ws, &e);
    if (cap_now)
        end_impact(ws, m, st, iv, u, 1, tau0);
}

static void
leave_contact(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv, double u,
              const model_stage *c, double *w, double tau0)
{
    integ_event e;
    int side = integ_mode_side(st->mode);
    double h0 = side == MODEL_DRIVE ? c->hd : c->hk;
    if (w != NULL)
        w[1] += m->c * h0 * w[0];
    st->mode = INTEG_GAP;
    pulses_drop_side(st, side);
    ws->modes |= 1u << INTEG_GAP;
    ev_fill(&e, m, st, iv, INTEG_EV_SEPARATE, side, u, tau0);
    emit(ws, &e);
}

static void
end_impact(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv, double u,
           int capture, double tau0)
{
    integ_event e;
    int side = integ_mode_side(st->mode);
    double d, dd;
    imp_def(m, st->mode, st->x, st->v, &d, &dd);
    ev_fill(&e, m, st, iv, capture ? INTEG_EV_CAPTURE : INTEG_EV_BOUNCE, side, u, tau0);
    ev_episode(&e, st);
    if (capture) {
        /* The force jumps from h k d^n to h k d (MODEL.md 6.4 rule 3). */
        e.delta = d;
        e.jump = d > 0.0 ? 1.0 - pow(d, m->n - 1.0) : 0.0;
        st->mode = side == MODEL_DRIVE ? INTEG_MESH_D : INTEG_MESH_K;
    } else {
        e.v_out = fabs(st->v);
        st->mode = INTEG_GAP;
    }
    st->clamped = 0;
    st->no_capture = 0;
    ws->modes |= 1u << st->mode;
    emit(ws, &e);
}

/* Make the mode agree with the state (chained transitions at one instant,
 * e.g. D = 0, and the clamp after a stiffness jump). */
static void
resolve(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv, double u,
        const model_stage *c, double *w, double tau0)
{
    for (int it = 0; it < 8; it++) {
        double d, dd;
        switch (st->mode) {
        case INTEG_GAP:
            if (st->x > m->D) {
                enter_contact(ws, m, st, iv, MODEL_DRIVE, u, c, w, tau0);
                continue;
            }
            if (st->x < -m->D) {
                enter_contact(ws, m, st, iv, MODEL_BACK, u, c, w, tau0);
                continue;
            }
            break;
        case INTEG_MESH_D:
        case INTEG_MESH_K:
            if (st->mode == INTEG_MESH_D ? st->x < m->D : st->x > -m->D) {
                leave_contact(ws, m, st, iv, u, c, w, tau0);
                continue;
            }
            break;
        default:
            imp_def(m, st->mode, st->x, st->v, &d, &dd);
            if (d < 0.0) {
                end_impact(ws, m, st, iv, u, 0, tau0);
                continue;
            }
            st->clamped = imp_bracket(m, st, c, st->x, st->v) < 0.0;
            break;
        }
        break;
    }
    for (int p = st->npulse - 1; p >= 0; p--)
        if (st->pulse[p].d < 0.0)
            pulse_remove(st, p);
}

static void
transition(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv, int k, double u,
           const model_stage *c, double *w, double tau0)
{
    switch (k) {
    case EVF_UP: enter_contact(ws, m, st, iv, MODEL_DRIVE, u, c, w, tau0); break;
    case EVF_DOWN: enter_contact(ws, m, st, iv, MODEL_BACK, u, c, w, tau0); break;
    case EVF_LEAVE_D:
    case EVF_LEAVE_K: leave_contact(ws, m, st, iv, u, c, w, tau0); break;
    case EVF_SEP: end_impact(ws, m, st, iv, u, 0, tau0); break;
    case EVF_CAPTURE: end_impact(ws, m, st, iv, u, 1, tau0); break;
    case EVF_CLAMP: st->clamped = !st->clamped; break;
    default: pulse_remove(st, k - EVF_PULSE); break;
    }
}

/* Bookkeeping at a step end or event point: episode peak, extremes, sample. */
static void
after_step(integ_ws *ws, const model *m, integ_state *st, const model_stage *c, double tau)
{
    double P = force_xv(m, st, c, st->x, st->v);
    if (integ_mode_is_impact(st->mode)) {
        double d, dd;
        imp_def(m, st->mode, st->x, st->v, &d, &dd);
        if (fabs(P) > st->f_peak)
            st->f_peak = fabs(P);
        if (d > st->d_max)
            st->d_max = d;
    }
    if (st->mode != INTEG_GAP) {
        if (P > ws->pmax)
            ws->pmax = P;
        if (P < ws->pmin)
            ws->pmin = P;
    }
    if (ws->ring != NULL)
        ring_put(ws->ring, tau, st->x, st->v, P, mode_k(st->mode, c), st->mode);
}

/* ===== Switching impacts (S0 diagnostics, S1 pulses) ===== */

static void
one_switch(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv, int side,
           int at, int pair, double P, double dL, double Lm, double Lp, double k, double f,
           int both, double u, double tau0)
{
    double aP = fabs(P), dF = fabs(dL) * aP, n = m->n;
    if (!(dF > 0.0) || !(k > 0.0))
        return;
    double d0 = pow(dF / k, 1.0 / n);
    double vm = sqrt(2.0 * k * pow(d0, n + 1.0) / (n + 1.0));
    double fpre = (m->preload == SD_ON && both) ? fmax(Lm, Lp) * aP : 0.0;
    double dm = fpre > 0.0 ? pow(fpre / k, 1.0 / n) : 0.0;
    integ_event e;
    ev_fill(&e, m, st, iv, INTEG_EV_SWITCH, side, u, tau0);
    e.pair = pair;
    e.at_switch = at;
    e.dL = dL;
    e.P = P;
    e.dF = dF;
    e.v_in = vm;
    e.k_pair = k;
    e.f_pre = fpre;
    e.f_sw = k * pow(d0 + dm, n);
    e.f_inc = e.f_sw - fpre;
    e.t_imp = vm > 0.0 ? 1.5 * d0 / vm + 1.5 * d0 / (m->e * vm) : 0.0;
    e.t_el = vm > 0.0 ? 2.0 * m->I_el * d0 / vm : 0.0;
    emit(ws, &e);
    /* S1: a pulse on the pair while it is in compression. */
    int compressive = side == MODEL_DRIVE ? P > 0.0 : P < 0.0;
    if (m->impacts == SD_IMPACTS_FULL && compressive && vm > 0.0
        && st->npulse < INTEG_MAX_PULSE) {
        integ_pulse *q = &st->pulse[st->npulse++];
        q->d = 0.0;
        q->dv = vm;
        q->k = k;
        q->lam = model_lambda(m, k, vm);
        q->g = (side == MODEL_DRIVE ? 1.0 : -1.0) * (dL > 0.0 ? 1.0 : -1.0) * m->a_s1 * f;
        q->side = side;
    }
}

static void
switch_impacts(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv, int side,
               int at, double tau0)
{
    double u = iv->u0 + iv->h;
    double P = force_xv(m, st, &iv->s[2], st->x, st->v);   /* just before the switch */
    model_pairs L, R;
    if (at == 0) {
        /* phi_j = 0: pair i meshes in; the old pair 1 becomes pair 2. */
        model_pairs_at(m, side, PC_SINGLE, 1.0, &L);
        model_pairs_at(m, side, PC_DOUBLE, 0.0, &R);
        one_switch(ws, m, st, iv, side, at, 1, P, R.L[0], 0.0, R.L[0], R.kp[0], R.f[0], 0, u,
                   tau0);
        one_switch(ws, m, st, iv, side, at, 2, P, R.L[1] - L.L[0], L.L[0], R.L[1], R.kp[1],
                   R.f[1], 1, u, tau0);
    } else {
        /* phi_j = eps_m - 1: pair 1 takes the whole load, pair 2 meshes out. */
        model_pairs_at(m, side, PC_DOUBLE, m->phi_s, &L);
        model_pairs_at(m, side, PC_SINGLE, m->phi_s, &R);
        one_switch(ws, m, st, iv, side, at, 1, P, R.L[0] - L.L[0], L.L[0], R.L[0], R.kp[0],
                   R.f[0], 1, u, tau0);
        one_switch(ws, m, st, iv, side, at, 2, P, -L.L[1], L.L[1], 0.0, L.kp[1], L.f[1], 0, u,
                   tau0);
    }
}

static void
time_event(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv, double tau0)
{
    unsigned ev = iv->ev;
    if (m->impacts == SD_IMPACTS_OFF)
        return;
    if (st->mode == INTEG_MESH_D && (ev & (MODEL_EV_D0 | MODEL_EV_DS)))
        switch_impacts(ws, m, st, iv, MODEL_DRIVE, (ev & MODEL_EV_D0) ? 0 : 1, tau0);
    if (st->mode == INTEG_MESH_K && (ev & (MODEL_EV_K0 | MODEL_EV_KS)))
        switch_impacts(ws, m, st, iv, MODEL_BACK, (ev & MODEL_EV_K0) ? 0 : 1, tau0);
}

/* The contact force P and its rate dP/dtau of the mode at one end of a
 * step: x, x' in y, x'' in a, the stage c; kdot is the rate of the side's
 * stiffness over the step.  The impact law's d^n has the rate
 * n d^(n-1) d' (0 at d = 0, where the episode starts or ends). */
static void
force_rate(const model *m, const integ_state *st, const model_stage *c, const double *y,
           double a, double kdot, double *P, double *dP)
{
    double x = y[0], v = y[1];
    *P = force_xv(m, st, c, x, v);
    switch (st->mode) {
    case INTEG_MESH_D: *dP = kdot * (x - m->D) + c->kd * v + m->c * a; break;
    case INTEG_MESH_K: *dP = kdot * (x + m->D) + c->kk * v + m->c * a; break;
    case INTEG_IMPACT_D:
    case INTEG_IMPACT_K: {
        if (st->clamped) {
            *dP = 0.0;
            break;
        }
        double d, dd, sg = st->mode == INTEG_IMPACT_D ? 1.0 : -1.0;
        imp_def(m, st->mode, x, v, &d, &dd);
        double k = st->mode == INTEG_IMPACT_D ? c->kd : c->kk;
        double dn = contact_pow(m, d), ndd = d > 0.0 ? m->n * dn / d : 0.0;
        double ddd = sg * a;
        *dP = sg * (kdot * dn + (k + st->lam * dd) * ndd * dd + (st->lam * dn + m->cv * m->c) * ddd);
        break;
    }
    default: *dP = 0.0; break;
    }
}

/* The contact force at the interior extremum of an impact step [u, u + s]
 * from y0: the time from the cubic Hermite interpolant of P (end values
 * P0, P1, scaled slopes m0, m1), the force there from a trial step of the
 * method to that time.  Near the extremum P is flat, so a time error dt
 * costs only P'' dt^2 / 2: with end slopes accurate to O(s^3) (the stiffness
 * rate from its three stage values, fast_impact and step_peaks) dt is
 * O(s^2) and the value O(s^4), where the interpolant's own extremum value
 * errs by O(s^2) through those slopes' O(s^2) error.  Once per episode
 * peak, so the trial costs one step per episode. */
static __attribute__((noinline)) double
imp_peak(integ_ws *ws, const gctx *g, double u, double s, const double *y0, double P0,
         double m0, double P1, double m1)
{
    double a2 = 3.0 * (P1 - P0) - 2.0 * m0 - m1, a3 = 2.0 * (P0 - P1) + m0 + m1;
    double th = herm_ext_theta(m0, a2, a3), yt[DIM];
    model_stage ct;
    trial(ws, g, u, th * s, y0, yt, &ct);
    return force_xv(g->m, g->st, &ct, yt[0], yt[1]);
}

/* Extremes of P (pmax, pmin, the episode's f_peak) and the episode's d_max
 * inside a step of length s from (y0, c0) to (y1, c1) in one mode, from the
 * cubic Hermite interpolants of P and d (see above: their error is
 * s^4 max|P^(4)| / 384, resp. for d; about 3e-11 at 512 steps for the
 * mesh law).  The step ends themselves are sampled by after_step. */
static __attribute__((noinline)) void
step_peaks(integ_ws *ws, const gctx *g, double u, const model_stage *c0, const double *y0,
           const model_stage *c1, const double *y1, double s)
{
    const model *m = g->m;
    integ_state *st = (integ_state *)g->st;
    if (st->mode == INTEG_GAP || !(s > 0.0) || ws->no_peaks)
        return;
    double dy0[DIM], dy1[DIM];
    grhs(g, c0, y0, dy0);
    grhs(g, c1, y1, dy1);
    double kdot = (mode_k(st->mode, c1) - mode_k(st->mode, c0)) / s;
    double P0, P1, dP0, dP1;
    force_rate(m, st, c0, y0, dy0[1], kdot, &P0, &dP0);
    force_rate(m, st, c1, y1, dy1[1], kdot, &P1, &dP1);
    if (dP0 * dP1 < 0.0 && integ_mode_is_impact(st->mode) && !st->clamped) {
        /* The rates with the stiffness rate at each end from its values at
         * both ends and the midpoint (see imp_peak). */
        model_stage cm;
        stage_eval(g, u + 0.5 * s, &cm);
        double k0 = mode_k(st->mode, c0), km = mode_k(st->mode, &cm), k1 = mode_k(st->mode, c1);
        force_rate(m, st, c0, y0, dy0[1], (-3.0 * k0 + 4.0 * km - k1) / s, &P0, &dP0);
        force_rate(m, st, c1, y1, dy1[1], (k0 - 4.0 * km + 3.0 * k1) / s, &P1, &dP1);
        if (dP0 * dP1 < 0.0) {
            double P = imp_peak(ws, g, u, s, y0, P0, s * dP0, P1, s * dP1);
            if (P > ws->pmax)
                ws->pmax = P;
            if (P < ws->pmin)
                ws->pmin = P;
            if (fabs(P) > st->f_peak)
                st->f_peak = fabs(P);
        }
    } else if (dP0 * dP1 < 0.0) {
        double P = herm_ext(P0, s * dP0, P1, s * dP1);
        if (P > ws->pmax)
            ws->pmax = P;
        if (P < ws->pmin)
            ws->pmin = P;
        if (integ_mode_is_impact(st->mode) && fabs(P) > st->f_peak)
            st->f_peak = fabs(P);
    }
    if (integ_mode_is_impact(st->mode)) {
        double d0, dd0, d1, dd1;
        imp_def(m, st->mode, y0[0], y0[1], &d0, &dd0);
        imp_def(m, st->mode, y1[0], y1[1], &d1, &dd1);
        if (dd0 > 0.0 && dd1 < 0.0) {
            double d = herm_ext(d0, s * dd0, d1, s * dd1);
            if (d > st->d_max)
                st->d_max = d;
        }
    }
}

/* Grazing in a step without an event at its ends: the earliest boundary
 * event function of the mode whose interpolant dips below its bound inside
 * the step (graze_time) and is found negative there by a trial.  Returns
 * the event (-1 for none) with the trial at *b in yb, cb. */
static int
graze_step(integ_ws *ws, const gctx *g, const int *list, int nl, double u, const double *y0,
           const model_stage *c0, const double *y1, const model_stage *c1, double s,
           double *b, double *yb, model_stage *cb)
{
    const model *m = g->m;
    double sg, c, dy0[DIM], dy1[DIM];
    int have_a = 0;
    for (int j = 0; j < nl; j++) {
        int k = list[j];
        if (!evf_linear(m, g->st, k, &sg, &c))
            continue;
        /* Only a step in which f' changes sign can hide a crossing. */
        if (!(sg * y0[1] < 0.0 && sg * y1[1] > 0.0))
            continue;
        if (!have_a) {
            grhs(g, c0, y0, dy0);
            grhs(g, c1, y1, dy1);
            have_a = 1;
        }
        double t = graze_time(sg, c, y0[0], y0[1], dy0[1], y1[0], y1[1], dy1[1], s);
        if (!(t > 0.0))
            continue;
        trial(ws, g, u, t, y0, yb, cb);
        if (evf(g, k, yb, cb) < 0.0) {
            *b = t;
            return k;
        }
    }
    return -1;
}

/* ===== Graded sub-steps at the ends of an impact episode =====
 *
 * The contact law's d^n with a non-integer n (default 10/9) is only C1 at
 * d = 0, and an impact episode starts (entry) and may end (bounce) at
 * d = 0 with d' != 0, so along the solution the force behaves like z^n in
 * the distance z from that end.  An RK4 step of length h there errs in x'
 * by O(h^(n+1)), and so do the steps after it: a step at distance z errs by
 * h^5 z^(n-4), and summed over z = h, 2h, ... that is again O(h^(n+1)).
 * Per episode end the error is O(h^(n+1)) = O(h^2.1) instead of O(h^4): a
 * global order of about 2 (measured 1.6 to 3.2 per halving).  Grading only
 * the step at the end, or one step's span, changes the constant, not the
 * order.  What restores the order: sub-steps of length sigma(z) = h
 * sqrt(z / H) over a fixed span H next to the end (EP_SPAN of the forcing
 * period), the grid step beyond it.  The error is then
 * int sigma^4 z^(n-4) dz = O(h^4 H^(n-3)) (the integral converges at 0
 * because 2 + n - 4 > -1 and at H because n - 3 < -1), and the first
 * sub-step, at distance h^2 / H, errs by (h^2/H)^(n+1) = O(h^4.2).  The
 * sub-step points are at distance H (j/N)^2, j = 1 .. N, N = 2 H / h
 * (ep_nsub): twice the grid's steps over H, so H / h extra steps per
 * episode end (16 at 512 steps per period).  This holds for n > 1; integer
 * n is smooth and not graded.  `impact_steps plain` turns the grading off:
 * order n + 1 with impacts, for sweeps where speed matters more (the
 * impacts/no-impacts time ratio of make bench is printed for both).
 *
 * The entry is a located event (its time u_in in period m_in).  The bounce is not
 * known in advance: while d' < 0 the time to d = 0 is estimated from the
 * quadratic d + d' z + d'' z^2 / 2 at each sub-step (its error O(z^3) is
 * below the local sub-step as z -> 0), the grading is laid out from that
 * estimate, and the last sub-step overshoots it by the finest sub-step so
 * that the bounce falls inside a sub-step and is located as usual.  The
 * fast impact loop hands over to the general path once the bounce can be
 * within 1.25 H + h_step (fast_impact), and the general path takes every
 * interval that starts within H of the entry (run_range).  The adaptive
 * methods need none of this: their error control shrinks the step there. */

#define EP_SPAN (1.0 / 32.0)  /* graded span H, as a fraction of the forcing period */
#define EP_TINY 1e-3          /* sub-steps shorter than 1e-3 h/N^2 are merged */

static int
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

/* N = 2 H / h sub-steps over the span (at least 2). */
static int
ep_nsub(const model *m)
{
    int n = (int)ceil(2.0 * EP_SPAN * (double)m->steps);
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
    return integ_mode_is_impact(st->mode) && ep_since_entry(m, st, u) < ep_span(m);
}

/* The length of the next step from local time u (state x, v, x'' = a) when
 * it is less than s, else s. */
static double
ep_substep(const model *m, const integ_state *st, double u, double x, double v, double a,
           double s)
{
    const double H = ep_span(m);
    const double N = (double)ep_nsub(m), fine = H / (N * N);
    double d, dd, z;
    imp_def(m, st->mode, x, v, &d, &dd);
    /* After the entry. */
    z = ep_since_entry(m, st, u);
    if (z >= 0.0 && z < H) {
        double j = floor(N * sqrt(z / H)) + 1.0;
        double l = H * (j / N) * (j / N) - z;
        if (l < EP_TINY * fine)   /* at a point already: the next one, or none */
            l = j < N ? H * ((j + 1.0) / N) * ((j + 1.0) / N) - z : s;
        if (l > 0.0 && l < s)
            s = l;
    }
    /* Before a bounce: the first root of d + d' z + d'' z^2 / 2. */
    if (dd < 0.0 && d > 0.0) {
        double dda = st->mode == INTEG_IMPACT_D ? a : -a;
        double disc = dd * dd - 2.0 * dda * d;
        if (disc >= 0.0) {
            z = 2.0 * d / (-dd + sqrt(disc));
            if (z < H) {
                double j = ceil(N * sqrt(z / H)) - 1.0;
                double l = j >= 1.0 ? z - H * (j / N) * (j / N) : z + fine;
                if (l < EP_TINY * fine)
                    l = j >= 2.0 ? z - H * ((j - 1.0) / N) * ((j - 1.0) / N) : z + fine;
                if (l > 0.0 && l < s)
                    s = l;
            }
        }
    }
    return s;
}

/* ===== Graded sub-steps without events: the general path's arithmetic, fast =====
 *
 * Most steps of the general path in an impact episode are the graded
 * sub-steps, and most of those see no event.  This loop takes them with
 * the general path's own arithmetic, operation for operation (grhs,
 * rk4_gen, ep_substep, step_peaks, after_step), so the results are the same
 * doubles; what it leaves out is the machinery: the event-function table,
 * the packing, and the half of model_eval that belongs to the other side
 * (model_eval_side: an impact mode reads only its own side's k and h).
 * It stops before a sub-step whose end has an event (d < 0, a capture from
 * d' <= 0, a sign change of the bracket) or may hide a bounce inside (d'
 * from negative to positive), undoing that trial's count, and the general
 * loop takes that sub-step as before.  Returns 1 when the interval is done. */

/* x'' of an impact mode (not clamped) at (x, v) and the stage c of its side:
 * grhs's s->F - h force_xv with force_xv = +-imp_bracket. */
static inline double
imp_acc(const model *m, int drive, double lam, const model_stage *c, double x, double v)
{
    double d = drive ? x - m->D : -(x + m->D), dd = drive ? v : -v;
    double k = drive ? c->kd : c->kk, h = drive ? c->hd : c->hk;
    double dn = contact_pow(m, d);
    double b = k * dn + lam * dn * dd + m->cv * m->c * dd;
    return c->F - h * (drive ? b : -b);
}

static __attribute__((noinline)) int
graded_run(integ_ws *ws, const gctx *g, integ_state *st, const model_ivl *iv, double *pu,
           model_stage *pcu, double uend, double tau0)
{
    const model *m = g->m;
    const int drive = st->mode == INTEG_IMPACT_D, side = drive ? MODEL_DRIVE : MODEL_BACK;
    const int graded = ep_graded(m), nocap = st->no_capture;
    const double lam = st->lam;
    double u = *pu;
    model_stage cu = *pcu, cs1 = cu, cs2 = cu;   /* other side: defined, unused */
    const model_stage *p1, *p2;
    int done = 0, partial = 0;
    for (;;) {
        double s = uend - u;
        if (!(s > 0.0))
            break;
        const double x = st->x, v = st->v;
        const double a1 = imp_acc(m, drive, lam, &cu, x, v);
        int last = 1;
        if (graded) {
            double sub = ep_substep(m, st, u, x, v, a1, s);
            if (sub < s) {
                s = sub;
                last = 0;
            }
        }
        /* rk4_gen from (u, x, v) with its stages (the first is cu). */
        if (u == iv->u0 && s == iv->h) {
            p1 = &iv->s[1];
            p2 = &iv->s[2];
        } else {
            model_eval_side(m, iv, u + 0.5 * s, side, &cs1);
            model_eval_side(m, iv, u + s, side, &cs2);
            p1 = &cs1;
            p2 = &cs2;
        }
        ws->n_sub++;
        const double s2 = 0.5 * s, s6 = s / 6.0;
        const double xa = x + s2 * v, va = v + s2 * a1;
        const double a2 = imp_acc(m, drive, lam, p1, xa, va);
        const double xq = x + s2 * va, vq = v + s2 * a2;
        const double a3 = imp_acc(m, drive, lam, p1, xq, vq);
        const double xc = x + s * vq, vc = v + s * a3;
        const double a4 = imp_acc(m, drive, lam, p2, xc, vc);
        double y0[DIM] = {x, v}, y1[DIM] = {0.0};
        y1[0] = x + s6 * (v + 2.0 * (va + vq) + vc);
        y1[1] = v + s6 * (a1 + 2.0 * (a2 + a3) + a4);
        /* The events of the general loop (evf, graze_step) at this end. */
        double d0, dd0, d1, dd1;
        imp_def(m, st->mode, x, v, &d0, &dd0);
        imp_def(m, st->mode, y1[0], y1[1], &d1, &dd1);
        if (d1 < 0.0 || (!nocap && -dd1 < 0.0 && -dd0 >= 0.0)
            || imp_bracket(m, st, p2, y1[0], y1[1]) < 0.0 || (dd0 < 0.0 && dd1 > 0.0)) {
            ws->n_sub--;   /* the general loop repeats this trial */
            break;
        }
        /* step_peaks: x'' at the ends is a1 and ae (grhs's), the rates from
         * force_rate; a step with a turn of P goes to step_peaks itself. */
        if (!ws->no_peaks) {
            const double ae = imp_acc(m, drive, lam, p2, y1[0], y1[1]);
            const double kdot = (mode_k(st->mode, p2) - mode_k(st->mode, &cu)) / s;
            double P0, P1, dP0, dP1;
            force_rate(m, st, &cu, y0, a1, kdot, &P0, &dP0);
            force_rate(m, st, p2, y1, ae, kdot, &P1, &dP1);
            if (dP0 * dP1 < 0.0) {
                step_peaks(ws, g, u, &cu, y0, p2, y1, s);
            } else if (dd0 > 0.0 && dd1 < 0.0) {
                const double de = herm_ext(d0, s * dd0, d1, s * dd1);
                if (de > st->d_max)
                    st->d_max = de;
            }
        }
        st->x = y1[0];
        st->v = y1[1];
        u = last ? uend : u + s;
        cu = *p2;
        partial = p2 != &iv->s[2];
        after_step(ws, m, st, &cu, tau0 + u);
        if (last) {
            done = 1;
            break;
        }
    }
    /* The general loop goes on with the whole stage at u (model_eval's). */
    if (!done && partial) {
        if (u == iv->u0)
            cu = iv->s[0];
        else
            stage_eval(g, u, &cu);
    }
    *pu = u;
    *pcu = cu;
    return done;
}

/* ===== The general interval: any method, events located ===== */

static int
check_state(const model *m, const integ_state *st, double tau, sd_err *err)
{
    if (!isfinite(st->x) || !isfinite(st->v))
        return sd_err_set(err, SD_ENOCONV, "integration failed: non-finite state "
                          "(x = %g, x' = %g) near tau = %.10g", st->x, st->v, tau);
    if (fabs(st->x) > m->xbound)
        return sd_err_set(err, SD_ERUNAWAY, "runaway: |x| = %.6g exceeds the bound %.6g "
                          "near tau = %.10g", fabs(st->x), m->xbound, tau);
    return SD_OK;
}

static int
slow_interval(integ_ws *ws, const model *m, integ_state *st, int i, double *w, double tau0,
              sd_err *err)
{
    const model_ivl *iv = &m->ivl[i];
    const double uend = iv->u0 + iv->h;
    double u = iv->u0;
    model_stage cu = iv->s[0], c1, cb, cbest;
    stage_cache sc;
    sc.n = sc.next = 0;
    gctx g = {m, iv, st, 0, 0, 0, &sc};
    double y0[DIM], y1[DIM], yb[DIM], ybest[DIM];
    int list[EVF_PULSE + INTEG_MAX_PULSE];

    resolve(ws, m, st, iv, u, &cu, w, tau0);
    /* GSL's evolve reuses the derivative at the end of its last step as the
     * first stage of the next one.  At an interval start that derivative
     * belongs to the previous interval's right-hand side (which jumps at the
     * time event), or to another trajectory altogether: start afresh. */
    ws_evolve_reset(ws);
    /* The adaptive step restarts at every interval (so at every forcing
     * period): its first trial is the whole interval, and the step sequence
     * depends only on the state at the interval start.  A step size carried
     * over from the previous interval made the periods' step sequences
     * differ, and a P-3 at rk8pd, tol 1e-12 recurred only to 1.7e-10; with
     * the restart it recurs to 1e-12 (issue 10, item 4). */
    st->h_ad = 0.0;
    for (int guard = 0;; guard++) {
        if (guard > 100000)
            return sd_err_set(err, SD_EFAILED, "events do not advance near tau = %.10g",
                              tau0 + u);
        double s = uend - u;
        if (!(s > 0.0))
            break;
        pack(st, w, &g, y0);
        if (w == NULL && ws->method == SD_METHOD_RK4 && st->npulse == 0
            && integ_mode_is_impact(st->mode) && !st->clamped) {
            if (graded_run(ws, &g, st, iv, &u, &cu, uend, tau0))
                break;
            s = uend - u;
            pack(st, w, &g, y0);
        }
        int last = 1;
        if (is_adaptive(ws, &g)) {
            double t = u, h = st->h_ad;
            if (!(h > 0.0) || h > s)
                h = s;
            int rc = ws_stepper(ws, g.np, err);
            if (rc != SD_OK)
                return rc;
            gsl_odeiv2_system sys = {gsl_rhs, NULL, (size_t)g.dim, &g};
            memcpy(y1, y0, sizeof y1);
            rc = gsl_odeiv2_evolve_apply(ws->ge[g.np], ws->gc, ws->gs[g.np], &sys, &t, uend, &h,
                                         y1);
            if (rc != GSL_SUCCESS)
                return sd_err_set(err, SD_ENOCONV, "%s step failed near tau = %.10g (%s)",
                                  model_method_name(ws->method), tau0 + u,
                                  gsl_strerror(rc));
            st->h_ad = h;
            ws->n_adapt++;
            last = t >= uend;
            s = t - u;
            model_eval(m, iv, last ? uend : t, &c1);
        } else {
            if (ep_graded(m) && integ_mode_is_impact(st->mode) && !st->clamped) {
                double dy[DIM];
                grhs(&g, &cu, y0, dy);
                double sub = ep_substep(m, st, u, y0[0], y0[1], dy[1], s);
                if (sub < s) {
                    s = sub;
                    last = 0;
                }
            }
            trial(ws, &g, u, s, y0, y1, &c1);
        }

        /* The earliest event of the step, if any. */
        int nl = active_events(st, list), kbest = -1;
        double bbest = 0.0, t0 = ws->timing ? now_s() : 0.0;
        for (int j = 0; j < nl; j++) {
            int k = list[j];
            double f1 = evf(&g, k, y1, &c1);
            if (!(f1 < 0.0))
                continue;
            double f0 = evf(&g, k, y0, &cu);
            if (!(f0 >= 0.0)) {
                if (k == EVF_CAPTURE)
                    continue;
                f0 = 0.0;   /* invariant violated by rounding: the event is at u */
            }
            double b;
            if (kbest < 0) {
                memcpy(yb, y1, sizeof yb);
                cb = c1;
                b = locate(ws, &g, k, u, y0, f0, s, f1, hermite_guess(m, k, y0, y1, s), yb,
                           &cb);
            } else {
                double fb = evf(&g, k, ybest, &cbest);
                if (!(fb < 0.0))
                    continue;   /* its root lies after the earliest one */
                memcpy(yb, ybest, sizeof yb);
                cb = cbest;
                b = locate(ws, &g, k, u, y0, f0, bbest, fb, -1.0, yb, &cb);
            }
            kbest = k;
            bbest = b;
            memcpy(ybest, yb, sizeof ybest);
            cbest = cb;
        }
        /* No sign change at the ends: a dip of a boundary event function
         * inside the step (grazing contact or contact loss). */
        if (kbest < 0) {
            int k = graze_step(ws, &g, list, nl, u, y0, &cu, y1, &c1, s, &bbest, yb, &cb);
            if (k >= 0) {
                double f0 = evf(&g, k, y0, &cu);
                if (!(f0 >= 0.0))
                    f0 = 0.0;
                double fb = evf(&g, k, yb, &cb);
                bbest = locate(ws, &g, k, u, y0, f0, bbest, fb,
                               hermite_guess(m, k, y0, yb, bbest), yb, &cb);
                kbest = k;
                memcpy(ybest, yb, sizeof ybest);
                cbest = cb;
            }
        }
        if (ws->timing && kbest >= 0)
            ws->t_loc += now_s() - t0;

        if (kbest < 0) {
            step_peaks(ws, &g, u, &cu, y0, &c1, y1, s);
            unpack(st, w, &g, y1);
            u = last ? uend : u + s;
            cu = c1;
            after_step(ws, m, st, &cu, tau0 + u);
            if (last)
                break;
            continue;
        }
        step_peaks(ws, &g, u, &cu, y0, &cbest, ybest, bbest);
        unpack(st, w, &g, ybest);
        u += bbest;
        cu = cbest;
        ws->n_loc++;
        after_step(ws, m, st, &cu, tau0 + u);
        int mode0 = st->mode;
        transition(ws, m, st, iv, kbest, u, &cu, w, tau0);
        resolve(ws, m, st, iv, u, &cu, w, tau0);
        /* A second sample at the same instant shows the jump of P. */
        if (st->mode != mode0)
            after_step(ws, m, st, &cu, tau0 + u);
        if (is_adaptive(ws, &g))
            ws_evolve_reset(ws);
    }
    return check_state(m, st, tau0 + uend, err);
}

/* ===== The fast path: rk4, GAP and MESH modes, no pulses ===== */

enum { FAST_DONE, FAST_EVENT, FAST_TIME };

/* Advance intervals [*pi, iend) in one mode with the precomputed stages.
 * Stops before an interval in which an event function changes sign or the
 * state leaves the bound (FAST_EVENT: the general path redoes it), or after
 * an interval that ends with a time event (FAST_TIME).  `mode` is a
 * compile-time constant at every call, so each mode gets its own loop. */
static inline __attribute__((always_inline)) int
fast_run(integ_ws *ws, const model *m, integ_state *st, int *pi, int iend, const int mode,
         const double tau0)
{
    const model_ivl *ivl = m->ivl;
    const double D = m->D, c = m->c, xb = m->xbound;
    const double off = mode == INTEG_MESH_D ? -D : D;
    integ_ring *ring = ws->ring;
    double x = st->x, v = st->v, pmax = ws->pmax, pmin = ws->pmin;
    const int no_peaks = ws->no_peaks;
    int i = *pi, why = FAST_DONE;
    for (; i < iend; i++) {
        const model_ivl *iv = &ivl[i];
        const double h = iv->h, h2 = iv->h2, h6 = iv->h6;
        double x1, v1, P = 0.0, k;
        if (mode == INTEG_GAP) {
            /* x'' = F(u): RK4 reduces to quadrature. */
            const double F0 = iv->s[0].F, F1 = iv->s[1].F, F2 = iv->s[2].F;
            x1 = x + h * v + h * h6 * (F0 + 2.0 * F1);
            v1 = v + h6 * (F0 + 4.0 * F1 + F2);
            if (x1 > D || x1 < -D || !(fabs(x1) <= xb)) {
                why = FAST_EVENT;
                break;
            }
            /* A turn of x inside the step may hide a touch of +-D. */
            if (v * v1 < 0.0
                && graze_time(v > 0.0 ? -1.0 : 1.0, v > 0.0 ? D : -D, x, v, F0, x1, v1, F2, h)
                       > 0.0) {
                why = FAST_EVENT;
                break;
            }
            k = iv->s[2].kd;
        } else {
            const model_stage *s0 = &iv->s[0], *s1 = &iv->s[1], *s2 = &iv->s[2];
            const double A0 = mode == INTEG_MESH_D ? s0->Ad : s0->Ak;
            const double B0 = mode == INTEG_MESH_D ? s0->Bd : s0->Bk;
            const double A1 = mode == INTEG_MESH_D ? s1->Ad : s1->Ak;
            const double B1 = mode == INTEG_MESH_D ? s1->Bd : s1->Bk;
            const double A2 = mode == INTEG_MESH_D ? s2->Ad : s2->Ak;
            const double B2 = mode == INTEG_MESH_D ? s2->Bd : s2->Bk;
            double a1 = s0->F - A0 * (x + off) - B0 * v;
            double xa = x + h2 * v, va = v + h2 * a1;
            double a2 = s1->F - A1 * (xa + off) - B1 * va;
            double xq = x + h2 * va, vq = v + h2 * a2;
            double a3 = s1->F - A1 * (xq + off) - B1 * vq;
            double xc = x + h * vq, vc = v + h * a3;
            double a4 = s2->F - A2 * (xc + off) - B2 * vc;
            x1 = x + h6 * (v + 2.0 * (va + vq) + vc);
            v1 = v + h6 * (a1 + 2.0 * (a2 + a3) + a4);
            if ((mode == INTEG_MESH_D ? x1 < D : x1 > -D) || !(fabs(x1) <= xb)) {
                why = FAST_EVENT;
                break;
            }
            /* x'' at the end, ae, is read only by the two tests below; a
             * turn of x towards the boundary may hide a loss of contact
             * inside the step. */
            if (v * v1 < 0.0
                && graze_time(mode == INTEG_MESH_D ? 1.0 : -1.0, -off, x, v, a1, x1, v1,
                              s2->F - A2 * (x1 + off) - B2 * v1, h) > 0.0) {
                why = FAST_EVENT;
                break;
            }
            const double k0 = mode == INTEG_MESH_D ? s0->kd : s0->kk;
            k = mode == INTEG_MESH_D ? s2->kd : s2->kk;
            P = k * (x1 + off) + c * v1;
            pmax = P > pmax ? P : pmax;
            pmin = P < pmin ? P : pmin;
            /* An extremum of P inside the step: its slopes h dP/dtau at the
             * ends, dP/dtau = k' (x -+ D) + k x' + c x'' (step_peaks); not
             * when nobody reads the extremes (ws->no_peaks: a sweep point's
             * transient; measured 8 % of a no-impact sweep's instructions). */
            if (!no_peaks) {
                const double ae = s2->F - A2 * (x1 + off) - B2 * v1;
                const double dk = k - k0;
                const double m0 = dk * (x + off) + h * (k0 * v + c * a1);
                const double m1 = dk * (x1 + off) + h * (k * v1 + c * ae);
                if (m0 * m1 < 0.0) {
                    const double Pe = herm_ext(k0 * (x + off) + c * v, m0, P, m1);
                    pmax = Pe > pmax ? Pe : pmax;
                    pmin = Pe < pmin ? Pe : pmin;
                }
            }
        }
        x = x1;
        v = v1;
        if (ring != NULL)
            ring_put(ring, tau0 + iv->u0 + h, x, v, P, k, mode);
        if (iv->ev) {
            i++;
            why = FAST_TIME;
            break;
        }
    }
    ws->n_step += (uint64_t)(i - *pi);
    ws->modes |= 1u << mode;
    st->x = x;
    st->v = v;
    ws->pmax = pmax;
    ws->pmin = pmin;
    *pi = i;
    return why;
}

/* The same for an impact episode without pulses, in the deformation
 * coordinates of the side: d'' = s F - h B(d, d') with s = +1 (drive) or -1
 * (back) and B the contact-law bracket (0 while clamped).  Events: d < 0
 * (bounce), d' from <= 0 to > 0 (capture), a sign change of B (clamp). */
static inline __attribute__((always_inline)) int
fast_impact(integ_ws *ws, const model *m, integ_state *st, int *pi, int iend, const int mode,
            const int p109, const double tau0)
{
    const int drive = mode == INTEG_IMPACT_D;
    /* Graded sub-steps before a bounce (see "Graded sub-steps"): hand over
     * while d + d' L + d'' L^2 / 2 < 0 at L = 1.25 H + h_step. */
    const int graded = ep_graded(m) && !st->clamped;
    const double Lg = 1.25 * ep_span(m);
    const double sg = drive ? 1.0 : -1.0, D = m->D, n = m->n, lam = st->lam;
    const double cvc = m->cv * m->c, xb = m->xbound;
    const int clamped = st->clamped, nocap = st->no_capture, no_peaks = ws->no_peaks;
    const model_ivl *ivl = m->ivl;
    integ_ring *ring = ws->ring;
    double d = drive ? st->x - D : -(st->x + D), dv = drive ? st->v : -st->v;
    double x = st->x, v = st->v, fpk = st->f_peak, dmx = st->d_max;
    double pmax = ws->pmax, pmin = ws->pmin;
    int i = *pi, why = FAST_DONE;
    /* d^n: p109 (n = 10/9) is a compile-time constant at every call. */
#define SD_POWN(dd) (p109 ? sd_pow109(dd) : pow((dd), n))
#define SD_BRACKET_DN(k, dd, ddv, dn) \
    (clamped ? 0.0 : (dd) > 0.0 ? ((k) + lam * (ddv)) * (dn) + cvc * (ddv) : cvc * (ddv))
#define SD_BRACKET(k, dd, ddv) \
    (clamped ? 0.0 : (dd) > 0.0 ? ((k) + lam * (ddv)) * SD_POWN(dd) + cvc * (ddv) \
                                : cvc * (ddv))
    /* d^n at the start of the step: the end-of-step value of the previous
     * step (the same d), so four powers per step instead of five. */
    double dn = d > 0.0 ? SD_POWN(d) : 0.0, nd0 = d > 0.0 ? n * dn / d : 0.0;
    for (; i < iend; i++) {
        const model_ivl *iv = &ivl[i];
        const model_stage *s0 = &iv->s[0], *s1 = &iv->s[1], *s2 = &iv->s[2];
        const double h = iv->h, h2 = iv->h2, h6 = iv->h6;
        const double k0 = drive ? s0->kd : s0->kk, g0 = drive ? s0->hd : s0->hk;
        const double k1 = drive ? s1->kd : s1->kk, g1 = drive ? s1->hd : s1->hk;
        const double k2 = drive ? s2->kd : s2->kk, g2 = drive ? s2->hd : s2->hk;
        const double B0 = SD_BRACKET_DN(k0, d, dv, dn);
        double a1 = sg * s0->F - g0 * B0;
        if (graded && dv < 0.0 && d + (Lg + h) * (dv + 0.5 * (Lg + h) * a1) < 0.0) {
            why = FAST_EVENT;
            break;
        }
        double da = d + h2 * dv, va = dv + h2 * a1;
        double a2 = sg * s1->F - g1 * SD_BRACKET(k1, da, va);
        double dq = d + h2 * va, vq = dv + h2 * a2;
        double a3 = sg * s1->F - g1 * SD_BRACKET(k1, dq, vq);
        double dc = d + h * vq, vc = dv + h * a3;
        double a4 = sg * s2->F - g2 * SD_BRACKET(k2, dc, vc);
        double d1 = d + h6 * (dv + 2.0 * (va + vq) + vc);
        double dv1 = dv + h6 * (a1 + 2.0 * (a2 + a3) + a4);
        double x1 = drive ? D + d1 : -D - d1, v1 = sg * dv1;
        if (!(d1 >= 0.0) || (!nocap && dv <= 0.0 && dv1 > 0.0) || !(fabs(x1) <= xb)) {
            why = FAST_EVENT;
            break;
        }
        /* The bracket itself, clamp or not, decides the clamp event. */
        const double dn1 = SD_POWN(d1);   /* d1 >= 0 here; 0^n = 0 */
        double B1 = (k2 + lam * dv1) * dn1 + cvc * dv1;
        if (clamped ? B1 > 0.0 : B1 < 0.0) {
            why = FAST_EVENT;
            break;
        }
        /* d'' at the end; without capture a turn of d inside the step may
         * hide a bounce (d < 0) there. */
        const double ae = sg * s2->F - g2 * (clamped ? 0.0 : B1);
        if (nocap && dv < 0.0 && dv1 > 0.0
            && graze_time(1.0, 0.0, d, dv, a1, d1, dv1, ae, h) > 0.0) {
            why = FAST_EVENT;
            break;
        }
        double P = clamped ? 0.0 : sg * B1;
        fpk = fabs(P) > fpk ? fabs(P) : fpk;
        dmx = d1 > dmx ? d1 : dmx;
        pmax = P > pmax ? P : pmax;
        pmin = P < pmin ? P : pmin;
        /* Extremes inside the step (step_peaks): of the bracket from its
         * slopes h dB/dtau = h (k' d^n + (k + lam d') n d^(n-1) d'
         * + (lam d^n + c_v c) d''), and of d; not when nobody reads them
         * (ws->no_peaks), which leaves the state and the events' times
         * as they are (only f_peak, d_max, pmax and pmin see less). */
        const double nd1 = !no_peaks && d1 > 0.0 ? n * dn1 / d1 : 0.0;
        if (!clamped && !no_peaks) {
            /* h k' at both ends from the three stage values (imp_peak). */
            const double dk0 = 4.0 * k1 - 3.0 * k0 - k2, dk1 = k0 - 4.0 * k1 + 3.0 * k2;
            const double m0 = dk0 * dn + h * ((k0 + lam * dv) * nd0 * dv + (lam * dn + cvc) * a1);
            const double m1 = dk1 * dn1 + h * ((k2 + lam * dv1) * nd1 * dv1
                                               + (lam * dn1 + cvc) * ae);
            if (m0 * m1 < 0.0) {
                const gctx g = {m, iv, st, 0, 0, 2, NULL};
                const double y0[DIM] = {x, v};
                const double Pe = imp_peak(ws, &g, iv->u0, h, y0, sg * B0, sg * m0, sg * B1,
                                           sg * m1);
                fpk = fabs(Pe) > fpk ? fabs(Pe) : fpk;
                pmax = Pe > pmax ? Pe : pmax;
                pmin = Pe < pmin ? Pe : pmin;
            }
        }
        if (dv > 0.0 && dv1 < 0.0 && !no_peaks) {
            const double de = herm_ext(d, h * dv, d1, h * dv1);
            dmx = de > dmx ? de : dmx;
        }
        d = d1;
        dv = dv1;
        dn = dn1;
        nd0 = nd1;
        x = x1;
        v = v1;
        if (ring != NULL)
            ring_put(ring, tau0 + iv->u0 + h, x, v, P, k2, mode);
        if (iv->ev) {
            i++;
            why = FAST_TIME;
            break;
        }
    }
#undef SD_BRACKET
#undef SD_BRACKET_DN
#undef SD_POWN
    ws->n_step += (uint64_t)(i - *pi);
    ws->modes |= 1u << mode;
    st->x = x;
    st->v = v;
    st->f_peak = fpk;
    st->d_max = dmx;
    ws->pmax = pmax;
    ws->pmin = pmin;
    *pi = i;
    return why;
}

/* An impact state whose clamp agrees with the bracket at the start of
 * interval i (after a stiffness jump it may not: the general path resolves). */
static int
impact_consistent(const model *m, const integ_state *st, int i)
{
    double d, dd;
    imp_def(m, st->mode, st->x, st->v, &d, &dd);
    return d >= 0.0 && (imp_bracket(m, st, &m->ivl[i].s[0], st->x, st->v) < 0.0) == st->clamped;
}

static int
run_range(integ_ws *ws, const model *m, integ_state *st, int i, int iend, double *w,
          sd_err *err)
{
    int rc = integ_ws_setup(ws, m->method, m->tol, err);
    if (rc != SD_OK)
        return rc;
    if (st->T_org != m->T) {
        /* omega changed: keep the tau labels continuous. */
        st->tau_org += (double)(st->m - st->m_org) * st->T_org;
        st->m_org = st->m;
        st->T_org = m->T;
    }
    const double tau0 = integ_tau(st, m);
    const int fast_ok = m->method == SD_METHOD_RK4 && w == NULL;
    const int p109 = SD_USE_POW109 && m->n == SD_N109;
    const int graded = ep_graded(m);
    while (i < iend) {
        if (fast_ok && st->npulse == 0
            && (st->mode <= INTEG_MESH_K
                || (impact_consistent(m, st, i)
                    && !(graded && ep_near_entry(m, st, m->ivl[i].u0))))) {
            int why;
            switch (st->mode) {
            case INTEG_GAP: why = fast_run(ws, m, st, &i, iend, INTEG_GAP, tau0); break;
            case INTEG_MESH_D: why = fast_run(ws, m, st, &i, iend, INTEG_MESH_D, tau0); break;
            case INTEG_MESH_K: why = fast_run(ws, m, st, &i, iend, INTEG_MESH_K, tau0); break;
            case INTEG_IMPACT_D:
                why = p109 ? fast_impact(ws, m, st, &i, iend, INTEG_IMPACT_D, 1, tau0)
                           : fast_impact(ws, m, st, &i, iend, INTEG_IMPACT_D, 0, tau0);
                break;
            default:
                why = p109 ? fast_impact(ws, m, st, &i, iend, INTEG_IMPACT_K, 1, tau0)
                           : fast_impact(ws, m, st, &i, iend, INTEG_IMPACT_K, 0, tau0);
                break;
            }
            if (why == FAST_TIME) {
                time_event(ws, m, st, &m->ivl[i - 1], tau0);
                continue;
            }
            if (why == FAST_DONE)
                break;
        }
        rc = slow_interval(ws, m, st, i, w, tau0, err);
        if (rc != SD_OK)
            return rc;
        ws->n_step++;
        if (m->ivl[i].ev)
            time_event(ws, m, st, &m->ivl[i], tau0);
        i++;
    }
    if (iend == m->nivl)
        st->m++;
    return SD_OK;
}

int
integ_period(integ_ws *ws, const model *m, integ_state *st, sd_err *err)
{
    return run_range(ws, m, st, 0, m->nivl, NULL, err);
}

int
integ_interval(integ_ws *ws, const model *m, integ_state *st, int i, double *w, sd_err *err)
{
    if (i < 0 || i >= m->nivl)
        return sd_err_set(err, SD_EINVAL, "interval %d outside [0, %d)", i, m->nivl);
    return run_range(ws, m, st, i, i + 1, w, err);
}
