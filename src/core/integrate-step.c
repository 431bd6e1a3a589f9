/* integrate-step.c - the general right-hand side and its RK4 step, the event
 * functions and their locator, and the step's cubic Hermite interpolants. */
#include <config.h>
#include "integrate-internal.h"

/* ===== General right-hand side (events, impacts, pulses, tangent) ===== */

/* model_eval on the context's interval, through its stage cache. */
void
ig_stage_eval(const gctx *g, double u, model_stage *s)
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

/* x'' of the gear pair alone (no pulses, no tangent): ig_grhs's first line. */
static inline double
grhs_acc(const gctx *g, const model_stage *s, double x, double v)
{
    return s->F - mode_h(g->st->mode, s) * force_xv(g->pw, g->m, g->st, s, x, v);
}

void
ig_grhs(const gctx *g, const model_stage *s, const double *y, double *dy)
{
    const model *m = g->m;
    const integ_state *st = g->st;
    double x = y[0], v = y[1];
    double a = grhs_acc(g, s, x, v);
    for (int p = 0; p < g->np; p++) {
        const integ_pulse *q = &st->pulse[p];
        double d = y[2 + 2 * p], dv = y[3 + 2 * p];
        double dn = contact_pow(g->pw, m, d);
        double f = q->k * dn + q->lam * dn * dv;
        dy[2 + 2 * p] = dv;
        dy[3 + 2 * p] = -f;
        a -= q->g * (f > 0.0 ? f : 0.0);
    }
    dy[0] = v;
    dy[1] = a;
    if (g->tan) {
        /* Variational equation w' = Df w (MODEL.md 7.2) and the trace of Df
         * for Liouville's ln det; the gap and a clamped impact have no
         * state-dependent force. */
        const int t = g->tan;
        double ax = 0.0, av = 0.0;
        double w0 = y[t], w1 = y[t + 1];
        if (st->mode == INTEG_MESH_D) {
            ax = s->Ad;
            av = s->Bd;
        } else if (st->mode == INTEG_MESH_K) {
            ax = s->Ak;
            av = s->Bk;
        }
        dy[t] = w1;
        if (ig_is_impact(st->mode) && !st->clamped) {
            double al;
            impact_jacobian(g->pw, m, st, s, x, v, &ax, &av, &al);
            dy[t + 1] = -ax * w0 - av * w1 - al * y[t + 2];
        } else {
            dy[t + 1] = -ax * w0 - av * w1;
        }
        dy[t + 2] = 0.0;
        dy[t + 3] = -av;
    }
}

int
ig_gsl_rhs(double t, const double y[], double dydt[], void *params)
{
    const gctx *g = params;
    model_stage s;
    model_eval(g->m, g->iv, t, &s);
    ig_grhs(g, &s, y, dydt);   /* g->dim components, the system's dimension */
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
    const double s2 = 0.5 * s, s6 = s / 6.0;
    if (g->dim == 2) {
        /* The gear pair alone (most trials of the event locator): the same
         * operations as the loops below for n = 2, without them.  Measured
         * (bench-batch, perf): the loops and ig_grhs's calls were a third
         * of the general path's RK4 arithmetic. */
        const double x = y0[0], v = y0[1];
        const double xa = x + s2 * k1[0], va = v + s2 * k1[1];
        const double a2 = grhs_acc(g, p1, xa, va);
        const double xq = x + s2 * va, vq = v + s2 * a2;
        const double a3 = grhs_acc(g, p1, xq, vq);
        const double xc = x + s * vq, vc = v + s * a3;
        const double a4 = grhs_acc(g, p2, xc, vc);
        y1[0] = x + s6 * (k1[0] + 2.0 * (va + vq) + vc);
        y1[1] = v + s6 * (k1[1] + 2.0 * (a2 + a3) + a4);
        for (int j = 2; j < IG_DIM; j++)
            y1[j] = 0.0;
        return;
    }
    double k2[IG_DIM], k3[IG_DIM], k4[IG_DIM], yt[IG_DIM] = {0.0};
    const int n = g->dim;
    for (int j = 0; j < n; j++)
        yt[j] = y0[j] + s2 * k1[j];
    ig_grhs(g, p1, yt, k2);
    for (int j = 0; j < n; j++)
        yt[j] = y0[j] + s2 * k2[j];
    ig_grhs(g, p1, yt, k3);
    for (int j = 0; j < n; j++)
        yt[j] = y0[j] + s * k3[j];
    ig_grhs(g, p2, yt, k4);
    for (int j = 0; j < n; j++)
        y1[j] = y0[j] + s6 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
    for (int j = n; j < IG_DIM; j++)
        y1[j] = 0.0;
}

