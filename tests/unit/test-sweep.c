/* test-sweep.c - bifurcation sweeps: the same numbers for any number of
 * threads and shards, the point cache, extension on the same grid,
 * transitions by bisection against a closed form (two in one grid interval
 * too), files and merging. */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/period.h"
#include "core/sweep.h"
#include "core/lyapunov.h"
#include "core/model.h"
#include "fixtures.h"
#include "tap.h"

static geom_pair G;
static sd_params P;

/* Threads the core can run: without OpenMP a sweep asked for N threads runs
 * on one (and says so in sweep.threads); the comparisons across thread
 * counts then compare a run with itself and are skipped. */
#ifdef _OPENMP
#define HAVE_THREADS 1
#else
#define HAVE_THREADS 0
#endif
#define NO_THREADS "built without OpenMP"

static void
spec_omega(sweep_spec *s, double from, double to, int n)
{
    memset(s, 0, sizeof *s);
    snprintf(s->param, sizeof s->param, "omega");
    s->from = from;
    s->to = to;
    s->n = n;
    s->dirs = SWEEP_UP;
    s->start = SWEEP_START_CONTINUE;
    s->transient = 100;
    s->keep = 40;
    s->chunk = 4;
}

static void
env_init(sweep_env *e, int threads, sweep_cache *c)
{
    memset(e, 0, sizeof *e);
    e->geom = &G;
    e->tables = NULL;
    e->threads = threads;
    e->cache = c;
}

/* Initialise and run; returns the status of sweep_run. */
static int
run(sweep *sw, const sweep_spec *s, const sd_params *p, const sweep_env *e)
{
    sd_err err;
    if (sweep_init(sw, s, p, &err) != SD_OK) {
        printf("# init: %s\n", err.msg);
        return -1;
    }
    int rc = sweep_run(sw, e, &err);
    if (rc != SD_OK)
        printf("# run: %s\n", err.msg);
    return rc;
}

/* Motion-type counts, for the diagnostics. */
static void
census(const sweep *sw, const char *label)
{
    int per = 0, other = 0;
    for (int i = 0; i < sw->spec.n; i++)
        if (sw->pts[0][i].period > 0)
            per++;
        else
            other++;
    printf("# %s: %d periodic, %d aperiodic points\n", label, per, other);
}

static void
test_threads(void)
{
    sweep_spec s;
    sweep_env e;
    sweep a, b, c;
    spec_omega(&s, 0.5, 2.5, 21);
    env_init(&e, 1, NULL);
    ok(run(&a, &s, &P, &e) == SD_OK && a.computed == 21 && a.threads == 1,
       "1 thread: 21 points computed");
    census(&a, "omega 0.5..2.5");
    /* run() first: the order in which ok()'s arguments are evaluated is
     * unspecified, and the messages printed the threads before the run. */
    env_init(&e, 2, NULL);
    int rb = run(&b, &s, &P, &e);
    ok(rb == SD_OK && b.computed == 21 && b.threads == (HAVE_THREADS ? 2 : 1),
       "2 threads asked: 21 points computed on %d", b.threads);
    env_init(&e, 3, NULL);
    int rc3 = run(&c, &s, &P, &e);
    ok(rc3 == SD_OK && c.threads == (HAVE_THREADS ? 3 : 1), "3 threads asked: run on %d",
       c.threads);
    int nd = -2, nm = -2, same_ab, same_ac;
    if (HAVE_THREADS) {
        same_ab = sweep_equal(&a, &b, &nd, &nm);
        ok(same_ab, "1 and 2 threads: identical bit for bit (%d differ)", nd);
        same_ac = sweep_equal(&a, &c, &nd, &nm);
        ok(same_ac, "1 and 3 threads: identical bit for bit (%d differ)", nd);
    } else {
        skip(NO_THREADS, "1 and 2 threads: identical bit for bit");
        skip(NO_THREADS, "1 and 3 threads: identical bit for bit");
    }
    int varied = 0;
    for (int i = 1; i < 21; i++)
        varied |= sweep_compare_points(&a.pts[0][i - 1], &a.pts[0][i]) != 0;
    ok(varied, "the sweep crosses at least one change of motion or contact");

    /* An adaptive method too: each point resets the stepper's memory (GSL
     * reuses the last derivative as the next first stage), so what a
     * thread computed before does not leak into the next point. */
    sd_params q = P;
    q.method = SD_METHOD_RK8PD;
    q.tol = 1e-8;
    q.steps = 32;
    sweep r1, r2;
    spec_omega(&s, 0.7, 1.8, 12);
    s.transient = 40;
    s.keep = 12;
    s.start = SWEEP_START_FIXED;
    env_init(&e, 1, NULL);
    int rr1 = run(&r1, &s, &q, &e);
    env_init(&e, 2, NULL);
    int rr2 = run(&r2, &s, &q, &e);
    /* Two sweeps whose points all failed compare equal: every point must
     * have been computed first. */
    int ok12 = rr1 == SD_OK && rr2 == SD_OK;
    for (int i = 0; ok12 && i < 12; i++)
        ok12 = r1.pts[0][i].status == SWEEP_PT_OK && r2.pts[0][i].status == SWEEP_PT_OK;
    ok(ok12, "rk8pd, 1 and 2 threads: every point computed");
    if (HAVE_THREADS) {
        same_ab = sweep_equal(&r1, &r2, &nd, &nm);
        ok(ok12 && same_ab, "rk8pd, 1 and 2 threads: identical bit for bit (%d differ)", nd);
    } else {
        skip(NO_THREADS, "rk8pd, 1 and 2 threads: identical bit for bit");
    }
    sweep_free(&r1);
    sweep_free(&r2);
    spec_omega(&s, 0.5, 2.5, 21);

    /* A chunk starts from the fixed state: its first point is the point
     * of a fixed-start sweep at the same value. */
    sweep f;
    s.start = SWEEP_START_FIXED;
    env_init(&e, 2, NULL);
    run(&f, &s, &P, &e);
    int same = 1;
    for (int i = 0; i < 21; i++) {
        const sweep_point *pc = &a.pts[0][i], *pf = &f.pts[0][i];
        int start = (a.grid.k0 + i) % a.spec.chunk == 0;
        int eq = pc->npc == pf->npc
                 && memcmp(pc->x, pf->x, (size_t)pc->npc * sizeof *pc->x) == 0;
        if (start && !eq)
            same = 0;
    }
    ok(same, "every chunk's first point equals the fixed-start point");
    sweep_free(&a);
    sweep_free(&b);
    sweep_free(&c);
    sweep_free(&f);
}

