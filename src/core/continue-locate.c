/* continue-locate.c - locating the test functions' changes between branch
 * points, and natural-parameter steps past a grazing (continue.h,
 * continue-internal.h). */
#include <config.h>
#include "continue-internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "lyapunov.h"

static int shoot_at(cont_ctx *c, const integ_state *st, int N, double p, orbit_result *r,
                    sd_err *err);
static int locate_halve(cont_ctx *c, cont_branch *b, size_t k, double tolp,
                        const integ_state *tmpl, cont_event *ev, sd_err *err);

/* ===== Location ===== */

/* The real multiplier nearest target (or the largest when both complex). */
void
ct_crit_mu(const orbit_result *r, double target, double *re, double *im)
{
    if (r->mu_im[0] != 0.0 || isnan(target)) {
        *re = r->mu_re[0];
        *im = r->mu_im[0];
        return;
    }
    int k = fabs(r->mu_re[1] - target) < fabs(r->mu_re[0] - target);
    *re = r->mu_re[k];
    *im = 0.0;
}

/* The eigenvector of M for the real eigenvalue mu, unit length. */
static void
evec2(const double M[2][2], double mu, double e[2])
{
    double a[2] = {M[0][1], mu - M[0][0]}, b[2] = {mu - M[1][1], M[1][0]};
    double na = hypot(a[0], a[1]), nb = hypot(b[0], b[1]);
    if (na >= nb && na > 0.0) {
        e[0] = a[0] / na;
        e[1] = a[1] / na;
    } else if (nb > 0.0) {
        e[0] = b[0] / nb;
        e[1] = b[1] / nb;
    } else {
        e[0] = 1.0;
        e[1] = 0.0;
    }
}

/* One trial of a location: the orbit at arclength s from point a along
 * its ct_tangent (same section), from the secant guess between the bracket's
 * ends ylo (at slo) and yhi (at shi); res its analysis, y the point. */
static int
trial(cont_ctx *c, cont_branch *b, const cont_point *a, const integ_state *tmpl, double s,
      const double ylo[3], double slo, const double yhi[3], double shi, orbit_result *res,
      double y[3], sd_err *err)
{
    double w = shi > slo ? (s - slo) / (shi - slo) : 0.0;
    for (int i = 0; i < 3; i++)
        y[i] = ylo[i] + w * (yhi[i] - ylo[i]);
    double ya[3] = {a->z[0], a->z[1], a->p / c->pscale};
    double rhs = ct_dot3(a->t, ya) + s;
    int it, rc;
    b->orbits++;
    if ((rc = ct_correct(c, tmpl, a->sec, b->N, y, a->t, rhs, &it, err)) != SD_OK)
        return rc;
    rc = ct_analyse_at(c, tmpl, a->sec, b->N, y, y[2] * c->pscale, res, err);
    if (rc == CONT_ESECTION)
        return sd_err_set(err, SD_EFAILED, "the section moved inside the bracket");
    return rc;
}

/* The test function tf of an analysed orbit. */
double
ct_tf_of(const orbit_result *r, int tf)
{
    cont_point q;
    ct_point_tests(r, &q, NULL, 0);
    return q.tf[tf];
}

/* locate's bracket: the arclength s along the first point's tangent, the
 * test function f, the parameter p and the point y in (x, x', q) at each
 * end, and which end the last trial replaced (Illinois). */
typedef struct loc_bracket {
    double slo, shi, flo, fhi, plo, phi, ylo[3], yhi[3];
    int side;
} loc_bracket;

/* The next trial's arclength: the bisection for a contact sequence (tf <
 * 0); else the Illinois point (the regula falsi point, the retained end's
 * value halved when the same end is kept twice), bisecting when it falls
 * outside or hugs an end of a wide bracket. */
static double
loc_next(const loc_bracket *q, int tf)
{
    if (tf < 0)
        return 0.5 * (q->slo + q->shi);
    double s = (q->slo * q->fhi - q->shi * q->flo) / (q->fhi - q->flo);
    if (!(s > q->slo && s < q->shi) || fabs(q->shi - q->slo) < 1e-15)
        s = 0.5 * (q->slo + q->shi);
    double w = q->shi - q->slo;
    if (s - q->slo < 1e-3 * w || q->shi - s < 1e-3 * w)
        s = 0.5 * (q->slo + q->shi);
    return s;
}

/* 1 when the trial y at s is far off the chord between the bracket's ends
 * (in (x, x', q)): the corrector found another sheet of the branch there
 * (the step jumped over a turn it could not follow). */
static int
loc_off_chord(const loc_bracket *q, double s, const double y[3])
{
    double w = q->shi > q->slo ? (s - q->slo) / (q->shi - q->slo) : 0.0, off = 0.0, len = 0.0;
    for (int i = 0; i < 3; i++) {
        double ch = q->yhi[i] - q->ylo[i], dv = y[i] - (q->ylo[i] + w * ch);
        off += dv * dv;
        len += ch * ch;
    }
    return sqrt(off) > 0.5 * sqrt(len) + 1e-12;
}

