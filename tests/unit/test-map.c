/* test-map.c - two-parameter maps: a map's cells are the points of the
 * sweeps of P1 at each P2 value (the same keys, the same numbers); the same
 * cells for any number of threads and shards; files round-trip byte for
 * byte; shards merge to the whole map and bad sets are refused; extending
 * either range computes only the new cells. */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/map.h"
#include "fixtures.h"
#include "tap.h"

static geom_pair G;
static sd_params P;

#ifdef _OPENMP
#define HAVE_THREADS 1
#else
#define HAVE_THREADS 0
#endif

static void
env_init(sweep_env *e, int threads, sweep_cache *c)
{
    memset(e, 0, sizeof *e);
    e->geom = &G;
    e->threads = threads;
    e->cache = c;
}

static int
run(map *mp, const map_spec *s, const sweep_env *e)
{
    sd_err err;
    if (map_init(mp, s, &P, &err) != SD_OK) {
        printf("# init: %s\n", err.msg);
        return -1;
    }
    int rc = map_run(mp, e, &err);
    if (rc != SD_OK)
        printf("# run: %s\n", err.msg);
    return rc;
}

/* The text of a map file in memory (malloc'd, *n bytes), or NULL. */
static char *
map_text(const map *mp, size_t *n)
{
    FILE *f = tmpfile();
    sd_err err;
    if (f == NULL || map_write(f, mp, &err) != SD_OK) {
        if (f != NULL)
            fclose(f);
        return NULL;
    }
    long len = ftell(f);
    rewind(f);
    char *buf = malloc((size_t)len + 1);
    *n = buf != NULL ? fread(buf, 1, (size_t)len, f) : 0;
    fclose(f);
    return buf;
}

/* Read back what map_write wrote. */
static int
round_trip(const map *mp, map *back)
{
    FILE *f = tmpfile();
    sd_err err;
    if (f == NULL)
        return -1;
    int rc = map_write(f, mp, &err);
    rewind(f);
    if (rc == SD_OK && (rc = map_read(f, back, &err)) != SD_OK)
        printf("# read: %s\n", err.msg);
    fclose(f);
    return rc;
}

static void
test_threads_and_rows(void)
{
    map_spec s;
    sweep_env e;
    map a, b;
    fixture_map(&s, 2.5, 9, 0.15, 3);
    sweep_cache *c = sweep_cache_alloc(0);
    env_init(&e, 1, c);
    int ra = run(&a, &s, &e);
    ok(ra == SD_OK && a.computed == 27 && a.reused == 0 && a.missing == 0,
       "a 9 x 3 map computes its 27 cells (computed %ld)", a.computed);
    ok(a.nrows == 3 && map_ntasks(&a) == 9, "3 rows of 3 chunks: 9 tasks (%d)", map_ntasks(&a));
    int periodic = 0;
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 9; i++)
            periodic += map_cell(&a, i, j)->period > 0;
    printf("# %d of 27 cells periodic\n", periodic);
    ok(fabs(map_value1(&a, 8) - 2.5) < 1e-12 && fabs(map_value2(&a, 2) - 0.15) < 1e-12
       && fabs(map_value2(&a, 1) - 0.1) < 1e-12, "the grids end at 2.5 and 0.15");

    env_init(&e, 3, NULL);
    int rb = run(&b, &s, &e);
    int nd = -2;
    int eq = rb == SD_OK && map_equal(&a, &b, &nd);
    if (HAVE_THREADS)
        ok(eq && b.threads == 3,
           "1 and 3 threads: identical cells bit for bit (%d differ)", nd);
    else
        skip("built without OpenMP", "1 and 3 threads: identical cells");
    map_free(&b);

    /* Row j is the sweep of omega at Fm = value2(j): through the cache the
     * map filled, the sweep computes nothing and holds the same cells. */
    int same = 1;
    long computed = 0;
    for (int j = 0; j < 3; j++) {
        sweep sw;
        sd_params q = P;
        q.Fm = map_value2(&a, j);
        sd_err err;
        env_init(&e, 1, c);
        if (sweep_init(&sw, &s.row, &q, &err) != SD_OK || sweep_run(&sw, &e, &err) != SD_OK) {
            same = 0;
            continue;
        }
        computed += sw.computed;
        for (int i = 0; i < 9; i++)
            same &= sw.pts[0][i].key == map_cell(&a, i, j)->key
                    && sw.pts[0][i].period == map_cell(&a, i, j)->period
                    && sw.pts[0][i].end.x == map_cell(&a, i, j)->end.x;
        sweep_free(&sw);
    }
    ok(same && computed == 0, "each row is the sweep of omega at its Fm: the same keys and "
       "cells, nothing computed (%ld)", computed);

    /* The file round trip: the same cells, and the same bytes written again. */
    map back;
    size_t n1 = 0, n2 = 0;
    int rr = round_trip(&a, &back);
    eq = rr == SD_OK && map_equal(&a, &back, &nd);
    ok(eq, "write and read: the same cells (%d differ)", rr == SD_OK ? nd : -1);
    char *t1 = map_text(&a, &n1), *t2 = rr == SD_OK ? map_text(&back, &n2) : NULL;
    ok(t1 != NULL && t2 != NULL && n1 == n2 && n1 > 0 && memcmp(t1, t2, n1) == 0,
       "and the same bytes written again (%zu, %zu)", n1, n2);
    free(t1);
    free(t2);
    if (rr == SD_OK)
        map_free(&back);

    /* Extensions on the same steps: omega to 3.25 (3 more columns) and Fm
     * to 0.175 (one more row).  Chunks are aligned to the absolute grid, so
     * the old chains are unchanged: exactly the new cells are computed. */
    map x;
    fixture_map(&s, 3.25, 12, 0.15, 3);
    env_init(&e, 2, c);
    int rx = run(&x, &s, &e);
    ok(rx == SD_OK && x.computed == 9 && x.reused == 27,
       "omega extended by 3 columns: 9 cells computed, 27 reused (%ld, %ld)", x.computed,
       x.reused);
    same = rx == SD_OK;
    for (int j = 0; same && j < 3; j++)
        for (int i = 0; i < 9; i++)
            same &= map_cell(&x, i, j)->key == map_cell(&a, i, j)->key;
    ok(same, "the old cells keep their keys");
    map_free(&x);
    fixture_map(&s, 2.5, 9, 0.2, 4);
    rx = run(&x, &s, &e);
    ok(rx == SD_OK && x.computed == 9 && x.reused == 27,
       "Fm extended by a row: 9 cells computed, 27 reused (%ld, %ld)", x.computed, x.reused);
    map_free(&x);
    map_free(&a);
    sweep_cache_free(c);
}