/* One classical RK4 step of length s from local time u; the stage
 * coefficients come from the interval's table when the step is the whole
 * interval.  cend receives the coefficients at u + s.  With side a
 * MODEL_* side (or -1: F alone) the stages inside the step are evaluated
 * for that side only (model_eval_side), enough for the right-hand side of
 * an impact mode (or of the gap); rk4_gen evaluates them whole. */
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
        ig_stage_eval(g, u, &c0);
        p0 = &c0;
    }
    if (u == iv->u0 && s == iv->h) {
        p1 = &iv->s[1];
        p2 = &iv->s[2];
    } else if (side == STAGE_ALL) {
        ig_stage_eval(g, u + 0.5 * s, &c1);
        ig_stage_eval(g, u + s, &c2);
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
    double k1[IG_DIM];
    ig_grhs(g, p0, y0, k1);
    rk4_from(g, s, y0, k1, p1, p2, y1);
    *cend = *p2;
}

static void
rk4_gen(const gctx *g, double u, double s, const double *y0, double *y1, model_stage *cend)
{
    rk4_gen_side(g, u, s, y0, y1, cend, STAGE_ALL);
}

/* One step of length s from (u, y0) without error control: the trial of
 * the event locator (re-integration from the saved state). */
void
ig_trial(integ_ws *ws, const gctx *g, double u, double s, const double *y0, double *y1,
         model_stage *cend)
{
    ws->n_sub++;
    if (!is_adaptive(ws, g)) {
        rk4_gen(g, u, s, y0, y1, cend);
        return;
    }
    double yerr[IG_DIM];
    gsl_odeiv2_system sys = {ig_gsl_rhs, NULL, (size_t)g->dim, (void *)g};
    memcpy(y1, y0, sizeof(double) * IG_DIM);
    gsl_odeiv2_step_apply(ws->gs[g->np], u, s, y1, yerr, NULL, NULL, &sys);
    model_eval(g->m, g->iv, u + s, cend);
}

void
ig_pack(const integ_state *st, const double *w, gctx *g, double *y)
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
        for (int j = 0; j < INTEG_TAN; j++)
            y[g->dim + j] = w[j];
        g->dim += INTEG_TAN;
    }
    for (int j = g->dim; j < IG_DIM; j++)
        y[j] = 0.0;
}

void
ig_unpack(integ_state *st, double *w, const gctx *g, const double *y)
{
    st->x = y[0];
    st->v = y[1];
    for (int p = 0; p < g->np; p++) {
        st->pulse[p].d = y[2 + 2 * p];
        st->pulse[p].dv = y[3 + 2 * p];
    }
    if (w != NULL)
        for (int j = 0; j < INTEG_TAN; j++)
            w[j] = y[g->tan + j];
}

/* ===== Events ===== */

double
ig_evf(const gctx *g, int k, const double *y, const model_stage *s)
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
        impact_deformation(m, st->mode, x, v, &d, &dd);
        return d;
    case EVF_CAPTURE:
        impact_deformation(m, st->mode, x, v, &d, &dd);
        return -dd;
    case EVF_CLAMP: {
        double b = impact_bracket(g->pw, m, st, s, x, v);
        return st->clamped ? -b : b;
    }
    default:
        return y[2 + 2 * (k - EVF_PULSE)];
    }
}

