/* continue-orbit.c - the continuation's map, corrector, analysis of a point,
 * sections and tangents (continue.h, continue-internal.h). */
#include <config.h>
#include "continue-internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "lyapunov.h"

/* ===== Linear algebra of 2 and 3 ===== */

/* A x = b for 3x3 A by Gaussian elimination with partial pivoting; -1 when
 * singular. */
static int
solve3(double A[3][3], double b[3], double x[3])
{
    int perm[3] = {0, 1, 2};
    for (int c = 0; c < 3; c++) {
        int pr = c;
        for (int r = c + 1; r < 3; r++)
            if (fabs(A[perm[r]][c]) > fabs(A[perm[pr]][c]))
                pr = r;
        int tmp = perm[c];
        perm[c] = perm[pr];
        perm[pr] = tmp;
        double piv = A[perm[c]][c];
        if (!(fabs(piv) > 1e-300))
            return -1;
        for (int r = c + 1; r < 3; r++) {
            double f = A[perm[r]][c] / piv;
            for (int j = c; j < 3; j++)
                A[perm[r]][j] -= f * A[perm[c]][j];
            b[perm[r]] -= f * b[perm[c]];
        }
    }
    for (int c = 2; c >= 0; c--) {
        double s = b[perm[c]];
        for (int j = c + 1; j < 3; j++)
            s -= A[perm[c]][j] * x[j];
        x[c] = s / A[perm[c]][c];
        if (!isfinite(x[c]))
            return -1;
    }
    return 0;
}

double
ct_dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void
unit3(double t[3])
{
    double n = sqrt(ct_dot3(t, t));
    if (n > 0.0)
        for (int i = 0; i < 3; i++)
            t[i] /= n;
}

/* ===== The map and its derivatives ===== */

/* The step of the central difference in p. */
static double
dp_of(const cont_ctx *c, double p)
{
    double s = fabs(p) > c->pscale ? fabs(p) : c->pscale;
    return 1e-6 * (s > 1.0 ? s : 1.0);
}

/* G = P^N(z; p) - z from the section state tmpl at interval sec, with the
 * model in slot i (built at p). */
static int
gmap(cont_ctx *c, int i, const integ_state *tmpl, int sec, int N, const double z[2],
     double G[2], sd_err *err)
{
    integ_state img;
    int rc = orbit_map(&c->m[i], tmpl, sec, z[0], z[1], N, &img, NULL, NULL, err);
    if (rc != SD_OK)
        return rc;
    G[0] = img.x - z[0];
    G[1] = img.v - z[1];
    if (!isfinite(G[0]) || !isfinite(G[1]))
        return sd_err_set(err, SD_ENOCONV, "the map is not finite");
    return SD_OK;
}

/* dG/dq at (z, p) by central differences in p (the models at p +- dp). */
static int
gq(cont_ctx *c, const integ_state *tmpl, int sec, int N, const double z[2], double p,
   double g[2], sd_err *err)
{
    double dp = dp_of(c, p), Gp[2], Gm[2];
    double pp = p + dp, pm = p - dp;
    if (pp > c->pd->hi)
        pp = p;
    if (pm < c->pd->lo)
        pm = p;
    int rc;
    if ((rc = ct_slot_model(c, 1, pp, err)) != SD_OK || (rc = ct_slot_model(c, 2, pm, err)) != SD_OK
        || (rc = gmap(c, 1, tmpl, sec, N, z, Gp, err)) != SD_OK
        || (rc = gmap(c, 2, tmpl, sec, N, z, Gm, err)) != SD_OK)
        return rc;
    double d = (pp - pm) / c->pscale;
    g[0] = (Gp[0] - Gm[0]) / d;
    g[1] = (Gp[1] - Gm[1]) / d;
    return SD_OK;
}

static int
jac_kind(const model *m, int sec)
{
    (void)sec;   /* the variational monodromy starts at any section */
    return orbit_jac_auto(m);
}

