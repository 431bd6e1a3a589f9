/* test-batch.c - the lanes (integ_lanes_period) against the scalar path
 * (integ_period), bit for bit: states, counters, extremes, events and
 * samples of every lane, for lane counts around the vector width (1, 2,
 * 3, 8, 13, 17), in every mode (gap, both meshes, impacts on both sides
 * with and without capture, the graded episode ends and plain steps,
 * impacts full with its pulses), with another contact index (pow for d^n),
 * an adaptive method and another grid in the same batch (both run
 * integ_period), a model changed between periods, a lane that runs away,
 * and skipped lanes.  Tolerance: none; every double must be equal. */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/model.h"
#include "core/integrate.h"
#include "core/pow109.h"
#include "core/sweep.h"
#include "core/map.h"
#include "core/basins.h"
#include "fixtures.h"
#include "tap.h"

#define KMAX 17

static geom_pair G;
static const char *ISA;   /* the kernel under test */

/* What a lane's sink saw: a hash of every event's fields that matter. */
typedef struct seen {
    unsigned long long h;
    long n;
} seen;

static void
sink(void *ctx, const integ_event *e)
{
    seen *s = ctx;
    const double d[] = {e->tau, e->phi, e->x, e->v, e->tau_in, e->v_in, e->v_out, e->lam,
                        e->f_peak, e->d_max, e->dur, e->P, e->f_sw};
    const long long k[] = {e->type, e->side, e->zone, e->pair, e->no_capture, (long long)e->m};
    s->h = sd_hash_bytes(s->h, d, sizeof d);
    s->h = sd_hash_bytes(s->h, k, sizeof k);
    s->n++;
}

/* One lane's world: model, workspace, state, outputs. */
typedef struct world {
    model m;
    integ_ws ws;
    integ_state st;
    seen ev;
    integ_ring ring;
    integ_sample buf[4096];
} world;

static void
world_init(world *w, const sd_params *p, double x0, double v0, int ring, int no_peaks)
{
    sd_err e;
    memset(w, 0, sizeof *w);
    model_init(&w->m);
    if (model_build(&w->m, p, &G, NULL, &e) != SD_OK)
        printf("# model_build: %s\n", e.msg);
    integ_ws_init(&w->ws);
    w->ws.sink = sink;
    w->ws.sink_ctx = &w->ev;
    w->ws.no_peaks = no_peaks;
    w->ring.buf = w->buf;
    w->ring.cap = sizeof w->buf / sizeof w->buf[0];
    w->ws.ring = ring ? &w->ring : NULL;
    integ_state_init(&w->st, &w->m, x0, v0);
}

static void
world_free(world *w)
{
    integ_ws_free(&w->ws);
    model_free(&w->m);
}

/* 1 when the two worlds hold the same doubles. */
static int
same(const world *a, const world *b, char *why, size_t n)
{
    if (memcmp(&a->st, &b->st, sizeof a->st) != 0) {
        size_t off = 0;
        while (off < sizeof a->st && ((const unsigned char *)&a->st)[off]
                                         == ((const unsigned char *)&b->st)[off])
            off++;
        snprintf(why, n, "state (first byte apart: %zu of %zu): x %.17g / %.17g, f_peak %.17g / "
                 "%.17g, d_max %.17g / %.17g, mode %d / %d", off, sizeof a->st, a->st.x, b->st.x,
                 a->st.f_peak, b->st.f_peak, a->st.d_max, b->st.d_max, a->st.mode, b->st.mode);
        return 0;
    }
    if (a->ws.n_step != b->ws.n_step || a->ws.n_sub != b->ws.n_sub || a->ws.n_loc != b->ws.n_loc
        || a->ws.modes != b->ws.modes) {
        snprintf(why, n, "counters: steps %llu / %llu, substeps %llu / %llu, located %llu / %llu, "
                 "modes %#x / %#x", (unsigned long long)a->ws.n_step,
                 (unsigned long long)b->ws.n_step, (unsigned long long)a->ws.n_sub,
                 (unsigned long long)b->ws.n_sub, (unsigned long long)a->ws.n_loc,
                 (unsigned long long)b->ws.n_loc, a->ws.modes, b->ws.modes);
        return 0;
    }
    if (memcmp(&a->ws.pmax, &b->ws.pmax, sizeof a->ws.pmax) != 0
        || memcmp(&a->ws.pmin, &b->ws.pmin, sizeof a->ws.pmin) != 0) {
        snprintf(why, n, "extremes %.17g / %.17g", a->ws.pmax, b->ws.pmax);
        return 0;
    }
    if (a->ev.n != b->ev.n || a->ev.h != b->ev.h) {
        snprintf(why, n, "events %ld / %ld", a->ev.n, b->ev.n);
        return 0;
    }
    if (a->ring.total != b->ring.total
        || memcmp(a->buf, b->buf, a->ring.count * sizeof a->buf[0]) != 0) {
        snprintf(why, n, "samples");
        return 0;
    }
    return 1;
}