/* The trial (s, f, p, y) replaces the end of its sign (Illinois). */
static void
loc_take(loc_bracket *q, double s, double f, double p, const double y[3])
{
    if ((f > 0) == (q->flo > 0)) {
        q->slo = s;
        q->flo = f;
        q->plo = p;
        memcpy(q->ylo, y, sizeof q->ylo);
        if (q->side == -1)
            q->fhi *= 0.5;
        q->side = -1;
    } else {
        q->shi = s;
        q->fhi = f;
        q->phi = p;
        memcpy(q->yhi, y, sizeof q->yhi);
        if (q->side == 1)
            q->flo *= 0.5;
        q->side = 1;
    }
}

/* The event ev located at the best trial's orbit (at pbest) of a bracket
 * now plo..phi wide. */
static void
loc_event(cont_event *ev, size_t k, int tf, double tolp, const loc_bracket *q,
          const orbit_result *best, double pbest, int trials)
{
    ev->k = k;
    ev->located = fabs(q->phi - q->plo) < tolp;
    ev->p = pbest;
    ev->width = fabs(q->phi - q->plo);
    ev->resid = tf >= 0 ? ct_tf_of(best, tf) : 0.0;
    ev->trials = trials;
    ev->z[0] = best->sec_st.x;
    ev->z[1] = best->sec_st.v;
    ev->sec = best->sec;
    ev->tmpl = best->sec_st;
    double target = tf == CONT_TF_PD                          ? -1.0
                    : tf == CONT_TF_FOLD || tf == CONT_TF_HALF ? 1.0
                                                               : NAN;
    ct_crit_mu(best, target, &ev->mu_re, &ev->mu_im);
    if (tf == CONT_TF_PD)
        evec2(best->M, ev->mu_re, ev->evec);
}

/* Locate a sign change of test function tf (tf < 0: a change of the
 * contact sequence, by bisection) between points a and bb of b.  s_end is
 * the arclength of bb from a along a's tangent. */
static int
locate(cont_ctx *c, cont_branch *b, size_t k, int tf, double tolp, const integ_state *tmpl,
       cont_event *ev, sd_err *err)
{
    const cont_point *a = &b->pt[k], *bb = &b->pt[k + 1];
    double ya[3] = {a->z[0], a->z[1], a->p / c->pscale};
    double yb[3] = {bb->z[0], bb->z[1], bb->p / c->pscale}, d[3];
    for (int i = 0; i < 3; i++)
        d[i] = yb[i] - ya[i];
    loc_bracket q;
    q.slo = 0.0;
    q.shi = ct_dot3(a->t, d);
    q.flo = tf >= 0 ? a->tf[tf] : 0.0;
    q.fhi = tf >= 0 ? bb->tf[tf] : 1.0;
    q.plo = a->p;
    q.phi = bb->p;
    memcpy(q.ylo, ya, sizeof q.ylo);
    memcpy(q.yhi, yb, sizeof q.yhi);
    q.side = 0;
    unsigned long seq_lo = a->seq;
    orbit_result r, best;
    double pbest = NAN, fbest = HUGE_VAL;
    int trials = 0, rc, have = 0;
    memset(&best, 0, sizeof best);
    const int graze = tf == CONT_TF_GRAZE_D || tf == CONT_TF_GRAZE_K;
    while (trials < 80) {
        /* A grazing is solved further, to its margin below CONT_GRAZE_TOL
         * (while the arclength bracket can still shrink). */
        if (fabs(q.phi - q.plo) < tolp && fabs(q.shi - q.slo) < 1e-2 * sqrt(tolp) && have
            && (!graze || fbest < CONT_GRAZE_TOL || fabs(q.shi - q.slo) < 1e-14))
            break;
        double s = loc_next(&q, tf);
        double p, f, y[3];
        if ((rc = trial(c, b, a, tmpl, s, q.ylo, q.slo, q.yhi, q.shi, &r, y, err)) != SD_OK)
            return rc;
        p = y[2] * c->pscale;
        trials++;
        if (loc_off_chord(&q, s, y))
            return sd_err_set(err, SD_EFAILED, "the branch leaves the step's chord inside it");
        if (tf < 0) {
            char tmp[CONT_SEQ_MAX];
            int ns;
            unsigned long h;
            cont_seq(&r, tmp, sizeof tmp, &ns, &h);
            if (h == seq_lo) {
                q.slo = s;
                q.plo = p;
                memcpy(q.ylo, y, sizeof q.ylo);
            } else {
                q.shi = s;
                q.phi = p;
                memcpy(q.yhi, y, sizeof q.yhi);
                best = r;
                pbest = p;
                have = 1;
            }
            fbest = 0.0;
            continue;
        }
        f = ct_tf_of(&r, tf);
        if (!isfinite(f))
            return sd_err_set(err, SD_EFAILED, "the test function is undefined inside the "
                              "bracket");
        if (fabs(f) <= fbest) {
            fbest = fabs(f);
            best = r;
            pbest = p;
            have = 1;
        }
        if (f == 0.0) {
            q.plo = q.phi = p;
            q.slo = q.shi = s;
            break;
        }
        loc_take(&q, s, f, p, y);
    }
    if (!have)
        return sd_err_set(err, SD_EFAILED, "no trial inside the bracket");
    loc_event(ev, k, tf, tolp, &q, &best, pbest, trials);
    return SD_OK;
}

