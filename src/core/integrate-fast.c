/* integrate-fast.c - rk4's loops per mode on the precomputed stages: no table
 * lookup, no allocation; an interval with an event goes back to the general path. */
#include <config.h>
#include "integrate-internal.h"

/* ===== The fast path: rk4, GAP, MESH and IMPACT modes, no pulses ===== */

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
                && ig_graze_time(v > 0.0 ? -1.0 : 1.0, v > 0.0 ? D : -D, x, v, F0, x1, v1, F2, h)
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
                && ig_graze_time(mode == INTEG_MESH_D ? 1.0 : -1.0, -off, x, v, a1, x1, v1,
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
                    const double Pe = ig_herm_ext(k0 * (x + off) + c * v, m0, P, m1);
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

/* fast_impact's extreme of the bracket inside a step of interval iv from
 * (x, v): from its slopes h dB/dtau = h (k' d^n + (k + lam d') n d^(n-1)
 * d' + (lam d^n + c_v c) d'') at the ends (de: d^n, n d^(n-1), d', d'' at
 * the start, de1 at the end; k at the three stages, B0 and B1 the bracket
 * at the ends), when they differ in sign (imp_peak), into the extremes.
 * Inlined: the loop's values stay in registers (bench-batch's scalar
 * impact sweep runs at the same speed as with the lines in the loop). */
static inline __attribute__((always_inline)) void
impact_step_peak(integ_ws *ws, const model *m, const model_ivl *iv, integ_state *st, double x,
                 double v, double sg, double lam, double cvc, const double kk[3],
                 const double de0[4], const double de1[4], double B0, double B1, double *fpk,
                 double *pmax, double *pmin)
{
    const double h = iv->h, k0 = kk[0], k1 = kk[1], k2 = kk[2];
    const double dn = de0[0], nd0 = de0[1], dv = de0[2], a1 = de0[3];
    const double dn1 = de1[0], nd1 = de1[1], dv1 = de1[2], ae = de1[3];
    /* h k' at both ends from the three stage values (imp_peak). */
    const double dk0 = 4.0 * k1 - 3.0 * k0 - k2, dk1 = k0 - 4.0 * k1 + 3.0 * k2;
    const double m0 = dk0 * dn + h * ((k0 + lam * dv) * nd0 * dv + (lam * dn + cvc) * a1);
    const double m1 = dk1 * dn1 + h * ((k2 + lam * dv1) * nd1 * dv1 + (lam * dn1 + cvc) * ae);
    if (m0 * m1 < 0.0) {
        const gctx g = {m, iv, st, 0, 0, 2, NULL, NULL};
        const double y0[IG_DIM] = {x, v};
        const double Pe = ig_imp_peak(ws, &g, iv->u0, h, y0, sg * B0, sg * m0, sg * B1, sg * m1);
        *fpk = fabs(Pe) > *fpk ? fabs(Pe) : *fpk;
        *pmax = Pe > *pmax ? Pe : *pmax;
        *pmin = Pe < *pmin ? Pe : *pmin;
    }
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
            && ig_graze_time(1.0, 0.0, d, dv, a1, d1, dv1, ae, h) > 0.0) {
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
            const double kk[3] = {k0, k1, k2}, de0[4] = {dn, nd0, dv, a1};
            const double de1[4] = {dn1, nd1, dv1, ae};
            impact_step_peak(ws, m, iv, st, x, v, sg, lam, cvc, kk, de0, de1, B0, B1, &fpk,
                             &pmax, &pmin);
        }
        if (dv > 0.0 && dv1 < 0.0 && !no_peaks) {
            const double de = ig_herm_ext(d, h * dv, d1, h * dv1);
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

int
ig_fast_range(integ_ws *ws, const model *m, integ_state *st, int *pi, int iend, int p109,
              double tau0)
{
    int why, i = *pi;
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
    *pi = i;
    return why;
}