int
ig_active_events(const integ_state *st, int *list)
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
double
ig_hermite_guess(const model *m, int k, const double *y0, const double *y1, double s)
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
        /* At the root, or a Newton step below the tolerance: done.  (Both
         * used to fall to the bisection below, because th itself had just
         * become the bracket's end, and the guess then crept back by
         * halvings: at 256 steps half of all guesses took 10 to 30
         * iterations and ended up to 1e-12 of the step short of the root
         * they had already found.) */
        if (f == 0.0)
            return th * s;
        double tn = df != 0.0 ? th - f / df : -1.0;
        if (df != 0.0 && fabs(tn - th) < 1e-14 && tn >= 0.0 && tn <= 1.0)
            return tn * s;
        if ((f < 0.0) == (flo < 0.0)) {
            lo = th;
            flo = f;
        } else {
            hi = th;
        }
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
__attribute__((noinline)) double
ig_herm_ext(double y0, double m0, double y1, double m1)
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
__attribute__((noinline)) double
ig_graze_time(double sg, double c, double x0, double v0, double a0, double x1, double v1,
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
 * (u, y0): fa = ig_evf(0) >= 0, fb = ig_evf(b) < 0, and yb, cb hold the trial at
 * b on entry.  Regula falsi with the Illinois modification, a bisection
 * whenever two iterations did not halve the bracket, and trial points kept
 * 0.4 tol inside the bracket so that it closes from both sides.
 * A first trial t0 in (0, b) (the Hermite estimate; <= 0 for none) replaces
 * the first secant point.  Returns the right end of the final bracket (the
 * event has happened there) with its state in yb, cb. */
double
ig_locate(integ_ws *ws, const gctx *g, int k, double u, const double *y0, double fa,
          double b, double fb, double t0, double *yb, model_stage *cb)
{
    double a = 0.0, yt[IG_DIM], w1 = 2.0 * b, w2 = 4.0 * b;
    double tol = fmax(INTEG_TLOC, 8.0 * DBL_EPSILON * b);
    model_stage ct;
    int side = 0, cb_part = 0;
    /* The trials of rk4 without pulses or tangent need only F (the gap) or
     * the mode's side of the stages (a mesh or an impact mode: its k and
     * h), and the event functions read no more; the stage at the final
     * bracket end is made whole below (the same doubles model_eval gives
     * there).  Measured (bench-batch, perf): a mesh mode's whole stages
     * were a sixth of the locator's time without impacts. */
    const int st_side = !is_adaptive(ws, g) && g->tan == 0 && g->np == 0
                                ? ig_side(g->st->mode)   /* -1 in the gap: F alone */
                                : STAGE_ALL;
    /* rk4's trials share the first stage at (u, y0). */
    const int fixed = !is_adaptive(ws, g);
    model_stage c0, c1, c2;
    const model_stage *p0 = &g->iv->s[0];
    double k1[IG_DIM];
    if (fixed) {
        if (u != g->iv->u0) {
            ig_stage_eval(g, u, &c0);
            p0 = &c0;
        }
        ig_grhs(g, p0, y0, k1);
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
                ig_stage_eval(g, u + 0.5 * t, &c1);
                ig_stage_eval(g, u + t, &c2);
            }
            rk4_from(g, t, y0, k1, &c1, &c2, yt);
            ct = c2;
        } else {
            ig_trial(ws, g, u, t, y0, yt, &ct);
        }
        double ft = ig_evf(g, k, yt, &ct);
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
            ig_stage_eval(g, u + b, cb);
    }
    return b;
}

/* The contact force P and its rate dP/dtau of the mode at one end of a
 * step: x, x' in y, x'' in a, the stage c; kdot is the rate of the side's
 * stiffness over the step.  The impact law's d^n has the rate
 * n d^(n-1) d' (0 at d = 0, where the episode starts or ends). */