/* Returned by detect when a change between the points could not be
 * followed along the step (the location's trials left the bracket, or did
 * not narrow it: the step jumped over a fold, or over a grazing where the
 * map's derivative is singular): the caller takes the step again shorter. */

/* A located event is credible: the critical multiplier at +-1 (PD, fold,
 * NS: to 1e-3, far above the differenced monodromy's 1e-8 error and far
 * below what a jump through a singular derivative gives), a grazing margin
 * at 0 (1e-6: the Hermite margin's error is about 1e-10). */
static int
credible(const cont_event *ev)
{
    if (!ev->located)
        return 0;
    switch (ev->type) {
    case CONT_EV_PD: return fabs(ev->mu_re + 1.0) < 1e-3;
    case CONT_EV_FOLD:
    case CONT_EV_BP: return fabs(ev->mu_re - 1.0) < 1e-3;
    case CONT_EV_NS: return fabs(hypot(ev->mu_re, ev->mu_im) - 1.0) < 1e-3;
    case CONT_EV_GRAZE: return fabs(ev->resid) < 1e-6;
    case CONT_EV_HALVE: return fabs(ev->mu_re + 1.0) < 1e-3;
    default: return 1;
    }
}

/* One event of type `type` (test function tf, -1 the sequence) between
 * points k and k + 1: located, checked, appended.  may_reject: a failed
 * or implausible location returns CONT_EREJECT instead of recording it. */
static int
one_event(cont_ctx *c, cont_branch *b, size_t k, int type, int tf, int side,
          const integ_state *tmpl, double tolp, int may_reject, const char *seq_a,
          const char *seq_b, int *kept, sd_err *err)
{
    const cont_point *a = &b->pt[k], *bb = &b->pt[k + 1];
    cont_event ev;
    memset(&ev, 0, sizeof ev);
    ev.type = type;
    ev.side = side;
    ev.jump = NAN;
    /* A grazing between two points of the branch: the family goes on past
     * it, or turns at it when the tangent's q component changes sign. */
    ev.graze_kind = (a->t[2] > 0) != (bb->t[2] > 0) ? CONT_GK_FOLD : CONT_GK_PERSIST;
    *kept = 0;
    int done = 0, rc;
    if (type == CONT_EV_HALVE) {
        rc = locate_halve(c, b, k, tolp, tmpl, &ev, err);
        if (rc == SD_EINTR || rc == SD_ENOMEM)
            return rc;
        done = rc == SD_OK;
        if (!done)
            snprintf(ev.why, sizeof ev.why, "%.95s", err->msg);
    } else if (a->sec == bb->sec) {
        rc = locate(c, b, k, tf, tolp, tmpl, &ev, err);
        if (rc == SD_EINTR || rc == SD_ENOMEM)
            return rc;
        done = rc == SD_OK;
        if (!done)
            snprintf(ev.why, sizeof ev.why, "%.95s", err->msg);
    } else {
        snprintf(ev.why, sizeof ev.why, "the section moved between the points");
    }
    if (!done || !credible(&ev)) {
        if (may_reject)
            return CONT_EREJECT;
        /* A margin that jumps across 0 (another turning point taking
         * over) is no grazing: the sequence test sees that change.  Two
         * points crossing in x alone (their x' apart) are no halving.  A
         * located change whose multiplier is not at +-1 is a jump of the
         * monodromy through a singular point (next to a grazing), no
         * bifurcation of a smooth branch. */
        if (type == CONT_EV_GRAZE || type == CONT_EV_HALVE || (done && type != CONT_EV_SEQ))
            return SD_OK;
    }
    if (!done) {
        ev.located = 0;
        ev.k = k;
        ev.p = 0.5 * (a->p + bb->p);
        ev.width = fabs(bb->p - a->p);
        ev.resid = NAN;
        ev.mu_re = bb->mu_re[0];
        ev.mu_im = bb->mu_im[0];
    }
    if (type == CONT_EV_SEQ)
        ev.resid = NAN;
    if (type == CONT_EV_GRAZE || type == CONT_EV_SEQ) {
        snprintf(ev.seq_before, sizeof ev.seq_before, "%s", seq_a);
        snprintf(ev.seq_after, sizeof ev.seq_after, "%s", seq_b);
    }
    *kept = 1;
    return ct_push_event(b, &ev, err);
}


