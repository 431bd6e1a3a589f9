/* lyapunov.c - top Lyapunov exponent, Benettin and variational (see lyapunov.h). */
#include <config.h>
#include "lyapunov.h"

#include <math.h>
#include <string.h>

int
lyap_method_for(int asked, int method, int impacts, int *unreliable)
{
    int adaptive = method != SD_METHOD_RK4, m = asked;
    if (asked == LYAP_BENETTIN && adaptive && impacts != SD_IMPACTS_FULL)
        m = LYAP_VARIATIONAL;
    if (unreliable != NULL)
        *unreliable = m == LYAP_BENETTIN && adaptive;
    return m;
}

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

/* Batch means: the log growth and the time of each of LYAP_NBATCH
 * consecutive batches of the n periods. */
typedef struct batches {
    double sum[LYAP_NBATCH], tau[LYAP_NBATCH];
} batches;

static void
batch_add(batches *b, int64_t k, int64_t n, double lg, double dt)
{
    int i = (int)(k * LYAP_NBATCH / (n > 0 ? n : 1));
    if (i >= LYAP_NBATCH)
        i = LYAP_NBATCH - 1;
    b->sum[i] += lg;
    b->tau[i] += dt;
}

/* se = sd of the batch exponents / sqrt(batches with time). */
static void
batch_se(const batches *b, lyap_result *res)
{
    double mean = 0.0, ss = 0.0, x[LYAP_NBATCH];
    int nb = 0;
    for (int i = 0; i < LYAP_NBATCH; i++)
        if (b->tau[i] > 0.0)
            x[nb++] = b->sum[i] / b->tau[i];
    res->nbatch = nb;
    res->se = NAN;
    if (nb < 2)
        return;
    for (int i = 0; i < nb; i++)
        mean += x[i] / nb;
    for (int i = 0; i < nb; i++)
        ss += (x[i] - mean) * (x[i] - mean);
    res->se = sqrt(ss / (nb - 1) / nb);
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
              const sd_cancel *cancel, sd_progress *progress, lyap_result *res,
              sd_err *err)
{
    integ_ws ws;
    integ_state a = *start, b;
    int rc = SD_OK, have_b = 0, due = 0, wait = 0;
    double sum = 0.0, tau_start = 0.0, tau_last = 0.0;
    batches bt;
    memset(res, 0, sizeof *res);
    memset(&bt, 0, sizeof bt);
    res->se = NAN;
    if (n <= 0)
        return sd_err_set(err, SD_EINVAL, "the exponent needs at least one period");
    if (!(d0 > 0.0))
        d0 = LYAP_D0;
    integ_ws_init(&ws);
    ws.no_peaks = 1;   /* only the distance or the tangent is read */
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
            /* Until the period ends nothing is read from a pair of copies
             * that is not due: both run to the end of the period at once. */
            const int iend = have_b && !due ? m->nivl : i + 1;
            if ((rc = integ_intervals(&ws, m, &a, i, iend, err)) != SD_OK)
                break;
            if (have_b && (rc = integ_intervals(&ws, m, &b, i, iend, err)) != SD_OK)
                break;
            i = iend - 1;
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
            double tau_prev = tau_last;
            res->renorms++;
            if (i != m->nivl - 1)
                res->delayed++;
            if (integ_mode_is_impact(a.mode))
                res->inside++;
            /* The time of this step end (the start of the new period when
             * i closed the period). */
            tau_last = i == m->nivl - 1 ? integ_tau(&a, m)
                                        : integ_tau(&a, m) + m->ivl[i].u0 + m->ivl[i].h;
            batch_add(&bt, k, n, log(d / d0), tau_last - tau_prev);
            due = 0;
            wait = 0;
        }
        if (rc == SD_OK) {
            res->periods++;
            sd_progress_add(progress, 1);
        }
    }
    res->tau = tau_last - tau_start;
    res->lambda = res->tau > 0.0 ? sum / res->tau : 0.0;
    batch_se(&bt, res);
    integ_ws_free(&ws);
    if (rc == SD_OK && res->renorms == 0)
        rc = sd_err_set(err, SD_EFAILED, "the two copies were never in the same mode at a "
                        "step end; no exponent");
    return rc;
}