void
ig_force_rate(integ_pow_memo *pw, const model *m, const integ_state *st, const model_stage *c,
              const double *y, double a, double kdot, double *P, double *dP)
{
    double x = y[0], v = y[1];
    *P = force_xv(pw, m, st, c, x, v);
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
        impact_deformation(m, st->mode, x, v, &d, &dd);
        double k = st->mode == INTEG_IMPACT_D ? c->kd : c->kk;
        double dn = contact_pow(pw, m, d), ndd = d > 0.0 ? m->n * dn / d : 0.0;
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
__attribute__((noinline)) double
ig_imp_peak(integ_ws *ws, const gctx *g, double u, double s, const double *y0, double P0,
            double m0, double P1, double m1)
{
    double a2 = 3.0 * (P1 - P0) - 2.0 * m0 - m1, a3 = 2.0 * (P0 - P1) + m0 + m1;
    double th = herm_ext_theta(m0, a2, a3), yt[IG_DIM];
    model_stage ct;
    ig_trial(ws, g, u, th * s, y0, yt, &ct);
    return force_xv(g->pw, g->m, g->st, &ct, yt[0], yt[1]);
}

/* Extremes of P (pmax, pmin, the episode's f_peak) and the episode's d_max
 * inside a step of length s from (y0, c0) to (y1, c1) in one mode, from the
 * cubic Hermite interpolants of P and d (see above: their error is
 * s^4 max|P^(4)| / 384, resp. for d; about 3e-11 at 512 steps for the
 * mesh law).  The step ends themselves are sampled by after_step. */
__attribute__((noinline)) void
ig_step_peaks(integ_ws *ws, const gctx *g, double u, const model_stage *c0, const double *y0,
              const model_stage *c1, const double *y1, double s)
{
    const model *m = g->m;
    integ_state *st = (integ_state *)g->st;
    if (st->mode == INTEG_GAP || !(s > 0.0) || ws->no_peaks)
        return;
    double dy0[IG_DIM], dy1[IG_DIM];
    ig_grhs(g, c0, y0, dy0);
    ig_grhs(g, c1, y1, dy1);
    double kdot = (mode_k(st->mode, c1) - mode_k(st->mode, c0)) / s;
    double P0, P1, dP0, dP1;
    ig_force_rate(g->pw, m, st, c0, y0, dy0[1], kdot, &P0, &dP0);
    ig_force_rate(g->pw, m, st, c1, y1, dy1[1], kdot, &P1, &dP1);
    if (dP0 * dP1 < 0.0 && ig_is_impact(st->mode) && !st->clamped) {
        /* The rates with the stiffness rate at each end from its values at
         * both ends and the midpoint (see imp_peak). */
        model_stage cm;
        ig_stage_eval(g, u + 0.5 * s, &cm);
        double k0 = mode_k(st->mode, c0), km = mode_k(st->mode, &cm), k1 = mode_k(st->mode, c1);
        ig_force_rate(g->pw, m, st, c0, y0, dy0[1], (-3.0 * k0 + 4.0 * km - k1) / s, &P0, &dP0);
        ig_force_rate(g->pw, m, st, c1, y1, dy1[1], (k0 - 4.0 * km + 3.0 * k1) / s, &P1, &dP1);
        if (dP0 * dP1 < 0.0) {
            double P = ig_imp_peak(ws, g, u, s, y0, P0, s * dP0, P1, s * dP1);
            if (P > ws->pmax)
                ws->pmax = P;
            if (P < ws->pmin)
                ws->pmin = P;
            if (fabs(P) > st->f_peak)
                st->f_peak = fabs(P);
        }
    } else if (dP0 * dP1 < 0.0) {
        double P = ig_herm_ext(P0, s * dP0, P1, s * dP1);
        if (P > ws->pmax)
            ws->pmax = P;
        if (P < ws->pmin)
            ws->pmin = P;
        if (ig_is_impact(st->mode) && fabs(P) > st->f_peak)
            st->f_peak = fabs(P);
    }
    if (ig_is_impact(st->mode)) {
        double d0, dd0, d1, dd1;
        impact_deformation(m, st->mode, y0[0], y0[1], &d0, &dd0);
        impact_deformation(m, st->mode, y1[0], y1[1], &d1, &dd1);
        if (dd0 > 0.0 && dd1 < 0.0) {
            double d = ig_herm_ext(d0, s * dd0, d1, s * dd1);
            if (d > st->d_max)
                st->d_max = d;
        }
    }
}

/* Grazing in a step without an event at its ends: the earliest boundary
 * event function of the mode whose interpolant dips below its bound inside
 * the step (graze_time) and is found negative there by a trial.  Returns
 * the event (-1 for none) with the trial at *b in yb, cb. */
int
ig_graze_step(integ_ws *ws, const gctx *g, const int *list, int nl, double u, const double *y0,
              const model_stage *c0, const double *y1, const model_stage *c1, double s,
              double *b, double *yb, model_stage *cb)
{
    const model *m = g->m;
    double sg, c, dy0[IG_DIM], dy1[IG_DIM];
    int have_a = 0;
    for (int j = 0; j < nl; j++) {
        int k = list[j];
        if (!evf_linear(m, g->st, k, &sg, &c))
            continue;
        /* Only a step in which f' changes sign can hide a crossing. */
        if (!(sg * y0[1] < 0.0 && sg * y1[1] > 0.0))
            continue;
        if (!have_a) {
            ig_grhs(g, c0, y0, dy0);
            ig_grhs(g, c1, y1, dy1);
            have_a = 1;
        }
        double t = ig_graze_time(sg, c, y0[0], y0[1], dy0[1], y1[0], y1[1], dy1[1], s);
        if (!(t > 0.0))
            continue;
        ig_trial(ws, g, u, t, y0, yb, cb);
        if (ig_evf(g, k, yb, cb) < 0.0) {
            *b = t;
            return k;
        }
    }
    return -1;
}
