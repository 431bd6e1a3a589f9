/* period.c - period detection, classification and transient length (see period.h). */
#include <config.h>
#include "period.h"

#include <math.h>

static double
pdist(const traj_point *a, const traj_point *b)
{
    double dx = fabs(a->x - b->x), dv = fabs(a->v - b->v);
    double d = dx > dv ? dx : dv;
    return isnan(d) ? HUGE_VAL : d;
}

double
period_tol_abs(const model *m)
{
    return m->period_tol * (m->D > 0.0 ? m->D : 1.0);
}

/* max_m |P_{m+lag} - P_m| over the comparisons [from, to) (m indexes the
 * earlier point). */
static double
lag_max(const traj_point *pts, size_t lag, size_t from, size_t to)
{
    double worst = 0.0;
    for (size_t i = from; i < to; i++) {
        double d = pdist(&pts[i + lag], &pts[i]);
        if (d > worst)
            worst = d;
    }
    return worst;
}

/* Does the residual at `lag` fall systematically across the n points?
 * Its max over the second half of the comparisons is below half the max
 * over the first half (a stationary noise floor gives a ratio near 1; a
 * geometric approach exp(-a m) gives exp(-a h) over h comparisons). */
static int
falls(const traj_point *pts, size_t n, size_t lag, double *r1, double *r2)
{
    size_t ncmp = n - lag, h = ncmp / 2;
    if (h < 2)
        return 0;
    *r1 = lag_max(pts, lag, 0, h);
    *r2 = lag_max(pts, lag, ncmp - h, ncmp);
    return *r1 > 0.0 && *r2 < 0.5 * *r1;
}

/* A slower systematic fall: the maxima over PERIOD_BLOCKS consecutive
 * blocks of the comparisons decrease strictly, the last below 0.8 times
 * the first (stationary noise orders 8 block maxima so with probability
 * 1/8! = 2.5e-5).  r1, r2 as for falls(). */
#define PERIOD_BLOCKS 8
static int
falls_slowly(const traj_point *pts, size_t n, size_t lag, double *r1, double *r2)
{
    size_t ncmp = n - lag, b = ncmp / PERIOD_BLOCKS;
    if (b < 2)
        return 0;
    double prev = HUGE_VAL, first = 0.0, last = 0.0;
    for (size_t k = 0; k < PERIOD_BLOCKS; k++) {
        double r = lag_max(pts, lag, k * b, (k + 1) * b);
        if (!(r < prev))
            return 0;
        if (k == 0)
            first = r;
        last = prev = r;
    }
    if (!(last < 0.8 * first))
        return 0;
    *r1 = lag_max(pts, lag, 0, ncmp / 2);
    *r2 = lag_max(pts, lag, ncmp - ncmp / 2, ncmp);
    return *r1 > 0.0 && *r2 < *r1;
}

/* Is the candidate p still converging (see period.h)?  1 with the lag and
 * the halves' maxima filled in. */
static int
converging(const traj_point *pts, size_t n, int p, double tol, period_fit *f)
{
    double r1, r2;
    for (int d = 1; d < p; d++)
        if (p % d == 0 && falls(pts, n, (size_t)d, &r1, &r2)) {
            f->toward = d;
            f->r_first = r1;
            f->r_last = r2;
            return 1;
        }
    if (falls(pts, n, (size_t)p, &r1, &r2) || falls_slowly(pts, n, (size_t)p, &r1, &r2)) {
        /* Decay per period between the halves' centres, h comparisons
         * apart, and the geometric remainder of the lag-p sequence. */
        size_t h = (n - (size_t)p) / 2;
        double rho_p = pow(r2 / r1, (double)p / (double)h);
        if (r2 / (1.0 - rho_p) >= tol) {
            f->toward = p;
            f->r_first = r1;
            f->r_last = r2;
            return 1;
        }
    }
    return 0;
}

void
period_fit_points(const traj_point *pts, size_t n, int pmax, double tol, period_fit *f)
{
    double best = HUGE_VAL;
    f->p = 0;
    f->resid = HUGE_VAL;
    f->resid2 = NAN;
    f->cand = f->toward = f->converging = 0;
    f->r_first = f->r_last = NAN;
    if (pmax > PERIOD_PMAX)
        pmax = PERIOD_PMAX;
    for (int p = 1; p <= pmax && (size_t)(2 * p) <= n; p++) {
        double worst = lag_max(pts, (size_t)p, 0, n - (size_t)p);
        if (worst < best)
            best = worst;
        if (!(worst < tol))
            continue;
        /* A candidate: the recurrence must hold at 2p too, and nothing
         * may still be converging. */
        double w2 = (size_t)(3 * p) <= n ? lag_max(pts, (size_t)(2 * p), 0, n - (size_t)(2 * p))
                                         : NAN;
        int conv = converging(pts, n, p, tol, f);
        if (!conv && !(w2 >= tol)) {
            f->p = p;
            f->resid = worst;
            f->resid2 = w2;
            return;
        }
        if (conv) {
            f->cand = p;
            f->resid = worst;
            f->resid2 = w2;
            f->converging = 1;
            return;
        }
        /* Fails at 2p without a trend: not a clean recurrence; go on. */
    }
    f->resid = best;
}

int
period_detect(const traj_point *pts, size_t n, int pmax, double tol, double *resid)
{
    period_fit f;
    period_fit_points(pts, n, pmax, tol, &f);
    if (resid != NULL)
        *resid = f.resid;
    return f.p;
}

