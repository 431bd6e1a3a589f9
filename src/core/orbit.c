/* orbit.c - Newton shooting for periodic orbits, monodromy, orbit analysis (see orbit.h). */
#include <config.h>
#include "orbit.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "lyapunov.h"

void
orbit_opts_default(orbit_opts *o)
{
    o->tol = ORBIT_TOL;
    o->maxit = ORBIT_MAXIT;
    o->fd_h = ORBIT_FD_H;
    o->jac = ORBIT_JAC_AUTO;
}

/* The start state moved to (x, v): the mode kept while it agrees with x
 * (an impact mode always: sections are chosen outside episodes, so only an
 * unperturbed state on the orbit is in one), else taken from x as
 * integ_state_init does. */
void
orbit_state_at(const model *m, const integ_state *st0, double x, double v, integ_state *st)
{
    *st = *st0;
    st->x = x;
    st->v = v;
    int agrees = st->mode == INTEG_GAP     ? fabs(x) <= m->D
                 : st->mode == INTEG_MESH_D ? x >= m->D
                 : st->mode == INTEG_MESH_K ? x <= -m->D
                                            : 1;
    if (!agrees)
        st->mode = x > m->D ? INTEG_MESH_D : x < -m->D ? INTEG_MESH_K : INTEG_GAP;
}

int
orbit_map(const model *m, const integ_state *st0, int sec, double x, double v, int N,
          integ_state *out, double *pts_x, double *pts_v, sd_err *err)
{
    integ_ws ws;
    int rc;
    if (sec < 0 || sec >= m->nivl)
        return sd_err_set(err, SD_EINVAL, "section interval %d outside [0, %d)", sec, m->nivl);
    integ_ws_init(&ws);
    ws.no_peaks = 1;   /* only the state is read */
    if ((rc = integ_ws_setup(&ws, m->method, m->tol, err)) != SD_OK)
        return rc;
    orbit_state_at(m, st0, x, v, out);
    for (int k = 0; k < N && rc == SD_OK; k++) {
        if (pts_x != NULL)
            pts_x[k] = out->x;
        if (pts_v != NULL)
            pts_v[k] = out->v;
        /* At the period start one integ_period, the doubles of `run`;
         * from a later section the rest of the period and its beginning. */
        if (sec == 0)
            rc = integ_period(&ws, m, out, err);
        else if ((rc = integ_intervals(&ws, m, out, sec, m->nivl, err)) == SD_OK)
            rc = integ_intervals(&ws, m, out, 0, sec, err);
    }
    integ_ws_free(&ws);
    return rc;
}

int
orbit_monodromy(const model *m, const integ_state *st, int sec, int N, int jac, double fd_h,
                double M[2][2], sd_err *err)
{
    int rc;
    if (jac == ORBIT_JAC_VAR)
        return lyap_monodromy(m, st, sec, N, M, NULL, err);
    if (!(fd_h > 0.0))
        fd_h = ORBIT_FD_H;
    /* Central differences: the error is O(h^2) from the map's third
     * derivative plus (the map's noise)/h; the noise is rounding and the
     * event location (INTEG_TLOC in tau, a jump of x'' times 1e-13 in x'),
     * so h = 1e-5 keeps both near 1e-8 on smooth pieces of the map. */
    for (int c = 0; c < 2; c++) {
        double z[2] = {st->x, st->v};
        double h = fd_h * (fabs(z[c]) > 1.0 ? fabs(z[c]) : 1.0);
        integ_state a, b;
        double zp[2] = {z[0], z[1]}, zm[2] = {z[0], z[1]};
        zp[c] += h;
        zm[c] -= h;
        if ((rc = orbit_map(m, st, sec, zp[0], zp[1], N, &a, NULL, NULL, err)) != SD_OK
            || (rc = orbit_map(m, st, sec, zm[0], zm[1], N, &b, NULL, NULL, err)) != SD_OK)
            return rc;
        /* The actual step (zp - zm is not exactly 2h in floating point). */
        double dd = zp[c] - zm[c];
        M[0][c] = (a.x - b.x) / dd;
        M[1][c] = (a.v - b.v) / dd;
    }
    return SD_OK;
}

int
orbit_jac_auto(const model *m)
{
    return m->impacts == SD_IMPACTS_FULL ? ORBIT_JAC_FD : ORBIT_JAC_VAR;
}