/* det(M + I) of the P-M orbit at p (M = N/2), Newton at fixed p from the
 * period-start state *st, which the orbit found replaces. */
static int
half_pd(cont_ctx *c, integ_state *st, int M, double p, orbit_result *h, double *f, sd_err *err)
{
    int rc = shoot_at(c, st, M, p, h, err);
    if (rc != SD_OK)
        return rc;
    *st = h->st;
    *f = 1.0 + h->M[0][0] + h->M[1][1] + (h->M[0][0] * h->M[1][1] - h->M[0][1] * h->M[1][0]);
    return SD_OK;
}

/* The period halving between points k and k + 1, where the P-N turns at
 * the vertex of its pitchfork (its points swap there): the P-N/2 orbit it
 * meets is followed at fixed p (Newton from the P-N's state) and its
 * period doubling, det(M + I) = 0 for P^(N/2), located by the Illinois
 * regula falsi in p on a bracket about the vertex (widened until the sign
 * changes).  The corrector itself converges only slowly there (the
 * Jacobian of the P-N is singular at the vertex: a branch point). */
static int
locate_halve(cont_ctx *c, cont_branch *b, size_t k, double tolp, const integ_state *tmpl,
             cont_event *ev, sd_err *err)
{
    const cont_point *a = &b->pt[k], *bb = &b->pt[k + 1];
    orbit_result ra, h;
    int rc = ct_analyse_at(c, tmpl, a->sec, b->N, a->z, a->p, &ra, err);
    if (rc == CONT_ESECTION)
        rc = ct_analyse(c, tmpl, a->sec, b->N, a->z, a->p, &ra, err);
    if (rc != SD_OK)
        return rc;
    int M = b->N / 2;
    integ_state st = ra.st;
    double pc = 0.5 * (a->p + bb->p), d = fmax(fabs(bb->p - a->p), 1e-7 * c->pscale);
    double plo = NAN, phi = NAN, flo = 0.0, fhi = 0.0;
    for (int grow = 0; grow < 8 && isnan(plo); grow++, d *= 4.0) {
        double p1 = fmax(pc - d, c->pd->lo), p2 = fmin(pc + d, c->pd->hi), f1, f2;
        integ_state s1 = st, s2 = st;
        if ((rc = half_pd(c, &s1, M, p1, &h, &f1, err)) != SD_OK
            || (rc = half_pd(c, &s2, M, p2, &h, &f2, err)) != SD_OK) {
            if (rc == SD_EINTR)
                return rc;
            continue;
        }
        b->orbits += 2;
        if ((f1 > 0) != (f2 > 0)) {
            plo = p1;
            phi = p2;
            flo = f1;
            fhi = f2;
            st = s1;
        }
    }
    if (isnan(plo))
        return sd_err_set(err, SD_EFAILED, "no period doubling of the P-%d near the vertex", M);
    int side = 0, trials = 0;
    double pbest = plo, fbest = fabs(flo);
    orbit_result best = h;
    while (fabs(phi - plo) >= tolp && trials < 80) {
        double pm = (plo * fhi - phi * flo) / (fhi - flo), f;
        if (!(pm > plo && pm < phi))
            pm = 0.5 * (plo + phi);
        if ((rc = half_pd(c, &st, M, pm, &h, &f, err)) != SD_OK)
            return rc;
        trials++;
        b->orbits++;
        if (fabs(f) <= fbest) {
            fbest = fabs(f);
            pbest = pm;
            best = h;
        }
        if (f == 0.0)
            break;
        if ((f > 0) == (flo > 0)) {
            plo = pm;
            flo = f;
            if (side == -1)
                fhi *= 0.5;
            side = -1;
        } else {
            phi = pm;
            fhi = f;
            if (side == 1)
                flo *= 0.5;
            side = 1;
        }
    }
    ev->k = k;
    ev->located = fabs(phi - plo) < tolp || fbest == 0.0;
    ev->p = pbest;
    ev->width = fabs(phi - plo);
    ev->resid = 1.0 + best.M[0][0] + best.M[1][1]
                + (best.M[0][0] * best.M[1][1] - best.M[0][1] * best.M[1][0]);
    ev->trials = trials;
    ct_crit_mu(&best, -1.0, &ev->mu_re, &ev->mu_im);
    ev->z[0] = best.sec_st.x;
    ev->z[1] = best.sec_st.v;
    ev->sec = best.sec;
    ev->tmpl = best.sec_st;
    evec2(best.M, ev->mu_re, ev->evec);
    return SD_OK;
}

