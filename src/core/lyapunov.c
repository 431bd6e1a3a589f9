/* lyapunov.c - top Lyapunov exponent, Benettin and variational (see lyapunov.h). */
#include <config.h>
#include "lyapunov.h"

#include <math.h>
#include <string.h>

/* The Benettin copies may be compared at a step end: same mode and the
 * same pulses, and neither inside an impact episode unless `inside` (the
 * fallback after a whole period of waiting, MODEL.md gives no rule for an
 * orbit that is always in an impact, e.g. D = 0 with impacts on). */
static int
comparable(const integ_state *a, const integ_state *b, int inside)
{
    return a->mode == b->mode && a->npulse == b->npulse
           && (inside || !integ_mode_is_impact(a->mode));
}

/* Distance of b from a over x, x' and the pulse states. */
static double
distance(const integ_state *a, const integ_state *b)
{
    double s = (b->x - a->x) * (b->x - a->x) + (b->v - a->v) * (b->v - a->v);
    for (int p = 0; p < a->npulse; p++) {
        double dd = b->pulse[p].d - a->pulse[p].d, dv = b->pulse[p].dv - a->pulse[p].dv;
        s += dd * dd + dv * dv;
    }
    return sqrt(s);
}

static void
rescale(const integ_state *a, integ_state *b, double f)
{
    b->x = a->x + f * (b->x - a->x);
    b->v = a->v + f * (b->v - a->v);
    for (int p = 0; p < a->npulse; p++) {
        b->pulse[p].d = a->pulse[p].d + f * (b->pulse[p].d - a->pulse[p].d);
        b->pulse[p].dv = a->pulse[p].dv + f * (b->pulse[p].dv - a->pulse[p].dv);
    }
}

int
lyap_benettin(const model *m, const integ_state *start, int64_t n, double d0,
              const sd_cancel *cancel, lyap_result *res, sd_err *err)
{
    integ_ws ws;
    integ_state a = *start, b;
    int rc = SD_OK, have_b = 0, due = 0, wait = 0;
    double sum = 0.0, tau_start = 0.0, tau_last = 0.0;
    memset(res, 0, sizeof *res);
    if (n <= 0)
        return sd_err_set(err, SD_EINVAL, "the exponent needs at least one period");
    if (!(d0 > 0.0))
        d0 = LYAP_D0;
    integ_ws_init(&ws);
    if ((rc = integ_ws_setup(&ws, m->method, m->tol, err)) != SD_OK)
        return rc;
    for (int64_t k = 0; k < n && rc == SD_OK; k++) {
        if (SD_CANCELLED(cancel)) {
            rc = sd_err_set(err, SD_EINTR, "interrupted after %lld of %lld periods",
                            (long long)k, (long long)n);
            break;
        }
        for (int i = 0; i < m->nivl; i++) {
            if (!have_b && (!integ_mode_is_impact(a.mode) || wait > m->nivl)) {
                /* Start the perturbed copy where the fiducial one is not
                 * inside an impact (after a period of waiting: anywhere).
                 * It copies the mode, episode and pulses; if the kick moves
                 * it across a boundary, the integrator resolves its mode
                 * at the first step. */
                b = a;
                b.x += d0 * M_SQRT1_2;
                b.v += d0 * M_SQRT1_2;
                have_b = 1;
                tau_start = tau_last = integ_tau(&a, m) + m->ivl[i].u0;
            } else if (!have_b) {
                wait++;
            }
            if ((rc = integ_interval(&ws, m, &a, i, NULL, err)) != SD_OK)
                break;
            if (have_b && (rc = integ_interval(&ws, m, &b, i, NULL, err)) != SD_OK)
                break;
            if (have_b && i == m->nivl - 1 && !due) {
                due = 1;
                wait = 0;
            }
            if (!due)
                continue;
            if (!comparable(&a, &b, wait > m->nivl)) {
                wait++;
                continue;
            }
            double d = distance(&a, &b);
            if (!(d > 0.0) || !isfinite(d)) {
                rc = sd_err_set(err, SD_EFAILED, "Benettin copies at distance %g", d);
                break;
            }
            sum += log(d / d0);
            rescale(&a, &b, d0 / d);
            res->renorms++;
            if (i != m->nivl - 1)
                res->delayed++;
            if (integ_mode_is_impact(a.mode))
                res->inside++;
            /* The time of this step end (the start of the new period when
             * i closed the period). */
            tau_last = i == m->nivl - 1 ? integ_tau(&a, m)
                                        : integ_tau(&a, m) + m->ivl[i].u0 + m->ivl[i].h;
            due = 0;
            wait = 0;
        }
        if (rc == SD_OK)
            res->periods++;
    }
    res->tau = tau_last - tau_start;
    res->lambda = res->tau > 0.0 ? sum / res->tau : 0.0;
    integ_ws_free(&ws);
    if (rc == SD_OK && res->renorms == 0)
        rc = sd_err_set(err, SD_EFAILED, "the two copies were never in the same mode at a "
                        "step end; no exponent");
    return rc;
}

int
lyap_variational(const model *m, const integ_state *start, int64_t n,
                 const sd_cancel *cancel, lyap_result *res, sd_err *err)
{
    integ_ws ws;
    integ_state a = *start;
    double w[2] = {M_SQRT1_2, M_SQRT1_2}, sum = 0.0;
    int rc = SD_OK;
    memset(res, 0, sizeof *res);
    if (m->impacts != SD_IMPACTS_OFF)
        return sd_err_set(err, SD_EINVAL, "the variational exponent needs impacts off "
                          "(use the two-trajectory method with impacts)");
    if (n <= 0)
        return sd_err_set(err, SD_EINVAL, "the exponent needs at least one period");
    integ_ws_init(&ws);
    for (int64_t k = 0; k < n; k++) {
        if (SD_CANCELLED(cancel)) {
            rc = sd_err_set(err, SD_EINTR, "interrupted after %lld of %lld periods",
                            (long long)k, (long long)n);
            break;
        }
        for (int i = 0; i < m->nivl && rc == SD_OK; i++)
            rc = integ_interval(&ws, m, &a, i, w, err);
        if (rc != SD_OK)
            break;
        double nw = hypot(w[0], w[1]);
        if (!(nw > 0.0) || !isfinite(nw)) {
            rc = sd_err_set(err, SD_EFAILED, "tangent vector of norm %g", nw);
            break;
        }
        sum += log(nw);
        w[0] /= nw;
        w[1] /= nw;
        res->periods++;
        res->renorms++;
    }
    res->tau = (double)res->periods * m->T;
    res->lambda = res->tau > 0.0 ? sum / res->tau : 0.0;
    integ_ws_free(&ws);
    return rc;
}
