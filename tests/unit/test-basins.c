/* test-basins.c - basins of attraction: at a point of the reference model with
 * impacts where a P-1 and a P-3 coexist (Fm 0.1, xi 0.15, eps 0.2, omega 2:
 * `sweep omega 0.5 2.5 41 --both` finds up and down apart over 1.75..2.1),
 * a grid of initial states finds both; the early-exit labels equal the
 * full-integration labels and the cells that did not exit are the full
 * cells bit for bit; the same grid for any number of threads and shards;
 * files round-trip; the second pass's cells never pass for sweep points in
 * the cache; extending the grid on the same steps computes only the new
 * cells; the fractions agree with random initial states. */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include "core/params.h"
#include "core/pipeline.h"
#include "core/period.h"
#include "core/basins.h"
#include "tap.h"

static sd_pipeline PL;
static sd_params P;

/* The reference model with boundary impacts and the contact tables, at
 * omega 2 in the band of coexistence, with coarse numerics (256 steps,
 * 300 + 100 periods) so that a grid takes a second or two. */
static int
base_params(sd_err *err)
{
    params_default(&P);
    P.Fm = 0.1;
    P.xi = 0.15;
    P.eps = 0.2;
    P.omega = 2.0;
    P.steps = 256;
    pipe_init(&PL);
    return pipe_update(&PL, &P, err);
}

/* x0 and v0 over -2..2 (step 4/(n - 1)). */
static void
spec_grid(basins_spec *s, double x_to, int nx, int nv, int early)
{
    memset(s, 0, sizeof *s);
    s->x_from = -2.0;
    s->x_to = x_to;
    s->nx = nx;
    s->v_from = -2.0;
    s->v_to = 2.0;
    s->nv = nv;
    s->transient = 300;
    s->keep = 100;
    s->tables = 1;
    s->early = early;
}

static void
env_init(sweep_env *e, int threads, sweep_cache *c)
{
    memset(e, 0, sizeof *e);
    e->geom = &PL.geom;
    e->tables = &PL.mesh;
    e->threads = threads;
    e->cache = c;
}

static int
run(basins *b, const basins_spec *s, const sweep_env *e)
{
    sd_err err;
    if (basins_init(b, s, &P, &err) != SD_OK) {
        printf("# init: %s\n", err.msg);
        return -1;
    }
    int rc = basins_run(b, e, &err);
    if (rc != SD_OK)
        printf("# run: %s\n", err.msg);
    return rc;
}

/* The attractor of cell (i, j) as words independent of label order. */
static void
cell_attr(const basins *b, int i, int j, char *buf, size_t n)
{
    int k = b->label[j * b->spec.nx + i];
    if (k < 0) {
        snprintf(buf, n, "missing");
        return;
    }
    char name[64];
    basins_attr_name(b, k, name, sizeof name);
    /* The canonical point to 4 digits: distinct attractors of one kind
     * differ far more (their points are > 1000 period tolerances apart). */
    snprintf(buf, n, "%s %.4f %.4f", name, b->attr[k].px, b->attr[k].pv);
}

static int
round_trip(basins *b, basins *back)
{
    FILE *f = tmpfile();
    sd_err err;
    if (f == NULL)
        return -1;
    int rc = basins_write(f, b, &err);
    rewind(f);
    if (rc == SD_OK && (rc = basins_read(f, back, &err)) != SD_OK)
        printf("# read: %s\n", err.msg);
    fclose(f);
    return rc;
}

static int
find_period(const basins *b, int p)
{
    for (int k = 0; k < b->nattr; k++)
        if (!b->attr[k].failed && b->attr[k].period == p)
            return k;
    return -1;
}