static void
test_cache(void)
{
    sweep_spec s;
    sweep_env e;
    sweep a, b, c, d, full;
    sweep_cache *cache = sweep_cache_alloc(0);
    spec_omega(&s, 0.5, 2.5, 21);
    env_init(&e, 2, cache);
    run(&a, &s, &P, &e);
    ok(a.computed == 21 && a.reused == 0, "first run computes 21 points");
    run(&b, &s, &P, &e);
    ok(b.computed == 0 && b.reused == 21, "second run computes nothing, reuses 21 (%ld, %ld)",
       b.computed, b.reused);
    ok(sweep_equal(&a, &b, NULL, NULL), "reused points are the computed ones");

    /* The same 0.1 grid, 5 more points: only the new ones (up, continue). */
    spec_omega(&s, 0.5, 3.0, 26);
    run(&c, &s, &P, &e);
    ok(c.computed == 5 && c.reused == 21, "extension to 3.0 computes the 5 new points only "
       "(%ld computed, %ld reused)", c.computed, c.reused);
    env_init(&e, 1, NULL);
    run(&full, &s, &P, &e);
    ok(sweep_equal(&c, &full, NULL, NULL), "the extended sweep equals a fresh one");

    /* Down: the old partial top chunk now starts higher, so it is redone. */
    env_init(&e, 2, cache);
    spec_omega(&s, 0.5, 2.5, 21);
    s.dirs = SWEEP_DOWN;
    sweep_free(&a);
    run(&a, &s, &P, &e);
    spec_omega(&s, 0.5, 3.0, 26);
    s.dirs = SWEEP_DOWN;
    run(&d, &s, &P, &e);
    ok(d.computed == 7 && d.reused == 19, "down extension: 5 new points and the 2 of the old "
       "partial chunk (%ld computed, %ld reused)", d.computed, d.reused);

    /* A refined window on a finer grid shares nothing it should not. */
    size_t np, nb;
    unsigned long hits, misses;
    sweep_cache_stats(cache, &np, &nb, &hits, &misses);
    ok(np == 21 + 5 + 21 + 7 && nb > 0, "cache holds %zu points (%zu bytes)", np, nb);

    /* The exponent later: computed for the cached points that lack it. */
    sweep l;
    spec_omega(&s, 0.5, 2.5, 21);
    s.lyap = 1;
    run(&l, &s, &P, &e);
    int have = 0, nolam = 0;
    for (int i = 0; i < 21; i++) {
        have += l.pts[0][i].have_lambda != 0;   /* SWEEP_LAMBDA_*: a kind, not a count */
        nolam += b.pts[0][i].have_lambda == 0;
    }
    ok(l.computed == 0 && l.lyap_added == nolam && have == 21,
       "--lyap on cached points computes only the %d missing exponents (%ld)", nolam,
       l.lyap_added);
    int consistent = 1;
    for (int i = 0; i < 21; i++)
        if (b.pts[0][i].have_lambda && b.pts[0][i].lambda != l.pts[0][i].lambda)
            consistent = 0;
    ok(consistent, "exponents computed with the point equal those added later");

    /* With impacts (issue 21 item 4): a periodic point's exponent is its
     * orbit's Floquet exponent (Newton from the point's end state, the
     * variational monodromy through the impact episodes), recorded as such.
     * A windowed estimate converges to it as 1/window (the tangent's
     * oscillation about the decay, 1.2e-3 over 200 periods in
     * test-lyapunov): over 4000 periods it must lie within 2e-4 of it.
     * Aperiodic points keep the windowed estimate. */
    {
        sd_params pi = P;
        pi.impacts = SD_IMPACTS_BOUNDARY;
        pi.Fm = 0.1;
        pi.xi = 0.15;
        pi.eps = 0.2;
        sweep li;
        sweep_spec si;
        spec_omega(&si, 0.7, 0.9, 5);
        si.transient = 400;
        si.keep = 100;
        si.lyap = 1;
        sweep_env ei;
        env_init(&ei, 1, NULL);
        int rl = run(&li, &si, &pi, &ei);
        int nf = 0, nw = 0, ncmp = 0, good = rl == SD_OK;
        double worst = 0.0;
        model mi;
        model_init(&mi);
        sd_err me;
        good &= model_build(&mi, &pi, &G, NULL, &me) == SD_OK;
        for (int i = 0; good && i < si.n; i++) {
            sweep_point *q = &li.pts[0][i];
            if (q->period > 0) {
                nf += q->have_lambda == SWEEP_LAMBDA_FLOQUET;
                sd_params pq = pi;
                pq.omega = q->value;
                lyap_result lb;
                if (model_build(&mi, &pq, &G, NULL, &me) == SD_OK
                    && lyap_benettin(&mi, &q->end, 4000, 0.0, NULL, NULL, &lb, &me) == SD_OK) {
                    worst = tap_worst(worst, fabs(lb.lambda - q->lambda));
                    ncmp++;
                }
                good &= q->lambda < 0.0;
            } else {
                nw += q->have_lambda == SWEEP_LAMBDA_WINDOW;
            }
        }
        model_free(&mi);
        int nper = 0;
        for (int i = 0; i < si.n && rl == SD_OK; i++)
            nper += li.pts[0][i].period > 0;
        printf("# impacts: %d periodic points (%d Floquet), %d windowed; worst |windowed(4000) "
               "- Floquet| %.3g\n", nper, nf, nw, worst);
        ok(good && nper > 0 && nf == nper && nw == si.n - nper,
           "--lyap with impacts: the %d periodic points take their orbit's Floquet exponent, "
           "recorded as such", nper);
        /* Every periodic point compared (a failed estimate once left worst 0). */
        ok(ncmp == nper && nper > 0 && worst < 2e-4,
           "windowed estimates over 4000 periods within 2e-4 of them (%.2g, %d of %d compared)",
           worst, ncmp, nper);
        sweep_free(&li);
    }

    /* Fixed start: up and down share every point. */
    sweep both;
    spec_omega(&s, 0.5, 2.5, 21);
    s.start = SWEEP_START_FIXED;
    s.dirs = SWEEP_BOTH;
    sweep_cache_clear(cache);
    run(&both, &s, &P, &e);
    ok(both.computed == 21 && both.ndir == 1, "--both --start fixed: the directions coincide, "
       "21 points computed once (%ld)", both.computed);
    sweep_free(&a);
    sweep_free(&b);
    sweep_free(&c);
    sweep_free(&d);
    sweep_free(&full);
    sweep_free(&l);
    sweep_free(&both);
    sweep_cache_free(cache);
}