/* Newton on G(z, p) = 0, nrm . y = rhs from y (updated); *iters the steps. */
int
ct_correct(cont_ctx *c, const integ_state *tmpl, int sec, int N, double y[3],
        const double nrm[3], double rhs, int *iters, sd_err *err)
{
    int rc;
    double r0 = HUGE_VAL;
    *iters = 0;
    for (int it = 0;; it++) {
        if (SD_CANCELLED(c->cancel))
            return sd_err_set(err, SD_EINTR, "continuation interrupted");
        double p = y[2] * c->pscale, G[2];
        if ((rc = ct_slot_model(c, 0, p, err)) != SD_OK
            || (rc = gmap(c, 0, tmpl, sec, N, y, G, err)) != SD_OK)
            return rc;
        double r = fmax(fabs(G[0]), fabs(G[1])), cons = ct_dot3(nrm, y) - rhs;
        if (r < c->tol && fabs(cons) < 1e-12) {
            *iters = it;
            return SD_OK;
        }
        if (it >= CONT_MAXIT || (it > 2 && r > r0) || !(r < 1.0))
            return sd_err_set(err, SD_EMAXITER, "the corrector did not converge (residual "
                              "%.3g after %d steps)", r, it);
        if (it == 0)
            r0 = r;
        integ_state cur;
        orbit_state_at(&c->m[0], tmpl, y[0], y[1], &cur);
        double M[2][2], g[2];
        if ((rc = orbit_monodromy(&c->m[0], &cur, sec, N, jac_kind(&c->m[0], sec), 0.0, M,
                                  err)) != SD_OK
            || (rc = gq(c, tmpl, sec, N, y, p, g, err)) != SD_OK)
            return rc;
        double A[3][3] = {{M[0][0] - 1.0, M[0][1], g[0]},
                          {M[1][0], M[1][1] - 1.0, g[1]},
                          {nrm[0], nrm[1], nrm[2]}};
        double b[3] = {-G[0], -G[1], -cons}, dy[3];
        if (solve3(A, b, dy) != 0)
            return sd_err_set(err, SD_EFAILED, "singular corrector matrix");
        for (int i = 0; i < 3; i++)
            y[i] += dy[i];
        if (!(y[2] * c->pscale >= c->pd->lo && y[2] * c->pscale <= c->pd->hi))
            return sd_err_set(err, SD_EINVAL, "the corrector left the allowed values of %s",
                              c->pd->name);
    }
}

/* ===== Points ===== */

/* The test functions and the sequence of an analysed orbit. */
void
ct_point_tests(const orbit_result *r, cont_point *q, char *seq, size_t nseq)
{
    double tr = r->M[0][0] + r->M[1][1];
    double det = r->M[0][0] * r->M[1][1] - r->M[0][1] * r->M[1][0];
    q->tf[CONT_TF_PD] = 1.0 + tr + det;
    q->tf[CONT_TF_FOLD] = 1.0 - tr + det;
    q->tf[CONT_TF_NS] = r->mu_im[0] != 0.0 ? det - 1.0 : NAN;
    q->tf[CONT_TF_GRAZE_D] = r->graze_sdist[MODEL_DRIVE] < HUGE_VAL
                                 ? r->graze_sdist[MODEL_DRIVE] : NAN;
    q->tf[CONT_TF_GRAZE_K] = r->graze_sdist[MODEL_BACK] < HUGE_VAL
                                 ? r->graze_sdist[MODEL_BACK] : NAN;
    q->tf[CONT_TF_HALF] = r->N % 2 == 0 ? r->x[0] - r->x[r->N / 2] : NAN;
    for (int i = 0; i < 2; i++) {
        q->mu_re[i] = r->mu_re[i];
        q->mu_im[i] = r->mu_im[i];
    }
    q->stable = r->stable;
    char tmp[CONT_SEQ_MAX];
    cont_seq(r, seq != NULL ? seq : tmp, seq != NULL ? nseq : sizeof tmp, &q->nseq, &q->seq);
}

/* The orbit through (z, p) at section sec: the state at the next period
 * start, then orbit_shoot from it (polishing, the section chosen afresh,
 * the analysis).  The model at p is in slot 0 afterwards. */
int
ct_analyse(cont_ctx *c, const integ_state *tmpl, int sec, int N, const double z[2], double p,
        orbit_result *res, sd_err *err)
{
    int rc;
    if ((rc = ct_slot_model(c, 0, p, err)) != SD_OK)
        return rc;
    const model *m = &c->m[0];
    integ_state st;
    orbit_state_at(m, tmpl, z[0], z[1], &st);
    if ((rc = orbit_to_start(m, &st, sec, 0, err)) != SD_OK)
        return rc;
    orbit_opts o;
    orbit_opts_default(&o);
    o.tol = c->tol;
    o.maxit = 8;
    return orbit_shoot(m, &st, N, &o, c->cancel, res, err);
}

