/* test-keys.c - every cache key against a rebuild of what it stands for.
 *
 * The registry's stage tags are the one declaration of what each builder
 * reads (params.h).  For every registered parameter in turn, in several
 * contexts (so that a conditional read, like kratio under a square wave or
 * the stiffness model under lsr stiffness, is exercised), this perturbs the
 * parameter to each of a few other valid values, rebuilds each stage from scratch for both
 * parameter sets and compares the results:
 *   - a stage whose result changed must have a changed key (else a cache
 *     would serve a stale result), in every context;
 *   - a stage whose key changed must have a changed result in at least one
 *     context (else the tag is not a read and costs needless rebuilds).
 * Results are compared by a digest of the fields that matter (exact bytes
 * of numbers: the builders are deterministic, so any real change shows):
 *   geometry     the geom_pair numbers
 *   stiffness    k_av, m_e, omega_n and the k, kp1, kp2 nodes of both sides
 *   contact      Lambda and the L, mu, sigma, f, h nodes of both sides
 *   model        the model's numeric fields (pointers left out), its period
 *                grid with the stage coefficients, and the per-pair data it
 *                reads from the tables at sample phases
 *   trajectory   40 periods from the initial state: Poincare points, end
 *                state, and every event's numbers
 *   analysis     transient + keep periods from the initial state: period,
 *                residual, transient length, top exponent and class
 * The dimensional studies and the display are not rebuilt here (their
 * outputs are printed tables; test-meshforce covers the study). */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/mesh.h"
#include "core/model.h"
#include "core/operating.h"
#include "core/trajectory.h"
#include "core/period.h"
#include "core/lyapunov.h"
#include "tap.h"

enum { K_GEOM, K_MESH, K_CONTACT, K_MODEL, K_TRAJ, K_ANALYSIS, K_N };
static const unsigned stage_bit[K_N] = {SD_ST_GEOM, SD_ST_MESH, SD_ST_CONTACT, SD_ST_MODEL,
                                        SD_ST_TRAJ, SD_ST_ANALYSIS};
static const char *const stage_name[K_N] = {"geometry", "stiffness", "contact", "model",
                                            "trajectory", "analysis"};

static uint64_t
hd(uint64_t h, double x)
{
    return sd_hash_bytes(h, &x, sizeof x);
}

static uint64_t
hi(uint64_t h, int64_t x)
{
    return sd_hash_bytes(h, &x, sizeof x);
}

static uint64_t
hcurve(uint64_t h, const pcurve *c)
{
    size_t n = c->n1 + c->n2;
    h = hi(h, (int64_t)n);
    return n ? sd_hash_bytes(h, c->v, n * sizeof *c->v) : h;
}

static uint64_t
hgeom(const geom_pair *g)
{
    uint64_t h = SD_HASH_INIT;
    h = hi(hi(h, g->z[0]), g->z[1]);
    h = hd(hd(hd(hd(h, g->m), g->alpha0), g->ha), g->cs);
    h = hd(h, g->rho_star);
    for (int i = 0; i < 2; i++) {
        h = hd(hd(hd(hd(h, g->r[i]), g->rb[i]), g->ra[i]), g->rf[i]);
        h = hd(h, g->alpha2[i]);
    }
    h = hd(hd(hd(hd(hd(h, g->a), g->pb), g->N1N2), g->eps_m), g->dphi_k);
    for (int i = 0; i < GEOM_NPOS; i++)
        h = hd(h, g->s[i]);
    return hi(hi(h, g->root_above_base[0]), g->root_above_base[1]);
}

/* p as the program keys and builds it: under mapping operating omega, Fm
 * and eps follow from the operating point and p's tables (op_resolve, as
 * the session's commit and a sweep's points do before anything is keyed
 * or built); -1 when that fails. */
static int
resolve(sd_params *p)
{
    if (p->mapping != SD_MAP_OPERATING)
        return 0;
    sd_err e;
    geom_pair g;
    mesh_tables t;
    mesh_tables_init(&t);
    int rc = geom_compute(p, &g, &e) == SD_OK && mesh_build_stiffness(p, &g, &t, &e) == SD_OK
                     && op_resolve(p, &g, &t, &e) == SD_OK
                 ? 0
                 : -1;
    mesh_tables_free(&t);
    return rc;
}

