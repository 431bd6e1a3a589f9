/*
 * basins.h - basins of attraction over the initial state (x0, x0') at the
 * base parameters (MODEL.md 7.3; ARCHITECTURE.md "Concurrency and scale").
 *
 * A basins grid is a map (map.h) of the parameters x0 (rows along x0) and
 * v0 (one row per v0 value) with `start fixed`: every cell is a sweep
 * point started from its own initial state, computed by the map's runner
 * (tasks across rows, threads, shards, the point cache).  On top of the
 * cells this layer adds:
 *
 * Two passes.  The first computes, in full, the coarse cells: those whose
 * absolute grid indices (sweep.h "The grid") along x0 and v0 are both
 * multiples of `stride`.  Every shard computes all of them (1/stride^2 of
 * the grid), so every shard has the same first pass.  Their periodic
 * attractors (below) become the references of the early exit
 * (sweep_early): each reference is its representative's cycle rotated to
 * start at its point of least x (then x'), rounded to multiples of the
 * period tolerance tol, the list sorted by period and points.  The second
 * pass computes the other cells with early exit at BASINS_EXIT_TOL tol.
 * The hash of the references is part of the keys of the second pass's
 * cells (the point key, a tag and that hash), so their early-exited
 * results never pass for full sweep points in the cache, and a grid
 * extended on the same steps whose first pass finds the same references
 * reuses them.  With no periodic reference (or early 0) the second pass
 * runs in full under the plain keys.
 *
 * Attractors.  Two cells reach the same attractor when both are periodic
 * with the same period and their cycles match up to a cyclic shift within
 * BASINS_APART tol (the rule that tells coexisting orbits apart in `sweep
 * --both`), or both are aperiodic of the same motion class and each one's
 * Poincare points lie, at least BASINS_BOX_SHARE of them, inside the
 * other's bounding box widened on each axis by BASINS_APART tol plus
 * BASINS_BOX_MARGIN of its width; the unresolved cells (aperiodic with no
 * exponent, PERIOD_NONE) are one class whatever their points.  Full cells are
 * grouped first, in grid order (v0 rows, x0 along a row), each group
 * represented by its first cell; early-exited cells then join the group
 * they match (or start one).  Failed cells (runaway, non-finite) are a
 * group of their own, not an attractor.  The groups are sorted by kind
 * (periodic by period, then quasi-periodic, chaos, converging,
 * unresolved) and, within a kind, by the representative's canonical point
 * (periodic: the cycle's point of least x; aperiodic: the centre of its
 * box), so the labels do not depend on discovery order, threads or
 * shards.
 *
 * Files.  basins_write stores a short header (the stride, early exit, the
 * references' count and hash) and then the map; basins_read checks it
 * (and, for a whole grid with its first pass complete, that the references
 * follow from the coarse cells); basins_merge joins shards that agree on
 * the first pass.
 */
#ifndef SD_BASINS_H
#define SD_BASINS_H

#include <stdint.h>
#include <stdio.h>
#include "map.h"

#define BASINS_FORMAT 1
#define BASINS_STRIDE 4       /* default first-pass stride */
#define BASINS_EXIT_TOL 10.0  /* early exit within this many period tolerances */
#define BASINS_APART 1e3      /* attractors apart: this many period tolerances */
#define BASINS_BOX_MARGIN 0.1 /* aperiodic attractors: box widening, of its width */
#define BASINS_BOX_SHARE 0.9  /* aperiodic attractors: share of points inside the box */

enum { BASINS_MISSING = -1, BASINS_FAILED = -2 };

/* The request. */
typedef struct basins_spec {
    double x_from, x_to;      /* x0 range */
    int nx;                   /* x0 grid points (columns), >= 2 */
    double v_from, v_to;      /* v0 range */
    int nv;                   /* v0 grid points (rows), >= 2 */
    int transient, keep;      /* periods per cell (as a sweep point) */
    int chunk;                /* cells per task along x0 (0: SWEEP_CHUNK_FIXED) */
    int tables;               /* 1: the contact tables (as the REPL's models) */
    int stride;               /* first pass every stride-th cell each way (0: default) */
    int early;                /* 1: early exit in the second pass */
} basins_spec;