static double
maxabs2(double a, double b)
{
    a = fabs(a);
    b = fabs(b);
    return isnan(a) || isnan(b) ? HUGE_VAL : a > b ? a : b;
}

/* ===== The trace of the orbit ===== */

typedef struct trace_ctx {
    orbit_result *res;
} trace_ctx;

/* Crossings of the boundaries and their speeds, from the events. */
static void
trace_sink(void *ctx, const integ_event *e)
{
    orbit_result *r = ((trace_ctx *)ctx)->res;
    if (e->type != INTEG_EV_CONTACT && e->type != INTEG_EV_SEPARATE
        && e->type != INTEG_EV_IMPACT && e->type != INTEG_EV_BOUNCE)
        return;
    int j = e->side == MODEL_BACK ? MODEL_BACK : MODEL_DRIVE;
    r->ncross[j]++;
    if (fabs(e->v) < r->graze_speed[j])
        r->graze_speed[j] = fabs(e->v);
}

/* Samples of the ring appended to the growing array. */
static int
drain(integ_ring *ring, uint64_t *seen, integ_sample **buf, size_t *n, size_t *cap,
      sd_err *err)
{
    uint64_t fresh = ring->total - *seen;
    if (fresh > ring->count)
        return sd_err_set(err, SD_EFAILED, "%llu samples in one period overflow the "
                          "trace", (unsigned long long)fresh);
    if (*n + fresh > *cap) {
        size_t nc = *cap ? *cap : 4096;
        while (nc < *n + fresh)
            nc *= 2;
        integ_sample *nb = realloc(*buf, nc * sizeof *nb);
        if (nb == NULL)
            return sd_err_set(err, SD_ENOMEM, "no memory for %zu samples", nc);
        *buf = nb;
        *cap = nc;
    }
    for (size_t i = ring->count - (size_t)fresh; i < ring->count; i++)
        (*buf)[(*n)++] = *integ_ring_at(ring, i);
    *seen = ring->total;
    return SD_OK;
}

/* x at the turning point of the cubic Hermite interpolant through (xa, va)
 * and (xb, vb) over dt: the root of its derivative in [0, 1] nearest s0
 * (the linear estimate; s0 itself when the quadratic has none there). */
static double
hermite_turn(double xa, double va, double xb, double vb, double dt, double s0)
{
    double A = 6.0 * (xa - xb) + 3.0 * dt * (va + vb);
    double B = 6.0 * (xb - xa) - dt * (4.0 * va + 2.0 * vb);
    double C = dt * va, s = s0;
    if (fabs(A) > 1e-300) {
        double disc = B * B - 4.0 * A * C;
        if (disc >= 0.0) {
            double q = -0.5 * (B + copysign(sqrt(disc), B));
            double r1 = q / A, r2 = q != 0.0 ? C / q : r1;
            double best = HUGE_VAL;
            for (int k = 0; k < 2; k++) {
                double r = k ? r2 : r1;
                if (r >= 0.0 && r <= 1.0 && fabs(r - s0) < best) {
                    best = fabs(r - s0);
                    s = r;
                }
            }
        }
    } else if (B != 0.0 && -C / B >= 0.0 && -C / B <= 1.0) {
        s = -C / B;
    }
    double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * xa + (s3 - 2 * s2 + s) * dt * va + (-2 * s3 + 3 * s2) * xb
           + (s3 - s2) * dt * vb;
}

/* Segments from the samples' modes, and the turning points' distances to
 * the boundaries.  A turning point between samples a and b (x' changes
 * sign) is placed where the linear interpolant of x' vanishes and x there
 * from the trapezoid rule, x_a + x'_a t/2: the error is O(dt^3 x'''), about
 * 1e-8 at 2048 steps per period. */