/* Digests of every stage result for p; -1 when a build fails. */
static int
digests(const sd_params *p, uint64_t out[K_N])
{
    sd_err e;
    geom_pair g;
    mesh_tables t;
    model m;
    traj tr;
    int rc = -1;
    mesh_tables_init(&t);
    model_init(&m);
    traj_init(&tr);
    if (geom_compute(p, &g, &e) != SD_OK)
        goto done;
    out[K_GEOM] = hgeom(&g);
    if (mesh_build_stiffness(p, &g, &t, &e) != SD_OK)
        goto done;
    uint64_t h = hd(hd(hd(SD_HASH_INIT, t.k_av), t.m_e), t.omega_n);
    const mesh_side *sd[2] = {&t.drive, &t.back};
    for (int s = 0; s < 2; s++)
        h = hcurve(hcurve(hcurve(h, &sd[s]->k), &sd[s]->kp1), &sd[s]->kp2);
    out[K_MESH] = h;
    if (mesh_build_contact(p, &g, &t, &e) != SD_OK)
        goto done;
    h = hd(SD_HASH_INIT, t.Lambda);
    for (int s = 0; s < 2; s++) {
        const pcurve *c[] = {&sd[s]->L1, &sd[s]->L2, &sd[s]->mu1, &sd[s]->mu2, &sd[s]->sig1,
                             &sd[s]->sig2, &sd[s]->f1, &sd[s]->f2, &sd[s]->h};
        for (size_t i = 0; i < sizeof c / sizeof c[0]; i++)
            h = hcurve(h, c[i]);
    }
    out[K_CONTACT] = h;
    if (model_build(&m, p, &g, &t, &e) != SD_OK)
        goto done;
    model mc = m;             /* numbers only: no pointers, no capacity */
    mc.tab = NULL;
    mc.ivl = NULL;
    mc.cap_ivl = 0;
    h = SD_HASH_INIT;
    h = hd(hd(hd(hd(hd(h, mc.Fm), mc.omega), mc.xi), mc.eps), mc.D);
    h = hd(hd(hd(hd(hd(h, mc.phase0), mc.c), mc.T), mc.famp), mc.e);
    h = hi(hi(hi(hi(h, mc.xi_factor), mc.impacts), mc.backside), mc.damping_law);
    h = hd(hd(hd(hd(hd(h, mc.n), mc.cv), mc.a_s1), mc.lam_coef), mc.I_el);
    h = hi(hi(hi(hi(h, mc.preload), mc.rlaw), mc.caprule), mc.method);
    h = hi(hi(hi(hi(h, mc.impact_steps), mc.steps), mc.transient), mc.keep);
    h = hd(hd(hd(hd(hd(h, mc.tol), mc.period_tol), mc.lyap_tol), mc.x0), mc.v0);
    h = hd(hd(hd(hd(hd(h, mc.xbound), mc.phi_s), mc.dphi_k), mc.kratio), mc.k_hi);
    h = hd(hd(hd(h, mc.k_lo), mc.kamp), mc.inv_kav);
    h = hi(hi(hi(hi(h, mc.kwave), mc.tab_k), mc.tab_c), mc.nivl);
    for (int i = 0; i < m.nivl; i++) {
        const model_ivl *iv = &m.ivl[i];
        h = hd(hd(hd(hd(h, iv->u0), iv->h), iv->bd), iv->bk);
        h = hi(hi(hi(h, iv->zd), iv->zk), iv->ev);
        for (int k = 0; k < 3; k++) {
            const model_stage *st = &iv->s[k];
            h = hd(hd(hd(hd(hd(h, st->F), st->Ad), st->Bd), st->Ak), st->Bk);
            h = hd(hd(hd(hd(h, st->kd), st->kk), st->hd), st->hk);
        }
    }
    for (int s = 0; s < 2; s++)
        for (int k = 0; k < 20; k++) {
            double phi = (k + 0.5) / 20.0;
            model_pairs mp;
            model_pairs_at(&m, s, phi < m.phi_s ? PC_DOUBLE : PC_SINGLE, phi, &mp);
            for (int c = 0; c < 2; c++)
                h = hd(hd(hd(h, mp.L[c]), mp.kp[c]), mp.f[c]);
        }
    out[K_MODEL] = h;

    /* Trajectory: a fixed length, so that only what the integration reads
     * can change it. */
    if (traj_reset(&tr, &m, &e) != SD_OK || traj_run(&tr, &m, 40, NULL, &e) != SD_OK)
        goto done;
    h = SD_HASH_INIT;
    for (size_t i = 0; i < traj_npoints(&tr); i++) {
        const traj_point *q = &traj_points(&tr)[i];
        h = hd(hd(hi(hi(h, q->m), q->mode), q->x), q->v);
    }
    h = hd(hd(hi(hi(h, tr.st.m), tr.st.mode), tr.st.x), tr.st.v);
    for (size_t i = 0; i < traj_nevents(&tr); i++) {
        const integ_event *v = traj_event_at(&tr, i);
        h = hi(hi(hi(hi(h, v->type), v->side), v->zone), v->pair);
        h = hd(hd(hd(hd(hd(h, v->tau), v->x), v->v), v->v_in), v->v_out);
        h = hd(hd(hd(hd(hd(h, v->f_peak), v->d_max), v->P), v->dF), v->f_pre);
        h = hd(hd(hd(hd(h, v->f_sw), v->f_inc), v->t_imp), v->k_pair);
    }
    out[K_TRAJ] = h;

    /* Analysis: transient + keep periods from the initial state. */
    if (traj_reset(&tr, &m, &e) != SD_OK
        || traj_run(&tr, &m, (int64_t)m.transient + m.keep, NULL, &e) != SD_OK)
        goto done;
    period_info pi;
    if (period_analyse(&tr, &m, &pi, &e) != SD_OK)
        goto done;
    lyap_result lr;
    int have = m.impacts == SD_IMPACTS_OFF
                   ? lyap_variational(&m, &tr.st, m.keep, NULL, NULL, &lr, &e) == SD_OK
                   : lyap_benettin(&m, &tr.st, m.keep, 0.0, NULL, NULL, &lr, &e) == SD_OK;
    h = hd(hd(hi(hi(SD_HASH_INIT, pi.p), pi.transient), pi.resid), pi.tol);
    h = hd(hi(h, have), have ? lr.lambda : 0.0);
    h = hi(h, period_classify(pi.p, have, have ? lr.lambda : 0.0, m.lyap_tol));
    out[K_ANALYSIS] = h;
    rc = 0;
done:
    traj_free(&tr);
    model_free(&m);
    mesh_tables_free(&t);
    return rc;
}