typedef struct scenario {
    const char *name;
    int impacts, istep, backside, method;
    double n;                 /* contact index */
    double Fm0, dFm;          /* the lanes' loads: Fm0 + k dFm */
    int ring, no_peaks;
    int odd_grid;             /* lane 1 on another grid (steps) */
} scenario;

/* K lanes of a scenario over `periods` periods, the lanes against the
 * scalar path; lane k at omega 0.6 + 0.13 k (every mode on the way). */
static void
check(const scenario *sc, int K, int periods)
{
    static world A[KMAX], B[KMAX];
    integ_lane L[KMAX];
    integ_batch bt;
    integ_batch_init(&bt);
    integ_batch_use(&bt, ISA);
    for (int k = 0; k < K; k++) {
        sd_params p;
        params_default(&p);
        p.mesh_stiffness = SD_KW_SQUARE;
        p.impacts = sc->impacts;
        p.impact_steps = sc->istep;
        p.backside = sc->backside;
        p.method = sc->method;
        p.contact_index = sc->n;
        p.Fm = sc->Fm0 + k * sc->dFm;
        p.xi = 0.05;
        p.eps = 0.3;
        p.steps = sc->odd_grid && k == 1 ? 200 : 128;
        p.omega = 0.6 + 0.13 * k;
        double x0 = -1.5 + 0.25 * k, v0 = 0.1 * k;
        world_init(&A[k], &p, x0, v0, sc->ring, sc->no_peaks);
        world_init(&B[k], &p, x0, v0, sc->ring, sc->no_peaks);
        L[k].ws = &B[k].ws;
        L[k].m = &B[k].m;
        L[k].st = &B[k].st;
        L[k].skip = 0;
    }
    int bad = -1, rca = SD_OK, rcb = SD_OK;
    char why[400] = "";
    for (int t = 0; t < periods && bad < 0; t++) {
        for (int k = 0; k < K; k++) {
            sd_err e;
            rca = integ_period(&A[k].ws, &A[k].m, &A[k].st, &e);
            if (rca != SD_OK && bad < 0) {
                bad = k;
                snprintf(why, sizeof why, "scalar failed: %.150s", e.msg);
            }
        }
        if (bad >= 0)
            break;
        integ_lanes_period(&bt, L, K);
        for (int k = 0; k < K && bad < 0; k++) {
            rcb = L[k].rc;
            if (rcb != SD_OK) {
                bad = k;
                snprintf(why, sizeof why, "lane failed: %.150s", L[k].err.msg);
            } else if (!same(&A[k], &B[k], why, sizeof why)) {
                bad = k;
            }
        }
    }
    unsigned modes = 0;
    long events = 0;
    for (int k = 0; k < K; k++) {
        modes |= A[k].ws.modes;
        events += A[k].ev.n;
    }
    ok(bad < 0, "%s: %s, %d lanes, %d periods: the same doubles as integ_period (modes %#x, "
       "%ld events)%s%s", ISA, sc->name, K, periods, modes, events, bad < 0 ? "" : "; ", why);
    for (int k = 0; k < K; k++) {
        world_free(&A[k]);
        world_free(&B[k]);
    }
    integ_batch_free(&bt);
}