int
lyap_variational(const model *m, const integ_state *start, int64_t n,
                 const sd_cancel *cancel, sd_progress *progress, lyap_result *res,
                 sd_err *err)
{
    integ_ws ws;
    integ_state a = *start;
    double w[INTEG_TAN] = {M_SQRT1_2, M_SQRT1_2, 0.0, 0.0}, sum = 0.0;
    int rc = SD_OK;
    batches bt;
    memset(res, 0, sizeof *res);
    memset(&bt, 0, sizeof bt);
    res->se = NAN;
    if (m->impacts == SD_IMPACTS_FULL)
        return sd_err_set(err, SD_EINVAL, "the variational exponent needs no switching-impact "
                          "pulses (impacts off or boundary; use the two-trajectory method with "
                          "impacts full)");
    if (n <= 0)
        return sd_err_set(err, SD_EINVAL, "the exponent needs at least one period");
    integ_ws_init(&ws);
    ws.no_peaks = 1;   /* only the distance or the tangent is read */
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
        batch_add(&bt, k, n, log(nw), m->T);
        w[0] /= nw;
        w[1] /= nw;
        w[2] /= nw;   /* the tangent is linear: all of it scales */
        res->periods++;
        res->renorms++;
        sd_progress_add(progress, 1);
    }
    res->tau = (double)res->periods * m->T;
    res->lambda = res->tau > 0.0 ? sum / res->tau : 0.0;
    batch_se(&bt, res);
    integ_ws_free(&ws);
    return rc;
}

void
lyap_eig2(const double M[2][2], double re[2], double im[2])
{
    double tr = M[0][0] + M[1][1];
    double det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
    double disc = tr * tr / 4.0 - det;
    re[0] = re[1] = im[0] = im[1] = 0.0;
    if (disc >= 0.0) {
        /* Real pair; the larger-modulus root without cancellation, the other
         * from the determinant. */
        double r1 = tr / 2.0 + copysign(sqrt(disc), tr);
        re[0] = r1;
        re[1] = r1 != 0.0 ? det / r1 : 0.0;
    } else {
        re[0] = re[1] = tr / 2.0;
        im[0] = sqrt(-disc);
        im[1] = -im[0];
    }
}

int
lyap_monodromy(const model *m, const integ_state *start, int sec, int p, double M[2][2],
               double *ldet, sd_err *err)
{
    integ_ws ws;
    int rc = SD_OK;
    if (m->impacts == SD_IMPACTS_FULL)
        return sd_err_set(err, SD_EINVAL, "the variational monodromy needs no switching-impact "
                          "pulses (impacts off or boundary): their states carry no tangent");
    if (p < 1)
        return sd_err_set(err, SD_EINVAL, "the Floquet multipliers need a period (got %d)", p);
    if (sec < 0 || sec >= m->nivl)
        return sd_err_set(err, SD_EINVAL, "section interval %d outside [0, %d)", sec, m->nivl);
    if (integ_mode_is_impact(start->mode))
        return sd_err_set(err, SD_EINVAL, "the variational monodromy starts outside impact "
                          "episodes (the state of an episode includes its entry)");
    integ_ws_init(&ws);
    ws.no_peaks = 1;   /* only the distance or the tangent is read */
    /* One column of the monodromy per unit tangent, each carried from its
     * own copy of the start state (the copies follow the same orbit) over
     * the intervals sec .. nivl - 1, 0 .. sec - 1 of p periods. */
    for (int c = 0; c < 2 && rc == SD_OK; c++) {
        integ_state a = *start;
        double w[INTEG_TAN] = {c == 0, c == 1, 0.0, 0.0};
        for (int k = 0; k < p && rc == SD_OK; k++)
            for (int j = 0; j < m->nivl && rc == SD_OK; j++)
                rc = integ_interval(&ws, m, &a, (sec + j) % m->nivl, w, err);
        M[0][c] = w[0];
        M[1][c] = w[1];
        if (ldet != NULL)
            *ldet = w[3];
    }
    integ_ws_free(&ws);
    return rc;
}

int
lyap_floquet_of(const model *m, const integ_state *start, int p, lyap_floquet *res,
                sd_err *err)
{
    int rc;
    memset(res, 0, sizeof *res);
    if ((rc = lyap_monodromy(m, start, 0, p, res->M, NULL, err)) != SD_OK)
        return rc;
    lyap_eig2(res->M, res->mu_re, res->mu_im);
    double mod = hypot(res->mu_re[0], res->mu_im[0]);
    if (!(mod > 0.0) || !isfinite(mod))
        return sd_err_set(err, SD_EFAILED, "Floquet multiplier of modulus %g", mod);
    res->p = p;
    res->lambda = log(mod) / (p * m->T);
    return SD_OK;
}