/*
 * Zero-mean contact loss of the linear oscillator in mesh: with constant
 * stiffness k = 1, impacts off and h = 1, while in contact the motion is
 * x = D + Fm + A cos(omega tau - psi), A = eps omega^2/sqrt((1 - omega^2)^2
 * + (c omega)^2).  Contact is lost when A > Fm, that is above
 * eps* = Fm sqrt((1 - omega^2)^2 + (c omega)^2)/omega^2.
 */
static void
test_transitions(void)
{
    sd_params p = P;
    p.mesh_stiffness = SD_KW_CONSTANT;
    p.omega = 1.2;
    double c = p.xi, w = p.omega;
    double eps_star = p.Fm * sqrt((1 - w * w) * (1 - w * w) + c * c * w * w) / (w * w);
    sweep_spec s;
    memset(&s, 0, sizeof s);
    snprintf(s.param, sizeof s.param, "eps");
    s.from = 0.01;
    s.to = 0.06;
    s.n = 11;
    s.dirs = SWEEP_UP;
    s.start = SWEEP_START_CONTINUE;
    s.transient = 100;
    s.keep = 20;
    sweep sw;
    sweep_env e;
    sweep_cache *cache = sweep_cache_alloc(0);
    env_init(&e, 2, cache);
    ok(run(&sw, &s, &p, &e) == SD_OK, "eps sweep of the linear oscillator");
    sweep_transition *tr = NULL;
    size_t n = 0;
    sd_err err;
    int rc = sweep_transitions(&sw, &e, 1e-6, &tr, &n, &err);
    for (size_t k = 0; k < n; k++) {
        char a[40], b[40], c1[60], c2[60];
        sweep_motion_name(&tr[k].before, a, sizeof a);
        sweep_motion_name(&tr[k].after, b, sizeof b);
        sweep_modes_name(tr[k].before.modes, c1, sizeof c1);
        sweep_modes_name(tr[k].after.modes, c2, sizeof c2);
        printf("# transition at %.8g: %s %s region %u -> %s %s region %u (what %u)\n",
               tr[k].value, a, c1, tr[k].before.region, b, c2, tr[k].after.region,
               tr[k].what);
    }
    /* Just above eps* the teeth come back into contact in the single-tooth
     * zone; as the amplitude grows the re-entry moves into the double zone. */
    ok(rc == SD_OK && n == 2, "two transitions (%zu)", n);
    if (n == 2)
        ok(tr[1].what == SWEEP_CH_REGION && tr[1].before.region == SWEEP_RG_DRIVE_SINGLE
               && tr[1].after.region == SWEEP_RG_DRIVE_DOUBLE && tr[1].value > eps_star,
           "then the contact re-entry moves from the single to the double zone at %.6f",
           tr[1].value);
    if (n >= 1) {
        ok(tr[0].what == (SWEEP_CH_CONTACT | SWEEP_CH_REGION)
               && tr[0].after.region == SWEEP_RG_DRIVE_SINGLE,
           "the first changes the contact states and the region (re-entry, single zone)");
        ok(tr[0].refined && tr[0].hi - tr[0].lo <= 1e-6, "bisected to 1e-6 (%d midpoints)",
           tr[0].bisections);
        ok(tr[0].before.modes == (1u << INTEG_MESH_D)
               && tr[0].after.modes == ((1u << INTEG_MESH_D) | (1u << INTEG_GAP)),
           "from mesh only to mesh and gap");
        /* The loss is seen once the dip below D is caught at a step end:
         * a dip of depth d lasts about 2 sqrt(2 d/(A omega^2)), one step
         * (T/128) when d ~ 3e-5, that is about 1e-5 in eps.  1e-4 leaves
         * room; the bisection itself is 1e-6. */
        is_abs(tr[0].value, eps_star, 1e-4, "critical eps %.7f against %.7f", tr[0].value,
               eps_star);
    }
    free(tr);
    size_t np0, np1, nb;
    unsigned long h, m;
    sweep_cache_stats(cache, &np0, &nb, &h, &m);
    rc = sweep_transitions(&sw, &e, 1e-6, &tr, &n, &err);
    sweep_cache_stats(cache, &np1, &nb, &h, &m);
    ok(rc == SD_OK && n == 2 && tr[0].bisections > 0 && np1 == np0,
       "transitions again: every midpoint from the cache (%zu points held)", np1);
    free(tr);
    rc = sweep_transitions(&sw, &e, 0.0, &tr, &n, &err);
    ok(rc == SD_OK && n == 2 && !tr[0].refined && tr[0].bisections == 0
           && fabs(tr[0].hi - tr[0].lo - 0.005) < 1e-12, "tolerance 0: the grid bracket");
    free(tr);
    sweep_free(&sw);
    sweep_cache_free(cache);
}

