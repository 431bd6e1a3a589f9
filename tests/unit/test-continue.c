/* test-continue.c - continuation of periodic orbits (issue 15): a period
 * doubling located by continuation lies inside the sweep's bisected
 * brackets for it, the P-2 branch switched onto there matches the sweep's
 * P-2 points, the located values converge (the test function vanishes
 * there, and a different step finds the same value), a fold is an
 * extremum of the branch with a multiplier +1, and bad input is refused. */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/model.h"
#include "core/integrate.h"
#include "core/trajectory.h"
#include "core/orbit.h"
#include "core/continue.h"
#include "core/sweep.h"
#include "core/pipeline.h"
#include "tap.h"

static geom_pair G;

/* The square-wave stand-in of the issue (impacts on, the default). */
static void
stand_in(sd_params *p, double omega)
{
    params_default(p);
    p->mesh_stiffness = SD_KW_SQUARE;
    p->Fm = 0.1;
    p->xi = 0.15;
    p->eps = 0.2;
    p->omega = omega;
}

/* The orbit of period N after n periods from rest at p (tab: the contact
 * tables, as the REPL reads them, or NULL). */
static int
orbit_after(const sd_params *p, const mesh_tables *tab, int n, int N, orbit_result *r)
{
    model m;
    traj t;
    sd_err e;
    int rc;
    model_init(&m);
    traj_init(&t);
    if ((rc = model_build(&m, p, &G, tab, &e)) == SD_OK && (rc = traj_reset(&t, &m, &e)) == SD_OK
        && (rc = traj_run(&t, &m, n, NULL, &e)) == SD_OK)
        rc = orbit_shoot(&m, &t.st, N, NULL, NULL, r, &e);
    if (rc != SD_OK)
        printf("# %s\n", e.msg);
    traj_free(&t);
    model_free(&m);
    return rc;
}

/* A branch in omega from the orbit r found at base, towards target. */
static int
branch(cont_ctx *c, const sd_params *base, const mesh_tables *tab, const orbit_result *r,
       double target, double step, cont_branch *b)
{
    sd_err e;
    cont_opts o;
    cont_opts_default(&o);
    o.h0 = step;
    cont_ctx_init(c, base, cont_find_param("omega", &e), &G, tab, &e);
    cont_branch_init(b);
    int rc = cont_start(c, r, target, &o, b, &e);
    if (rc == SD_OK)
        rc = cont_run(c, b, &o, NULL, &e);
    if (rc != SD_OK)
        printf("# %s\n", e.msg);
    return rc;
}

static const cont_event *
first_event(const cont_branch *b, int type)
{
    for (size_t i = 0; i < b->nev; i++)
        if (b->ev[i].type == type)
            return &b->ev[i];
    return NULL;
}

