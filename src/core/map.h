/*
 * map.h - two-parameter maps: a grid over (P1, P2) whose every cell is a
 * sweep point (sweep.h), computed as N2 row sweeps of P1, one at each P2
 * value of the map's second grid (ARCHITECTURE.md "Concurrency and scale").
 *
 * Rows.  Row j is the sweep of P1 over [from, to] in n points with the base
 * parameters and P2 set to the j-th value of the P2 grid, which is built as
 * a sweep's grid is (the same 12-digit steps and offsets, so maps with the
 * same steps share their rows and cells).  A row is cut into chunks and
 * started as a sweep is (start continue: along the row from the first
 * point of each chunk, which starts from rest; start fixed: every cell from
 * rest), in one direction (up or down along P1).  A cell's cache key is the
 * point key of its row, which covers every parameter that reaches the
 * dynamics (P2's value included): the cells of a map join the session's
 * point cache with the sweeps', a map again computes nothing, and a map
 * extended in P1 or P2 on the same steps computes only the new cells (and
 * those whose chain changed: the tail of a partial chunk).
 *
 * Tasks.  The tasks of row j (its chunks) are numbered after those of
 * rows 0..j-1; every row has the same count.  All tasks of a map run in
 * one team of threads (dynamic scheduling), and shard I of N takes the
 * tasks t with t mod N = I - 1, so a map gives the same cells, bit for bit,
 * with any number of threads and any sharding.  Cancellation as for
 * sweeps: finished cells are kept.
 *
 * Files.  map_write stores the map header (format, key, the second
 * parameter and its range, the shard) and then every row as sweep_write
 * writes a sweep; map_read reads it back and checks every row's key
 * against the map's; map_merge joins the shards of one map.
 */
#ifndef SD_MAP_H
#define SD_MAP_H

#include <stdint.h>
#include <stdio.h>
#include "sweep.h"

#define MAP_FORMAT 1
#define MAP_MAX_CELLS 1000000 /* cells of one map (the command and the reader) */

/* The request. */
typedef struct map_spec {
    sweep_spec row;           /* P1 and the protocol of every row (dirs: up or down) */
    char param2[32];          /* the second parameter (registry name) */
    double from2, to2;        /* its range, storage unit */
    int n2;                   /* its grid points (rows), >= 2 */
} map_spec;

typedef struct map {
    map_spec spec;            /* the request (chunk resolved) */
    const param_desc *pd1, *pd2; /* the two parameters */
    sweep axis;               /* the P2 grid, built as a sweep of P2 (its points unused) */
    sd_params base;           /* base parameters as the caller had them */
    int nrows;                /* n2 */
    sweep *rows;              /* row j: P1 at P2 = map_value2(j); owned */
    uint64_t key;             /* the map's key (the rows' keys, P2 and its grid) */
    int shard_i, shard_n;     /* shard held (0, 0: not a shard) */
    /* What the last map_run did (sums over the rows). */
    long computed, reused, lyap_added, missing;
    uint64_t steps;
    int threads;
} map;

/* Validate spec, build both grids and the rows (every cell missing). */
int map_init(map *mp, const map_spec *spec, const sd_params *base, sd_err *err);
void map_free(map *mp);
/* P1 at column i, P2 at row j (storage unit). */
double map_value1(const map *mp, int i);
double map_value2(const map *mp, int j);
/* The cell at column i (P1) of row j (P2). */
const sweep_point *map_cell(const map *mp, int i, int j);
/* Tasks of the whole map, and the task holding cell (i, j). */
int map_ntasks(const map *mp);
int map_task_of(const map *mp, int i, int j);
/* Cells with status (SWEEP_PT_*). */
long map_count(const map *mp, int status);
/* "omega 0.8..1.6 (9) x Fm 0.05..0.15 (5), up, start continue, transient
 * 300, keep 100, rk4, 512 steps, c_xi 1". */
void map_describe(const map *mp, char *buf, size_t n);

/* Compute the missing cells of env's shard, through env's cache.  SD_EINTR
 * when cancelled (finished cells kept), SD_ENOMEM, SD_EINVAL. */
int map_run(map *mp, const sweep_env *env, sd_err *err);
/* Put every present cell in the cache (after map_read). */
int map_cache_put_all(sweep_cache *c, const map *mp, sd_err *err);

/* Files.  SD_EIO / SD_EINVAL with what is wrong. */
int map_write(FILE *f, const map *mp, sd_err *err);
int map_read(FILE *f, map *mp, sd_err *err);
/* Join n shards of one map (the same key and shard count, each shard
 * once, none missing; "file K" names the part that differs). */
int map_merge(map *out, const map *const *parts, size_t n, sd_err *err);
/* 1 when two maps hold the same cells bit for bit; *ndiff counts cells
 * that differ (-1: other maps). */
int map_equal(const map *a, const map *b, int *ndiff);

#endif /* SD_MAP_H */
