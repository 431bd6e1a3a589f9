/* integrate-general.c - the general interval (any method, every event located) and
 * the graded sub-steps at the ends of an impact episode. */
#include <config.h>
#include "integrate-internal.h"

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

/* The grading's points: H q^p for q = j / N (p = 2 written as the state's
 * grading always evaluated it, so its doubles are unchanged). */
static inline double
ep_point(double H, double q, int p)
{
    return p == 2 ? H * q * q : H * (q * q) * (q * q);
}

static inline double
ep_root(double r, int p)
{
    return p == 2 ? sqrt(r) : sqrt(sqrt(r));
}

/* The length of the next step from local time u (state x, v, x'' = a) when
 * it is less than s, else s; p the grading power (2 the state, 4 a tangent). */
static double
ep_substep(const model *m, const integ_state *st, double u, double x, double v, double a,
           double s, int p)
{
    const double H = ep_span(m);
    const double N = (double)ep_nsub(m, p), fine = p == 2 ? H / (N * N) : ep_point(H, 1.0 / N, p);
    double d, dd, z;
    impact_deformation(m, st->mode, x, v, &d, &dd);
    /* After the entry. */
    z = ep_since_entry(m, st, u);
    if (z >= 0.0 && z < H) {
        double j = floor(N * ep_root(z / H, p)) + 1.0;
        double l = ep_point(H, j / N, p) - z;
        if (l < EP_TINY * fine)   /* at a point already: the next one, or none */
            l = j < N ? ep_point(H, (j + 1.0) / N, p) - z : s;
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
                double j = ceil(N * ep_root(z / H, p)) - 1.0;
                double l = j >= 1.0 ? z - ep_point(H, j / N, p) : z + fine;
                if (l < EP_TINY * fine)
                    l = j >= 2.0 ? z - ep_point(H, (j - 1.0) / N, p) : z + fine;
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
 * grhs's s->F - h force_xv with force_xv = +-impact_bracket. */
static inline double
imp_acc(integ_pow_memo *pw, const model *m, int drive, double lam, const model_stage *c, double x,
        double v)
{
    double d = drive ? x - m->D : -(x + m->D), dd = drive ? v : -v;
    double k = drive ? c->kd : c->kk, h = drive ? c->hd : c->hk;
    double dn = contact_pow(pw, m, d);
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
    int done = 0, partial = 0, have_a1 = 0;
    double a1n = 0.0;
    /* The sub-steps' ends as the general path's packed states.  Their
     * dimension is 2 here (no pulses, no tangent: ig_pack's g->dim), so
     * what they are passed to reads x and x' alone; the rest is left
     * unset.  Zeroing all IG_DIM doubles (rep stos, twice a sub-step) was
     * a sixth of this loop's time (perf, bench-batch, boundary impacts). */
    double y0[IG_DIM], y1[IG_DIM];
    for (;;) {
        double s = uend - u;
        if (!(s > 0.0))
            break;
        const double x = st->x, v = st->v;
        /* x'' at the start: the last sub-step's at its end when it was
         * evaluated there (the same call on the same stage and state). */
        const double a1 = have_a1 ? a1n : imp_acc(g->pw, m, drive, lam, &cu, x, v);
        have_a1 = 0;
        int last = 1;
        if (graded) {
            double sub = ep_substep(m, st, u, x, v, a1, s, 2);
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
        const double a2 = imp_acc(g->pw, m, drive, lam, p1, xa, va);
        const double xq = x + s2 * va, vq = v + s2 * a2;
        const double a3 = imp_acc(g->pw, m, drive, lam, p1, xq, vq);
        const double xc = x + s * vq, vc = v + s * a3;
        const double a4 = imp_acc(g->pw, m, drive, lam, p2, xc, vc);
        y0[0] = x;
        y0[1] = v;
        y1[0] = x + s6 * (v + 2.0 * (va + vq) + vc);
        y1[1] = v + s6 * (a1 + 2.0 * (a2 + a3) + a4);
        /* The events of the general loop (evf, graze_step) at this end. */
        double d0, dd0, d1, dd1;
        impact_deformation(m, st->mode, x, v, &d0, &dd0);
        impact_deformation(m, st->mode, y1[0], y1[1], &d1, &dd1);
        const double br1 = impact_bracket(g->pw, m, st, p2, y1[0], y1[1]);
        if (d1 < 0.0 || (!nocap && -dd1 < 0.0 && -dd0 >= 0.0) || br1 < 0.0
            || (dd0 < 0.0 && dd1 > 0.0)) {
            ws->n_sub--;   /* the general loop repeats this trial */
            break;
        }
        /* step_peaks: x'' at the ends is a1 and ae (grhs's), the rates from
         * force_rate; a step with a turn of P goes to step_peaks itself. */
        if (!ws->no_peaks) {
            /* imp_acc at the end, from the bracket just computed there
             * (impact_bracket and imp_acc's bracket are one expression). */
            const double ae = p2->F - (drive ? p2->hd : p2->hk) * (drive ? br1 : -br1);
            a1n = ae;
            have_a1 = 1;
            const double kdot = (mode_k(st->mode, p2) - mode_k(st->mode, &cu)) / s;
            double P0, P1, dP0, dP1;
            ig_force_rate(g->pw, m, st, &cu, y0, a1, kdot, &P0, &dP0);
            ig_force_rate(g->pw, m, st, p2, y1, ae, kdot, &P1, &dP1);
            if (dP0 * dP1 < 0.0) {
                ig_step_peaks(ws, g, u, &cu, y0, p2, y1, s);
            } else if (dd0 > 0.0 && dd1 < 0.0) {
                const double de = ig_herm_ext(d0, s * dd0, d1, s * dd1);
                if (de > st->d_max)
                    st->d_max = de;
            }
        }
        st->x = y1[0];
        st->v = y1[1];
        u = last ? uend : u + s;
        cu = *p2;
        partial = p2 != &iv->s[2];
        ig_after_step(ws, m, st, &cu, tau0 + u);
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
            ig_stage_eval(g, u, &cu);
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
    if (fabs(st->x) > m->xbound) {
        int need = m->method == SD_METHOD_RK4 ? model_rk4_steps_min(m) : 0;
        if (need > m->steps) {
            /* The step, not the model: RK4 amplifies the mesh's own oscillation. */
            double h = m->T / m->steps, lam = model_lambda_max(m);
            return sd_err_set(err, SD_ERUNAWAY, "runaway: |x| = %.6g exceeds the bound %.6g "
                              "near tau = %.10g: the RK4 step T/steps = %.4g times the mesh's "
                              "fastest rate %.4g is %.3g, beyond RK4's stability limit %.3g; "
                              "steps >= %d is stable at this omega (`set steps %d`)",
                              fabs(st->x), m->xbound, tau, h, lam, h * lam, RK4_STABLE, need,
                              need);
        }
        return sd_err_set(err, SD_ERUNAWAY, "runaway: |x| = %.6g exceeds the bound %.6g "
                          "near tau = %.10g%s", fabs(st->x), m->xbound, tau,
                          m->method == SD_METHOD_RK4 ? " (the RK4 step is within its "
                          "stability limit on the mesh)" : "");
    }
    return SD_OK;
}

/* The step of ig_slow_interval from u, at most *s to the interval's end
 * uend: the adaptive method's step, else one RK4 step, shortened to the
 * graded sub-step inside an impact episode.  y1 and c1 at its end, its
 * length in *s, *last 1 when it reaches uend.  SD_OK, or the adaptive
 * stepper's failure. */
static int
slow_trial(integ_ws *ws, gctx *g, integ_state *st, const model_ivl *iv, double u, double uend,
           const double *w, const double *y0, const model_stage *cu, double *s, double *y1,
           model_stage *c1, int *last, double tau0, sd_err *err)
{
    const model *m = g->m;
    *last = 1;
    if (is_adaptive(ws, g)) {
        double t = u, h = st->h_ad;
        if (!(h > 0.0) || h > *s)
            h = *s;
        int rc = ig_ws_stepper(ws, g->np, err);
        if (rc != SD_OK)
            return rc;
        gsl_odeiv2_system sys = {ig_gsl_rhs, NULL, (size_t)g->dim, g};
        memcpy(y1, y0, IG_DIM * sizeof *y1);
        rc = gsl_odeiv2_evolve_apply(ws->ge[g->np], ws->gc, ws->gs[g->np], &sys, &t, uend, &h,
                                     y1);
        if (rc != GSL_SUCCESS)
            return sd_err_set(err, SD_ENOCONV, "%s step failed near tau = %.10g (%s)",
                              model_method_name(ws->method), tau0 + u, gsl_strerror(rc));
        st->h_ad = h;
        ws->n_adapt++;
        *last = t >= uend;
        *s = t - u;
        model_eval(m, iv, *last ? uend : t, c1);
        return SD_OK;
    }
    if ((w == NULL ? ep_graded(m) : ep_graded_tangent(m)) && ig_is_impact(st->mode)
        && !st->clamped) {
        double dy[IG_DIM];
        ig_grhs(g, cu, y0, dy);
        double sub = ep_substep(m, st, u, y0[0], y0[1], dy[1], *s, w == NULL ? 2 : 4);
        if (sub < *s) {
            *s = sub;
            *last = 0;
        }
    }
    ig_trial(ws, g, u, *s, y0, y1, c1);
    return SD_OK;
}

/* The earliest event of the step of length s from u (y0, cu at its start,
 * y1, c1 at its end), located: its event function, or -1 for none; its
 * time from u in *bbest, the state and stage there in ybest, cbest. */
static int
earliest_event(integ_ws *ws, const gctx *g, const integ_state *st, double u, const double *y0,
               const model_stage *cu, const double *y1, const model_stage *c1, double s,
               double *bbest, double *ybest, model_stage *cbest)
{
    const model *m = g->m;
    int list[EVF_PULSE + INTEG_MAX_PULSE];
    double yb[IG_DIM];
    model_stage cb;
    int nl = ig_active_events(st, list), kbest = -1;
    double t0 = ws->timing ? now_s() : 0.0;
    *bbest = 0.0;
    for (int j = 0; j < nl; j++) {
        int k = list[j];
        double f1 = ig_evf(g, k, y1, c1);
        if (!(f1 < 0.0))
            continue;
        double f0 = ig_evf(g, k, y0, cu);
        if (!(f0 >= 0.0)) {
            if (k == EVF_CAPTURE)
                continue;
            f0 = 0.0;   /* invariant violated by rounding: the event is at u */
        }
        double b;
        if (kbest < 0) {
            memcpy(yb, y1, sizeof yb);
            cb = *c1;
            b = ig_locate(ws, g, k, u, y0, f0, s, f1, ig_hermite_guess(m, k, y0, y1, s), yb,
                          &cb);
        } else {
            double fb = ig_evf(g, k, ybest, cbest);
            if (!(fb < 0.0))
                continue;   /* its root lies after the earliest one */
            memcpy(yb, ybest, sizeof yb);
            cb = *cbest;
            b = ig_locate(ws, g, k, u, y0, f0, *bbest, fb, -1.0, yb, &cb);
        }
        kbest = k;
        *bbest = b;
        memcpy(ybest, yb, sizeof yb);
        *cbest = cb;
    }
    /* No sign change at the ends: a dip of a boundary event function
     * inside the step (grazing contact or contact loss). */
    if (kbest < 0) {
        int k = ig_graze_step(ws, g, list, nl, u, y0, cu, y1, c1, s, bbest, yb, &cb);
        if (k >= 0) {
            double f0 = ig_evf(g, k, y0, cu);
            if (!(f0 >= 0.0))
                f0 = 0.0;
            double fb = ig_evf(g, k, yb, &cb);
            *bbest = ig_locate(ws, g, k, u, y0, f0, *bbest, fb,
                               ig_hermite_guess(m, k, y0, yb, *bbest), yb, &cb);
            kbest = k;
            memcpy(ybest, yb, sizeof yb);
            *cbest = cb;
        }
    }
    if (ws->timing && kbest >= 0)
        ws->t_loc += now_s() - t0;
    return kbest;
}

int
ig_slow_interval(integ_ws *ws, const model *m, integ_state *st, int i, double *w, double tau0,
                 sd_err *err)
{
    const model_ivl *iv = &m->ivl[i];
    const double uend = iv->u0 + iv->h;
    double u = iv->u0;
    model_stage cu = iv->s[0], c1, cbest;
    stage_cache sc;
    sc.n = sc.next = 0;
    gctx g = {m, iv, st, 0, 0, 0, &sc, &ws->pw};
    double y0[IG_DIM], y1[IG_DIM], ybest[IG_DIM];

    ig_resolve(ws, m, st, iv, u, &cu, w, tau0);
    /* GSL's evolve reuses the derivative at the end of its last step as the
     * first stage of the next one.  At an interval start that derivative
     * belongs to the previous interval's right-hand side (which jumps at the
     * time event), or to another trajectory altogether: start afresh. */
    ig_ws_evolve_reset(ws);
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
        ig_pack(st, w, &g, y0);
        if (w == NULL && ws->method == SD_METHOD_RK4 && st->npulse == 0
            && ig_is_impact(st->mode) && !st->clamped) {
            if (graded_run(ws, &g, st, iv, &u, &cu, uend, tau0))
                break;
            s = uend - u;
            ig_pack(st, w, &g, y0);
        }
        int last, rc = slow_trial(ws, &g, st, iv, u, uend, w, y0, &cu, &s, y1, &c1, &last,
                                  tau0, err);
        if (rc != SD_OK)
            return rc;
        double bbest;
        const int kbest = earliest_event(ws, &g, st, u, y0, &cu, y1, &c1, s, &bbest, ybest,
                                         &cbest);

        if (kbest < 0) {
            ig_step_peaks(ws, &g, u, &cu, y0, &c1, y1, s);
            ig_unpack(st, w, &g, y1);
            u = last ? uend : u + s;
            cu = c1;
            ig_after_step(ws, m, st, &cu, tau0 + u);
            if (last)
                break;
            continue;
        }
        ig_step_peaks(ws, &g, u, &cu, y0, &cbest, ybest, bbest);
        ig_unpack(st, w, &g, ybest);
        u += bbest;
        cu = cbest;
        ws->n_loc++;
        ig_after_step(ws, m, st, &cu, tau0 + u);
        int mode0 = st->mode;
        ig_transition(ws, m, st, iv, kbest, u, &cu, w, tau0);
        ig_resolve(ws, m, st, iv, u, &cu, w, tau0);
        /* A second sample at the same instant shows the jump of P. */
        if (st->mode != mode0)
            ig_after_step(ws, m, st, &cu, tau0 + u);
        if (is_adaptive(ws, &g))
            ig_ws_evolve_reset(ws);
    }
    return check_state(m, st, tau0 + uend, err);
}