static void
test_grid(void)
{
    basins_spec s;
    sweep_env e;
    basins a, f, t;
    sweep_cache *c = sweep_cache_alloc(0);

    /* 11 x 11 over [-2, 2]^2, step 0.4: the coarse cells are those at
     * multiples of 1.6, 3 x 3 of them. */
    spec_grid(&s, 2.0, 11, 11, 1);
    env_init(&e, 1, c);
    int ra = run(&a, &s, &e);
    ok(ra == SD_OK && a.computed == 121 && a.missing == 0 && a.coarse == 9,
       "11 x 11 cells, 9 in the first pass (computed %ld, coarse %ld)", a.computed, a.coarse);
    int k1 = find_period(&a, 1), k3 = find_period(&a, 3);
    ok(k1 >= 0 && k3 >= 0, "both coexisting attractors found: P-1 (%c) and P-3 (%c)",
       basins_symbol(&a, k1), basins_symbol(&a, k3));
    ok(k1 >= 0 && k3 >= 0 && a.attr[k1].cells > 15 && a.attr[k3].cells > 15,
       "each attracts a good part of the grid (%ld and %ld cells)",
       k1 >= 0 ? a.attr[k1].cells : 0, k3 >= 0 ? a.attr[k3].cells : 0);
    ok(a.nref >= 2 && a.exited > 80, "the first pass gives %d references, %ld cells exit early",
       a.nref, a.exited);
    long sum = 0;
    for (int k = 0; k < a.nattr; k++)
        sum += a.attr[k].cells;
    ok(sum == 121, "the attractors' cells add up to the grid (%ld)", sum);
    /* Labels in canonical order: periodic by period first. */
    ok(k1 >= 0 && k3 >= 0 && k1 < k3 && k1 == 0, "labels sorted: P-1 is A, P-3 after it");

    /* The same grid in full, with a transient of 600 periods in which
     * every cell settles (at 300 a few cells near the P-1 are still
     * converging when their run ends, while early exit has already seen
     * them within 10 tolerances of it for two periods, and a few more are
     * unresolved at 300 without exiting).  The cells that did not exit are
     * full cells (test_no_match). */
    env_init(&e, 2, NULL);
    spec_grid(&s, 2.0, 11, 11, 0);
    s.transient = 600;
    int rf = run(&f, &s, &e);
    int same = 1, nexit = 0;
    for (int j = 0; j < 11; j++)
        for (int i = 0; i < 11; i++) {
            if (!basins_is_early(&a, i, j))
                continue;
            char x[96], y[96];
            cell_attr(&a, i, j, x, sizeof x);
            cell_attr(&f, i, j, y, sizeof y);
            nexit++;
            if (strcmp(x, y) != 0) {
                printf("# cell (%d, %d): early %s, full %s\n", i, j, x, y);
                same = 0;
            }
        }
    ok(rf == SD_OK && f.exited == 0 && same && nexit == a.exited,
       "each of the %d early-exited cells has the full integration's label", nexit);
    basins_free(&f);

    /* Threads: two give the same grid, bit for bit. */
    env_init(&e, 2, NULL);
    spec_grid(&s, 2.0, 11, 11, 1);
    int rt = run(&t, &s, &e);
    int nd = -2, eq = rt == SD_OK && basins_equal(&a, &t, &nd);
    ok(eq, "-j 2: the same cells (%d differ)", nd);
    ok(t.nattr == a.nattr && memcmp(t.label, a.label, 121 * sizeof *a.label) == 0,
       "-j 2: the same labels");
    basins_free(&t);

    /* The file round trip. */
    basins back;
    int rr = round_trip(&a, &back);
    ok(rr == SD_OK && basins_equal(&a, &back, &nd) && back.nattr == a.nattr
       && memcmp(back.label, a.label, 121 * sizeof *a.label) == 0,
       "write and read: the same cells and labels");
    if (rr == SD_OK)
        basins_free(&back);

    /* The cache: the same grid again computes nothing; a map of the same
     * initial states reuses only the first pass (early-exit cells are
     * keyed apart from sweep points). */
    env_init(&e, 2, c);
    int rc2 = run(&t, &s, &e);
    ok(rc2 == SD_OK && t.computed == 0 && t.reused == 121 && basins_equal(&a, &t, &nd),
       "the same grid again: everything from the cache (reused %ld)", t.reused);
    basins_free(&t);
    map m;
    sd_err err;
    map_init(&m, &a.mp.spec, &P, &err);
    map_run(&m, &e, &err);
    ok(m.reused == 9 && m.computed == 112, "a map of (x0, v0) takes only the 9 full first-pass "
       "cells from the cache (reused %ld)", m.reused);
    map_free(&m);

    /* Extension by a column on the same step (x0 to 2.4): no new coarse
     * cell, the same references, only the 11 new cells. */
    spec_grid(&s, 2.4, 12, 11, 1);
    int rx = run(&t, &s, &e);
    int kept = 1;
    for (int j = 0; j < 11; j++)
        for (int i = 0; i < 11; i++) {
            char x[96], y[96];
            cell_attr(&a, i, j, x, sizeof x);
            cell_attr(&t, i, j, y, sizeof y);
            kept &= strcmp(x, y) == 0;
        }
    ok(rx == SD_OK && t.computed == 11 && t.ref_hash == a.ref_hash && kept,
       "a column more: 11 cells computed (%ld), the old cells keep their labels", t.computed);
    basins_free(&t);

    /* Shards: two merged are the whole grid. */
    basins sh[2], mg;
    for (int k = 0; k < 2; k++) {
        env_init(&e, 1, NULL);
        e.shard_i = k + 1;
        e.shard_n = 2;
        spec_grid(&s, 2.0, 11, 11, 1);
        run(&sh[k], &s, &e);
    }
    /* Through files, as spurdyn merge takes them. */
    basins r0, r1;
    int f0 = round_trip(&sh[0], &r0), f1 = round_trip(&sh[1], &r1);
    const basins *parts[2] = {&r1, &r0};
    int rm = f0 == SD_OK && f1 == SD_OK ? basins_merge(&mg, parts, 2, &err) : -1;
    eq = rm == SD_OK && basins_equal(&a, &mg, &nd);
    ok(eq && memcmp(mg.label, a.label,
       121 * sizeof *a.label) == 0, "two shards merged: the whole grid (%d differ)", nd);
    ok(basins_count(&sh[0]) + basins_count(&sh[1]) == 121 && basins_count(&sh[0]) < 121,
       "the shards split the cells (%ld + %ld)", basins_count(&sh[0]), basins_count(&sh[1]));
    const basins *twice[2] = {&r0, &r0};
    basins bad;
    ok(basins_merge(&bad, twice, 2, &err) == SD_EINVAL && strstr(err.msg, "repeats") != NULL,
       "a repeated shard is refused: %s", err.msg);
    if (rm == SD_OK)
        basins_free(&mg);
    if (f0 == SD_OK)
        basins_free(&r0);
    if (f1 == SD_OK)
        basins_free(&r1);
    basins_free(&sh[0]);
    basins_free(&sh[1]);

    /* Random initial states over the box, integrated in full: the counts
     * agree with the grid's fractions.  The count K of an attractor of
     * true fraction f among N random states is binomial, variance
     * f (1 - f) / N for K/N.  The grid's fraction is treated as a sample
     * of its M cells: a lattice laid over a basin boundary that does not
     * follow it estimates an area at least as well as M random states do
     * (stratified sampling), so the difference has variance at most
     * f (1 - f) (1/N + 1/M).  Bound: 3 of those standard deviations (a
     * correct grid fails it with probability about 0.003 per attractor;
     * the states come from a fixed seed, so the test is repeatable). */
    enum { N = 240 };
    double xs[N], vs[N];
    int lab[N];
    unsigned long long st = 12345;
    for (int q = 0; q < N; q++) {
        st = st * 6364136223846793005ull + 1442695040888963407ull;
        xs[q] = -2.0 + 4.0 * (double)(st >> 11) / 9007199254740992.0;
        st = st * 6364136223846793005ull + 1442695040888963407ull;
        vs[q] = -2.0 + 4.0 * (double)(st >> 11) / 9007199254740992.0;
    }
    env_init(&e, 2, NULL);
    int rs = basins_classify(&a, &e, N, xs, vs, lab, &err);
    int agree = rs == SD_OK;
    for (int k = 0; k < a.nattr && agree; k++) {
        if (k != k1 && k != k3)
            continue;
        long cnt = 0;
        for (int q = 0; q < N; q++)
            cnt += lab[q] == k;
        double fg = (double)a.attr[k].cells / 121.0, fs = (double)cnt / N;
        double bound = 3.0 * sqrt(fg * (1.0 - fg) * (1.0 / N + 1.0 / 121.0));
        printf("# %c: grid %.4f, %d random states %.4f, bound %.4f\n", basins_symbol(&a, k),
               fg, N, fs, bound);
        agree = fabs(fs - fg) <= bound;
    }
    ok(agree && k1 >= 0 && k3 >= 0, "P-1 and P-3: the random states' fractions agree with the "
       "grid's within the binomial bound");
    basins_free(&a);
    sweep_cache_free(c);
}