/* An attractor (or the failed cells). */
typedef struct basins_attr {
    int failed;               /* 1: the failed cells, not an attractor */
    int cls, period;          /* motion class (PERIOD_*) and period of the representative */
    int have_lambda;
    double lambda;            /* its top exponent (as a sweep point has it) */
    int rep_i, rep_j;         /* the representative cell */
    double px, pv;            /* its canonical Poincare point */
    double box[4];            /* its points' box: x min, max, x' min, max */
    long cells;               /* cells it attracts */
    long early;               /* of which exited early */
} basins_attr;

typedef struct basins {
    basins_spec spec;         /* the request (defaults resolved) */
    map mp;                   /* the cells: x0 along rows, a row per v0 */
    double tol;               /* period tolerance, absolute (period_tol D) */
    /* The early-exit references (after a complete first pass). */
    int nref;
    int *ref_period, *ref_off;
    double *ref_x, *ref_v;
    uint64_t ref_hash;        /* 0: none */
    sweep_early early;
    /* The attractors in label order, and each cell's label (index into
     * attr, or BASINS_MISSING; failed cells point at the failed entry). */
    int nattr;
    basins_attr *attr;
    int *label;               /* nx nv, row j (v0) after row j - 1 */
    uint64_t key;             /* the grid's key (the map's, stride, early) */
    /* What the last basins_run did (both passes). */
    long computed, reused, missing, coarse, exited;
    uint64_t steps;
    int threads;
} basins;

int basins_init(basins *b, const basins_spec *spec, const sd_params *base, sd_err *err);
void basins_free(basins *b);
/* x0 of column i, v0 of row j; the cell. */
double basins_x(const basins *b, int i);
double basins_v(const basins *b, int j);
const sweep_point *basins_cell(const basins *b, int i, int j);
/* 1 when cell (i, j) belongs to the first pass. */
int basins_is_coarse(const basins *b, int i, int j);
/* 1 when cell (i, j) exited early (an OK cell holding fewer than keep
 * Poincare points). */
int basins_is_early(const basins *b, int i, int j);
/* Cells present (OK or failed). */
long basins_count(const basins *b);
/* "x0 -1..1 (21) x v0 -1..1 (21), transient 300, keep 100, rk4, 512 steps". */
void basins_describe(const basins *b, char *buf, size_t n);
/* "A".."Z", "a".."z", then "&"; "X" for the failed cells. */
char basins_symbol(const basins *b, int k);
/* "P-2", "chaos", ... of attractor k ("failed"). */
void basins_attr_name(const basins *b, int k, char *buf, size_t n);

/* Both passes for env's shard (a shard keeps only its own cells of the
 * first pass in the end), then the attractors.  SD_EINTR (finished cells
 * kept, attractors of those), SD_ENOMEM, SD_EINVAL. */
int basins_run(basins *b, const sweep_env *env, sd_err *err);
/* Group the present cells into attractors (after a run, read or merge). */
int basins_identify(basins *b, sd_err *err);
/* Integrate the states (x0[q], v0[q]), q < n, in full as cells are (over
 * env's threads, no early exit, no cache) and give each the label of the
 * attractor it reaches: an index into b->attr (the failed entry for a
 * failed state), or BASINS_MISSING when it matches none.  SD_EINTR. */
int basins_classify(const basins *b, const sweep_env *env, int n, const double *x0,
                    const double *v0, int *label, sd_err *err);

int basins_write(FILE *f, const basins *b, sd_err *err);
int basins_read(FILE *f, basins *b, sd_err *err);
int basins_merge(basins *out, const basins *const *parts, size_t n, sd_err *err);
int basins_equal(const basins *a, const basins *b, int *ndiff);

#endif /* SD_BASINS_H */
