/*
 * sweep-internal.h - what the sweep modules share (not part of the API).
 *
 * sweep.c holds the request, the grid, chunks, tasks and keys;
 * sweep-run.c computes points on per-thread workspaces and runs the chunks;
 * sweep-cache.c is the point cache; sweep-trans.c locates transitions;
 * sweep-file.c reads, writes, merges and compares sweeps.  See sweep.h for
 * the contracts of each.
 */
#ifndef SD_SWEEP_INTERNAL_H
#define SD_SWEEP_INTERNAL_H

#include <stddef.h>
#include <stdint.h>
#include "sweep.h"
#include "map.h"
#include "model.h"
#include "trajectory.h"
#include "pipeline.h"
#include "period.h"

/* Every input that reaches a point's result (its analysis), and every input
 * of the tables (a swept input means own tables), from the registry's tags. */
#define SWEEP_STAGES params_stage_inputs(SD_ST_ANALYSIS)
#define SWEEP_TABLE_STAGES params_stage_inputs(SD_ST_CONTACT)

/* Key material: an integer or a double, hashed into h (sd_hash_bytes). */
static inline uint64_t
sw_hash_i(uint64_t h, int64_t v)
{
    return sd_hash_bytes(h, &v, sizeof v);
}

static inline uint64_t
sw_hash_d(uint64_t h, double v)
{
    return sd_hash_bytes(h, &v, sizeof v);
}

/* ===== Grid, tasks, keys, points (sweep.c) ===== */

/* The registry entry of name, or NULL (SD_ENOTFOUND in err). */
const param_desc *sw_find_param(const char *name, sd_err *err);
/* The chunk holding grid point i. */
int64_t sw_chunk_of(const sweep *sw, int i);
/* The grid indices [*lo, *hi] of task j, and its direction slot *d. */
void sw_task_range(const sweep *sw, int j, int *d, int *lo, int *hi);
/* Key of a point at value x in direction dir whose chain predecessor has
 * key pred (0 at a chunk start or with start fixed). */
uint64_t sw_point_key(const sweep *sw, double x, int dir, uint64_t pred);
/* Free the Poincare points of p and reset it to missing, keeping its
 * value and key. */
void sw_point_clear(sweep_point *p);

/* ===== Points and workspaces (sweep-run.c) ===== */

/* What one thread owns while it computes points. */
typedef struct sweep_ws {
    model m;                  /* the model of the point in hand */
    traj t;                   /* its trajectory */
    sd_pipeline pipe;         /* own tables (swept table input) */
    uint64_t steps;           /* integration intervals done by this workspace */
} sweep_ws;

void sw_ws_init(sweep_ws *w);
void sw_ws_free(sweep_ws *w);
/* Build the model of value x in w; a refused value returns its code with
 * the reason in err. */
int sw_ws_model(sweep_ws *w, const sweep *sw, const sweep_env *env, double x, sd_err *err);
/* Of the shards 1..N of a merge, those that none of the n parts is (each
 * part's index the int at byte off of it: offsetof(sweep, shard_i)):
 * SD_EINVAL naming them ("2 shards missing: 2/4, 4/4"), else SD_OK. */
int sw_shards_missing(const void *const *parts, size_t off, size_t n, int N, sd_err *err);
/* Deep copy of src into dst (dst's own arrays are not freed); SD_ENOMEM. */
int sw_point_copy(sweep_point *dst, const sweep_point *src);
/* The same point without its Poincare points (dst owns nothing). */
void sw_point_summary(sweep_point *dst, const sweep_point *src);
/* The top exponent of p from its end state with the model in w. */
int sw_point_lyap(sweep_ws *w, const sweep *sw, sweep_point *p, const sd_cancel *cancel,
                  sd_err *err);
/* Compute the point at value x into out (out->key set) from start (NULL:
 * the fixed initial state).  A failing point is stored as failed and SD_OK
 * returned; SD_EINTR and SD_ENOMEM leave out missing. */
int sw_point_compute(sweep_ws *w, const sweep *sw, const sweep_env *env, double x,
                     const integ_state *start, int want_lambda, sweep_point *out, sd_err *err);
/* The modes of an early transient's latest periods (a match needs
 * 2p <= 2 PERIOD_PMAX). */
#define SW_EARLY_RING (2 * PERIOD_PMAX)
/* A point in hand between the parts of its computation (sw_pt_begin, its
 * runs, sw_pt_end): what sw_point_compute keeps on its stack, and a lane of
 * the lanes runner in its slot. */