/* Points that run through the early-exit path without a match are the
 * points of a run without it, bit for bit (the transient period by period
 * is the transient in one go): a reference orbit far from every state. */
static void
test_no_match(void)
{
    sweep_spec s;
    memset(&s, 0, sizeof s);
    snprintf(s.param, sizeof s.param, "x0");
    s.from = -2.0;
    s.to = 2.0;
    s.n = 6;
    s.dirs = SWEEP_UP;
    s.start = SWEEP_START_FIXED;
    s.transient = 300;
    s.keep = 100;
    s.tables = 1;
    int per[1] = {2}, off[1] = {0};
    double x[8] = {50.0, 60.0}, v[8] = {50.0, 60.0};
    sweep_early far = {1, per, off, x, v, 1e-5};
    sweep a, b;
    sweep_env e;
    sd_err err;
    env_init(&e, 2, NULL);
    sweep_init(&a, &s, &P, &err);
    sweep_init(&b, &s, &P, &err);
    int ra = sweep_run(&a, &e, &err);
    e.early = &far;
    int rb = sweep_run(&b, &e, &err);
    int nd = -2, eq = ra == SD_OK && rb == SD_OK && sweep_equal(&a, &b, &nd, NULL);
    ok(eq, "no match: the early-exit path gives the full points bit for bit (%d differ)", nd);
    /* The attractor of the last point as the reference: the points that
     * stop early on it are those that reach it in full. */
    const sweep_point *p = &a.pts[0][5];
    int q0 = p->period;
    if (q0 > 0 && q0 <= 8) {
        per[0] = q0;
        for (int u = 0; u < q0; u++) {
            x[u] = p->x[u];
            v[u] = p->v[u];
        }
        sweep c;
        sweep_init(&c, &s, &P, &err);
        sweep_run(&c, &e, &err);
        int exits = 0, match = 1;
        for (int i = 0; i < 6; i++) {
            const sweep_point *q = &c.pts[0][i], *r = &a.pts[0][i];
            if (q->npc < s.keep) {
                exits++;
                match &= r->period == q0 && q->period == q0 && q->settle < s.transient
                         && q->npc == q0;
            }
        }
        ok(exits > 0 && match, "a P-%d reference: %d of 6 points stop early on it, each one "
           "a P-%d in full", q0, exits, q0);
        sweep_free(&c);
    } else {
        ok(0, "x0 = 2 reaches a periodic orbit of period <= 8 (period %d)", q0);
    }
    sweep_free(&a);
    sweep_free(&b);
}

