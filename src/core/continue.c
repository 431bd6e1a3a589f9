/* continue.c - pseudo-arclength continuation of periodic orbits (see continue.h). */
#include <config.h>
#include "continue.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "lyapunov.h"

/* ===== Set-up ===== */

const param_desc *
cont_find_param(const char *name, sd_err *err)
{
    const param_desc *d = params_lookup(name, err);
    if (d == NULL)
        return NULL;
    if (d->type != SD_PT_REAL) {
        sd_err_set(err, SD_EINVAL, "%s is not a real number (continuation needs a continuous "
                   "parameter)", d->name);
        return NULL;
    }
    if ((d->stages & SD_ST_MODEL) == 0) {
        sd_err_set(err, SD_EINVAL, "%s does not change the dynamics", d->name);
        return NULL;
    }
    if (d->stages & (SD_ST_GEOM | SD_ST_MESH | SD_ST_CONTACT)) {
        sd_err_set(err, SD_EINVAL, "%s feeds the geometry or the mesh tables, which would be "
                   "rebuilt at every step: continue in a parameter of the dimensionless "
                   "model (omega, Fm, xi, eps, D, ...)", d->name);
        return NULL;
    }
    return d;
}

void
cont_opts_default(cont_opts *o)
{
    memset(o, 0, sizeof *o);
}

int
cont_ctx_init(cont_ctx *c, const sd_params *base, const param_desc *pd, const geom_pair *g,
              const mesh_tables *t, sd_err *err)
{
    memset(c, 0, sizeof *c);
    c->base = *base;
    c->pd = pd;
    c->geom = g;
    c->tables = t;
    for (int i = 0; i < 3; i++) {
        model_init(&c->m[i]);
        c->mp[i] = NAN;
    }
    c->pscale = 1.0;
    c->tol = ORBIT_TOL;
    (void)err;
    return SD_OK;
}

void
cont_ctx_free(cont_ctx *c)
{
    for (int i = 0; i < 3; i++)
        model_free(&c->m[i]);
}

/* The model at p in slot i. */
static int
slot_model(cont_ctx *c, int i, double p, sd_err *err)
{
    if (c->mp[i] == p)
        return SD_OK;
    if (!(p >= c->pd->lo && p <= c->pd->hi))
        return sd_err_set(err, SD_EINVAL, "%s %.10g is outside its allowed values",
                          c->pd->name, p);
    sd_params q = c->base;
    param_value v = {p, 0};
    params_store(&q, c->pd, &v);
    c->mp[i] = NAN;
    int rc = model_build(&c->m[i], &q, c->geom, c->tables, err);
    if (rc == SD_OK)
        c->mp[i] = p;
    return rc;
}

int
cont_model(cont_ctx *c, double p, const model **m, sd_err *err)
{
    int rc = slot_model(c, 0, p, err);
    *m = &c->m[0];
    return rc;
}

void
cont_branch_init(cont_branch *b)
{
    memset(b, 0, sizeof *b);
}

void
cont_branch_free(cont_branch *b)
{
    free(b->pt);
    free(b->px);
    free(b->pv);
    free(b->ev);
    cont_branch_init(b);
}

const char *
cont_event_name(int type)
{
    static const char *const n[CONT_EV_NTYPES] = {
        "period doubling", "fold", "branch point", "Neimark-Sacker", "grazing",
        "contact sequence"};
    return type >= 0 && type < CONT_EV_NTYPES ? n[type] : "?";
}

const char *
cont_event_word(int type)
{
    static const char *const n[CONT_EV_NTYPES] = {"pd", "fold", "bp", "ns", "graze", "seq"};
    return type >= 0 && type < CONT_EV_NTYPES ? n[type] : "?";
}

const char *
cont_stop_name(int stop)
{
    switch (stop) {
    case CONT_STOP_END: return "reached the target";
    case CONT_STOP_RANGE: return "left the range";
    case CONT_STOP_MAXPTS: return "point limit";
    case CONT_STOP_HMIN: return "step too small";
    case CONT_STOP_MERGE: return "fell back onto half the period";
    case CONT_STOP_INTR: return "interrupted";
    case CONT_STOP_ERROR: return "error";
    default: return "running";
    }
}

void
cont_seq(const orbit_result *r, char *buf, size_t n, int *nseq, unsigned long *hash)
{
    int modes[ORBIT_SEG_MAX], k = 0;
    for (int i = 0; i < r->nseg; i++)
        if (k == 0 || modes[k - 1] != r->seg[i].mode)
            modes[k++] = r->seg[i].mode;
    if (k > 1 && modes[k - 1] == modes[0])
        k--;                  /* the cycle closes in the segment it began with */
    /* The hash of the rotation that is smallest in lexicographic order. */
    int best = 0;
    for (int s = 1; s < k; s++)
        for (int j = 0; j < k; j++) {
            int a = modes[(s + j) % k], b = modes[(best + j) % k];
            if (a != b) {
                if (a < b)
                    best = s;
                break;
            }
        }
    unsigned long h = 1469598103UL;
    for (int j = 0; j < k; j++)
        h = (h ^ (unsigned long)(modes[(best + j) % k] + 1)) * 16777619UL;
    if (r->nseg_total > r->nseg)
        h ^= (unsigned long)r->nseg_total * 2654435761UL;
    *hash = h;
    *nseq = r->nseg_total > r->nseg ? r->nseg_total : k;
    size_t len = 0;
    buf[0] = '\0';
    for (int j = 0; j < k && len + 1 < n; j++) {
        int w = snprintf(buf + len, n - len, "%s%s", j ? " " : "",
                         integ_mode_name(modes[(best + j) % k]));
        if (w < 0)
            break;
        len += (size_t)w;
    }
    if (len >= n)
        buf[n - 1] = '\0';
}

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