/* The linear oscillator of test_transitions on one grid interval that
 * holds both of its changes: eps 0.01 (in mesh) and 0.045 (contact lost,
 * re-entry in the double zone), with the single-zone re-entry between.
 * (Not up to 0.06: from rest there, as the down sweep starts, the pair
 * settles on another orbit that lives down to 0.0514.) */
static void
eps_spec(sweep_spec *s, double to, int n, int dirs)
{
    memset(s, 0, sizeof *s);
    snprintf(s->param, sizeof s->param, "eps");
    s->from = 0.01;
    s->to = to;
    s->n = n;
    s->dirs = dirs;
    s->start = SWEEP_START_CONTINUE;
    s->transient = 100;
    s->keep = 20;
}

static int
same_point_class(const sweep_point *a, const sweep_point *b)
{
    return sweep_compare_points(a, b) == 0 && a->status == b->status;
}

static void
test_two_changes(void)
{
    sd_params p = P;
    p.mesh_stiffness = SD_KW_CONSTANT;
    p.omega = 1.2;
    double c = p.xi, w = p.omega;
    double eps_star = p.Fm * sqrt((1 - w * w) * (1 - w * w) + c * c * w * w) / (w * w);
    const double tol = 1e-6;
    sweep_spec s;
    sweep fine, one, one1;
    sweep_env e, e1;
    sd_err err;
    sweep_cache *cache = sweep_cache_alloc(0), *cache1 = sweep_cache_alloc(0);
    env_init(&e, 2, cache);
    env_init(&e1, 1, cache1);

    /* The reference: the 11-point grid puts each change in its own interval. */
    eps_spec(&s, 0.06, 11, SWEEP_UP);
    ok(run(&fine, &s, &p, &e) == SD_OK, "eps 0.01..0.06 in 11 points");
    sweep_transition *tf = NULL, *tr = NULL, *t1 = NULL;
    size_t nf = 0, n = 0, n1 = 0;
    int rc = sweep_transitions(&fine, &e, tol, &tf, &nf, &err);
    ok(rc == SD_OK && nf == 2 && tf[0].i != tf[1].i, "11 points: two changes in two intervals");

    /* Two points: one interval, whose ends differ in the contact states and
     * the region.  The midpoints 0.0275, 0.03625 and 0.031875 are each like
     * one end; the fourth, 0.0340625 (single-zone re-entry), is like
     * neither, and both of its sides must be followed. */
    eps_spec(&s, 0.045, 2, SWEEP_BOTH);
    ok(run(&one, &s, &p, &e) == SD_OK, "eps 0.01..0.045 in 2 points, both directions");
    ok(sweep_compare_points(&one.pts[0][0], &one.pts[0][1])
           == (SWEEP_CH_CONTACT | SWEEP_CH_REGION),
       "the ends differ in the contact states and the region");
    size_t np0, np1, nb;
    unsigned long h, m;
    sweep_cache_stats(cache, &np0, &nb, &h, &m);
    rc = sweep_transitions(&one, &e, tol, &tr, &n, &err);
    sweep_cache_stats(cache, &np1, &nb, &h, &m);
    for (size_t k = 0; k < n; k++) {
        char a[200], b[200];
        sweep_region_name(tr[k].before.region, a, sizeof a);
        sweep_region_name(tr[k].after.region, b, sizeof b);
        printf("# %s %zu: %.10g +- %.3g, %s -> %s (what %u, %d midpoints)\n",
               tr[k].dir == SWEEP_UP ? "up" : "down", k, tr[k].value,
               0.5 * (tr[k].hi - tr[k].lo), a, b, tr[k].what, tr[k].bisections);
    }
    ok(rc == SD_OK && n == 4, "both changes listed in each direction (%zu transitions)", n);
    if (rc == SD_OK && n == 4) {
        for (int d = 0; d < 2; d++) {
            const sweep_transition *x = &tr[2 * d], *y = &tr[2 * d + 1];
            int up = d == 0;
            const char *dn = up ? "up" : "down";
            ok(x->dir == (up ? SWEEP_UP : SWEEP_DOWN) && y->dir == x->dir && x->i == 0
                   && y->i == 0, "%s: both from grid interval 0", dn);
            ok(x->refined && y->refined && x->hi - x->lo <= tol && y->hi - y->lo <= tol,
               "%s: both bracketed below %g (%.3g, %.3g)", dn, tol, x->hi - x->lo,
               y->hi - y->lo);
            ok(x->hi < y->lo, "%s: in order of value, apart (%.8f < %.8f)", dn, x->value,
               y->value);
            /* Up the lower change leads into the middle state and the higher
             * one out of it; down the other way round. */
            const sweep_point *mid_a = up ? &x->after : &y->after;
            const sweep_point *mid_b = up ? &y->before : &x->before;
            ok(same_point_class(mid_a, mid_b) && mid_a->region == SWEEP_RG_DRIVE_SINGLE
                   && mid_a->modes == ((1u << INTEG_MESH_D) | (1u << INTEG_GAP)),
               "%s: the changes meet in the single-zone re-entry", dn);
            ok(x->what == (SWEEP_CH_CONTACT | SWEEP_CH_REGION) && y->what == SWEEP_CH_REGION,
               "%s: contact+region, then region", dn);
            /* The loss of contact against the closed form, as in
             * test_transitions (1e-4: a dip is caught at a step end). */
            is_abs(x->value, eps_star, 1e-4, "%s: contact lost at %.7f (closed form %.7f)", dn,
                   x->value, eps_star);
            /* The zone change has no closed form: the 11-point sweep's
             * bracket.  Each bracket (width <= tol) holds the change of the
             * same P-1 orbit (100 transient periods at xi 0.15 erase the
             * start state), so their centres lie within tol. */
            if (nf == 2)
                is_abs(y->value, tf[1].value, tol, "%s: zone change at %.8f as on the fine grid "
                       "(%.8f)", dn, y->value, tf[1].value);
        }
        /* Every midpoint is new (no other sweep continued from these
         * predecessors) and counted with exactly one transition. */
        size_t mids = 0;
        for (size_t k = 0; k < n; k++)
            mids += (size_t)tr[k].bisections;
        ok(mids == np1 - np0 && mids > 0, "each midpoint counted once (%zu, %zu computed)",
           mids, np1 - np0);
    }
    /* Chunks of one point: the later neighbour starts from rest, and of the
     * two changes only the last in sweep order (up: the higher, down: the
     * lower) may be a jump to another attractor. */
    {
        sweep ch;
        sweep_transition *tc = NULL;
        size_t nc = 0;
        sweep_spec s1 = s;
        s1.chunk = 1;
        ok(run(&ch, &s1, &p, &e) == SD_OK, "the same interval in chunks of 1");
        rc = sweep_transitions(&ch, &e, tol, &tc, &nc, &err);
        ok(rc == SD_OK && nc == 4 && !tc[0].chunk_start && tc[1].chunk_start
               && tc[2].chunk_start && !tc[3].chunk_start,
           "chunk start marked once per interval and direction, on the last change swept");
        free(tc);
        sweep_free(&ch);
    }
    /* One thread, its own cache: the same list bit for bit. */
    ok(run(&one1, &s, &p, &e1) == SD_OK, "the same sweep with one thread");
    rc = sweep_transitions(&one1, &e1, tol, &t1, &n1, &err);
    int same = rc == SD_OK && n1 == n;
    for (size_t k = 0; same && k < n; k++)
        same = t1[k].lo == tr[k].lo && t1[k].hi == tr[k].hi && t1[k].what == tr[k].what
               && t1[k].bisections == tr[k].bisections;
    ok(same, "1 and 2 threads: the same transitions bit for bit");
    /* Again: every midpoint of both branches from the cache. */
    sweep_cache_stats(cache, &np0, &nb, &h, &m);
    free(t1);
    rc = sweep_transitions(&one, &e, tol, &t1, &n1, &err);
    sweep_cache_stats(cache, &np1, &nb, &h, &m);
    ok(rc == SD_OK && n1 == n && np1 == np0, "again: nothing new computed (%zu points held)",
       np1);
    free(t1);
    free(tr);
    free(tf);
    sweep_free(&fine);
    sweep_free(&one);
    sweep_free(&one1);
    sweep_cache_free(cache);
    sweep_cache_free(cache1);
}