/* Another valid value of d (the k-th candidate: small relative steps first,
 * then one far across the range), stored into q; 0 when there are no more
 * candidates. */
static int
perturb(sd_params *q, const param_desc *d, int k)
{
    param_value v;
    params_load(q, d, &v);
    int nw = 0;
    if (d->words != NULL)
        while (d->words[nw] != NULL)
            nw++;
    switch (d->type) {
    case SD_PT_ENUM:
        if (k >= nw - 1)
            return 0;
        v.mode = (v.mode + 1 + k) % nw;
        break;
    case SD_PT_INT: {
        const double c[] = {v.x + 1, v.x - 1};
        if (k >= 2 || c[k] < d->lo || c[k] > d->hi)
            return k < 1 ? perturb(q, d, k + 1) : 0;
        v.x = c[k];
        break;
    }
    case SD_PT_REAL:
    case SD_PT_REALENUM: {
        if (d->type == SD_PT_REALENUM && v.mode < nw) {
            /* A word: the next word, else a value. */
            if (k < nw - 1) {
                v.mode = (v.mode + 1 + k) % nw;
                break;
            }
            k -= nw - 1;
            v.x = 0.0;
            v.mode = nw;
        }
        double span = d->hi - d->lo;
        const double c[] = {v.x * 1.05, v.x * 0.95, v.x + 0.01 * span, v.x - 0.01 * span,
                            d->lo + 0.3 * span};
        int nc = (int)(sizeof c / sizeof c[0]);
        for (; k < nc; k++)
            if (c[k] != v.x && c[k] >= d->lo && c[k] <= d->hi)
                break;
        if (k >= nc)
            return 0;
        v.x = c[k];
        break;
    }
    default:
        return 0;
    }
    params_store(q, d, &v);
    return 1;
}