typedef struct pt_run {
    uint64_t key;             /* the point's key (out->key on entry) */
    int64_t m0;               /* the period the point started at */
    int early;                /* 1: the transient may stop early (basins) */
    int early_p;              /* > 0: it matched a reference of this period */
    double early_resid;
    unsigned early_modes;
    unsigned ring[SW_EARLY_RING];
} pt_run;
/* The point's start: its model, its trajectory from rest or from start,
 * the transient's settings.  *go 1: its runs follow (the transient, by
 * sw_early_after period by period when r->early, then the kept periods
 * after a good transient unless r->early_p, with no_peaks cleared between
 * them), then sw_pt_end; 0: it is done (stored as failed, SD_OK) or a hard
 * failure (its code, out missing, e set). */
int sw_pt_begin(sweep_ws *w, const sweep *sw, const sweep_env *env, double x,
                const integ_state *start, sweep_point *out, pt_run *r, int *go, sd_err *e);
/* The point from its runs' code rc (the transient's, or the kept periods'
 * after a good transient) and their reason e: its analysis, its exponent;
 * sw_point_compute's result (err: a hard failure's reason). */
int sw_pt_end(sweep_ws *w, const sweep *sw, const sweep_env *env, pt_run *r, int rc,
              int want_lambda, sweep_point *out, sd_err *e, sd_err *err);
/* Does the point need work?  1: compute it; 2: only its exponent. */
int sw_point_need(const sweep *sw, const sweep_point *p);
/* A point of need 2: its exponent added from its end state (*got 1), or a
 * hard failure's code. */
int sw_point_add_lyap(sweep_ws *w, const sweep *sw, const sweep_env *env, sweep_point *p, int *got,
                      sd_err *err);
/* Threads for ntasks tasks (at least 1). */
int sw_nthreads(const sweep_env *env, int ntasks);
/* Count k finished points in env's progress (atomically). */
void sw_progress_add(const sweep_env *env, long k);

/* The first failure of a parallel loop over tasks, by task index (not by
 * time), so the error reported does not depend on the threads: q the
 * failing task (INT_MAX: none), err its code and reason. */
typedef struct sw_first {
    int q;
    sd_err err;
} sw_first;
void sw_first_init(sw_first *f);
/* Task q failed with code rc and reason e: kept when it is the first so
 * far (callable from the loop's threads). */
void sw_first_note(sw_first *f, int q, int rc, const sd_err *e);
/* SD_OK when no task failed; else the first failure's code, its reason
 * copied to *err (NULL allowed). */
int sw_first_result(const sw_first *f, sd_err *err);
/* SD_EINVAL unless env gives what the sweep reads. */
int sw_env_check(const sweep *sw, const sweep_env *env, sd_err *err);
/* A task of a run over several sweeps: the sweep (row) and its task. */
typedef struct sw_task_ref {
    int row;                  /* index in rows */
    int j;                    /* task of that sweep */
    int work;                 /* its points with work left */
    int owner;                /* the process that computes it (sw_dist_assign; 0 alone) */
} sw_task_ref;
/* sweep_run over nrows sweeps at once (the rows of a map): their tasks
 * numbered across the rows in order (row 0's first) for the shard of env,
 * spread over one team of threads; each row's counts are its own. */
int sw_run_rows(sweep *const *rows, int nrows, const sweep_env *env, sd_err *err);

/* The tasks todo[0..ntodo) of rows with env->lanes points per thread in
 * lock-step (sweep-lanes.c): what sw_run_rows's loop over run_task does,
 * with the same per-task outputs (fresh flags at foff, counts, first
 * failure), the same points bit for bit. */
void sw_run_lanes(sweep *const *rows, const sweep_env *env, const sw_task_ref *todo, int ntodo,
                  int threads, unsigned char *fresh, const size_t *foff, long *tcomp,
                  long *tadd, uint64_t *tsteps, sw_first *first);

/* The bisection of one grid interval between two different points, as a
 * machine that asks for its midpoints one at a time (sweep-trans.c):
 * sw_bis_next gives the next one to compute (its value, the state it
 * starts from, its key), 0 when the machine is done; sw_bis_take takes
 * it back computed (sw_point_compute's code and reason); sw_bis_done
 * finishes the interval's list once the machine is done. */
typedef struct sw_bis sw_bis;
int sw_bis_next(sw_bis *c, double *x, const integ_state **start, uint64_t *key);
void sw_bis_take(sw_bis *c, sweep_point *m, int rc, const sd_err *e);
void sw_bis_done(sw_bis *c);
const sweep *sw_bis_sweep(const sw_bis *c);
/* The machines bis[0..n) with env->lanes points per thread in lock-step
 * (sweep-lanes.c): their midpoints the same as one at a time. */