/* Back-side impacts and back-side meshing are told apart: a change in
 * only one of them is a transition, named as such. */
static void
test_back_side(void)
{
    sweep_point a, b;
    char buf[80];
    memset(&a, 0, sizeof a);
    a.status = SWEEP_PT_OK;
    a.cls = PERIOD_PERIODIC;
    a.period = 2;
    a.modes = (1u << INTEG_GAP) | (1u << INTEG_MESH_D) | (1u << INTEG_IMPACT_D)
              | (1u << INTEG_IMPACT_K);
    b = a;
    ok(sweep_compare_points(&a, &b) == 0, "the same point: no change");
    sweep_back_name(a.modes, buf, sizeof buf);
    ok(strcmp(buf, "back impact") == 0, "impact_k without mesh_k: '%s'", buf);
    b.modes |= 1u << INTEG_MESH_K;
    sweep_back_name(b.modes, buf, sizeof buf);
    ok(strcmp(buf, "back impact+mesh") == 0, "impact_k and mesh_k: '%s'", buf);
    unsigned w = sweep_compare_points(&a, &b);
    sweep_change_name(w, buf, sizeof buf);
    ok(w == (SWEEP_CH_CONTACT | SWEEP_CH_BACK_MESH) && strcmp(buf, "contact+back-mesh") == 0,
       "back meshing appears alone: %s", buf);
    b.modes &= ~(1u << INTEG_IMPACT_K);
    sweep_back_name(b.modes, buf, sizeof buf);
    ok(strcmp(buf, "back mesh") == 0, "mesh_k without impact_k: '%s'", buf);
    w = sweep_compare_points(&a, &b);
    sweep_change_name(w, buf, sizeof buf);
    ok(w == (SWEEP_CH_CONTACT | SWEEP_CH_BACK_MESH | SWEEP_CH_BACK_IMPACT)
           && strcmp(buf, "contact+back-mesh+back-impact") == 0, "both swap: %s", buf);
    b = a;
    b.modes &= ~(1u << INTEG_IMPACT_K);
    b.region = SWEEP_RG_DRIVE_DOUBLE;
    sweep_back_name(b.modes, buf, sizeof buf);
    w = sweep_compare_points(&a, &b);
    ok(buf[0] == '\0' && w == (SWEEP_CH_CONTACT | SWEEP_CH_BACK_IMPACT | SWEEP_CH_REGION),
       "back impacts go, no back contact left ('%s', what %u)", buf, w);
    b = a;
    b.modes &= ~(1u << INTEG_MESH_D);
    ok(sweep_compare_points(&a, &b) == SWEEP_CH_CONTACT, "a drive-side change names no back "
       "state");
    sweep_change_name(SWEEP_CH_MOTION | SWEEP_CH_REGION, buf, sizeof buf);
    ok(strcmp(buf, "motion+region") == 0, "change words in order: %s", buf);
}