/* A model rebuilt between periods (its column must follow), a lane
 * skipped (left as it was), a lane that runs away (its code, the others
 * go on). */
static void
check_changes(void)
{
    static world A[3], B[3];
    integ_lane L[3];
    integ_batch bt;
    integ_batch_init(&bt);
    sd_params p;
    params_default(&p);
    p.mesh_stiffness = SD_KW_SQUARE;
    p.impacts = SD_IMPACTS_BOUNDARY;
    p.Fm = 0.1;
    p.eps = 0.3;
    p.xi = 0.05;
    p.steps = 128;
    for (int k = 0; k < 3; k++) {
        p.omega = 0.7 + 0.2 * k;
        world_init(&A[k], &p, 0.5, 0.0, 0, 0);
        world_init(&B[k], &p, 0.5, 0.0, 0, 0);
        L[k].ws = &B[k].ws;
        L[k].m = &B[k].m;
        L[k].st = &B[k].st;
        L[k].skip = 0;
    }
    sd_err e;
    int good = 1;
    char why[400] = "";
    for (int t = 0; t < 40 && good; t++) {
        if (t == 20) {
            /* Lane 0's model rebuilt at another omega, in both worlds. */
            p.omega = 1.9;
            model_build(&A[0].m, &p, &G, NULL, &e);
            model_build(&B[0].m, &p, &G, NULL, &e);
        }
        L[2].skip = t % 3 == 1;
        for (int k = 0; k < 3; k++)
            if (!(k == 2 && L[2].skip))
                integ_period(&A[k].ws, &A[k].m, &A[k].st, &e);
        integ_lanes_period(&bt, L, 3);
        for (int k = 0; k < 3 && good; k++)
            good = same(&A[k], &B[k], why, sizeof why);
    }
    ok(good, "a model rebuilt between periods and a lane skipped every third period: the "
       "same doubles%s%s", good ? "" : "; ", why);
    /* A runaway lane: x' huge at the start of lane 1. */
    integ_state_init(&A[1].st, &A[1].m, 0.0, 1e9);
    B[1].st = A[1].st;
    int ra = integ_period(&A[1].ws, &A[1].m, &A[1].st, &e);
    integ_period(&A[0].ws, &A[0].m, &A[0].st, &e);
    integ_period(&A[2].ws, &A[2].m, &A[2].st, &e);
    L[2].skip = 0;
    integ_lanes_period(&bt, L, 3);
    ok(ra != SD_OK && L[1].rc == ra && memcmp(&A[1].st, &B[1].st, sizeof A[1].st) == 0,
       "a lane that runs away: integ_period's code (%d, lane %d) and state", ra, L[1].rc);
    ok(L[0].rc == SD_OK && L[2].rc == SD_OK && same(&A[0], &B[0], why, sizeof why)
       && same(&A[2], &B[2], why, sizeof why), "the lanes beside it go on");
    for (int k = 0; k < 3; k++) {
        world_free(&A[k]);
        world_free(&B[k]);
    }
    integ_batch_free(&bt);
}

/* Sweeps, maps and basins with lanes against one point at a time: the
 * same points bit for bit (sweep_equal, map_equal, basins_equal compare
 * every field), at lanes 1, 2, 8 and 5 and on one and two threads. */