void sw_run_lanes_bis(sw_bis *const *bis, int n, const sweep_env *env, int threads);

/* ===== Early exit, sweep-early.c ===== */

/* The transient of a point from the fixed state with env->early set: one
 * period at a time, stopping at the first match (sweep_early).  On a
 * match *p is the reference's period, *resid max |P_{m+p} - P_m| over the
 * last 2p points and *modes the modes visited in the last p periods;
 * otherwise *p is 0 and the whole transient was run (the same numbers as
 * one traj_run of it).  traj_run's codes. */
int sw_early_transient(sweep_ws *w, const sweep *sw, const sweep_env *env, int *p,
                       double *resid, unsigned *modes, sd_err *err);
/* After period k of an early transient (a traj_run of one period on t):
 * the period's modes into ring (SW_EARLY_RING entries), and 1 on a match,
 * with *p, *resid and *modes as sw_early_transient sets them. */
int sw_early_after(const sweep_early *ea, const traj *t, int k, unsigned *ring, int *p,
                   double *resid, unsigned *modes);
/* The reference matched by the last 2p of the n points pts (sweep_early),
 * or -1. */
int sw_early_match(const sweep_early *ea, const traj_point *pts, size_t n);

/* ===== Processes (sweep-dist.c; sweep_dist in sweep.h) ===== */

/* Share the tasks todo[0..ntodo) out among the processes (their owner):
 * in list order, each to the process with the fewest points so far (the
 * lowest rank of those), so that every process gets as many points as
 * whole tasks allow, and the same list gives the same owners everywhere.
 * SD_ENOMEM: none is this process's (the exchange tells the others). */
int sw_dist_assign(const sweep_env *env, sw_task_ref *todo, int ntodo);
/* 1 when task t is this process's (always without env->dist). */
static inline int
sw_dist_mine(const sweep_env *env, const sw_task_ref *t)
{
    return env->dist == NULL || env->dist->size <= 1 || t->owner == env->dist->rank;
}
/* Between points: env->dist's poll, on the thread that called the run only. */
void sw_dist_poll(const sweep_env *env);
/* What the run's results are after the processes swapped theirs.  In: the
 * rows, the list of tasks todo[0..ntodo) (owners assigned) and their
 * per-task counts, fresh (the points computed here, foff[r] the offset of
 * row r's flags), *first and *first_err (this process's first failing
 * task, INT_MAX none, -1 a failure before any).  Out: the points, fresh
 * flags and counts of every process's tasks, the first failure over all,
 * *cancelled 1 when any process was interrupted.  SD_OK, else the code of
 * a failed exchange (every process gets the same). */
int sw_dist_exchange(sweep *const *rows, int nrows, const sweep_env *env,
                     const sw_task_ref *todo, int ntodo, unsigned char *fresh, const size_t *foff,
                     long *tcomp, long *tadd, uint64_t *tsteps, int *first, sd_err *first_err,
                     int *cancelled, sd_err *err);

/* ===== The cache (sweep-cache.c) ===== */

/* The point of key, or NULL; touch (use stamp, hit and miss counts) only
 * when asked: lookups from inside a parallel region must not write. */
const sweep_point *sw_cache_get(sweep_cache *c, uint64_t key, int touch);
/* Put a copy of p (OK or failed; others are skipped) in c (NULL: nothing),
 * replacing an entry of the same key.  SD_ENOMEM. */
int sw_cache_put(sweep_cache *c, const sweep_point *p);

/* ===== Files (sweep-file.c) ===== */

/* The text of one point as a file holds it (without the "pt" line's slot
 * and index). */
void sw_point_text(sd_buf *b, const sweep_point *p);
/* sweep_write with each point's key from key(sw, p, ctx) (NULL: its own):
 * a basins grid writes its cells' plain keys (basins-file.c). */
typedef uint64_t (*sw_key_fn)(const sweep *sw, const sweep_point *p, const void *ctx);
int sw_write_keyed(FILE *f, const sweep *sw, sw_key_fn key, const void *ctx, sd_err *err);
/* map_write with the rows' keys from key (map.c). */
int sw_map_write_keyed(FILE *f, const map *mp, sw_key_fn key, const void *ctx, sd_err *err);

#endif /* SD_SWEEP_INTERNAL_H */
