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
    return m->tol * (m->D > 0.0 ? m->D : 1.0);
}

int
period_detect(const traj_point *pts, size_t n, int pmax, double tol, double *resid)
{
    double best = HUGE_VAL;
    if (pmax > PERIOD_PMAX)
        pmax = PERIOD_PMAX;
    for (int p = 1; p <= pmax && (size_t)(2 * p) <= n; p++) {
        double worst = 0.0;
        for (size_t i = 0; i + (size_t)p < n; i++) {
            double d = pdist(&pts[i + (size_t)p], &pts[i]);
            if (d > worst)
                worst = d;
        }
        if (worst < tol) {
            if (resid != NULL)
                *resid = worst;
            return p;
        }
        if (worst < best)
            best = worst;
    }
    if (resid != NULL)
        *resid = best;
    return 0;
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
    if (n < 2)
        return sd_err_set(err, SD_EINVAL, "%zu Poincare points: run the trajectory first", n);
    if (keep > n)
        keep = n;
    out->npts = keep;
    out->p = period_detect(pts + (n - keep), keep, PERIOD_PMAX, out->tol, &out->resid);
    if (out->p > 0) {
        int64_t i = period_transient(pts, n, out->p, out->tol, PERIOD_WINDOW);
        out->transient = i >= 0 ? pts[i].m : -1;
    }
    return SD_OK;
}