static void
check_studies(void)
{
    sd_params p;
    fixture_params(&p);
    p.impacts = SD_IMPACTS_BOUNDARY;
    sweep_env env;
    memset(&env, 0, sizeof env);
    env.geom = &G;
    static const int lanes[] = {1, 2, 8, 5};
    for (int start = 0; start < 2; start++) {
        sweep_spec sp;
        memset(&sp, 0, sizeof sp);
        snprintf(sp.param, sizeof sp.param, "omega");
        sp.from = 0.5;
        sp.to = 2.5;
        sp.n = 41;
        sp.dirs = SWEEP_BOTH;
        sp.start = start ? SWEEP_START_FIXED : SWEEP_START_CONTINUE;
        sp.transient = 40;
        sp.keep = 20;
        sp.lyap = 1;
        sweep ref;
        sd_err e;
        env.lanes = 0;
        env.threads = 1;
        if (sweep_init(&ref, &sp, &p, &e) != SD_OK || sweep_run(&ref, &env, &e) != SD_OK) {
            ok(0, "the reference sweep: %s", e.msg);
            continue;
        }
        for (size_t k = 0; k < sizeof lanes / sizeof lanes[0]; k++)
            for (int th = 1; th <= 2; th++) {
                sweep sw;
                env.lanes = lanes[k];
                env.threads = th;
                int nd = -1, rc = sweep_init(&sw, &sp, &p, &e);
                if (rc == SD_OK)
                    rc = sweep_run(&sw, &env, &e);
                int eq = rc == SD_OK && sweep_equal(&ref, &sw, &nd, NULL);
                ok(eq, "sweep (start %s, both ways, exponents) at %d lanes, %d thread%s: the "
                   "same points as one at a time (%d differ)", sweep_start_name(sp.start),
                   lanes[k], th, th > 1 ? "s" : "", nd);
                if (rc == SD_OK)
                    sweep_free(&sw);
            }
        sweep_free(&ref);
    }
    /* Transitions bisected in lanes: the same list, bracket for bracket. */
    {
        sweep_spec sp;
        memset(&sp, 0, sizeof sp);
        snprintf(sp.param, sizeof sp.param, "omega");
        sp.from = 0.5;
        sp.to = 2.5;
        sp.n = 21;
        sp.dirs = SWEEP_BOTH;
        sp.start = SWEEP_START_CONTINUE;
        sp.transient = 40;
        sp.keep = 20;
        sweep sw;
        sd_err e;
        sweep_transition *t0 = NULL, *t1 = NULL;
        size_t n0 = 0, n1 = 0;
        env.lanes = 0;
        env.threads = 1;
        int rc = sweep_init(&sw, &sp, &p, &e), inited = rc == SD_OK;
        if (rc == SD_OK)
            rc = sweep_run(&sw, &env, &e);
        if (rc == SD_OK)
            rc = sweep_transitions(&sw, &env, 1e-3, &t0, &n0, &e);
        for (int th = 1; th <= 2 && rc == SD_OK; th++) {
            env.lanes = 3;
            env.threads = th;
            int rc1 = sweep_transitions(&sw, &env, 1e-3, &t1, &n1, &e);
            int same = rc1 == SD_OK && n1 == n0;
            for (size_t k = 0; same && k < n0; k++)
                same = t0[k].lo == t1[k].lo && t0[k].hi == t1[k].hi && t0[k].what == t1[k].what
                       && t0[k].bisections == t1[k].bisections
                       && t0[k].refined == t1[k].refined
                       && t0[k].chunk_start == t1[k].chunk_start
                       && sweep_compare_points(&t0[k].before, &t1[k].before) == 0
                       && sweep_compare_points(&t0[k].after, &t1[k].after) == 0;
            ok(same, "sweep transitions --refine 1e-3 at 3 lanes, %d thread%s: the same %zu "
               "brackets as one point at a time", th, th > 1 ? "s" : "", n0);
            free(t1);
            t1 = NULL;
        }
        if (rc != SD_OK)
            ok(0, "the transitions' sweep: %s", e.msg);
        free(t0);
        if (inited)
            sweep_free(&sw);
    }
    /* A map (rows continue along omega). */
    map_spec ms;
    fixture_map(&ms, 1.5, 5, 0.15, 3);
    map a;
    sd_err e;
    env.lanes = 0;
    env.threads = 1;
    if (map_init(&a, &ms, &p, &e) == SD_OK && map_run(&a, &env, &e) == SD_OK) {
        for (int th = 1; th <= 2; th++) {
            map b2;
            env.lanes = 3;
            env.threads = th;
            int nd = -1, rc = map_init(&b2, &ms, &p, &e);
            if (rc == SD_OK)
                rc = map_run(&b2, &env, &e);
            /* The comparison before the message reads nd (the order in
             * which a call's arguments are evaluated is unspecified). */
            const int eq = rc == SD_OK && map_equal(&a, &b2, &nd);
            ok(eq, "map at 3 lanes, %d thread%s: the same cells (%d differ)", th,
               th > 1 ? "s" : "", nd);
            if (rc == SD_OK)
                map_free(&b2);
        }
        map_free(&a);
    } else {
        ok(0, "the reference map: %s", e.msg);
    }
    /* Basins, with the early exit of its second pass. */
    basins_spec bs;
    memset(&bs, 0, sizeof bs);
    bs.x_from = -2.0;
    bs.x_to = 2.0;
    bs.nx = 9;
    bs.v_from = -1.0;
    bs.v_to = 1.0;
    bs.nv = 5;
    bs.transient = 150;
    bs.keep = 20;
    bs.early = 1;
    sd_params pb = p;
    pb.omega = 0.6;
    basins ba;
    env.lanes = 0;
    env.threads = 1;
    if (basins_init(&ba, &bs, &pb, &e) == SD_OK && basins_run(&ba, &env, &e) == SD_OK) {
        basins bb;
        env.lanes = 8;
        env.threads = 2;
        int nd = -1, rc = basins_init(&bb, &bs, &pb, &e);
        if (rc == SD_OK)
            rc = basins_run(&bb, &env, &e);
        const int eq = rc == SD_OK && basins_equal(&ba, &bb, &nd);
        ok(eq, "basins with early exits at 8 lanes, 2 threads: the same cells (%d differ, %ld "
           "exited early)", nd, (long)ba.exited);
        if (rc == SD_OK)
            basins_free(&bb);
        basins_free(&ba);
    } else {
        ok(0, "the reference basins: %s", e.msg);
    }
}