static void
test_shards(void)
{
    sweep_spec s;
    sweep_env e;
    sweep full, sh[3];
    spec_omega(&s, 0.5, 2.5, 21);
    s.dirs = SWEEP_BOTH;
    env_init(&e, 2, NULL);
    run(&full, &s, &P, &e);
    int nt = sweep_ntasks(&full), part = 1;
    for (int j = 0; j < nt; j++) {
        int in = 0;
        for (int k = 1; k <= 3; k++)
            in += sweep_task_in_shard(j, k, 3);
        part &= in == 1;
    }
    ok(part, "shards 1..3 of 3 partition the %d tasks", nt);
    long total = 0;
    int once = 1;
    for (int k = 0; k < 3; k++) {
        e.shard_i = k + 1;
        e.shard_n = 3;
        run(&sh[k], &s, &P, &e);
        total += sh[k].computed;
    }
    for (int d = 0; d < 2; d++)
        for (int i = 0; i < 21; i++) {
            int have = 0;
            for (int k = 0; k < 3; k++)
                have += sh[k].pts[d][i].status != SWEEP_PT_MISSING;
            once &= have == 1;
        }
    ok(total == 42 && once, "each of the 42 points is computed by exactly one shard");

    /* Files: write each shard, read it back, merge. */
    sweep back[3];
    const sweep *parts[3];
    int rt = 1;
    for (int k = 0; k < 3; k++) {
        FILE *f = tmpfile();
        sd_err err;
        if (f == NULL || sweep_write(f, &sh[k], &err) != SD_OK) {
            rt = 0;
            continue;
        }
        rewind(f);
        if (sweep_read(f, &back[k], &err) != SD_OK) {
            printf("# read: %s\n", err.msg);
            rt = 0;
        }
        fclose(f);
        rt &= sweep_equal(&sh[k], &back[k], NULL, NULL) && back[k].shard_i == k + 1
              && back[k].shard_n == 3;
        parts[k] = &back[k];
    }
    ok(rt, "shard files read back bit for bit");
    sweep merged;
    sd_err err;
    int rc = sweep_merge(&merged, parts, 3, &err);
    ok(rc == SD_OK && merged.shard_n == 0, "three shards merge");
    ok(rc == SD_OK && sweep_equal(&merged, &full, NULL, NULL),
       "the merged shards equal the unsharded sweep bit for bit");
    if (rc == SD_OK)
        sweep_free(&merged);

    /* Refusals. */
    const sweep *two[2] = {parts[0], parts[1]};
    rc = sweep_merge(&merged, two, 2, &err);
    ok(rc == SD_EINVAL && strstr(err.msg, "missing: 3/3") != NULL, "a missing shard: %s",
       err.msg);
    const sweep *dup[3] = {parts[0], parts[1], parts[1]};
    rc = sweep_merge(&merged, dup, 3, &err);
    ok(rc == SD_EINVAL && strstr(err.msg, "repeats shard 2/3") != NULL, "a repeated shard: %s",
       err.msg);
    sweep other;
    sd_params q = P;
    q.xi = 0.2;
    e.shard_i = 3;
    run(&other, &s, &q, &e);
    const sweep *mixed[3] = {parts[0], parts[1], &other};
    rc = sweep_merge(&merged, mixed, 3, &err);
    ok(rc == SD_EINVAL && strstr(err.msg, "other parameters (xi 0.15 vs 0.2)") != NULL,
       "a shard of another sweep: %s", err.msg);
    sweep_free(&other);
    spec_omega(&s, 0.5, 3.0, 26);
    s.dirs = SWEEP_BOTH;
    run(&other, &s, &P, &e);
    mixed[2] = &other;
    rc = sweep_merge(&merged, mixed, 3, &err);
    ok(rc == SD_EINVAL && strstr(err.msg, "file 3 is another sweep: omega 0.5..3") != NULL,
       "a shard of another range: %s", err.msg);
    const sweep *whole[2] = {&full, &full};
    rc = sweep_merge(&merged, whole, 2, &err);
    ok(rc == SD_EINVAL && strstr(err.msg, "whole sweep") != NULL,
       "whole sweeps are not merged: %s", err.msg);
    sweep half;
    spec_omega(&s, 0.5, 2.5, 21);
    s.dirs = SWEEP_BOTH;
    e.shard_i = 2;
    e.shard_n = 2;
    run(&half, &s, &P, &e);
    const sweep *counts[3] = {parts[0], parts[1], &half};
    rc = sweep_merge(&merged, counts, 3, &err);
    ok(rc == SD_EINVAL && strstr(err.msg, "file 3 is a shard of 2, file 1 of 3") != NULL,
       "shards of another count: %s", err.msg);
    sweep_free(&half);

    /* A damaged file. */
    FILE *f = tmpfile();
    sweep_write(f, &full, &err);
    rewind(f);
    char *txt = NULL;
    size_t cap = 0, len = 0;
    int ch;
    while ((ch = fgetc(f)) != EOF) {
        if (len + 2 > cap)
            txt = realloc(txt, cap = 2 * cap + 4096);
        txt[len++] = (char)ch;
    }
    txt[len] = '\0';
    fclose(f);
    char *xi = strstr(txt, "par xi 0 0.14999999999999999");
    ok(xi != NULL, "the file records every parameter exactly");
    if (xi != NULL) {
        memcpy(xi, "par xi 0 0.25000000000000000", 28);
        f = tmpfile();
        fputs(txt, f);
        rewind(f);
        sweep bad;
        rc = sweep_read(f, &bad, &err);
        ok(rc == SD_EINVAL && strstr(err.msg, "does not match") != NULL, "an edited file is "
           "refused: %s", err.msg);
        fclose(f);
    }
    f = tmpfile();
    fwrite(txt, 1, len / 2, f);
    rewind(f);
    sweep bad;
    rc = sweep_read(f, &bad, &err);
    ok(rc == SD_EINVAL, "a truncated file is refused: %s", err.msg);
    fclose(f);
    /* The same file under format 1 (keys from the mistyped hash basis). */
    char *ver = strstr(txt, "spurdyn-sweep 2\n");
    ok(ver == txt, "the file starts with its format, 2");
    if (ver == txt) {
        ver[14] = '1';
        f = tmpfile();
        fputs(txt, f);
        rewind(f);
        rc = sweep_read(f, &bad, &err);
        ok(rc == SD_EINVAL && strstr(err.msg, "format 1 is from an older spurdyn") != NULL
           && strstr(err.msg, "run the sweep again") != NULL, "a format-1 file is refused: %s",
           err.msg);
        fclose(f);
    }
    free(txt);

    sweep_free(&other);
    sweep_free(&full);
    for (int k = 0; k < 3; k++) {
        sweep_free(&sh[k]);
        sweep_free(&back[k]);
    }
}