int64_t
period_transient(const traj_point *pts, size_t n, int p, double tol, int window)
{
    if (p <= 0 || (size_t)p >= n)
        return -1;
    /* Scan back from the end for the last comparison that fails. */
    size_t ncmp = n - (size_t)p, i = ncmp;
    while (i > 0 && pdist(&pts[i - 1 + (size_t)p], &pts[i - 1]) < tol)
        i--;
    if (ncmp - i < (size_t)(window > 0 ? window : 1))
        return -1;
    return (int64_t)i;
}

int
period_classify(int p, int have_lambda, double lambda, double lyap_tol)
{
    if (p > 0)
        return PERIOD_PERIODIC;
    if (!have_lambda || !isfinite(lambda))
        return PERIOD_NONE;
    if (lambda > lyap_tol)
        return PERIOD_CHAOS;
    if (fabs(lambda) <= lyap_tol)
        return PERIOD_QUASI;
    return PERIOD_NONE;
}

const char *
period_class_name(int cls)
{
    switch (cls) {
    case PERIOD_PERIODIC: return "periodic";
    case PERIOD_QUASI: return "quasi-periodic";
    case PERIOD_CHAOS: return "chaos";
    case PERIOD_CONVERGING: return "converging";
    default: return "unresolved";
    }
}

int
period_analyse(const traj *t, const model *m, period_info *out, sd_err *err)
{
    size_t n = traj_npoints(t), keep = m->keep > 0 ? (size_t)m->keep : n;
    const traj_point *pts = traj_points(t);
    out->p = 0;
    out->resid = HUGE_VAL;
    out->tol = period_tol_abs(m);
    out->npts = 0;
    out->transient = -1;
    period_fit_points(pts, 0, 0, out->tol, &out->fit);
    if (n == 0)
        return sd_err_set(err, SD_EINVAL, "0 Poincare points: run the trajectory first");
    if (n < 2)   /* after `run 1`: a trajectory exists, it is only too short */
        return sd_err_set(err, SD_EINVAL, "1 Poincare point: the period needs at least 2; "
                                          "run more periods");
    if (keep > n)
        keep = n;
    out->npts = keep;
    period_fit_points(pts + (n - keep), keep, PERIOD_PMAX, out->tol, &out->fit);
    out->p = out->fit.p;
    out->resid = out->fit.resid;
    if (out->p > 0) {
        int64_t i = period_transient(pts, n, out->p, out->tol, PERIOD_WINDOW);
        out->transient = i >= 0 ? pts[i].m : -1;
    }
    return SD_OK;
}

/* Scaled distance of (x, v) to the nearest of the n points r. */
static double
settle_dist(double x, double v, const traj_point *r, size_t n, double ax, double av)
{
    double best = HUGE_VAL;
    for (size_t j = 0; j < n; j++) {
        double dx = fabs(x - r[j].x) / ax, dv = fabs(v - r[j].v) / av;
        double d = dx > dv ? dx : dv;
        if (d < best)
            best = d;
    }
    return best;
}

int
period_settle(const traj *t, const model *m, double band, period_settle_info *out,
              sd_err *err)
{
    size_t n = traj_npoints(t), keep = m->keep > 0 ? (size_t)m->keep : n;
    const traj_point *pts = traj_points(t);
    out->m = -1;
    out->band = band;
    out->ax = out->av = 0.0;
    out->dlast = HUGE_VAL;
    out->nref = keep < n / 2 ? keep : n / 2;
    if (!(band > 0.0) || !isfinite(band))
        return sd_err_set(err, SD_EINVAL, "the settling band %g is not positive", band);
    if (out->nref < 2)
        return sd_err_set(err, SD_EINVAL, "%zu Poincare point%s: steady state needs at least 4 "
                          "(a reference window and the points before it); run more periods",
                          n, n == 1 ? "" : "s");
    /* The motion's extents over the window, from the history ring (which
     * holds the last keep periods). */
    size_t nh = traj_hist_count(t);
    if (nh == 0)
        return sd_err_set(err, SD_EINVAL, "no time history to measure the attractor's size");
    double tau1 = traj_hist_at(t, nh - 1)->tau, tau0 = tau1 - (double)out->nref * m->T;
    double xlo = HUGE_VAL, xhi = -HUGE_VAL, vlo = HUGE_VAL, vhi = -HUGE_VAL;
    for (size_t i = 0; i < nh; i++) {
        const integ_sample *q = traj_hist_at(t, i);
        if (q->tau < tau0 - 1e-9 * m->T)
            continue;
        xlo = q->x < xlo ? q->x : xlo;
        xhi = q->x > xhi ? q->x : xhi;
        vlo = q->v < vlo ? q->v : vlo;
        vhi = q->v > vhi ? q->v : vhi;
    }
    out->ax = xhi - xlo;
    out->av = vhi - vlo;
    if (!(out->ax > 0.0) || !(out->av > 0.0))
        return sd_err_set(err, SD_EINVAL, "the motion has no extent in its window (a "
                          "fixed point): steady state is not defined by its size");
    const traj_point *ref = pts + (n - out->nref);
    size_t i = n - out->nref;
    out->dlast = settle_dist(pts[i - 1].x, pts[i - 1].v, ref, out->nref, out->ax, out->av);
    if (!(out->dlast <= band))
        return SD_OK;
    while (i > 0 && settle_dist(pts[i - 1].x, pts[i - 1].v, ref, out->nref, out->ax, out->av)
                        <= band)
        i--;
    out->m = pts[i].m;
    return SD_OK;
}