/* The orbit through (z, p) at the branch's own section sec: as
 * orbit_shoot's result (monodromy, multipliers, the Poincare points from
 * the next period start, the trace) without moving the section, so that
 * neighbouring points share coordinates.  SD_EAGAIN (the section no longer
 * serves: the orbit there is inside an impact episode or carries pulses)
 * sends the caller to ct_analyse(), which picks a section afresh. */
int
ct_analyse_at(cont_ctx *c, const integ_state *tmpl, int sec, int N, const double z[2], double p,
           orbit_result *res, sd_err *err)
{
    int rc;
    if ((rc = ct_slot_model(c, 0, p, err)) != SD_OK)
        return rc;
    const model *m = &c->m[0];
    integ_state sst, img;
    orbit_state_at(m, tmpl, z[0], z[1], &sst);
    if ((rc = orbit_map(m, &sst, sec, z[0], z[1], N, &img, NULL, NULL, err)) != SD_OK)
        return rc;
    if (integ_mode_is_impact(img.mode) || img.npulse > 0 || integ_mode_is_impact(sst.mode))
        return CONT_ESECTION;
    memset(res, 0, sizeof *res);
    res->N = N;
    res->sec = sec;
    res->sec_u = m->ivl[sec].u0;
    res->sec_st = sst;
    res->jac = jac_kind(m, sec);
    res->resid = fmax(fabs(img.x - z[0]), fabs(img.v - z[1]));
    if ((rc = orbit_monodromy(m, &sst, sec, N, res->jac, 0.0, res->M, err)) != SD_OK)
        return rc;
    res->st = sst;
    if ((rc = orbit_to_start(m, &res->st, sec, 0, err)) != SD_OK)
        return rc;
    return orbit_finish(m, N, res, err);
}

/* The section for a branch: of the interval starts over one period of the
 * orbit (st0 at a period start on it), the one outside impact episodes and
 * pulses whose x is farthest from both boundaries x = +-D, so that the
 * orbit at the section stays in one mode over many steps (at a boundary
 * the state's mode, and with it the map of (x, x'), would change).  *sec,
 * the state there (*out) and that distance (*dist; -1 when none). */
static int
choose_section(const model *m, const integ_state *st0, int *sec, integ_state *out,
               double *dist, sd_err *err)
{
    integ_ws ws;
    integ_state a = *st0;
    int rc;
    *dist = -1.0;
    *sec = 0;
    *out = a;
    integ_ws_init(&ws);
    ws.no_peaks = 1;
    if ((rc = integ_ws_setup(&ws, m->method, m->tol, err)) != SD_OK)
        return rc;
    for (int i = 0; i < m->nivl && rc == SD_OK; i++) {
        if (!integ_mode_is_impact(a.mode) && a.npulse == 0) {
            double d = fmin(fabs(a.x - m->D), fabs(a.x + m->D));
            if (d > *dist) {
                *dist = d;
                *sec = i;
                *out = a;
            }
        }
        rc = integ_interval(&ws, m, &a, i, NULL, err);
    }
    integ_ws_free(&ws);
    return rc;
}

/* The distance of a section state's x from the boundaries. */
static double
sec_dist(const model *m, double x)
{
    return fmin(fabs(x - m->D), fabs(x + m->D));
}

/* Below this distance of the section's x from a boundary the branch moves
 * its section (relative to D, floored for tiny backlash). */
static double
sec_thr(const model *m)
{
    return 0.1 * fmax(m->D, 0.01);
}

/* r analysed at p: when its section is near a boundary, the same orbit at
 * the best section instead (r replaced, its tangent recomputed with the
 * sign of sgn_q in its parameter component, or along t_old's parameter
 * component when that is small).  *moved 1 when it moved. */