static void
test_shards(void)
{
    map_spec s;
    sweep_env e;
    map whole, sh[3];
    fixture_map(&s, 2.5, 9, 0.15, 3);
    env_init(&e, 2, NULL);
    int rc = run(&whole, &s, &e);
    long cells = 0;
    int good = rc == SD_OK;
    map back[3];
    const map *parts[3];
    for (int k = 0; k < 3; k++) {
        sd_err err;
        e.shard_i = k + 1;
        e.shard_n = 3;
        good &= map_init(&sh[k], &s, &P, &err) == SD_OK && map_run(&sh[k], &e, &err) == SD_OK;
        cells += map_count(&sh[k], SWEEP_PT_OK) + map_count(&sh[k], SWEEP_PT_FAILED);
        /* The shards go through their files, as `spurdyn merge` reads them. */
        good &= round_trip(&sh[k], &back[k]) == SD_OK && back[k].shard_i == k + 1
                && back[k].shard_n == 3;
        parts[k] = &back[k];
    }
    ok(good && cells == 27, "3 shards hold the 27 cells between them (%ld)", cells);
    map merged;
    sd_err err;
    int nd = -2;
    rc = map_merge(&merged, parts, 3, &err);
    int eq = rc == SD_OK && map_equal(&merged, &whole, &nd);
    ok(eq && merged.shard_n == 0,
       "the merged shards equal the whole map bit for bit (%d differ)", nd);
    if (rc == SD_OK) {
        size_t n1 = 0, n2 = 0;
        char *t1 = map_text(&merged, &n1), *t2 = map_text(&whole, &n2);
        ok(t1 != NULL && t2 != NULL && n1 == n2 && memcmp(t1, t2, n1) == 0,
           "and write the same file byte for byte");
        free(t1);
        free(t2);
        map_free(&merged);
    }
    const map *dup[3] = {parts[0], parts[1], parts[1]};
    rc = map_merge(&merged, dup, 3, &err);
    ok(rc == SD_EINVAL && strstr(err.msg, "repeats shard 2/3") != NULL,
       "a repeated shard is refused: %s", err.msg);
    rc = map_merge(&merged, parts, 2, &err);
    ok(rc == SD_EINVAL && strstr(err.msg, "missing") != NULL, "a missing shard is refused: %s",
       err.msg);
    const map *mixed[2] = {parts[0], &whole};
    rc = map_merge(&merged, mixed, 2, &err);
    ok(rc == SD_EINVAL && strstr(err.msg, "file 2 is a whole map") != NULL,
       "a whole map among shards is refused: %s", err.msg);
    for (int k = 0; k < 3; k++) {
        map_free(&sh[k]);
        map_free(&back[k]);
    }
    map_free(&whole);
}

static void
test_errors(void)
{
    map_spec s;
    map mp;
    sd_err err;
    fixture_map(&s, 2.5, 9, 0.15, 3);
    snprintf(s.param2, sizeof s.param2, "omega");
    ok(map_init(&mp, &s, &P, &err) == SD_EINVAL && strstr(err.msg, "must differ") != NULL,
       "the same parameter twice: %s", err.msg);
    fixture_map(&s, 2.5, 9, 0.15, 3);
    s.row.dirs = SWEEP_BOTH;
    ok(map_init(&mp, &s, &P, &err) == SD_EINVAL && strstr(err.msg, "one direction") != NULL,
       "both directions: %s", err.msg);
    fixture_map(&s, 2.5, 2000, 0.15, 1000);
    ok(map_init(&mp, &s, &P, &err) == SD_EINVAL && strstr(err.msg, "cells") != NULL,
       "2000 x 1000 cells: %s", err.msg);
    fixture_map(&s, 2.5, 9, 0.15, 3);
    s.from2 = 0.2;
    ok(map_init(&mp, &s, &P, &err) == SD_EINVAL
       && strstr(err.msg, "Fm (the second parameter): FROM must be below TO, got 0.2 and 0.15") != NULL,
       "a reversed P2 range names P2: %s", err.msg);
    fixture_map(&s, 2.5, 9, 0.15, 3);
    snprintf(s.param2, sizeof s.param2, "keep");
    s.from2 = 10;
    s.to2 = 20;
    ok(map_init(&mp, &s, &P, &err) == SD_EINVAL && strstr(err.msg, "protocol") != NULL,
       "keep as P2: %s", err.msg);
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
    test_threads_and_rows();
    test_shards();
    test_errors();
    return tap_done();
}