static void
analyse(const model *m, const integ_sample *s, size_t n, double tau0, int mode0,
        orbit_result *r)
{
    int mode = mode0;
    r->nseg = r->nseg_total = 0;
    double t0 = 0.0;
    for (size_t i = 0; i <= n; i++) {
        int mi = i < n ? s[i].mode : -1;
        double ti = i < n ? s[i].tau - tau0 : (double)r->N * m->T;
        if (mi == mode)
            continue;
        if (r->nseg < ORBIT_SEG_MAX) {
            r->seg[r->nseg].mode = mode;
            r->seg[r->nseg].t0 = t0;
            r->seg[r->nseg].t1 = ti;
            r->nseg++;
        }
        r->nseg_total++;
        mode = mi;
        t0 = ti;
    }
    for (size_t i = 0; i + 1 < n; i++) {
        const integ_sample *a = &s[i], *b = &s[i + 1];
        double dt = b->tau - a->tau;
        if (!(dt > 0.0) || a->v == b->v || !(a->v * b->v < 0.0 || b->v == 0.0))
            continue;
        double t = dt * a->v / (a->v - b->v);
        double xs = a->x + 0.5 * a->v * t;
        double dd = fabs(xs - m->D), dk = fabs(xs + m->D);
        if (dd < r->graze_dist[MODEL_DRIVE])
            r->graze_dist[MODEL_DRIVE] = dd;
        if (dk < r->graze_dist[MODEL_BACK])
            r->graze_dist[MODEL_BACK] = dk;
        /* The signed margin from the cubic Hermite interpolant of x
         * through (x, x') at both samples, whose error is O(dt^4 x''''),
         * far below the trapezoid's: it is the test function that
         * continuation drives to 0, and its error moves the located
         * grazing.  Its derivative is a quadratic in s = t/dt. */
        double xh = hermite_turn(a->x, a->v, b->x, b->v, dt, t / dt);
        if (fabs(m->D - xh) < fabs(r->graze_sdist[MODEL_DRIVE]))
            r->graze_sdist[MODEL_DRIVE] = m->D - xh;
        if (fabs(xh + m->D) < fabs(r->graze_sdist[MODEL_BACK]))
            r->graze_sdist[MODEL_BACK] = xh + m->D;
    }
}

int
orbit_trace(const model *m, const integ_state *st, int N, orbit_result *res,
            integ_sample **out, size_t *nout, sd_err *err)
{
    integ_ws ws;
    integ_ring ring;
    trace_ctx tc = {res};
    integ_state a = *st;
    integ_sample *buf = NULL;
    size_t n = 0, cap = 0;
    uint64_t seen = 0;
    int rc;
    *out = NULL;
    *nout = 0;
    memset(&ring, 0, sizeof ring);
    ring.cap = 8 * ((size_t)m->nivl + 1024);
    if ((ring.buf = malloc(ring.cap * sizeof *ring.buf)) == NULL)
        return sd_err_set(err, SD_ENOMEM, "no memory for the trace");
    integ_ws_init(&ws);
    if ((rc = integ_ws_setup(&ws, m->method, m->tol, err)) != SD_OK) {
        free(ring.buf);
        return rc;
    }
    integ_ws_clear_counters(&ws);
    ws.ring = &ring;
    ws.sink = trace_sink;
    ws.sink_ctx = &tc;
    for (int j = 0; j < 2; j++) {
        res->graze_dist[j] = res->graze_speed[j] = res->graze_sdist[j] = HUGE_VAL;
        res->ncross[j] = 0;
    }
    const double tau0 = integ_tau(st, m);
    /* The start as the first sample, so that the trace covers [0, N T]. */
    {
        model_stage s0 = m->ivl[0].s[0];
        integ_sample *f = &ring.buf[0];
        f->tau = tau0;
        f->x = a.x;
        f->v = a.v;
        f->P = integ_force(m, &a, &s0);
        f->k = integ_mode_side(a.mode) == MODEL_BACK ? s0.kk : s0.kd;
        f->mode = a.mode;
        ring.head = 1;
        ring.count = 1;
        ring.total = 1;
    }
    for (int k = 0; k < N && rc == SD_OK; k++) {
        rc = integ_period(&ws, m, &a, err);
        if (rc == SD_OK)
            rc = drain(&ring, &seen, &buf, &n, &cap, err);
    }
    if (rc == SD_OK && n == 0)
        rc = drain(&ring, &seen, &buf, &n, &cap, err);
    res->pmax = ws.pmax;
    res->pmin = ws.pmin;
    integ_ws_free(&ws);
    free(ring.buf);
    if (rc != SD_OK) {
        free(buf);
        return rc;
    }
    analyse(m, buf, n, tau0, st->mode, res);
    *out = buf;
    *nout = n;
    return SD_OK;
}

/* ===== Shooting ===== */

/* The section: the first interval start from st (at a period start) where
 * the state is outside an impact episode and carries no pulses, found by
 * following the trajectory over at most N periods; *sec its interval index
 * and *a the state there. */