int
ct_reseat(cont_ctx *c, orbit_result *r, double p, int force, int *moved, sd_err *err)
{
    *moved = 0;
    int rc;
    if ((rc = ct_slot_model(c, 0, p, err)) != SD_OK)
        return rc;
    const model *m = &c->m[0];
    if (!force && sec_dist(m, r->sec_st.x) >= sec_thr(m))
        return SD_OK;
    int sec;
    integ_state sst;
    double d;
    if ((rc = choose_section(m, &r->st, &sec, &sst, &d, err)) != SD_OK)
        return rc;
    if (sec == r->sec || d <= sec_dist(m, r->sec_st.x))
        return SD_OK;
    orbit_result r2;
    double z[2] = {sst.x, sst.v};
    rc = ct_analyse_at(c, &sst, sec, r->N, z, p, &r2, err);
    if (rc == CONT_ESECTION)
        return SD_OK;         /* keep the section it has */
    if (rc != SD_OK)
        return rc;
    *r = r2;
    *moved = 1;
    return SD_OK;
}

/* The unit tangent at an analysed orbit (null vector of [M - I, dG/dq]). */
int
ct_tangent(cont_ctx *c, const orbit_result *r, double p, double t[3], sd_err *err)
{
    double g[2];
    double z[2] = {r->sec_st.x, r->sec_st.v};
    int rc = gq(c, &r->sec_st, r->sec, r->N, z, p, g, err);
    if (rc != SD_OK)
        return rc;
    double a[3] = {r->M[0][0] - 1.0, r->M[0][1], g[0]};
    double b[3] = {r->M[1][0], r->M[1][1] - 1.0, g[1]};
    t[0] = a[1] * b[2] - a[2] * b[1];
    t[1] = a[2] * b[0] - a[0] * b[2];
    t[2] = a[0] * b[1] - a[1] * b[0];
    if (!(ct_dot3(t, t) > 0.0) || !isfinite(ct_dot3(t, t)))
        return sd_err_set(err, SD_EFAILED, "no tangent at %s %.10g (the Jacobian has rank "
                          "below 2: a branch point)", c->pd->name, p);
    unit3(t);
    return SD_OK;
}

/* Append a point (and the orbit's Poincare points) to b. */
int
ct_push_point(cont_branch *b, const cont_point *q, const orbit_result *r, sd_err *err)
{
    if (b->n == b->cap) {
        size_t nc = b->cap ? 2 * b->cap : 64;
        cont_point *np = realloc(b->pt, nc * sizeof *np);
        if (np == NULL)
            return sd_err_set(err, SD_ENOMEM, "continuation: no memory for %zu points", nc);
        b->pt = np;
        double *nx = realloc(b->px, nc * (size_t)b->N * sizeof *nx);
        if (nx == NULL)
            return sd_err_set(err, SD_ENOMEM, "continuation: no memory for %zu points", nc);
        b->px = nx;
        double *nv = realloc(b->pv, nc * (size_t)b->N * sizeof *nv);
        if (nv == NULL)
            return sd_err_set(err, SD_ENOMEM, "continuation: no memory for %zu points", nc);
        b->pv = nv;
        b->cap = nc;
    }
    b->pt[b->n] = *q;
    for (int j = 0; j < b->N; j++) {
        b->px[b->n * (size_t)b->N + (size_t)j] = r->x[j];
        b->pv[b->n * (size_t)b->N + (size_t)j] = r->v[j];
    }
    b->n++;
    return SD_OK;
}

int
ct_push_event(cont_branch *b, const cont_event *e, sd_err *err)
{
    if (b->nev == b->capev) {
        size_t nc = b->capev ? 2 * b->capev : 16;
        cont_event *ne = realloc(b->ev, nc * sizeof *ne);
        if (ne == NULL)
            return sd_err_set(err, SD_ENOMEM, "continuation: no memory for events");
        b->ev = ne;
        b->capev = nc;
    }
    b->ev[b->nev++] = *e;
    return SD_OK;
}

/* The point from an analysed orbit at p with tangent t. */
void
ct_make_point(const cont_ctx *c, const orbit_result *r, double p, const double t[3], int iters,
           cont_point *q)
{
    (void)c;
    memset(q, 0, sizeof *q);
    q->p = p;
    q->z[0] = r->sec_st.x;
    q->z[1] = r->sec_st.v;
    memcpy(q->t, t, sizeof q->t);
    q->sec = r->sec;
    q->iters = iters;
    ct_point_tests(r, q, NULL, 0);
}