/* The key hash is 64-bit FNV-1a: its published test vectors (the empty
 * input gives the offset basis).  Exact: integer arithmetic. */
static void
test_hash(void)
{
    ok(SD_HASH_INIT == 0xcbf29ce484222325ull, "SD_HASH_INIT is the FNV-1a offset basis");
    ok(sd_hash_bytes(SD_HASH_INIT, "", 0) == 0xcbf29ce484222325ull, "FNV-1a of \"\"");
    ok(sd_hash_bytes(SD_HASH_INIT, "a", 1) == 0xaf63dc4c8601ec8cull, "FNV-1a of \"a\"");
    ok(sd_hash_bytes(SD_HASH_INIT, "foobar", 6) == 0x85944171f73967e8ull,
       "FNV-1a of \"foobar\"");
    ok(sd_hash_bytes(sd_hash_bytes(SD_HASH_INIT, "foo", 3), "bar", 3) == 0x85944171f73967e8ull,
       "FNV-1a continues: \"foo\" then \"bar\" is \"foobar\"");
}

/* The text buffer of the file writer: appends, growth, the NUL. */
static void
test_buf(void)
{
    sd_buf b = {0};
    sd_buf_put(&b, "ab", 2);
    for (int i = 0; i < 1000; i++)
        sd_buf_printf(&b, " %04d", i);
    sd_buf_put(&b, "!", 1);
    ok(!b.bad && b.n == 2 + 5000 + 1 && strlen(b.s) == b.n, "sd_buf: %zu characters", b.n);
    ok(b.s != NULL && strncmp(b.s, "ab 0000 0001", 12) == 0
       && strcmp(b.s + b.n - 6, " 0999!") == 0, "sd_buf: the text in order");
    free(b.s);
}