static int
find_section(const model *m, const integ_state *st, int N, int *sec, integ_state *a,
             sd_err *err)
{
    integ_ws ws;
    int rc = SD_OK;
    *a = *st;
    *sec = 0;
    if (!integ_mode_is_impact(a->mode) && a->npulse == 0)
        return SD_OK;
    integ_ws_init(&ws);
    ws.no_peaks = 1;
    if ((rc = integ_ws_setup(&ws, m->method, m->tol, err)) != SD_OK)
        return rc;
    for (int64_t k = 0; k < (int64_t)N * m->nivl && rc == SD_OK; k++) {
        int i = (int)(k % m->nivl);
        if ((rc = integ_interval(&ws, m, a, i, NULL, err)) != SD_OK)
            break;
        if (!integ_mode_is_impact(a->mode) && a->npulse == 0) {
            *sec = (i + 1) % m->nivl;
            integ_ws_free(&ws);
            return SD_OK;
        }
    }
    integ_ws_free(&ws);
    if (rc != SD_OK)
        return rc;
    return sd_err_set(err, SD_EINVAL, "the trajectory stays inside impact episodes (or keeps "
                      "switching-impact pulses) at every interval start over %d periods: no "
                      "section for the map of (x, x')", N);
}

int
orbit_shoot(const model *m, const integ_state *start, int N, const orbit_opts *o,
            const sd_cancel *cancel, orbit_result *res, sd_err *err)
{
    orbit_opts d;
    integ_state img, base;
    int rc, sec;
    memset(res, 0, sizeof *res);
    orbit_opts_default(&d);
    if (o != NULL) {
        if (o->tol > 0.0)
            d.tol = o->tol;
        if (o->maxit > 0)
            d.maxit = o->maxit;
        if (o->fd_h > 0.0)
            d.fd_h = o->fd_h;
        d.jac = o->jac;
    }
    if (N < 1 || N > ORBIT_NMAX)
        return sd_err_set(err, SD_EINVAL, "the orbit's period must be 1 to %d (got %d)",
                          ORBIT_NMAX, N);
    if (d.jac == ORBIT_JAC_AUTO)
        d.jac = orbit_jac_auto(m);
    if (d.jac == ORBIT_JAC_VAR && m->impacts == SD_IMPACTS_FULL)
        return sd_err_set(err, SD_EINVAL, "the variational monodromy needs no switching-impact "
                          "pulses (impacts off or boundary); use finite differences");
    if ((rc = find_section(m, start, N, &sec, &base, err)) != SD_OK)
        return rc;
    res->N = N;
    res->jac = d.jac;
    res->sec = sec;
    res->sec_u = m->ivl[sec].u0;
    double z[2] = {base.x, base.v};
    if ((rc = orbit_map(m, &base, sec, z[0], z[1], N, &img, NULL, NULL, err)) != SD_OK)
        return rc;
    double G[2] = {img.x - z[0], img.v - z[1]};
    double r = maxabs2(G[0], G[1]);
    int it = 0;
    while (!(r < d.tol)) {
        if (SD_CANCELLED(cancel))
            return sd_err_set(err, SD_EINTR, "interrupted after %d Newton steps", it);
        if (it >= d.maxit) {
            res->resid = r;
            res->iters = it;
            return sd_err_set(err, SD_EMAXITER, "Newton did not converge in %d steps "
                              "(residual %.3g, tolerance %.3g)", it, r, d.tol);
        }
        integ_state cur;
        orbit_state_at(m, &base, z[0], z[1], &cur);
        double M[2][2];
        if ((rc = orbit_monodromy(m, &cur, sec, N, d.jac, d.fd_h, M, err)) != SD_OK)
            return rc;
        /* (M - I) dz = -G by Cramer's rule; the determinant is
         * (1 - mu1)(1 - mu2), zero at a fold (a multiplier at +1). */
        double a = M[0][0] - 1.0, b = M[0][1], c = M[1][0], e = M[1][1] - 1.0;
        double det = a * e - b * c;
        double scale = fabs(a * e) + fabs(b * c);
        if (!(fabs(det) > 1e-14 * (scale > 1.0 ? scale : 1.0)))
            return sd_err_set(err, SD_EFAILED, "the Newton matrix M - I is singular at x %.6g, "
                              "x' %.6g after %d steps (a multiplier at +1 there: a fold, or "
                              "free flight through a whole period without contact)", z[0],
                              z[1], it);
        double dz[2] = {(-G[0] * e + b * G[1]) / det, (-a * G[1] + c * G[0]) / det};
        /* Halve the step until the residual falls. */
        double f = 1.0, znew[2] = {z[0], z[1]}, Gn[2] = {G[0], G[1]}, rn = HUGE_VAL;
        for (int h = 0; h <= ORBIT_MAXHALF; h++, f *= 0.5) {
            znew[0] = z[0] + f * dz[0];
            znew[1] = z[1] + f * dz[1];
            rc = orbit_map(m, &base, sec, znew[0], znew[1], N, &img, NULL, NULL, err);
            if (rc == SD_ERUNAWAY || rc == SD_ENOCONV)
                continue;   /* a trial too far: shorten it */
            if (rc != SD_OK)
                return rc;
            Gn[0] = img.x - znew[0];
            Gn[1] = img.v - znew[1];
            rn = maxabs2(Gn[0], Gn[1]);
            if (rn < r)
                break;
        }
        it++;
        if (!(rn < r)) {
            res->resid = r;
            res->iters = it;
            return sd_err_set(err, SD_EMAXITER, "Newton stalled at residual %.3g (tolerance "
                              "%.3g): no decrease along the Newton direction", r, d.tol);
        }
        z[0] = znew[0];
        z[1] = znew[1];
        G[0] = Gn[0];
        G[1] = Gn[1];
        r = rn;
    }
    res->iters = it;
    res->resid = r;
    orbit_state_at(m, &base, z[0], z[1], &res->sec_st);
    if ((rc = orbit_monodromy(m, &res->sec_st, sec, N, d.jac, d.fd_h, res->M, err)) != SD_OK)
        return rc;
    /* The orbit at the period start: from a later section, the rest of
     * that period and N - 1 more, which returns to the start's phase of the
     * orbit (the start's period + N); its Poincare points from there. */
    res->st = res->sec_st;
    if ((rc = orbit_to_start(m, &res->st, sec, N - 1, err)) != SD_OK)
        return rc;
    res->dz = maxabs2(res->st.x - start->x, res->st.v - start->v);
    return orbit_finish(m, N, res, err);
}