int
main(void)
{
    sd_params p;
    sd_err e;
    orbit_result r;
    gsl_set_error_handler_off();
    params_default(&p);
    if (geom_compute(&p, &G, &e) != SD_OK) {
        printf("Bail out! %s\n", e.msg);
        return 1;
    }

    /* ===== 1. The period doubling of the P-1 near omega 0.689 ===== */
    stand_in(&p, 0.686);
    int rc = orbit_after(&p, NULL, 1500, 1, &r);
    ok(rc == SD_OK && r.stable && r.mu_im[0] == 0.0, "P-1 at omega 0.686, stable, real "
       "multipliers (%.6f %.6f)", r.mu_re[0], r.mu_re[1]);
    cont_ctx c;
    cont_branch b;
    rc = branch(&c, &p, NULL, &r, 0.692, 0.0, &b);
    const cont_event *pd = rc == SD_OK ? first_event(&b, CONT_EV_PD) : NULL;
    ok(pd != NULL, "continue omega 0.686 -> 0.692 finds a period doubling (%zu points, %zu "
       "events)", b.n, b.nev);
    double p_pd = pd != NULL ? pd->p : NAN;
    if (pd != NULL) {
        printf("# PD at omega %.12f, bracket %.3g, multiplier %.12f, det(M + I) %.3g, %d "
               "trials\n", pd->p, pd->width, pd->mu_re, pd->resid, pd->trials);
        ok(pd->located && pd->width < CONT_TOLP, "located to %.3g < 1e-8 in omega", pd->width);
        /* The test function at the located value, from an orbit solved
         * there afresh: det(M + I) = (1 + mu1)(1 + mu2) vanishes to the
         * differenced monodromy's error (about 1e-8 of M, see orbit.h)
         * plus the location's 1e-8 times its slope (about 10 per unit
         * omega): 1e-6 leaves room for both and for another rounding. */
        orbit_result ro;
        rc = cont_orbit_at(&c, &b, pd->p, &ro, &e);
        double tf = rc == SD_OK ? 1.0 + ro.M[0][0] + ro.M[1][1]
                                      + (ro.M[0][0] * ro.M[1][1] - ro.M[0][1] * ro.M[1][0])
                                : HUGE_VAL;
        is_abs(tf, 0.0, 1e-6, "det(M + I) at the located omega: %.3g", tf);
        ok(rc == SD_OK && (fabs(ro.mu_re[1] + 1.0) < 1e-6 || fabs(ro.mu_re[0] + 1.0) < 1e-6),
           "a multiplier at -1 there (%.10f, %.10f)", ro.mu_re[0], ro.mu_re[1]);
    }
    /* Another step size: other points, other trials, the same value to
     * within twice the tolerance. */
    {
        cont_ctx c2;
        cont_branch b2;
        rc = branch(&c2, &p, NULL, &r, 0.692, 0.00037, &b2);
        const cont_event *pd2 = rc == SD_OK ? first_event(&b2, CONT_EV_PD) : NULL;
        ok(pd2 != NULL && pd != NULL && fabs(pd2->p - p_pd) < 2.0 * CONT_TOLP,
           "with another step the same period doubling: %.12f (%.3g apart)",
           pd2 != NULL ? pd2->p : NAN, pd2 != NULL ? pd2->p - p_pd : NAN);
        cont_branch_free(&b2);
        cont_ctx_free(&c2);
    }

    /* The sweep over the same interval, the transitions bisected to
     * step/32; the period doubling lies between the first change away
     * from P-1 and the last change into P-2.  Next to the doubling the
     * P-1's multiplier is near -1 and its alternation decays slowly: with
     * the default period_tol (1e-6) a sweep calls the alternation a P-2
     * once its two-period change falls below 1e-6, short of the doubling
     * (by 5e-5 here at 4000 periods).  period_tol 1e-10 calls the slow
     * approach on either side "converging" instead, so that the brackets
     * hold the doubling. */
    sweep sw;
    sweep_spec spec = {.from = 0.686, .to = 0.692, .n = 11, .dirs = SWEEP_UP,
                       .start = SWEEP_START_CONTINUE, .transient = 4000, .keep = 200};
    snprintf(spec.param, sizeof spec.param, "omega");
    sweep_env env = {.geom = &G, .threads = 2};
    sweep_transition *tr = NULL;
    size_t ntr = 0;
    sd_params ps = p;
    ps.period_tol = 1e-10;
    rc = sweep_init(&sw, &spec, &ps, &e);
    if (rc == SD_OK)
        rc = sweep_run(&sw, &env, &e);
    if (rc == SD_OK)
        rc = sweep_transitions(&sw, &env, sw.grid.h / 32.0, &tr, &ntr, &e);
    ok(rc == SD_OK, "the sweep and its transitions: %s", rc == SD_OK ? "yes" : e.msg);
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (size_t i = 0; i < ntr; i++) {
        if (tr[i].before.period == 1 && lo == HUGE_VAL)
            lo = tr[i].lo;
        if (tr[i].after.period == 2)
            hi = tr[i].hi;
        printf("# transition %.9f +- %.2g: P-%d -> P-%d\n", tr[i].value,
               0.5 * (tr[i].hi - tr[i].lo), tr[i].before.period, tr[i].after.period);
    }
    ok(lo <= p_pd && p_pd <= hi, "the period doubling %.9f lies in the sweep's [%.9f, %.9f]",
       p_pd, lo, hi);

    /* ===== 2. The P-2 branch switched onto at the period doubling ===== */
    cont_branch b2;
    cont_branch_init(&b2);
    rc = pd != NULL ? cont_start_pd(&c, &b, pd, 0.692, &(cont_opts){0}, &b2, &e) : SD_EFAILED;
    if (rc == SD_OK)
        rc = cont_run(&c, &b2, &(cont_opts){0}, NULL, &e);
    ok(rc == SD_OK && b2.N == 2 && b2.n > 3, "P-2 branch from the period doubling: %zu points "
       "(%s)", b2.n, rc == SD_OK ? b2.msg : e.msg);
    int ncmp = 0;
    double worst = 0.0;
    double bmin = HUGE_VAL, bmax = -HUGE_VAL;
    for (size_t k = 0; k < b2.n; k++) {
        bmin = fmin(bmin, b2.pt[k].p);
        bmax = fmax(bmax, b2.pt[k].p);
    }
    for (int i = 0; rc == SD_OK && i < sw.spec.n; i++) {
        const sweep_point *q = &sw.pts[0][i];
        /* Away from the doubling itself, where the sweep's attractor has
         * converged (the P-2's multipliers there are far inside the unit
         * circle), and inside the branch. */
        if (q->status != SWEEP_PT_OK || q->period != 2 || q->value < p_pd + 1e-3
            || q->value < bmin || q->value > bmax)
            continue;
        orbit_result ro;
        if (cont_orbit_at(&c, &b2, q->value, &ro, &e) != SD_OK) {
            ok(0, "branch orbit at omega %g: %s", q->value, e.msg);
            continue;
        }
        double sx0 = q->x[q->npc - 2], sx1 = q->x[q->npc - 1];
        double sv0 = q->v[q->npc - 2], sv1 = q->v[q->npc - 1];
        double d1 = fmax(fmax(fabs(ro.x[0] - sx0), fabs(ro.x[1] - sx1)),
                         fmax(fabs(ro.v[0] - sv0), fabs(ro.v[1] - sv1)));
        double d2 = fmax(fmax(fabs(ro.x[0] - sx1), fabs(ro.x[1] - sx0)),
                         fmax(fabs(ro.v[0] - sv1), fabs(ro.v[1] - sv0)));
        double d = fmin(d1, d2);
        printf("# omega %.4f: branch (%.9f, %.9f), sweep (%.9f, %.9f), %.3g apart\n", q->value,
               ro.x[0], ro.x[1], sx0, sx1, d);
        worst = tap_worst(worst, d);
        ncmp++;
    }
    /* The sweep's points after 4000 periods sit on the attractor to its
     * period tolerance (ps.period_tol, 1e-10 here, not the default 1e-6
     * this check once assumed); the branch's orbits to the Newton
     * tolerance 1e-10: measured 6.7e-11 apart, 1e-8 allowed (it was 1e-6). */
    ok(ncmp >= 3 && worst < 1e-8, "the branch's P-2 matches the sweep's P-2 points at %d grid "
       "values (worst %.3g)", ncmp, worst);
    /* Back down the P-2 from omega 0.6915: it meets the P-1 it doubled
     * from at the vertex of its pitchfork, located as the P-1's period
     * doubling from that side; both locations hold to 1e-8 with test
     * functions at 1e-9, so they agree to a few 1e-9 (5e-8 allowed). */
    {
        orbit_result rd;
        cont_ctx cd;
        cont_branch bd;
        cont_branch_init(&bd);
        sd_params pdn;
        stand_in(&pdn, 0.6915);
        rc = cont_orbit_at(&c, &b2, 0.6915, &rd, &e);
        if (rc == SD_OK)
            rc = branch(&cd, &pdn, NULL, &rd, 0.686, 0.0, &bd);
        else
            cont_ctx_init(&cd, &pdn, cont_find_param("omega", &e), &G, NULL, &e);
        const cont_event *hv = rc == SD_OK ? first_event(&bd, CONT_EV_HALVE) : NULL;
        ok(hv != NULL && hv->located && bd.stop == CONT_STOP_MERGE && fabs(hv->p - p_pd) < 5e-8
               && fabs(hv->mu_re + 1.0) < 1e-6,
           "the P-2 continued down merges at the period doubling: %.12f (%.3g from it), "
           "multiplier %.10f (%s)", hv != NULL ? hv->p : NAN, hv != NULL ? hv->p - p_pd : NAN,
           hv != NULL ? hv->mu_re : NAN, bd.msg);
        cont_branch_free(&bd);
        cont_ctx_free(&cd);
    }
    free(tr);
    sweep_free(&sw);
    cont_branch_free(&b2);
    cont_branch_free(&b);
    cont_ctx_free(&c);

    /* ===== 3. A fold: the P-7 near omega 0.8944 =====
     * No closed form is known for it; what makes it a fold is checked: a
     * multiplier +1 there (to the differenced monodromy's error over seven
     * periods, 1e-4), the branch turning (points on either side of it in
     * arclength both below it in omega), the located value the largest of
     * the branch to the tolerance, and no orbit near it just past it. */
    stand_in(&p, 0.894);
    sd_pipeline pl;
    pipe_init(&pl);
    rc = pipe_update(&pl, &p, &e);
    ok(rc == SD_OK, "the contact tables, as the REPL has them");
    rc = rc == SD_OK ? orbit_after(&p, &pl.mesh, 3000, 7, &r) : rc;
    ok(rc == SD_OK && r.stable, "P-7 at omega 0.894");
    rc = rc == SD_OK ? branch(&c, &p, &pl.mesh, &r, 0.8946, 1e-4, &b) : rc;
    const cont_event *fold = rc == SD_OK ? first_event(&b, CONT_EV_FOLD) : NULL;
    ok(fold != NULL && fold->located, "a fold located on it (%s)", rc == SD_OK ? b.msg : "");
    if (fold != NULL) {
        double pmax = -HUGE_VAL;
        for (size_t k = 0; k < b.n; k++)
            pmax = fmax(pmax, b.pt[k].p);
        printf("# fold at omega %.12f (bracket %.3g), multiplier %.10f, largest point %.12f\n",
               fold->p, fold->width, fold->mu_re, pmax);
        is_abs(fold->mu_re, 1.0, 1e-4, "a multiplier +1 at the fold (%.8f)", fold->mu_re);
        ok(fold->p >= pmax - CONT_TOLP, "the fold is the branch's largest omega");
        ok(fold->k + 1 < b.n && b.pt[fold->k].p < fold->p && b.pt[fold->k + 1].p < fold->p
               && b.stop == CONT_STOP_RANGE,
           "the branch turns there and goes back (%s)", b.msg);
        /* Newton at fixed omega just past it, from the branch's orbit
         * nearest to it. */
        orbit_result at, past;
        const model *m;
        int r1 = cont_orbit_at(&c, &b, pmax, &at, &e);
        int r2 = r1 == SD_OK && cont_model(&c, fold->p + 1e-6, &m, &e) == SD_OK
                     ? orbit_shoot(m, &at.st, 7, NULL, NULL, &past, &e)
                     : SD_EFAILED;
        ok(r1 == SD_OK && (r2 != SD_OK || fmax(fabs(past.st.x - at.st.x),
                                               fabs(past.st.v - at.st.v)) > 1e-3),
           "no orbit of the branch 1e-6 past the fold");
        /* Its locus in Fm (continue2 fold): every point a fold, a
         * multiplier within 1e-4 of +1 (the location's 1e-8 in omega moves
         * a multiplier at a fold by its square root), the branch through
         * it turning. */
        cont_locus L;
        cont_locus_init(&L);
        cont_opts lopt;
        cont_opts_default(&lopt);
        lopt.maxpts = 4;
        int lr = cont_locus_run(&p, cont_find_param("omega", &e), cont_find_param("Fm", &e), &G,
                                &pl.mesh, &b, fold, 0.102, &lopt, NULL, NULL, &L, &e);
        double wmu = 0.0;
        for (size_t k = 0; lr == SD_OK && k < L.n; k++)
            wmu = tap_worst(wmu, fabs(L.pt[k].mu_re - 1.0));
        printf("# fold locus: %zu points to Fm %.6f, worst |mu - 1| %.2g\n", L.n,
               L.n ? L.pt[L.n - 1].p2 : NAN, wmu);
        ok(lr == SD_OK && L.n == 4 && L.pt[3].p2 > 0.1 && wmu < 1e-4,
           "continue2 fold: %zu points, each a multiplier within 1e-4 of +1 (%.2g)", L.n, wmu);
        cont_locus_free(&L);
    }
    cont_branch_free(&b);
    cont_ctx_free(&c);
    pipe_free(&pl);

    /* ===== 4. The cyclic contact sequence =====
     * The same cycle whatever the phase the orbit starts at: gap, drive
     * impact, gap over a period is the cycle (gap, impact_d), as is
     * impact_d, gap; a third mode makes another. */
    {
        orbit_result q1, q2, q3;
        memset(&q1, 0, sizeof q1);
        q1.nseg = q1.nseg_total = 3;
        q1.seg[0].mode = INTEG_GAP;
        q1.seg[1].mode = INTEG_IMPACT_D;
        q1.seg[2].mode = INTEG_GAP;
        q2 = q1;
        q2.nseg = q2.nseg_total = 2;
        q2.seg[0].mode = INTEG_IMPACT_D;
        q2.seg[1].mode = INTEG_GAP;
        q3 = q1;
        q3.seg[2].mode = INTEG_MESH_D;
        char s1[CONT_SEQ_MAX], s2[CONT_SEQ_MAX], s3[CONT_SEQ_MAX];
        int n1, n2, n3;
        unsigned long h1, h2, h3;
        cont_seq(&q1, s1, sizeof s1, &n1, &h1);
        cont_seq(&q2, s2, sizeof s2, &n2, &h2);
        cont_seq(&q3, s3, sizeof s3, &n3, &h3);
        ok(h1 == h2 && n1 == 2 && n2 == 2 && strcmp(s1, s2) == 0,
           "gap impact_d gap and impact_d gap are one cycle: '%s', '%s'", s1, s2);
        ok(h3 != h1 && n3 == 3, "gap impact_d mesh_d is another: '%s'", s3);
    }

    /* ===== 5. Ctrl-C keeps the points found ===== */
    stand_in(&p, 0.686);
    if (orbit_after(&p, NULL, 300, 1, &r) == SD_OK) {
        sd_cancel stop = 1;
        cont_ctx_init(&c, &p, cont_find_param("omega", &e), &G, NULL, &e);
        cont_branch_init(&b);
        rc = cont_start(&c, &r, 0.692, &(cont_opts){0}, &b, &e);
        c.cancel = &stop;
        int rr = rc == SD_OK ? cont_run(&c, &b, &(cont_opts){0}, NULL, &e) : rc;
        ok(rr == SD_EINTR && b.stop == CONT_STOP_INTR && b.n == 1,
           "cancelled: SD_EINTR, the first point kept (%zu): %s", b.n, b.msg);
        cont_branch_free(&b);
        cont_ctx_free(&c);
    } else
        ok(0, "P-1 for the cancel");

    /* ===== 5b. The README's P-2 meets a grazing (issue 21 item 2) =====
     * Fm 0.1, xi 0.15, eps 0.2 with the REPL's tables: the P-2 from omega 0.8
     * is followed with the variational monodromy until its two drive
     * episodes nearly merge (the short gap between them closes).  The
     * grazing is solved for: the turning point's signed distance psi below
     * 1e-10 at an orbit whose residual is below 1e-10 (the gap's rate is 0
     * at a turning point by construction).  Past it the flank is captured
     * into mesh (rule 3) instead of re-entering with the impact law, so the
     * map jumps: at the grazing orbit's state, 1e-9 past it, the map moves
     * by a finite amount, 1e-9 before it by about |dG/dp| 1e-9; and no
     * orbit of the family exists past it (Newton from it fails or leaves). */
    {
        params_default(&p);
        p.Fm = 0.1;
        p.xi = 0.15;
        p.eps = 0.2;
        p.omega = 0.8;
        sd_pipeline pg;
        pipe_init(&pg);
        rc = pipe_update(&pg, &p, &e);
        rc = rc == SD_OK ? orbit_after(&p, &pg.mesh, 700, 2, &r) : rc;
        ok(rc == SD_OK, "README: the P-2 at omega 0.8");
        rc = rc == SD_OK ? branch(&c, &p, &pg.mesh, &r, 2.5, 0.017, &b) : rc;
        const cont_event *gz = rc == SD_OK ? first_event(&b, CONT_EV_GRAZE) : NULL;
        ok(gz != NULL && b.stop == CONT_STOP_HMIN, "a grazing ends the branch: %s",
           rc == SD_OK ? b.msg : "");
        /* ===== 5c. The locus of its period doubling in Fm (issue 21 item 5) =====
         * continue2's points are the doubling located on short branches at
         * fixed Fm; each must agree with the doubling an independent branch
         * finds: the P-2 reached from rest 0.01 before it, continued across
         * with another step (test: within 1e-7, the locator's 1e-8 twice
         * with room). */
        const cont_event *pdv = rc == SD_OK ? first_event(&b, CONT_EV_PD) : NULL;
        ok(pdv != NULL && pdv->located, "README: the P-2's period doubling located");
        if (pdv != NULL) {
            cont_locus L;
            cont_locus_init(&L);
            cont_opts lopt;
            cont_opts_default(&lopt);
            int lr = cont_locus_run(&p, cont_find_param("omega", &e), cont_find_param("Fm", &e),
                                    &G, &pg.mesh, &b, pdv, 0.12, &lopt, NULL, NULL, &L, &e);
            ok(lr == SD_OK && L.stop == CONT_STOP_END && L.n >= 4,
               "continue2 pd Fm 0.12: %zu points, %s", L.n, lr == SD_OK ? L.msg : e.msg);
            size_t pick[3] = {1, L.n / 2, L.n - 1};
            for (int q = 0; q < 3 && L.n >= 4; q++) {
                const cont_locus_pt *lp = &L.pt[pick[q]];
                sd_params p2 = p;
                p2.Fm = lp->p2;
                p2.omega = lp->p1 - 0.01;
                orbit_result r2;
                cont_ctx c2;
                cont_branch bq;
                int r2c = orbit_after(&p2, &pg.mesh, 700, 2, &r2), inited = r2c == SD_OK;
                r2c = inited ? branch(&c2, &p2, &pg.mesh, &r2, lp->p1 + 0.01, 0.0013, &bq) : r2c;
                const cont_event *pe = r2c == SD_OK ? first_event(&bq, CONT_EV_PD) : NULL;
                printf("# Fm %.10f: locus omega %.12f, one-parameter %.12f\n", lp->p2, lp->p1,
                       pe != NULL ? pe->p : NAN);
                ok(pe != NULL && pe->located && fabs(pe->p - lp->p1) < 1e-7,
                   "Fm %.6f: the locus is within 1e-7 of the branch's doubling (%.2g)", lp->p2,
                   pe != NULL ? fabs(pe->p - lp->p1) : HUGE_VAL);
                if (inited) {
                    cont_branch_free(&bq);
                    cont_ctx_free(&c2);
                }
            }
            cont_locus_free(&L);
        }
        if (gz != NULL) {
            printf("# grazing at omega %.12f, psi %.3g, orbit residual %.3g, jump %.3g: %s -> %s\n",
                   gz->p, gz->resid, gz->gres, gz->jump, gz->seq_before, gz->seq_after);
            ok(gz->located && fabs(gz->resid) < 1e-10 && gz->gres < 1e-10,
               "solved: |psi| %.2g and the orbit's |G| %.2g, both below 1e-10", gz->resid,
               gz->gres);
            ok(strcmp(gz->seq_before, "gap impact_d gap impact_d") == 0,
               "the sequence before: two drive episodes (%s)", gz->seq_before);
            /* Both sides of the grazing at its orbit's state. */
            model mg;
            sd_params q = p;
            double Gs[2] = {NAN, NAN};
            for (int side = 0; side < 2; side++) {
                q.omega = gz->p + (side ? 1e-9 : -1e-9) * fabs(2.5 - 0.8);
                model_init(&mg);
                integ_state img;
                if (model_build(&mg, &q, &G, &pg.mesh, &e) == SD_OK
                    && orbit_map(&mg, &gz->tmpl, gz->sec, gz->z[0], gz->z[1], 2, &img, NULL,
                                 NULL, &e) == SD_OK)
                    Gs[side] = fmax(fabs(img.x - gz->z[0]), fabs(img.v - gz->z[1]));
                model_free(&mg);
            }
            printf("# |G| 1e-9 before %.3g, after %.3g\n", Gs[0], Gs[1]);
            ok(Gs[0] < 1e-6 && Gs[1] > 1e-3, "the map jumps across it: |G| %.2g before, %.2g "
               "after", Gs[0], Gs[1]);
            /* No orbit of it a little past: Newton from the grazing orbit
             * fails, or lands on another orbit (farther than 1e-2). */
            q.omega = gz->p + 1e-6;
            model_init(&mg);
            orbit_result rp;
            int found = 0;
            if (model_build(&mg, &q, &G, &pg.mesh, &e) == SD_OK
                && orbit_shoot(&mg, &gz->tmpl, 2, NULL, NULL, &rp, &e) == SD_OK)
                found = fmax(fabs(rp.sec_st.x - gz->z[0]), fabs(rp.sec_st.v - gz->z[1])) < 1e-2;
            model_free(&mg);
            ok(!found, "no orbit of the family 1e-6 past it");
        }
        cont_branch_free(&b);
        cont_ctx_free(&c);

        /* A grazing the family goes through: the P-1 at omega 0.6 (one drive
         * episode a period) followed down in omega meets x = -D with a turning
         * point near 0.4066.  Past it the orbit has a back-side episode more,
         * and the family turns there (a non-smooth fold: the tangent's q
         * component changes sign across it, and stability with it). */
        p.omega = 0.6;
        rc = orbit_after(&p, &pg.mesh, 700, 1, &r);
        rc = rc == SD_OK ? branch(&c, &p, &pg.mesh, &r, 0.3, 0.003, &b) : rc;
        gz = rc == SD_OK ? first_event(&b, CONT_EV_GRAZE) : NULL;
        ok(gz != NULL && gz->side == MODEL_BACK, "P-1 from omega 0.6 down: a back grazing (%s)",
           rc == SD_OK ? b.msg : "");
        if (gz != NULL) {
            printf("# grazing at omega %.12f, psi %.3g: %s -> %s\n", gz->p, gz->resid,
                   gz->seq_before, gz->seq_after);
            ok(gz->located && fabs(gz->resid) < 1e-10, "solved: |psi| %.2g below 1e-10",
               gz->resid);
            ok(strcmp(gz->seq_before, "gap impact_d") == 0
                   && strcmp(gz->seq_after, "gap impact_d gap impact_k") == 0,
               "one contact episode more past it (%s -> %s)", gz->seq_before, gz->seq_after);
            const cont_point *qa = &b.pt[gz->k], *qb = &b.pt[gz->k + 1];
            ok(gz->graze_kind == CONT_GK_FOLD && (qa->t[2] > 0) != (qb->t[2] > 0)
                   && qa->p > gz->p && qb->p > gz->p && qa->stable != qb->stable,
               "the family turns there: q tangents %.3g, %.3g, both points above it, stability "
               "changes", qa->t[2], qb->t[2]);
            /* Its locus in Fm (continue2 grazing): every point solved to a
             * margin below 1e-10. */
            cont_locus L;
            cont_locus_init(&L);
            cont_opts lopt;
            cont_opts_default(&lopt);
            lopt.maxpts = 4;
            int lr = cont_locus_run(&p, cont_find_param("omega", &e), cont_find_param("Fm", &e),
                                    &G, &pg.mesh, &b, gz, 0.12, &lopt, NULL, NULL, &L, &e);
            double wpsi = 0.0;
            for (size_t k = 0; lr == SD_OK && k < L.n; k++)
                wpsi = tap_worst(wpsi, fabs(L.pt[k].resid));
            ok(lr == SD_OK && L.n == 4 && wpsi < 1e-10,
               "continue2 grazing: %zu points, margins below 1e-10 (%.2g)", L.n, wpsi);
            cont_locus_free(&L);
        }
        cont_branch_free(&b);
        cont_ctx_free(&c);
        pipe_free(&pg);
    }

    /* ===== 6. Bad input changes nothing and says why ===== */
    ok(cont_find_param("z1", &e) == NULL, "z1 (geometry) refused: %s", e.msg);
    ok(cont_find_param("steps", &e) == NULL, "steps (an integer) refused: %s", e.msg);
    ok(cont_find_param("charset", &e) == NULL, "charset refused: %s", e.msg);
    ok(cont_find_param("omega", &e) != NULL && cont_find_param("Fm", &e) != NULL,
       "omega and Fm accepted");
    stand_in(&p, 0.686);
    if (orbit_after(&p, NULL, 300, 1, &r) == SD_OK) {
        cont_ctx_init(&c, &p, cont_find_param("omega", &e), &G, NULL, &e);
        cont_branch_init(&b);
        ok(cont_start(&c, &r, 0.686, &(cont_opts){0}, &b, &e) == SD_EINVAL && b.n == 0,
           "a target equal to the start refused: %s", e.msg);
        ok(cont_start(&c, &r, 1e9, &(cont_opts){0}, &b, &e) == SD_EINVAL,
           "a target outside omega's range refused: %s", e.msg);
        cont_event ev = {.type = CONT_EV_FOLD, .located = 1};
        cont_branch b3;
        cont_branch_init(&b3);
        ok(cont_start_pd(&c, &b, &ev, 0.7, &(cont_opts){0}, &b3, &e) == SD_EINVAL,
           "branch switching at a fold refused: %s", e.msg);
        cont_branch_free(&b);
        cont_ctx_free(&c);
    } else
        ok(0, "P-1 for the bad input");
    return tap_done();
}