int
ct_halve(cont_ctx *c, cont_branch *b, size_t k, double tolp, const integ_state *tmpl,
         sd_err *err)
{
    cont_event ev;
    memset(&ev, 0, sizeof ev);
    ev.type = CONT_EV_HALVE;
    int rc = locate_halve(c, b, k, tolp, tmpl, &ev, err);
    if (rc == SD_EINTR || rc == SD_ENOMEM)
        return rc;
    if (rc != SD_OK || !credible(&ev))
        return SD_OK;
    return ct_push_event(b, &ev, err);
}

/* The events between points k and k + 1 of b, located and appended. */
int
ct_detect(cont_ctx *c, cont_branch *b, size_t k, const integ_state *tmpl, double tolp,
       int may_reject, const char *seq_a, const char *seq_b, sd_err *err)
{
    const cont_point a = b->pt[k], bb = b->pt[k + 1];
    int graze_found = 0, rc, kept;
    for (int tf = 0; tf < CONT_NTF; tf++) {
        double fa = a.tf[tf], fb = bb.tf[tf];
        if (!isfinite(fa) || !isfinite(fb) || (fa > 0) == (fb > 0) || fa == 0.0)
            continue;
        /* The points of a P-N crossing in x away from the vertex of a
         * pitchfork are no halving. */
        if (tf == CONT_TF_HALF && (a.t[2] > 0) == (bb.t[2] > 0))
            continue;
        int type = tf == CONT_TF_PD     ? CONT_EV_PD
                   : tf == CONT_TF_FOLD ? ((a.t[2] > 0) != (bb.t[2] > 0) ? CONT_EV_FOLD
                                                                           : CONT_EV_BP)
                   : tf == CONT_TF_NS   ? CONT_EV_NS
                   : tf == CONT_TF_HALF ? CONT_EV_HALVE
                                        : CONT_EV_GRAZE;
        int side = tf == CONT_TF_GRAZE_K ? MODEL_BACK : MODEL_DRIVE;
        /* A margin may jump across 0 without a grazing: never a reason to
         * reject the step (the sequence test decides). */
        rc = one_event(c, b, k, type, tf, side, tmpl, tolp,
                       type == CONT_EV_GRAZE || type == CONT_EV_HALVE ? 0 : may_reject, seq_a,
                       seq_b, &kept, err);
        if (rc != SD_OK)
            return rc;
        graze_found |= type == CONT_EV_GRAZE && kept;
    }
    if (a.seq != bb.seq && !graze_found)
        return one_event(c, b, k, CONT_EV_SEQ, -1, 0, tmpl, tolp, may_reject, seq_a, seq_b,
                         &kept, err);
    return SD_OK;
}

/* The orbit at p by Newton at fixed p (orbit_shoot) from the period-start
 * state st. */
static int
shoot_at(cont_ctx *c, const integ_state *st, int N, double p, orbit_result *r, sd_err *err)
{
    int rc;
    if ((rc = ct_slot_model(c, 0, p, err)) != SD_OK)
        return rc;
    orbit_opts o;
    orbit_opts_default(&o);
    o.tol = c->tol;
    return orbit_shoot(&c->m[0], st, N, &o, c->cancel, r, err);
}

/* The grazing at the end of a branch solved, not bisected: the orbit
 * equations G(z, p) = 0 with the grazing condition psi(z, p) = 0, psi the
 * signed distance of the turning point (x' = 0, so the gap's rate is 0
 * there by construction) nearest the boundary of test function tf.  Every
 * trial is a converged orbit at fixed p (Newton on G from the last one), so
 * the iteration is Newton on the augmented system reduced to p: the secant
 * on psi along the branch, psi(p) = psi_p + psi_z dz/dp, with the two
 * latest orbits.  The branch exists only on one side of the grazing (where
 * psi has the last orbit's sign): a trial past it, or without an orbit,
 * becomes the far end of a bracket, and the next trial the secant inside
 * it (regula falsi, Illinois-weighted).  Stops when |psi| < CONT_GRAZE_TOL
 * (the trace's Hermite interpolant errs by about 1e-10 in x*, so a smaller
 * target means nothing), or the bracket is below 1e-14 of p, or after 40
 * trials.  *last, *plo and *psi_lo are updated to the best orbit. */