int
orbit_to_start(const model *m, integ_state *st, int sec, int more, sd_err *err)
{
    if (sec == 0)
        return SD_OK;
    integ_ws ws;
    int rc;
    integ_ws_init(&ws);
    ws.no_peaks = 1;
    if ((rc = integ_ws_setup(&ws, m->method, m->tol, err)) == SD_OK)
        rc = integ_intervals(&ws, m, st, sec, m->nivl, err);
    for (int k = 0; k < more && rc == SD_OK; k++)
        rc = integ_period(&ws, m, st, err);
    integ_ws_free(&ws);
    return rc;
}

int
orbit_finish(const model *m, int N, orbit_result *res, sd_err *err)
{
    integ_state img;
    int rc;
    if ((rc = orbit_map(m, &res->st, 0, res->st.x, res->st.v, N, &img, res->x, res->v, err))
        != SD_OK)
        return rc;
    lyap_eig2(res->M, res->mu_re, res->mu_im);
    double mod0 = hypot(res->mu_re[0], res->mu_im[0]);
    double mod1 = hypot(res->mu_re[1], res->mu_im[1]);
    if (!(mod0 > 0.0) || !isfinite(mod0))
        return sd_err_set(err, SD_EFAILED, "Floquet multiplier of modulus %g", mod0);
    res->lambda = log(mod0) / (N * m->T);
    res->stable = mod0 < 1.0 && mod1 < 1.0;
    integ_sample *smp;
    size_t ns;
    if ((rc = orbit_trace(m, &res->st, N, res, &smp, &ns, err)) != SD_OK)
        return rc;
    free(smp);
    return SD_OK;
}

int
orbit_least_period(const orbit_result *r, double tol)
{
    for (int d = 1; d < r->N; d++) {
        if (r->N % d != 0)
            continue;
        int same = 1;
        for (int k = 0; k < r->N && same; k++) {
            int j = (k + d) % r->N;
            same = fabs(r->x[k] - r->x[j]) < tol && fabs(r->v[k] - r->v[j]) < tol;
        }
        if (same)
            return d;
    }
    return r->N;
}