/* The kernel's d^(10/9) against sd_pow109, bit for bit: d log-uniform
 * over [2^-905, 2^905] (both ends of sd_pow109's range and beyond, where
 * it calls pow), uniform on [0, 2] (where impacts live), every cell and
 * exponent residue at their edges, and the special values. */
static void
check_pow109(integ_batch *b)
{
    enum { N = 1 << 20 };
    double *d = malloc(N * sizeof *d), *y = malloc(N * sizeof *y);
    if (d == NULL || y == NULL) {
        ok(0, "%s: d^(10/9): out of memory", b->isa);
        free(d);
        free(y);
        return;
    }
    uint64_t s = 0x9e3779b97f4a7c15ULL;
    int k = 0;
    static const double special[] = {0.0, -0.0, -1.0, 1.0, 0x1p-900, 0x1p900, 0x1.fffffffffffffp-901,
                                     0x1.0000000000001p900, 0x1p-1074, 0x1p-1022, HUGE_VAL, -HUGE_VAL,
                                     NAN, 2.0, 0.5, 1e-300, 1e300};
    for (size_t j = 0; j < sizeof special / sizeof special[0]; j++)
        d[k++] = special[j];
    for (int ex = -905; ex <= 905 && k < N; ex++)
        for (int c = 0; c < 128 && k + 2 < N; c += 5) {
            const double m = 1.0 + c / 128.0;
            d[k++] = ldexp(m, ex);
            d[k++] = ldexp(nextafter(m, 0.0), ex);
        }
    while (k < N) {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        const double u = (double)(s >> 11) * 0x1p-53;
        d[k] = (k & 1) ? 2.0 * u : exp2(-905.0 + 1810.0 * u);
        k++;
    }
    integ_batch_pow109(b, d, y, N);
    long bad = 0, first = -1;
    for (int j = 0; j < N; j++) {
        const double r = sd_pow109(d[j]);
        if (memcmp(&r, &y[j], sizeof r) != 0 && !(isnan(r) && isnan(y[j]))) {
            if (first < 0)
                first = j;
            bad++;
        }
    }
    if (first >= 0)
        printf("# first difference at d = %.17g\n", d[first]);
    ok(bad == 0, "%s: d^(10/9) of %d values is sd_pow109's bit for bit (%ld differ)", b->isa, N,
       bad);
    free(d);
    free(y);
}