static int
graze_solve(cont_ctx *c, cont_branch *b, int tf, double pa, double psi_a, orbit_result *last,
            double *plo, double *psi_lo, double *phi, int *trials, sd_err *err)
{
    double p1 = pa, f1 = psi_a;          /* the older orbit of the secant */
    double far = *phi, ffar = NAN;       /* beyond: no orbit, or psi of the other sign */
    int keep = 0;                        /* the same end kept twice: Illinois */
    for (int it = 0; it < 40 && !(fabs(*psi_lo) < CONT_GRAZE_TOL); it++) {
        double pn;
        if (isfinite(ffar)) {
            /* regula falsi on the bracket [plo, far] */
            double w = keep >= 2 ? 0.5 : 1.0;
            pn = *plo - *psi_lo * (far - *plo) / (w * ffar - *psi_lo);
        } else if (f1 != *psi_lo && isfinite(f1)) {
            pn = *plo - *psi_lo * (*plo - p1) / (*psi_lo - f1);
        } else {
            pn = 0.5 * (*plo + far);
        }
        /* Inside (plo, far) when far is known; never past it. */
        if (isfinite(far) && !((pn - *plo) * (pn - far) < 0.0))
            pn = 0.5 * (*plo + far);
        if (fabs(pn - *plo) < 1e-14 * fmax(1.0, fabs(*plo)))
            break;
        orbit_result rt;
        int rc = shoot_at(c, &last->st, b->N, pn, &rt, err);
        (*trials)++;
        b->orbits++;
        if (rc == SD_EINTR)
            return rc;
        double ft = rc == SD_OK ? ct_tf_of(&rt, tf) : NAN;
        int near = rc == SD_OK && fmax(fabs(rt.st.x - last->st.x), fabs(rt.st.v - last->st.v))
                                      < 1e-2 * fmax(1.0, fabs(last->st.x));
        if (near && isfinite(ft) && (ft > 0.0) == (*psi_lo > 0.0)) {
            p1 = *plo;
            f1 = *psi_lo;
            *plo = pn;
            *psi_lo = ft;
            *last = rt;
            keep = isfinite(ffar) ? keep + 1 : 0;
        } else {
            /* Past the grazing: the far end of the bracket.  Without an orbit
             * there psi is unknown; take it as the mirror of the near end's
             * (a bisection step) until a trial has one. */
            far = pn;
            ffar = near && isfinite(ft) ? ft : -*psi_lo;
            keep = 0;
        }
    }
    *phi = isfinite(far) ? far : *phi;
    return SD_OK;
}

/* The branch stalled (the step below hmin) at its last point, next to a
 * grazing where the map's derivative is singular (a boundary reached at a
 * vanishing speed: the impact's force, and so the map, varies as a root of
 * the distance).  Natural-parameter steps go on where pseudo-arclength
 * cannot: the orbit at p_last + dir delta (delta growing from 1e-5 of the
 * range) by Newton at fixed p from the last orbit; the change between is
 * located by bisection in p (every trial an orbit at fixed p) on the
 * signed margin, or on the contact sequence, and recorded; the branch goes
 * on from the new orbit.  *jumped 0 when no step converged. */
/* ct_jump found no orbit of the branch just past its last point a (its
 * orbit ra; pfail the first parameter tried without one): the branch ends
 * there.  Its end by bisection on the existence of the orbit (each trial
 * Newton at fixed p from the last orbit), recorded as an event: at a
 * grazing (a margin at 0 there) that is where the turning point touches
 * the boundary, and the branch folds without a smooth turn. */