int
main(void)
{
    /* Small and fast, but every stage real: minimum table size, short runs. */
    sd_params base;
    params_default(&base);
    base.steps = 64;
    base.transient = 20;
    base.keep = 20;
    base.table_size = 400;
    enum { NCTX = 9 };
    sd_params ctx[NCTX];
    const char *ctx_name[NCTX] = {"default", "lsr stiffness", "square wave", "sine wave",
                                  "impacts full, rkf45", "impacts off, rk8pd",
                                  "impacting, both sides", "paper's case 3", "solid blanks"};
    for (int c = 0; c < NCTX; c++)
        ctx[c] = base;
    ctx[1].lsr = SD_LSR_STIFFNESS;
    ctx[2].mesh_stiffness = SD_KW_SQUARE;
    ctx[3].mesh_stiffness = SD_KW_SINE;
    ctx[4].impacts = SD_IMPACTS_FULL;
    ctx[4].method = SD_METHOD_RKF45;
    ctx[5].impacts = SD_IMPACTS_OFF;
    ctx[5].method = SD_METHOD_RK8PD;
    /* Light load, strong excitation: drive and back-side impacts within
     * the short runs, so the impact-law switches are exercised. */
    ctx[6].Fm = 0.1;
    ctx[6].eps = 0.5;
    ctx[6].omega = 1.5;
    ctx[6].D = 0.3;
    ctx[6].restitution = 0.8;
    ctx[6].backside = SD_BACKSIDE_DYNAMIC;
    /* The paper's case 3: the back flank is hit and, under the dynamic
     * back-side rule, captured into mesh within the short run (test-counts
     * shows the literal rule never meshes there). */
    ctx[7].Fm = 0.005;
    ctx[7].omega = 1.2;
    ctx[7].xi = 0.3;
    ctx[7].eps = 0.12;
    /* Solid blanks (density is read only then) at an operating point
     * (mapping operating: omega from the speed through w_n, Fm from the
     * torque and backlash): 13000 rpm and 100 N m on 80 um of backlash are
     * omega 1.17, Fm 0.079 for the reference pair. */
    ctx[8].inertia = SD_INERTIA_SOLID;
    ctx[8].mapping = SD_MAP_OPERATING;
    ctx[8].backlash_mode = SD_BACKLASH_VALUE;
    ctx[8].backlash = 80e-6;
    ctx[8].speed = 13000.0;
    ctx[8].torque_mode = SD_TORQUE_VALUE;
    ctx[8].torque = 100.0;

    static unsigned key_seen[256], out_seen[256];
    int stale = 0, untested = 0;
    ok(params_count <= 256, "registry fits the test's tables (%zu)", params_count);
    for (int c = 0; c < NCTX; c++) {
        uint64_t d0[K_N];
        ok(resolve(&ctx[c]) == 0 && digests(&ctx[c], d0) == 0, "context %s builds",
           ctx_name[c]);
        for (size_t i = 0; i < params_count && i < 256; i++) {
            const param_desc *d = &params_table[i];
            for (int k = 0;; k++) {
                sd_params q = ctx[c];
                if (!perturb(&q, d, k)) {
                    if (k == 0)
                        untested++;
                    break;
                }
                uint64_t d1[K_N];
                if (resolve(&q) != 0 || digests(&q, d1) != 0)
                    continue;     /* not buildable: try the next value */
                for (int s = 0; s < K_N; s++) {
                    int kc = params_stage_key(&ctx[c], stage_bit[s])
                             != params_stage_key(&q, stage_bit[s]);
                    int oc = d0[s] != d1[s];
                    if (kc)
                        key_seen[i] |= 1u << s;
                    if (oc)
                        out_seen[i] |= 1u << s;
                    if (oc && !kc) {
                        stale++;
                        printf("# %s (%s): %s result changed, key did not\n", d->name,
                             ctx_name[c], stage_name[s]);
                    }
                }
            }
        }
    }
    ok(stale == 0, "every changed result has a changed key (%d stale)", stale);
    int extra = 0;
    for (size_t i = 0; i < params_count && i < 256; i++) {
        const param_desc *d = &params_table[i];
        if ((d->stages & ~(unsigned)(SD_ST_STUDY | SD_ST_DISPLAY)) == 0)
            continue;         /* read by no stage rebuilt here */
        for (int s = 0; s < K_N; s++)
            if ((key_seen[i] >> s & 1) && !(out_seen[i] >> s & 1)) {
                extra++;
                printf("# %s: %s key changes, its result never does\n", d->name, stage_name[s]);
            }
        ok(key_seen[i] != 0 || (d->stages & (SD_ST_STUDY | SD_ST_DISPLAY)) != 0,
           "%s: perturbed and seen by some key", d->name);
    }
    ok(extra == 0, "every key change is a result change in some context (%d not)", extra);
    ok(untested == 0, "every parameter has another valid value (%d without)", untested);
    return tap_done();
}