static void
test_errors(void)
{
    basins_spec s;
    basins b;
    sd_err err;
    spec_grid(&s, 2.0, 11, 11, 1);
    s.stride = 5000;
    ok(basins_init(&b, &s, &P, &err) == SD_EINVAL && strstr(err.msg, "stride") != NULL,
       "a stride over 1000: %s", err.msg);
    spec_grid(&s, 2.0, 1, 13, 1);
    /* The core's messages carry no module prefix (the reporter adds it). */
    ok(basins_init(&b, &s, &P, &err) == SD_EINVAL && strstr(err.msg, "got 1 x 13") != NULL
       && strncmp(err.msg, "basins: ", 8) != 0 && strncmp(err.msg, "map: ", 5) != 0,
       "one column: %s", err.msg);
    FILE *f = tmpfile();
    fputs("spurdyn-basins 1\nkey 0123456789abcdef\nstride 4\nearly 1\nrefs 2 0000000000000000\n",
          f);
    rewind(f);
    ok(basins_read(f, &b, &err) == SD_EINVAL && strstr(err.msg, "refs") != NULL,
       "references without a hash are refused: %s", err.msg);
    fclose(f);
}

/* A run cancelled before its first cell (Ctrl-C in the first pass) keeps
 * no cell, and identifying the attractors of the empty grid gives none
 * (the fuzzer found the empty list handed to memcpy as NULL). */
static void
test_cancelled_first(void)
{
    basins_spec s;
    basins b;
    sweep_env e;
    sd_err err;
    sd_cancel stop = 1;
    spec_grid(&s, 2.0, 3, 3, 1);
    env_init(&e, 1, NULL);
    e.cancel = &stop;
    if (basins_init(&b, &s, &P, &err) != SD_OK) {
        ok(0, "init: %s", err.msg);
        return;
    }
    int rc = basins_run(&b, &e, &err);
    ok(rc == SD_EINTR, "a run cancelled before it starts: SD_EINTR (%d)", rc);
    int present = 0;
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 3; i++)
            present += basins_cell(&b, i, j)->status != SWEEP_PT_MISSING;
    ok(present == 0, "it keeps no cell (%d)", present);
    rc = basins_identify(&b, &err);
    ok(rc == SD_OK && b.nattr == 0, "no attractor in the empty grid (rc %d, %d)", rc, b.nattr);
    basins_free(&b);
}

int
main(void)
{
    sd_err err;
    gsl_set_error_handler_off();
    if (base_params(&err) != SD_OK) {
        printf("Bail out! %s\n", err.msg);
        return 1;
    }
    test_no_match();
    test_grid();
    test_errors();
    test_cancelled_first();
    pipe_free(&PL);
    return tap_done();
}