static int
jump_end(cont_ctx *c, cont_branch *b, const cont_point *a, const orbit_result *ra,
         double pfail, double tolp, sd_err *err)
{
    int rc;
    double plo = a->p, phi = pfail;
    orbit_result last = *ra, rt;
    int trials = 0;
    while (fabs(phi - plo) >= tolp && trials < 60) {
        double pm = 0.5 * (plo + phi);
        rc = shoot_at(c, &last.st, b->N, pm, &rt, err);
        trials++;
        b->orbits++;
        if (rc == SD_EINTR)
            return rc;
        if (rc == SD_OK && fmax(fabs(rt.st.x - last.st.x), fabs(rt.st.v - last.st.v))
                               < 1e-2 * fmax(1.0, fabs(last.st.x))) {
            plo = pm;
            last = rt;
        } else
            phi = pm;
    }
    cont_point ql;
    char sl[CONT_SEQ_MAX];
    ct_point_tests(&last, &ql, sl, sizeof sl);
    int j = fabs(ql.tf[CONT_TF_GRAZE_K]) < fabs(ql.tf[CONT_TF_GRAZE_D]) ? CONT_TF_GRAZE_K
                                                                         : CONT_TF_GRAZE_D;
    cont_event ev;
    memset(&ev, 0, sizeof ev);
    ev.type = fabs(ql.tf[j]) < 1e-3 ? CONT_EV_GRAZE : CONT_EV_FOLD;
    double jump = NAN;
    if (ev.type == CONT_EV_GRAZE) {
        /* Solved: psi to CONT_GRAZE_TOL (graze_solve), from the last
         * orbit and the branch's last point. */
        double psi = ql.tf[j];
        cont_point qa0;
        char s0[CONT_SEQ_MAX];
        ct_point_tests(ra, &qa0, s0, sizeof s0);
        rc = graze_solve(c, b, j, a->p, qa0.tf[j], &last, &plo, &psi, &phi, &trials, err);
        if (rc == SD_EINTR)
            return rc;
        ct_point_tests(&last, &ql, sl, sizeof sl);
        /* What lies past it: the map at the grazing orbit's state, a
         * little beyond (1e-9 of the scale).  A continuous map moves by
         * |dG/dp| dp there; a jump of the map stays finite as dp -> 0. */
        integ_state img;
        double pb = plo + (phi > plo ? 1.0 : -1.0) * 1e-9 * c->pscale;
        if (ct_slot_model(c, 0, pb, err) == SD_OK
            && orbit_map(&c->m[0], &last.sec_st, last.sec, last.sec_st.x, last.sec_st.v,
                         b->N, &img, NULL, NULL, err) == SD_OK)
            jump = fmax(fabs(img.x - last.sec_st.x), fabs(img.v - last.sec_st.v));
    }
    ev.side = j == CONT_TF_GRAZE_K ? MODEL_BACK : MODEL_DRIVE;
    ev.k = b->n - 1;
    ev.located = ev.type == CONT_EV_GRAZE ? fabs(ql.tf[j]) < CONT_GRAZE_TOL
                                          : fabs(phi - plo) < tolp;
    ev.p = plo;
    ev.width = fabs(phi - plo);
    ev.resid = ev.type == CONT_EV_GRAZE ? ql.tf[j] : ql.tf[CONT_TF_FOLD];
    ev.gres = last.resid;
    ev.jump = jump;
    ev.graze_kind = CONT_GK_END;
    ev.trials = trials;
    ct_crit_mu(&last, ev.type == CONT_EV_FOLD ? 1.0 : NAN, &ev.mu_re, &ev.mu_im);
    ev.z[0] = last.sec_st.x;
    ev.z[1] = last.sec_st.v;
    ev.sec = last.sec;
    ev.tmpl = last.sec_st;
    snprintf(ev.seq_before, sizeof ev.seq_before, "%s", sl);
    if (isfinite(jump))
        snprintf(ev.seq_after, sizeof ev.seq_after, "(no orbit past it: the map jumps by "
                 "%.2g across it)", jump);
    else
        snprintf(ev.seq_after, sizeof ev.seq_after, "(no orbit past it)");
    if ((rc = ct_push_event(b, &ev, err)) != SD_OK)
        return rc;
    return SD_OK;
}

/* ct_jump's natural step from the last point a (orbit ra) to the orbit rn
 * at pn: which test changed between them, a margin's sign or else the
 * contact sequence, located by bisection in p (every trial an orbit at
 * fixed p) and recorded as an event; nothing when none changed. */
static int
jump_change(cont_ctx *c, cont_branch *b, const cont_point *a, const orbit_result *ra,
            const orbit_result *rn, double pn, double tolp, sd_err *err)
{
    int rc;
    cont_point qa, qn;
    char sa[CONT_SEQ_MAX], sn[CONT_SEQ_MAX];
    ct_point_tests(ra, &qa, sa, sizeof sa);
    ct_point_tests(rn, &qn, sn, sizeof sn);
    int tf = -1, side = MODEL_DRIVE;
    for (int j = CONT_TF_GRAZE_D; j <= CONT_TF_GRAZE_K; j++)
        if (isfinite(qa.tf[j]) && isfinite(qn.tf[j]) && (qa.tf[j] > 0) != (qn.tf[j] > 0)) {
            tf = j;
            side = j == CONT_TF_GRAZE_K ? MODEL_BACK : MODEL_DRIVE;
        }
    if (tf >= 0 || qa.seq != qn.seq) {
        double plo = a->p, phi = pn, flo = tf >= 0 ? qa.tf[tf] : 0.0;
        orbit_result best = *rn, rt;
        int trials = 0;
        while (fabs(phi - plo) >= tolp && trials < 60) {
            double pm = 0.5 * (plo + phi);
            rc = shoot_at(c, &ra->st, b->N, pm, &rt, err);
            trials++;
            b->orbits++;
            if (rc == SD_EINTR)
                return rc;
            if (rc != SD_OK)
                break;
            cont_point qm;
            char sm[CONT_SEQ_MAX];
            ct_point_tests(&rt, &qm, sm, sizeof sm);
            int same = tf >= 0 ? (qm.tf[tf] > 0) == (flo > 0) : qm.seq == qa.seq;
            if (same)
                plo = pm;
            else {
                phi = pm;
                best = rt;
            }
        }
        cont_event ev;
        memset(&ev, 0, sizeof ev);
        ev.type = tf >= 0 ? CONT_EV_GRAZE : CONT_EV_SEQ;
        ev.side = side;
        ev.graze_kind = CONT_GK_PERSIST;   /* an orbit of it was found past it */
        ev.jump = NAN;
        ev.k = b->n - 1;
        ev.located = fabs(phi - plo) < tolp;
        ev.p = phi;
        ev.width = fabs(phi - plo);
        ev.resid = tf >= 0 ? ct_tf_of(&best, tf) : NAN;
        ev.trials = trials;
        ev.mu_re = best.mu_re[0];
        ev.mu_im = best.mu_im[0];
        ev.z[0] = best.sec_st.x;
        ev.z[1] = best.sec_st.v;
        ev.sec = best.sec;
        ev.tmpl = best.sec_st;
        if (!ev.located)
            snprintf(ev.why, sizeof ev.why, "the bisection's orbit failed to converge");
        snprintf(ev.seq_before, sizeof ev.seq_before, "%s", sa);
        snprintf(ev.seq_after, sizeof ev.seq_after, "%s", sn);
        if ((rc = ct_push_event(b, &ev, err)) != SD_OK)
            return rc;
    }
    return SD_OK;
}