int
main(void)
{
    sd_params p;
    sd_err e;
    params_default(&p);
    if (geom_compute(&p, &G, &e) != SD_OK) {
        printf("Bail out! %s\n", e.msg);
        return 1;
    }
    int w;
    const char *isa = integ_batch_isa(&w);
    printf("# vector code %s, %d doubles a vector\n", isa, w);
    ok(w == 2 || w == 4 || w == 8, "the vector width is 2, 4 or 8 doubles (%d, %s)", w, isa);
    const int G4 = SD_ISTEP_GRADED, PL = SD_ISTEP_PLAIN;
    const scenario sc[] = {
        {"impacts off, transient", SD_IMPACTS_OFF, G4, SD_BACKSIDE_DYNAMIC, SD_METHOD_RK4,
         SD_N109, 0.05, 0.03, 0, 1, 0},
        {"impacts off, extremes and samples", SD_IMPACTS_OFF, G4, SD_BACKSIDE_DYNAMIC,
         SD_METHOD_RK4, SD_N109, 0.05, 0.03, 1, 0, 0},
        {"impacts boundary, graded, transient", SD_IMPACTS_BOUNDARY, G4, SD_BACKSIDE_DYNAMIC,
         SD_METHOD_RK4, SD_N109, 0.05, 0.03, 0, 1, 0},
        {"impacts boundary, graded, extremes and samples", SD_IMPACTS_BOUNDARY, G4,
         SD_BACKSIDE_DYNAMIC, SD_METHOD_RK4, SD_N109, 0.05, 0.03, 1, 0, 0},
        {"impacts boundary, plain steps", SD_IMPACTS_BOUNDARY, PL, SD_BACKSIDE_DYNAMIC,
         SD_METHOD_RK4, SD_N109, 0.05, 0.03, 1, 0, 0},
        {"impacts boundary, backside literal (no capture)", SD_IMPACTS_BOUNDARY, G4,
         SD_BACKSIDE_LITERAL, SD_METHOD_RK4, SD_N109, 0.02, 0.02, 1, 0, 0},
        {"impacts boundary, contact index 1.5 (pow)", SD_IMPACTS_BOUNDARY, G4,
         SD_BACKSIDE_DYNAMIC, SD_METHOD_RK4, 1.5, 0.05, 0.03, 1, 0, 0},
        {"impacts full (pulses)", SD_IMPACTS_FULL, G4, SD_BACKSIDE_DYNAMIC, SD_METHOD_RK4,
         SD_N109, 0.05, 0.03, 1, 0, 0},
        {"rk8pd (integ_period in the batch)", SD_IMPACTS_BOUNDARY, G4, SD_BACKSIDE_DYNAMIC,
         SD_METHOD_RK8PD, SD_N109, 0.05, 0.03, 1, 0, 0},
        {"lane 1 on another grid", SD_IMPACTS_BOUNDARY, G4, SD_BACKSIDE_DYNAMIC, SD_METHOD_RK4,
         SD_N109, 0.05, 0.03, 1, 0, 1},
    };
    const int Ks[] = {1, 2, 3, 8, 13, 17};
    /* Every kernel this build and CPU have. */
    static const char *const isas[] = {"sse2", "avx2", "avx512f"};
    for (size_t a = 0; a < sizeof isas / sizeof isas[0]; a++) {
        integ_batch t;
        integ_batch_init(&t);
        if (integ_batch_use(&t, isas[a]) != SD_OK) {
            skip("not on this CPU or build", "the %s kernel", isas[a]);
            integ_batch_free(&t);
            continue;
        }
        ISA = isas[a];
        check_pow109(&t);
        integ_batch_free(&t);
        for (size_t s = 0; s < sizeof sc / sizeof sc[0]; s++)
            for (size_t k = 0; k < sizeof Ks / sizeof Ks[0]; k++) {
                if (sc[s].method != SD_METHOD_RK4 && Ks[k] > 3)
                    continue;   /* slow, and nothing new at more lanes */
                check(&sc[s], Ks[k], sc[s].method != SD_METHOD_RK4 ? 5 : 30);
            }
    }
    ISA = isas[0];
    check_changes();
    check_studies();
    return tap_done();
}