static double
dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void
unit3(double t[3])
{
    double n = sqrt(dot3(t, t));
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
    if ((rc = slot_model(c, 1, pp, err)) != SD_OK || (rc = slot_model(c, 2, pm, err)) != SD_OK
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
    return m->impacts == SD_IMPACTS_OFF && sec == 0 ? ORBIT_JAC_VAR : ORBIT_JAC_FD;
}

/* Newton on G(z, p) = 0, nrm . y = rhs from y (updated); *iters the steps. */
static int
correct(cont_ctx *c, const integ_state *tmpl, int sec, int N, double y[3],
        const double nrm[3], double rhs, int *iters, sd_err *err)
{
    int rc;
    double r0 = HUGE_VAL;
    *iters = 0;
    for (int it = 0;; it++) {
        if (SD_CANCELLED(c->cancel))
            return sd_err_set(err, SD_EINTR, "continuation interrupted");
        double p = y[2] * c->pscale, G[2];
        if ((rc = slot_model(c, 0, p, err)) != SD_OK
            || (rc = gmap(c, 0, tmpl, sec, N, y, G, err)) != SD_OK)
            return rc;
        double r = fmax(fabs(G[0]), fabs(G[1])), cons = dot3(nrm, y) - rhs;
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
static void
point_tests(const orbit_result *r, cont_point *q, char *seq, size_t nseq)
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
static int
analyse(cont_ctx *c, const integ_state *tmpl, int sec, int N, const double z[2], double p,
        orbit_result *res, sd_err *err)
{
    int rc;
    if ((rc = slot_model(c, 0, p, err)) != SD_OK)
        return rc;
    const model *m = &c->m[0];
    integ_state st;
    orbit_state_at(m, tmpl, z[0], z[1], &st);
    if (sec != 0) {
        integ_ws ws;
        integ_ws_init(&ws);
        ws.no_peaks = 1;
        if ((rc = integ_ws_setup(&ws, m->method, m->tol, err)) == SD_OK)
            rc = integ_intervals(&ws, m, &st, sec, m->nivl, err);
        integ_ws_free(&ws);
        if (rc != SD_OK)
            return rc;
    }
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
 * sends the caller to analyse(), which picks a section afresh. */
#define CONT_ESECTION (-1000)
static int
analyse_at(cont_ctx *c, const integ_state *tmpl, int sec, int N, const double z[2], double p,
           orbit_result *res, sd_err *err)
{
    int rc;
    if ((rc = slot_model(c, 0, p, err)) != SD_OK)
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
    if (sec != 0) {
        integ_ws ws;
        integ_ws_init(&ws);
        ws.no_peaks = 1;
        if ((rc = integ_ws_setup(&ws, m->method, m->tol, err)) == SD_OK)
            rc = integ_intervals(&ws, m, &res->st, sec, m->nivl, err);
        integ_ws_free(&ws);
        if (rc != SD_OK)
            return rc;
    }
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

static int tangent(cont_ctx *c, const orbit_result *r, double p, double t[3], sd_err *err);

/* r analysed at p: when its section is near a boundary, the same orbit at
 * the best section instead (r replaced, its tangent recomputed with the
 * sign of sgn_q in its parameter component, or along t_old's parameter
 * component when that is small).  *moved 1 when it moved. */
static int
reseat(cont_ctx *c, orbit_result *r, double p, int force, int *moved, sd_err *err)
{
    *moved = 0;
    int rc;
    if ((rc = slot_model(c, 0, p, err)) != SD_OK)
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
    rc = analyse_at(c, &sst, sec, r->N, z, p, &r2, err);
    if (rc == CONT_ESECTION)
        return SD_OK;         /* keep the section it has */
    if (rc != SD_OK)
        return rc;
    *r = r2;
    *moved = 1;
    return SD_OK;
}

/* The unit tangent at an analysed orbit (null vector of [M - I, dG/dq]). */
static int
tangent(cont_ctx *c, const orbit_result *r, double p, double t[3], sd_err *err)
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
    if (!(dot3(t, t) > 0.0) || !isfinite(dot3(t, t)))
        return sd_err_set(err, SD_EFAILED, "no tangent at %s %.10g (the Jacobian has rank "
                          "below 2: a branch point)", c->pd->name, p);
    unit3(t);
    return SD_OK;
}

/* Append a point (and the orbit's Poincare points) to b. */
static int
push_point(cont_branch *b, const cont_point *q, const orbit_result *r, sd_err *err)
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

static int
push_event(cont_branch *b, const cont_event *e, sd_err *err)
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
static void
make_point(const cont_ctx *c, const orbit_result *r, double p, const double t[3], int iters,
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
    point_tests(r, q, NULL, 0);
}

/* ===== Location ===== */

/* The real multiplier nearest target (or the largest when both complex). */
static void
crit_mu(const orbit_result *r, double target, double *re, double *im)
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
 * its tangent (same section), from the secant guess between the bracket's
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
    double rhs = dot3(a->t, ya) + s;
    int it, rc;
    b->orbits++;
    if ((rc = correct(c, tmpl, a->sec, b->N, y, a->t, rhs, &it, err)) != SD_OK)
        return rc;
    rc = analyse_at(c, tmpl, a->sec, b->N, y, y[2] * c->pscale, res, err);
    if (rc == CONT_ESECTION)
        return sd_err_set(err, SD_EFAILED, "the section moved inside the bracket");
    return rc;
}

/* The test function tf of an analysed orbit. */
static double
tf_of(const orbit_result *r, int tf)
{
    cont_point q;
    point_tests(r, &q, NULL, 0);
    return q.tf[tf];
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
    double slo = 0.0, shi = dot3(a->t, d);
    double flo = tf >= 0 ? a->tf[tf] : 0.0, fhi = tf >= 0 ? bb->tf[tf] : 1.0;
    double plo = a->p, phi = bb->p, ylo[3], yhi[3];
    memcpy(ylo, ya, sizeof ylo);
    memcpy(yhi, yb, sizeof yhi);
    unsigned long seq_lo = a->seq;
    orbit_result r, best;
    double pbest = NAN, fbest = HUGE_VAL;
    int side = 0, trials = 0, rc, have = 0;
    memset(&best, 0, sizeof best);
    while (trials < 80) {
        if (fabs(phi - plo) < tolp && fabs(shi - slo) < 1e-2 * sqrt(tolp) && have)
            break;
        double s;
        if (tf < 0) {
            s = 0.5 * (slo + shi);
        } else {
            /* Illinois: the regula falsi point, the retained end's value
             * halved when the same end is kept twice. */
            s = (slo * fhi - shi * flo) / (fhi - flo);
            if (!(s > slo && s < shi) || fabs(shi - slo) < 1e-15)
                s = 0.5 * (slo + shi);
            /* Bisect when the secant point hugs an end of a wide bracket. */
            double w = shi - slo;
            if (s - slo < 1e-3 * w || shi - s < 1e-3 * w)
                s = 0.5 * (slo + shi);
        }
        double p, f, y[3];
        if ((rc = trial(c, b, a, tmpl, s, ylo, slo, yhi, shi, &r, y, err)) != SD_OK)
            return rc;
        p = y[2] * c->pscale;
        trials++;
        /* Far off the chord between the bracket's ends (in (x, x', q)):
         * the corrector found another sheet of the branch there (the step
         * jumped over a turn it could not follow). */
        {
            double w = shi > slo ? (s - slo) / (shi - slo) : 0.0, off = 0.0, len = 0.0;
            for (int i = 0; i < 3; i++) {
                double ch = yhi[i] - ylo[i], dv = y[i] - (ylo[i] + w * ch);
                off += dv * dv;
                len += ch * ch;
            }
            if (sqrt(off) > 0.5 * sqrt(len) + 1e-12)
                return sd_err_set(err, SD_EFAILED, "the branch leaves the step's chord "
                                  "inside it");
        }
        if (tf < 0) {
            char tmp[CONT_SEQ_MAX];
            int ns;
            unsigned long h;
            cont_seq(&r, tmp, sizeof tmp, &ns, &h);
            f = h == seq_lo ? 0.0 : 1.0;
            if (f == 0.0) {
                slo = s;
                plo = p;
                memcpy(ylo, y, sizeof ylo);
            } else {
                shi = s;
                phi = p;
                memcpy(yhi, y, sizeof yhi);
                best = r;
                pbest = p;
                have = 1;
            }
            fbest = 0.0;
            continue;
        }
        f = tf_of(&r, tf);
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
            plo = phi = p;
            slo = shi = s;
            break;
        }
        if ((f > 0) == (flo > 0)) {
            slo = s;
            flo = f;
            plo = p;
            memcpy(ylo, y, sizeof ylo);
            if (side == -1)
                fhi *= 0.5;
            side = -1;
        } else {
            shi = s;
            fhi = f;
            phi = p;
            memcpy(yhi, y, sizeof yhi);
            if (side == 1)
                flo *= 0.5;
            side = 1;
        }
    }
    if (!have)
        return sd_err_set(err, SD_EFAILED, "no trial inside the bracket");
    ev->k = k;
    ev->located = fabs(phi - plo) < tolp;
    ev->p = pbest;
    ev->width = fabs(phi - plo);
    ev->resid = tf >= 0 ? tf_of(&best, tf) : 0.0;
    ev->trials = trials;
    ev->z[0] = best.sec_st.x;
    ev->z[1] = best.sec_st.v;
    ev->sec = best.sec;
    ev->tmpl = best.sec_st;
    double target = tf == CONT_TF_PD ? -1.0 : tf == CONT_TF_FOLD ? 1.0 : NAN;
    crit_mu(&best, target, &ev->mu_re, &ev->mu_im);
    if (tf == CONT_TF_PD)
        evec2(best.M, ev->mu_re, ev->evec);
    return SD_OK;
}

/* Returned by detect when a change between the points could not be
 * followed along the step (the location's trials left the bracket, or did
 * not narrow it: the step jumped over a fold, or over a grazing where the
 * map's derivative is singular): the caller takes the step again shorter. */
#define CONT_EREJECT (-1001)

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
    *kept = 0;
    int done = 0, rc;
    if (a->sec == bb->sec) {
        rc = locate(c, b, k, tf, tolp, tmpl, &ev, err);
        if (rc == SD_EINTR || rc == SD_ENOMEM)
            return rc;
        done = rc == SD_OK;
        if (!done)
            snprintf(ev.why, sizeof ev.why, "%s", err->msg);
    } else {
        snprintf(ev.why, sizeof ev.why, "the section moved between the points");
    }
    if (!done || !credible(&ev)) {
        if (may_reject)
            return CONT_EREJECT;
        /* A margin that jumps across 0 (another turning point taking
         * over) is no grazing: the sequence test sees that change.  A
         * located change whose multiplier is not at +-1 is a jump of the
         * monodromy through a singular point (next to a grazing), no
         * bifurcation of a smooth branch. */
        if (type == CONT_EV_GRAZE || (done && type != CONT_EV_SEQ))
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
    return push_event(b, &ev, err);
}

/* The events between points k and k + 1 of b, located and appended. */
static int
detect(cont_ctx *c, cont_branch *b, size_t k, const integ_state *tmpl, double tolp,
       int may_reject, const char *seq_a, const char *seq_b, sd_err *err)
{
    const cont_point a = b->pt[k], bb = b->pt[k + 1];
    int graze_found = 0, rc, kept;
    for (int tf = 0; tf < CONT_NTF; tf++) {
        double fa = a.tf[tf], fb = bb.tf[tf];
        if (!isfinite(fa) || !isfinite(fb) || (fa > 0) == (fb > 0) || fa == 0.0)
            continue;
        int type = tf == CONT_TF_PD     ? CONT_EV_PD
                   : tf == CONT_TF_FOLD ? ((a.t[2] > 0) != (bb.t[2] > 0) ? CONT_EV_FOLD
                                                                           : CONT_EV_BP)
                   : tf == CONT_TF_NS   ? CONT_EV_NS
                                        : CONT_EV_GRAZE;
        int side = tf == CONT_TF_GRAZE_K ? MODEL_BACK : MODEL_DRIVE;
        /* A margin may jump across 0 without a grazing: never a reason to
         * reject the step (the sequence test decides). */
        rc = one_event(c, b, k, type, tf, side, tmpl, tolp,
                       type == CONT_EV_GRAZE ? 0 : may_reject, seq_a, seq_b, &kept, err);
        if (rc != SD_OK)
            return rc;
        graze_found |= type == CONT_EV_GRAZE && kept;
    }
    if (a.seq != bb.seq && !graze_found)
        return one_event(c, b, k, CONT_EV_SEQ, -1, 0, tmpl, tolp, may_reject, seq_a, seq_b,
                         &kept, err);
    return SD_OK;
}

/* ===== Branches ===== */

static void
resolve_opts(const cont_ctx *c, const cont_branch *b, const cont_opts *o, cont_opts *d)
{
    *d = *o;
    double range = fabs(b->target - b->p0);
    if (!(d->h0 > 0.0))
        d->h0 = range / 100.0;
    if (!(d->hmax > 0.0))
        d->hmax = 4.0 * d->h0;
    if (!(d->hmin > 0.0))
        d->hmin = d->h0 / 4096.0;
    if (d->maxpts <= 0 || d->maxpts > CONT_MAXPTS)
        d->maxpts = CONT_MAXPTS;
    if (!(d->tolp > 0.0))
        d->tolp = CONT_TOLP;
    /* In q units. */
    d->h0 /= c->pscale;
    d->hmax /= c->pscale;
    d->hmin /= c->pscale;
}

static void
set_scale(cont_ctx *c, double p0, double target, const cont_opts *o)
{
    c->pscale = fabs(target - p0);
    if (!(c->pscale > 0.0))
        c->pscale = 1.0;
    c->tol = o->tol > 0.0 ? o->tol : ORBIT_TOL;
}

int
cont_start(cont_ctx *c, const orbit_result *orb, double target, const cont_opts *o,
           cont_branch *b, sd_err *err)
{
    param_value v;
    params_load(&c->base, c->pd, &v);
    double p0 = v.x;
    cont_branch_free(b);
    if (!(target != p0))
        return sd_err_set(err, SD_EINVAL, "the target equals the start value %.10g", p0);
    if (!(target >= c->pd->lo && target <= c->pd->hi))
        return sd_err_set(err, SD_EINVAL, "%s %.10g is outside its allowed values", c->pd->name,
                          target);
    set_scale(c, p0, target, o);
    b->pd = c->pd;
    b->N = orb->N;
    b->p0 = p0;
    b->target = target;
    b->plo = fmin(p0, target);
    b->phi = fmax(p0, target);
    cont_opts d;
    resolve_opts(c, b, o, &d);
    b->h = d.h0;
    int rc;
    if ((rc = slot_model(c, 0, p0, err)) != SD_OK)
        return rc;
    orbit_result r0 = *orb;
    int moved;
    if ((rc = reseat(c, &r0, p0, 1, &moved, err)) != SD_OK)
        return rc;
    double t[3];
    if ((rc = tangent(c, &r0, p0, t, err)) != SD_OK)
        return rc;
    if ((t[2] > 0) != (target > p0))
        for (int i = 0; i < 3; i++)
            t[i] = -t[i];
    cont_point q;
    make_point(c, &r0, p0, t, 0, &q);
    b->tmpl = r0.sec_st;
    b->orbits = 1;
    return push_point(b, &q, &r0, err);
}

int
cont_start_pd(cont_ctx *c, const cont_branch *parent, const cont_event *ev, double target,
              const cont_opts *o, cont_branch *b, sd_err *err)
{
    cont_branch_free(b);
    if (ev->type != CONT_EV_PD || !ev->located)
        return sd_err_set(err, SD_EINVAL, "branch switching needs a located period doubling");
    int N2 = 2 * parent->N;
    if (N2 > ORBIT_NMAX)
        return sd_err_set(err, SD_EINVAL, "the doubled period %d is past %d", N2, ORBIT_NMAX);
    double p0 = ev->p;
    if (!(target != p0))
        return sd_err_set(err, SD_EINVAL, "the target equals the period doubling's value");
    set_scale(c, parent->p0, parent->target, o);
    b->pd = c->pd;
    b->N = N2;
    b->p0 = p0;
    b->target = target;
    b->plo = fmin(fmin(parent->plo, target), p0);
    b->phi = fmax(fmax(parent->phi, target), p0);
    cont_opts d;
    resolve_opts(c, b, o, &d);
    b->h = d.h0;
    /* The displacement: small against the state, large against the
     * corrector's tolerance; the period-2N orbit is O(delta) from the PD
     * point in z and O(delta^2) in p, the period-N one O(delta) in p on the
     * same hyperplane, so the corrector lands on the former. */
    double scale = fmax(1e-2, fmax(fabs(ev->z[0]), fabs(ev->z[1])));
    double delta = 1e-2 * scale;
    double y0[3] = {ev->z[0], ev->z[1], p0 / c->pscale};
    int rc = SD_EFAILED;
    orbit_result r;
    double y[3];
    for (int sgn = 1; sgn >= -1; sgn -= 2) {
        double t0[3] = {sgn * ev->evec[0], sgn * ev->evec[1], 0.0};
        for (int i = 0; i < 3; i++)
            y[i] = y0[i] + delta * t0[i];
        int it;
        rc = correct(c, &ev->tmpl, ev->sec, N2, y, t0, dot3(t0, y), &it, err);
        if (rc == SD_EINTR)
            return rc;
        if (rc != SD_OK)
            continue;
        rc = analyse(c, &ev->tmpl, ev->sec, N2, y, y[2] * c->pscale, &r, err);
        if (rc == SD_EINTR)
            return rc;
        if (rc != SD_OK)
            continue;
        /* A genuine period 2N: P^N moves the point. */
        double sep = fmax(fabs(r.x[0] - r.x[parent->N]), fabs(r.v[0] - r.v[parent->N]));
        if (sep > 0.1 * delta)
            break;
        rc = sd_err_set(err, SD_EFAILED, "the corrector fell back onto the period-%d orbit "
                        "(P^%d moves the point by %.3g only)", parent->N, parent->N, sep);
    }
    if (rc != SD_OK)
        return rc;
    double p1 = y[2] * c->pscale, t[3];
    int moved;
    if ((rc = reseat(c, &r, p1, 1, &moved, err)) != SD_OK)
        return rc;
    if ((rc = tangent(c, &r, p1, t, err)) != SD_OK)
        return rc;
    double dy[3] = {r.sec_st.x - y0[0], r.sec_st.v - y0[1], p1 / c->pscale - y0[2]};
    if (r.sec != ev->sec || moved)
        dy[0] = dy[1] = 0.0;
    if (dot3(t, dy) < 0 || (dy[0] == 0.0 && (t[2] > 0) != (target > p0)))
        for (int i = 0; i < 3; i++)
            t[i] = -t[i];
    cont_point q;
    make_point(c, &r, p1, t, 0, &q);
    b->tmpl = r.sec_st;
    b->orbits = 1;
    return push_point(b, &q, &r, err);
}

/* 1 when the 2N orbit's points repeat after N (it is the N orbit again). */
static int
merged(const orbit_result *r)
{
    if (r->N % 2)
        return 0;
    int h = r->N / 2;
    double d = 0.0, s = 1e-3;
    for (int j = 0; j < h; j++) {
        d = fmax(d, fmax(fabs(r->x[j] - r->x[j + h]), fabs(r->v[j] - r->v[j + h])));
        s = fmax(s, fmax(fabs(r->x[j]), fabs(r->v[j])));
    }
    return d < 1e-6 * s;
}

/* The orbit at p by Newton at fixed p (orbit_shoot) from the period-start
 * state st. */
static int
shoot_at(cont_ctx *c, const integ_state *st, int N, double p, orbit_result *r, sd_err *err)
{
    int rc;
    if ((rc = slot_model(c, 0, p, err)) != SD_OK)
        return rc;
    orbit_opts o;
    orbit_opts_default(&o);
    o.tol = c->tol;
    return orbit_shoot(&c->m[0], st, N, &o, c->cancel, r, err);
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
static int
jump(cont_ctx *c, cont_branch *b, double tolp, int *jumped, sd_err *err)
{
    const cont_point a = b->pt[b->n - 1];
    orbit_result ra, rn;
    int rc;
    *jumped = 0;
    rc = analyse_at(c, &b->tmpl, a.sec, b->N, a.z, a.p, &ra, err);
    if (rc == CONT_ESECTION)
        rc = analyse(c, &b->tmpl, a.sec, b->N, a.z, a.p, &ra, err);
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
        /* No orbit of the branch just past its last point: the branch ends
         * there.  Its end by bisection on the existence of the orbit (each
         * trial Newton at fixed p from the last orbit); at a grazing (a
         * margin at 0 there) that is where the turning point touches the
         * boundary, and the branch folds without a smooth turn. */
        double plo = a.p, phi = pfail;
        orbit_result last = ra, rt;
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
        point_tests(&last, &ql, sl, sizeof sl);
        int j = fabs(ql.tf[CONT_TF_GRAZE_K]) < fabs(ql.tf[CONT_TF_GRAZE_D]) ? CONT_TF_GRAZE_K
                                                                             : CONT_TF_GRAZE_D;
        cont_event ev;
        memset(&ev, 0, sizeof ev);
        ev.type = fabs(ql.tf[j]) < 1e-3 ? CONT_EV_GRAZE : CONT_EV_FOLD;
        ev.side = j == CONT_TF_GRAZE_K ? MODEL_BACK : MODEL_DRIVE;
        ev.k = b->n - 1;
        ev.located = fabs(phi - plo) < tolp;
        ev.p = plo;
        ev.width = fabs(phi - plo);
        ev.resid = ev.type == CONT_EV_GRAZE ? ql.tf[j] : ql.tf[CONT_TF_FOLD];
        ev.trials = trials;
        crit_mu(&last, ev.type == CONT_EV_FOLD ? 1.0 : NAN, &ev.mu_re, &ev.mu_im);
        ev.z[0] = last.sec_st.x;
        ev.z[1] = last.sec_st.v;
        ev.sec = last.sec;
        ev.tmpl = last.sec_st;
        snprintf(ev.seq_before, sizeof ev.seq_before, "%s", sl);
        snprintf(ev.seq_after, sizeof ev.seq_after, "(no orbit past it)");
        if ((rc = push_event(b, &ev, err)) != SD_OK)
            return rc;
        *jumped = -1;
        return SD_OK;
    }
    /* Which test changed: a margin's sign, else the sequence. */
    cont_point qa, qn;
    char sa[CONT_SEQ_MAX], sn[CONT_SEQ_MAX];
    point_tests(&ra, &qa, sa, sizeof sa);
    point_tests(&rn, &qn, sn, sizeof sn);
    int tf = -1, side = MODEL_DRIVE;
    for (int j = CONT_TF_GRAZE_D; j <= CONT_TF_GRAZE_K; j++)
        if (isfinite(qa.tf[j]) && isfinite(qn.tf[j]) && (qa.tf[j] > 0) != (qn.tf[j] > 0)) {
            tf = j;
            side = j == CONT_TF_GRAZE_K ? MODEL_BACK : MODEL_DRIVE;
        }
    if (tf >= 0 || qa.seq != qn.seq) {
        double plo = a.p, phi = pn, flo = tf >= 0 ? qa.tf[tf] : 0.0;
        orbit_result best = rn, rt;
        int trials = 0;
        while (fabs(phi - plo) >= tolp && trials < 60) {
            double pm = 0.5 * (plo + phi);
            rc = shoot_at(c, &ra.st, b->N, pm, &rt, err);
            trials++;
            b->orbits++;
            if (rc == SD_EINTR)
                return rc;
            if (rc != SD_OK)
                break;
            cont_point qm;
            char sm[CONT_SEQ_MAX];
            point_tests(&rt, &qm, sm, sizeof sm);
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
        ev.k = b->n - 1;
        ev.located = fabs(phi - plo) < tolp;
        ev.p = phi;
        ev.width = fabs(phi - plo);
        ev.resid = tf >= 0 ? tf_of(&best, tf) : NAN;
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
        if ((rc = push_event(b, &ev, err)) != SD_OK)
            return rc;
    }
    /* The new orbit as the next point, at a good section. */
    int moved;
    if ((rc = reseat(c, &rn, pn, 1, &moved, err)) != SD_OK)
        return rc == SD_EINTR ? rc : SD_OK;
    double t[3];
    if ((rc = tangent(c, &rn, pn, t, err)) != SD_OK)
        return rc == SD_EINTR ? rc : SD_OK;
    if ((t[2] >= 0) != (dir > 0))
        for (int i = 0; i < 3; i++)
            t[i] = -t[i];
    cont_point q;
    make_point(c, &rn, pn, t, 0, &q);
    if ((rc = push_point(b, &q, &rn, err)) != SD_OK)
        return rc;
    b->tmpl = rn.sec_st;
    *jumped = 1;
    return SD_OK;
}

int
cont_run(cont_ctx *c, cont_branch *b, const cont_opts *o, sd_progress *progress, sd_err *err)
{
    cont_opts d;
    if (b->n == 0)
        return sd_err_set(err, SD_EINVAL, "continuation: no start point");
    resolve_opts(c, b, o, &d);
    double h = b->h > 0.0 ? b->h : d.h0;
    int rc = SD_OK, jumps = 0;
    b->stop = CONT_STOP_NONE;
    b->msg[0] = '\0';
    sd_err e;
    char seq_a[CONT_SEQ_MAX], seq_b[CONT_SEQ_MAX];
    {
        /* The first point's sequence text, from a fresh analysis. */
        orbit_result r0;
        const cont_point *a = &b->pt[b->n - 1];
        int r0c = analyse_at(c, &b->tmpl, a->sec, b->N, a->z, a->p, &r0, &e);
        if (r0c == CONT_ESECTION)
            r0c = analyse(c, &b->tmpl, a->sec, b->N, a->z, a->p, &r0, &e);
        if (r0c == SD_OK) {
            cont_point q;
            point_tests(&r0, &q, seq_a, sizeof seq_a);
        } else
            snprintf(seq_a, sizeof seq_a, "?");
    }
    while (b->stop == CONT_STOP_NONE) {
        if (SD_CANCELLED(c->cancel)) {
            b->stop = CONT_STOP_INTR;
            snprintf(b->msg, sizeof b->msg, "interrupted at %s %.10g, the %zu points kept",
                     c->pd->name, b->pt[b->n - 1].p, b->n);
            rc = SD_EINTR;
            break;
        }
        if (b->n >= (size_t)d.maxpts) {
            b->stop = CONT_STOP_MAXPTS;
            snprintf(b->msg, sizeof b->msg, "%d points reached at %s %.10g (--max)", d.maxpts,
                     c->pd->name, b->pt[b->n - 1].p);
            break;
        }
        if (h < d.hmin && jumps < 20) {
            int jumped;
            jumps++;
            rc = jump(c, b, d.tolp, &jumped, &e);
            if (rc == SD_ENOMEM) {
                *err = e;
                return rc;
            }
            if (rc == SD_EINTR)
                continue;
            if (jumped < 0) {
                const cont_event *ee = &b->ev[b->nev - 1];
                b->stop = CONT_STOP_HMIN;
                snprintf(b->msg, sizeof b->msg, "the branch ends at %s %.10g, %s: no orbit of it "
                         "past that value (Newton at fixed %s fails beyond; the branch folds "
                         "there without a smooth turn)", c->pd->name, ee->p,
                         ee->type == CONT_EV_GRAZE ? "a grazing" : "where its derivative is "
                         "singular", c->pd->name);
                break;
            }
            if (jumped) {
                h = d.h0 / 16.0;
                /* The last sequence text is the new orbit's. */
                orbit_result rj;
                const cont_point *qj = &b->pt[b->n - 1];
                if (analyse_at(c, &b->tmpl, qj->sec, b->N, qj->z, qj->p, &rj, &e) == SD_OK) {
                    cont_point tmp;
                    point_tests(&rj, &tmp, seq_a, sizeof seq_a);
                }
                sd_progress_add(progress, 1);
                continue;
            }
        }
        if (h < d.hmin) {
            b->stop = CONT_STOP_HMIN;
            snprintf(b->msg, sizeof b->msg, "the step fell below %.3g at %s %.10g: %s",
                     d.hmin * c->pscale, c->pd->name, b->pt[b->n - 1].p, e.msg);
            break;
        }
        const cont_point a = b->pt[b->n - 1];
        double ya[3] = {a.z[0], a.z[1], a.p / c->pscale}, y[3];
        for (int i = 0; i < 3; i++)
            y[i] = ya[i] + h * a.t[i];
        int it;
        b->orbits++;
        rc = correct(c, &b->tmpl, a.sec, b->N, y, a.t, dot3(a.t, y), &it, &e);
        if (rc == SD_EINTR)
            continue;
        if (rc == SD_ENOMEM) {
            *err = e;
            return rc;
        }
        if (rc != SD_OK) {
            h *= 0.5;
            continue;
        }
        /* Past an end of the range: the point at the end value itself. */
        double p = y[2] * c->pscale;
        int at_end = 0;
        if (p > b->phi || p < b->plo) {
            double pend = p > b->phi ? b->phi : b->plo;
            double f = (pend - a.p) / (p - a.p);
            for (int i = 0; i < 3; i++)
                y[i] = ya[i] + f * (y[i] - ya[i]);
            y[2] = pend / c->pscale;
            double nrm[3] = {0.0, 0.0, 1.0};
            rc = correct(c, &b->tmpl, a.sec, b->N, y, nrm, y[2], &it, &e);
            if (rc == SD_EINTR)
                continue;
            if (rc != SD_OK) {
                h *= 0.5;
                continue;
            }
            p = pend;
            at_end = pend == b->target ? 1 : 2;
        }
        orbit_result r;
        rc = analyse_at(c, &b->tmpl, a.sec, b->N, y, p, &r, &e);
        if (rc == CONT_ESECTION)
            rc = analyse(c, &b->tmpl, a.sec, b->N, y, p, &r, &e);
        if (rc == SD_EINTR)
            continue;
        if (rc != SD_OK) {
            h *= 0.5;
            continue;
        }
        double t[3];
        if ((rc = tangent(c, &r, p, t, &e)) != SD_OK) {
            if (rc == SD_EINTR)
                continue;
            h *= 0.5;
            continue;
        }
        double sec_d[3] = {r.sec_st.x - ya[0], r.sec_st.v - ya[1], p / c->pscale - ya[2]};
        if (r.sec != a.sec)
            sec_d[0] = sec_d[1] = 0.0;
        if (dot3(t, sec_d) < 0.0)
            for (int i = 0; i < 3; i++)
                t[i] = -t[i];
        /* A tangent turning by more than about 70 degrees in one step: the
         * step may have jumped to another branch; take it shorter (a fold
         * and a grazing turn it fast but smoothly at small steps). */
        if (dot3(t, a.t) < 0.35 && h > 8.0 * d.hmin && !at_end) {
            h *= 0.5;
            continue;
        }
        cont_point q;
        make_point(c, &r, p, t, it, &q);
        point_tests(&r, &q, seq_b, sizeof seq_b);
        memcpy(q.t, t, sizeof q.t);
        q.iters = it;
        integ_state tmpl_a = b->tmpl;
        if ((rc = push_point(b, &q, &r, err)) != SD_OK)
            return rc;
        b->tmpl = r.sec_st;
        sd_progress_add(progress, 1);
        size_t nev0 = b->nev;
        rc = detect(c, b, b->n - 2, &tmpl_a, d.tolp, h > 16.0 * d.hmin && !at_end, seq_a,
                    seq_b, &e);
        if (rc == SD_ENOMEM) {
            *err = e;
            return rc;
        }
        if (rc == SD_EINTR)
            continue;
        if (rc == CONT_EREJECT) {
            b->n--;
            b->nev = nev0;
            b->tmpl = tmpl_a;
            h *= 0.5;
            snprintf(e.msg, sizeof e.msg, "a change between the points could not be followed "
                     "(a grazing, where the orbit's derivative is singular, or a fold)");
            continue;
        }
        memcpy(seq_a, seq_b, sizeof seq_a);
        /* The section near a boundary: the point again at a better one
         * (the next interval then has both ends there). */
        {
            int moved;
            orbit_result r2 = r;
            rc = reseat(c, &r2, p, 0, &moved, &e);
            if (rc == SD_EINTR)
                continue;
            double t2[3];
            if (rc == SD_OK && moved && tangent(c, &r2, p, t2, &e) == SD_OK) {
                double ref = t[2];
                if ((t2[2] > 0) != (ref > 0))
                    for (int i = 0; i < 3; i++)
                        t2[i] = -t2[i];
                cont_point *qn = &b->pt[b->n - 1];
                qn->z[0] = r2.sec_st.x;
                qn->z[1] = r2.sec_st.v;
                qn->sec = r2.sec;
                memcpy(qn->t, t2, sizeof qn->t);
                b->tmpl = r2.sec_st;
            }
        }
        /* Step control. */
        if (it <= 3)
            h = fmin(1.5 * h, d.hmax);
        else if (it >= 7)
            h = fmax(0.7 * h, d.hmin);
        if (at_end) {
            b->stop = at_end == 1 ? CONT_STOP_END : CONT_STOP_RANGE;
            snprintf(b->msg, sizeof b->msg, "%s %s %.10g", at_end == 1 ? "reached" :
                     "turned back and left the range at", c->pd->name, p);
        } else if (merged(&r)) {
            b->stop = CONT_STOP_MERGE;
            snprintf(b->msg, sizeof b->msg, "the orbit's points repeat after %d periods at %s "
                     "%.10g: it has merged into the P-%d it doubled from", b->N / 2,
                     c->pd->name, p, b->N / 2);
        }
    }
    b->h = h;
    if (rc == SD_EINTR && err != NULL)
        sd_err_set(err, SD_EINTR, "%s", b->msg);
    return rc == SD_EINTR ? SD_EINTR : SD_OK;
}

int
cont_orbit_at(cont_ctx *c, const cont_branch *b, double p, orbit_result *res, sd_err *err)
{
    for (size_t k = 0; k + 1 < b->n; k++) {
        const cont_point *a = &b->pt[k], *bb = &b->pt[k + 1];
        if (!((p - a->p) * (p - bb->p) <= 0.0) || a->sec != bb->sec)
            continue;
        double f = bb->p != a->p ? (p - a->p) / (bb->p - a->p) : 0.0;
        double y[3] = {a->z[0] + f * (bb->z[0] - a->z[0]), a->z[1] + f * (bb->z[1] - a->z[1]),
                       p / c->pscale};
        double nrm[3] = {0.0, 0.0, 1.0};
        int it, rc;
        /* The template of the later point holds the mode at this section. */
        integ_state tmpl;
        const model *m;
        if ((rc = cont_model(c, p, &m, err)) != SD_OK)
            return rc;
        (void)m;
        tmpl = b->tmpl;
        if ((rc = correct(c, &tmpl, a->sec, b->N, y, nrm, y[2], &it, err)) != SD_OK)
            return rc;
        rc = analyse_at(c, &tmpl, a->sec, b->N, y, p, res, err);
        return rc == CONT_ESECTION ? analyse(c, &tmpl, a->sec, b->N, y, p, res, err) : rc;
    }
    return sd_err_set(err, SD_EINVAL, "%s %.10g is not on the branch's range", c->pd->name, p);
}