/* The new orbit rn at pn as the branch's next point after a (direction
 * dir in p), at a good section: *jumped 1 when it was pushed. */
static int
jump_next(cont_ctx *c, cont_branch *b, const cont_point *a, orbit_result *rn, double pn,
          double dir, int *jumped, sd_err *err)
{
    int rc;
    int moved;
    if ((rc = ct_reseat(c, rn, pn, 1, &moved, err)) != SD_OK)
        return rc == SD_EINTR ? rc : SD_OK;
    double t[3];
    if ((rc = ct_tangent(c, rn, pn, t, err)) != SD_OK)
        return rc == SD_EINTR ? rc : SD_OK;
    if ((t[2] >= 0) != (dir > 0))
        for (int i = 0; i < 3; i++)
            t[i] = -t[i];
    /* Next to a grazing the tangent's dG/dq (central differences in p) can
     * straddle the change of the map; the secant from the last point, a
     * short natural step away on the same section, is then the better
     * tangent: taken when the two disagree by more than 25 degrees. */
    if (rn->sec == a->sec) {
        double sc[3] = {rn->sec_st.x - a->z[0], rn->sec_st.v - a->z[1], (pn - a->p) / c->pscale};
        double ns = sqrt(ct_dot3(sc, sc));
        if (ns > 0.0) {
            for (int i = 0; i < 3; i++)
                sc[i] /= ns;
            if (ct_dot3(sc, t) < 0.9)
                memcpy(t, sc, sizeof t);
        }
    }
    cont_point q;
    ct_make_point(c, rn, pn, t, 0, &q);
    if ((rc = ct_push_point(b, &q, rn, err)) != SD_OK)
        return rc;
    b->tmpl = rn->sec_st;
    *jumped = 1;
    return SD_OK;
}

int
ct_jump(cont_ctx *c, cont_branch *b, double tolp, int *jumped, sd_err *err)
{
    const cont_point a = b->pt[b->n - 1];
    orbit_result ra, rn;
    int rc;
    *jumped = 0;
    rc = ct_analyse_at(c, &b->tmpl, a.sec, b->N, a.z, a.p, &ra, err);
    if (rc == CONT_ESECTION)
        rc = ct_analyse(c, &b->tmpl, a.sec, b->N, a.z, a.p, &ra, err);
    if (rc != SD_OK)
        return rc == SD_EINTR ? rc : SD_OK;
    double dir = a.t[2] >= 0 ? 1.0 : -1.0, pn = a.p, pfail = NAN;
    int found = 0;
    /* A near orbit: within 1e-2 of the last, as the branch moves little
     * over these steps (a far one belongs to another branch). */
    for (double f = 1e-6; f <= 1.1e-3 && !found; f *= 4.0) {
        pn = a.p + dir * f * c->pscale;
        if (pn > b->phi || pn < b->plo)
            break;
        rc = shoot_at(c, &ra.st, b->N, pn, &rn, err);
        b->orbits++;
        if (rc == SD_EINTR)
            return rc;
        found = rc == SD_OK && fmax(fabs(rn.st.x - ra.st.x), fabs(rn.st.v - ra.st.v))
                                   < 1e-2 * fmax(1.0, fabs(ra.st.x));
        if (!found && isnan(pfail))
            pfail = pn;
    }
    if (!found) {
        if (isnan(pfail))
            return SD_OK;
        rc = jump_end(c, b, &a, &ra, pfail, tolp, err);
        if (rc == SD_OK)
            *jumped = -1;
        return rc;
    }
    if ((rc = jump_change(c, b, &a, &ra, &rn, pn, tolp, err)) != SD_OK)
        return rc;
    return jump_next(c, b, &a, &rn, pn, dir, jumped, err);
}