static void
test_errors(void)
{
    sweep_spec s;
    sweep sw;
    sd_err err;
    spec_omega(&s, 0.5, 2.5, 21);
    snprintf(s.param, sizeof s.param, "omgea");
    ok(sweep_init(&sw, &s, &P, &err) == SD_ENOTFOUND, "unknown parameter: %s", err.msg);
    snprintf(s.param, sizeof s.param, "impacts");
    ok(sweep_init(&sw, &s, &P, &err) == SD_EINVAL, "enumerated parameter: %s", err.msg);
    snprintf(s.param, sizeof s.param, "keep");
    ok(sweep_init(&sw, &s, &P, &err) == SD_EINVAL, "keep is protocol: %s", err.msg);
    snprintf(s.param, sizeof s.param, "omega");
    s.n = 1;
    ok(sweep_init(&sw, &s, &P, &err) == SD_EINVAL, "one point: %s", err.msg);
    s.n = 21;
    s.from = 3.0;
    ok(sweep_init(&sw, &s, &P, &err) == SD_EINVAL, "FROM above TO: %s", err.msg);
    s.from = 0.5;
    s.keep = 1;
    ok(sweep_init(&sw, &s, &P, &err) == SD_EINVAL, "keep 1: %s", err.msg);
    spec_omega(&s, 128, 256, 4);
    snprintf(s.param, sizeof s.param, "steps");
    ok(sweep_init(&sw, &s, &P, &err) == SD_EINVAL, "integer parameter, fractional step: %s",
       err.msg);
    s.n = 3;
    ok(sweep_init(&sw, &s, &P, &err) == SD_OK && sweep_value(&sw, 1) == 192.0,
       "integer parameter, step 64");
    sweep_free(&sw);

    /* Grid values: common points of two sweeps on one grid are the same
     * numbers; an offset grid keeps its offset. */
    sweep a, b;
    spec_omega(&s, 0.5, 2.5, 201);
    sweep_init(&a, &s, &P, &err);
    spec_omega(&s, 0.5, 3.0, 251);
    sweep_init(&b, &s, &P, &err);
    int same = 1;
    for (int i = 0; i < 201; i++)
        same &= sweep_value(&a, i) == sweep_value(&b, i) && a.pts[0][i].key == b.pts[0][i].key;
    ok(same && sweep_value(&a, 7) == 0.57 && sweep_value(&b, 250) == 3.0,
       "0.5..2.5/201 and 0.5..3/251 share 201 values and keys");
    sweep_free(&a);
    sweep_free(&b);
    spec_omega(&s, 0.505, 0.535, 4);
    sweep_init(&a, &s, &P, &err);
    ok(sweep_value(&a, 0) == 0.505 && sweep_value(&a, 3) == 0.535, "offset grid 0.505..0.535");
    sweep_free(&a);

    /* Reading the contact tables is part of the key, and a sweep that
     * reads them needs them. */
    spec_omega(&s, 0.5, 2.5, 21);
    sweep_init(&a, &s, &P, &err);
    s.tables = 1;
    sweep_init(&b, &s, &P, &err);
    ok(a.key != b.key && a.pts[0][3].key != b.pts[0][3].key, "tables or none: other keys");
    sweep_env e0;
    env_init(&e0, 1, NULL);
    ok(sweep_run(&b, &e0, &err) == SD_EINVAL, "tables asked, none given: %s", err.msg);
    sweep_free(&a);
    sweep_free(&b);

    /* Cancellation before the first point: nothing computed, all kept. */
    sweep_env e;
    sd_cancel flag = 1;
    env_init(&e, 2, NULL);
    e.cancel = &flag;
    spec_omega(&s, 0.5, 2.5, 21);
    sweep_init(&a, &s, &P, &err);
    int rc = sweep_run(&a, &e, &err);
    ok(rc == SD_EINTR && a.computed == 0 && a.missing == 21, "cancelled: SD_EINTR, 21 missing");
    flag = 0;
    rc = sweep_run(&a, &e, &err);
    ok(rc == SD_OK && a.computed == 21 && a.missing == 0, "run again: all 21 computed");
    sweep_free(&a);
}

int
main(void)
{
    sd_err err;
    gsl_set_error_handler_off();
    fixture_params(&P);
    if (geom_compute(&P, &G, &err) != SD_OK) {
        printf("Bail out! %s\n", err.msg);
        return 1;
    }
    test_threads();
    test_cache();
    test_transitions();
    test_two_changes();
    test_back_side();
    test_shards();
    test_errors();
    test_hash();
    test_buf();
    return tap_done();
}
