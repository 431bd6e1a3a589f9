/*
 * sweep.h - bifurcation sweeps over one scalar parameter (MODEL.md 7, 8;
 * ARCHITECTURE.md "Concurrency and scale").
 *
 * The grid.  A sweep of PARAM over [from, to] in n points lives on an
 * absolute grid value(k) = off + k h, k an integer, with h = (to - from)/
 * (n - 1) and off the remainder of from modulo h (0 when from is a multiple
 * of h).  h and off are rounded to 12 significant digits and every grid
 * value is rounded the same way, so two sweeps with the same step put their
 * common points on the same numbers, bit for bit: `sweep omega 0.5 2.5 201`
 * and `sweep omega 0.5 3.0 251` share 201 values.
 *
 * Chunks.  The grid is cut into chunks of `chunk` consecutive indices
 * aligned to the absolute index (chunk c holds k in [c chunk, (c+1) chunk)),
 * so the chunks of an extended range are the old ones plus new ones (the
 * partial chunk at either end grows).  A chunk is one task: its first point
 * (in the direction of the sweep) starts from the fixed initial state
 * (x0, v0), and with `start continue` every further point starts from the
 * end state of the one before it (natural continuation, warm-started);
 * with `start fixed` every point starts from (x0, v0), so the directions
 * coincide and a sweep holds one (up) whatever it asked.  Tasks are spread
 * over OpenMP threads with dynamic scheduling, one workspace (model,
 * trajectory, and tables when the swept parameter feeds them) per thread.
 * A point's result depends only on its value, the base parameters and its
 * start state, never on the thread that ran it, so a sweep gives the same
 * numbers, bit for bit, with any number of threads and any sharding.
 *
 * A point.  From its start state: `transient` periods, then `keep` more,
 * whose Poincare points (x, x' at tau_m = m 2 pi/omega) are kept.  Stored:
 * the period (period_detect over the kept points), the motion type (with
 * the top exponent, Benettin over `keep` periods from the end state, when
 * no period is found or the exponent was asked for), the contact states
 * visited in the kept window (disengagement, drive or back mesh, drive or
 * back impact), the boundary-contact region (side and zone of the tooth
 * pair where each boundary impact, or contact entry with impacts off,
 * began), the runs of consecutive boundary impacts, the peak contact force,
 * the transient length and the end state (for continuation and for an
 * exponent computed later).
 *
 * The cache.  Every point has a 64-bit key: the hash of the base
 * parameters (every parameter that reaches the dynamics, with the swept one
 * left out and transient and keep taken from the sweep, and whether the
 * contact tables are read), the swept value,
 * the start policy, the direction and the key of its predecessor in the
 * chunk (0 at a chunk start and with `start fixed`).  A sweep_cache holds
 * points by key: rerunning a sweep computes nothing, extending it computes
 * only the points whose chain changed, and the points of the bisections
 * that locate transitions are cached the same way.  The exponent is not
 * part of the key: a cached point without one gets it computed from its
 * end state when a sweep asks for it.
 *
 * Shards.  The tasks of a sweep (chunks, times directions) are numbered in
 * order; shard I of N takes the tasks j with j mod N = I - 1.  sweep_write
 * and sweep_read store a sweep (or a shard of one) as text with its key,
 * its protocol, every base parameter and the points (and, for the reader,
 * the reading of the base switches, which sweep_read skips: files without
 * it read the same); sweep_merge joins the shards of one sweep and refuses
 * anything else.
 *
 * Threads and progress.  The core prints nothing: sweep_progress holds
 * counters that the caller may read from another thread (with
 * __atomic_load_n) while a sweep runs.  Cancellation: *cancel is polled
 * between periods; finished points are kept, the point in progress is
 * dropped, and the call returns SD_EINTR.
 */
#ifndef SD_SWEEP_H
#define SD_SWEEP_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "sd.h"
#include "params.h"
#include "geometry.h"
#include "mesh.h"
#include "integrate.h"

#define SWEEP_CHUNK 16        /* default points per chunk (start continue) */
#define SWEEP_CHUNK_FIXED 4   /* default with start fixed (results do not depend on it) */
/* Version of the sweep file format.  2: keys from the FNV-1a offset basis
 * (format 1 started its hashes from a mistyped SD_HASH_INIT, so none of its
 * keys can match; such files are refused). */
#define SWEEP_FORMAT 2
#define SWEEP_LANES 8         /* the program's default lanes per thread (bench/bench-batch) */
#define SWEEP_LANES_MAX 1024  /* at most this many */
#define SWEEP_MAX_POINTS 1000000 /* grid points of one sweep (the command and the reader) */

enum { SWEEP_UP = 1, SWEEP_DOWN = 2, SWEEP_BOTH = 3 };  /* directions, a bit mask */
/* Start policies: continue (each point from its predecessor's end state,
 * a chunk's first from rest), fixed (every point from rest), noimpact
 * (every point from the no-impact model's state after `transient` periods
 * from rest at that point, MODEL.md 7.5).  Under fixed and noimpact the
 * points are independent of their neighbours (sweep_start_indep). */
enum { SWEEP_START_CONTINUE = 0, SWEEP_START_FIXED = 1, SWEEP_START_NOIMPACT = 2 };
#define sweep_start_indep(start) ((start) != SWEEP_START_CONTINUE)
enum { SWEEP_PT_MISSING = 0, SWEEP_PT_OK = 1, SWEEP_PT_FAILED = 2 };

/* Boundary-contact region bits: side (drive, back) times zone (double, single). */
enum {
    SWEEP_RG_DRIVE_DOUBLE = 1u << 0,
    SWEEP_RG_DRIVE_SINGLE = 1u << 1,
    SWEEP_RG_BACK_DOUBLE = 1u << 2,
    SWEEP_RG_BACK_SINGLE = 1u << 3
};

/* What changes across a transition (bit mask).  BACK_MESH and BACK_IMPACT
 * come with CONTACT and say which of the two back-side states appears or
 * goes: meshing on the back flank (MESH_K) and boundary impacts on it
 * (IMPACT_K) are told apart, since an impact may bounce off and never
 * mesh (backside literal). */
enum {
    SWEEP_CH_MOTION = 1u << 0,    /* motion type or period (or a failed point) */
    SWEEP_CH_CONTACT = 1u << 1,   /* contact states visited */
    SWEEP_CH_REGION = 1u << 2,    /* boundary-contact region */
    SWEEP_CH_BACK_MESH = 1u << 3, /* back-side meshing (MESH_K) visited or not */
    SWEEP_CH_BACK_IMPACT = 1u << 4/* back-side impacts (IMPACT_K) visited or not */
};

/* The request, as the user gives it. */
typedef struct sweep_spec {
    char param[32];           /* name of the swept parameter (registry) */
    double from, to;          /* range, in the registry's storage unit (SI) */
    int n;                    /* grid points, >= 2 */
    int dirs;                 /* SWEEP_UP, SWEEP_DOWN or SWEEP_BOTH */
    int start;                /* SWEEP_START_* */
    int transient;            /* forcing periods discarded per point */
    int keep;                 /* forcing periods kept per point (>= 2) */
    int lyap;                 /* 1: the exponent at every point */
    int chunk;                /* points per chunk; 0: SWEEP_CHUNK or SWEEP_CHUNK_FIXED */
    int tables;               /* 1: the model reads the contact tables (h, L, friction),
                                 as the REPL's always does; 0: h = 1, no tables */
} sweep_spec;

/* Bytes that a study of npoints sweep points of `periods` periods, `keep`
 * of them kept, with `inflight` points computed at a time (threads times
 * lanes) may come to hold: each point with its keep Poincare points,
 * twice (the grid's and the cache's copy: the sizes sw_point_copy
 * allocates; about 0.8 KB a point besides), and each point in flight with
 * its trajectory's logs at their largest (traj_point_mem_bound).  The
 * bound the UI checks against mem_limit before a sweep, map or basins
 * grid is built. */
double sweep_mem_estimate(double npoints, int keep, int64_t periods, double inflight);
/* The threads a sweep runner uses for `requested` (-j; 0: the OpenMP
 * default, 1 without OpenMP) and ntasks tasks (<= 0: no bound). */
int sweep_threads(int requested, long ntasks);

/* The absolute grid of a sweep. */
typedef struct sweep_grid {
    double h;                 /* step (12 significant digits) */
    double off;               /* value at k = 0 (remainder of from modulo h) */
    int64_t k0;               /* index of the first point */
    int n;                    /* points */
} sweep_grid;

/* One point of a sweep. */
/* How a point's exponent was computed (sweep_point.have_lambda; any
 * non-zero value means it was).  A periodic point takes the Floquet
 * exponent of its orbit (Newton from the point's end state, the
 * variational monodromy: MODEL.md 7.2), exact and independent of where a
 * window starts; where Newton finds no orbit there, or with impacts full,
 * the windowed estimate stands and the record says which. */
enum {
    SWEEP_LAMBDA_NONE = 0,
    SWEEP_LAMBDA_WINDOW = 1,          /* windowed (Benettin, or variational) over keep */
    SWEEP_LAMBDA_FLOQUET = 2,         /* ln max |mu| / (p T) of the point's P-p orbit */
    SWEEP_LAMBDA_WINDOW_NONEWTON = 3  /* windowed: a periodic point whose orbit Newton
                                         did not find from its end state */
};

typedef struct sweep_point {
    double value;             /* swept value, storage unit */
    uint64_t key;             /* cache key */
    int status;               /* SWEEP_PT_* */
    int err;                  /* SD_* status of a failed point */
    char msg[96];             /* why it failed ("" otherwise) */
    int cls;                  /* PERIOD_* motion type */
    int period;               /* period found, 0 when none within PERIOD_PMAX */
    double resid;             /* period-detection residual (max |P_{m+p} - P_m|) */
    int have_lambda;          /* SWEEP_LAMBDA_*: 0 when lambda was not computed */
    double lambda;            /* top exponent per unit tau (NaN when not computed) */
    unsigned modes;           /* modes visited in the kept window (bit INTEG_*) */
    unsigned region;          /* SWEEP_RG_* where boundary contacts began in the window */
    uint64_t impacts[2][2];   /* boundary impacts in the window [side][zone] */
    uint64_t contacts[2];     /* GAP -> MESH entries in the window (impacts off) per side */
    int run_max[2];           /* longest run of consecutive impacts ended in the window */
    double run_mean[2];       /* mean run length (0 when no run ended) */
    int no_capture[2];        /* 1: impacts in the window but no run ended (no capture) */
    double per_period[2];     /* boundary impacts per forcing period per side */
    double pmax;              /* largest contact force at step ends in the window */
    int64_t settle;           /* periods from the point's start to steady state, -1 unknown */
    int npc;                  /* Poincare points kept (= keep when OK) */
    double *x, *v;            /* npc Poincare points, owned (malloc, one block: v = x + npc) */
    integ_state end;          /* state after transient + keep periods */
} sweep_point;

/* Counters a caller may read while a sweep runs (from another thread):
 * total the points (or exponents) to compute in this call. */
typedef sd_progress sweep_progress;

typedef struct sweep_cache sweep_cache;  /* opaque: points by key */

/* Early exit against known periodic orbits (basins.h, MODEL.md 7.3): a
 * point started from the fixed state runs its transient one period at a
 * time and stops at the first period whose last 2p Poincare points lie,
 * in order, each within tol (max(|dx|, |dx'|)) of the points of a
 * reference orbit of period p taken cyclically from some shift.  The point
 * then holds period p, those last p Poincare points (npc = p < keep), its
 * periods until the exit as `settle`, its end state there, and window
 * statistics (modes, impacts, region) over those p periods (the peak force
 * of the last period, at step ends only).  A point
 * that never matches runs in full, to the same numbers as without early
 * exit.  The caller keys such points apart from full ones (basins.c). */
typedef struct sweep_early {
    int n;                    /* reference orbits */
    const int *period;        /* period of orbit r (2 p <= the transient to matter) */
    const int *off;           /* its points are x[off[r] ..], v[off[r] ..] */
    const double *x, *v;      /* the points of every orbit, one after the other */
    double tol;               /* match distance, absolute */
} sweep_early;

/*
 * Processes sharing the runs (MPI ranks; the transport is the caller's, the
 * core has none).  Every process runs the same sw_run_rows calls on the
 * same rows, cache and shard (one command script, the same session state).
 * The tasks with work left are listed in the same order everywhere; process
 * `rank` computes those whose place in the list is rank modulo size (its
 * own threads share them as a lone process does), then the processes swap
 * what they computed with one gather: every process ends with the same
 * points, the same cache and the same counts and status, which are those
 * of a lone process, since a point depends only on its task.
 */
typedef struct sweep_dist {
    int rank, size;           /* this process, the number of processes (1: alone) */
    void *ctx;                /* the transport's own */
    /* Called between points on the thread that called the run (never from
     * another): take note of another process's interruption (by setting the
     * flag env->cancel points at) and make this one's known.  NULL allowed. */
    void (*poll)(void *ctx);
    /* Collective: every process gives len bytes at mine; *all (malloc'd; the
     * caller frees it) receives every process's bytes one after the other in
     * rank order, lens[r] (size entries, the caller's) the length of each.
     * It also settles the interruption: when any process was cancelled, the
     * flag env->cancel points at is set in all.  SD_OK, or a code and the
     * reason (every process gets the same code). */
    int (*gather)(void *ctx, const void *mine, size_t len, unsigned char **all, size_t *lens,
                  sd_err *err);
} sweep_dist;

/* What a sweep reads besides its spec; every pointer is borrowed for the call. */
typedef struct sweep_env {
    const geom_pair *geom;    /* geometry of the base parameters */
    const mesh_tables *tables;/* tables of the base parameters (spec.tables 1), or NULL */
    int threads;              /* threads, 0: the OpenMP default (OMP_NUM_THREADS) */
    int lanes;                /* points each thread advances in lock-step
                                 (integ_lanes_period); 0: one at a time.  The
                                 results do not depend on it (SWEEP_LANES) */
    int shard_i, shard_n;     /* compute only shard I of N (N = 0: everything) */
    sweep_cache *cache;       /* NULL: no cache */
    const sd_cancel *cancel;  /* NULL allowed */
    sweep_progress *progress; /* NULL allowed */
    const sweep_early *early; /* NULL: every point in full (basins.c sets it) */
    const sweep_dist *dist;   /* NULL: this process alone (see sweep_dist) */
} sweep_env;

/* A sweep: the spec, its grid and keys, the base parameters, the points. */
typedef struct sweep {
    sweep_spec spec;          /* the request (chunk resolved) */
    const param_desc *pd;     /* the swept parameter */
    sweep_grid grid;          /* absolute grid */
    sd_params base;           /* base parameters (the swept one as the caller had it) */
    uint64_t base_key;        /* hash of the base parameters without the swept one */
    uint64_t key;             /* the sweep's key (base_key, grid, protocol) */
    int ndir;                 /* 1 or 2 */
    int dir[2];               /* SWEEP_UP or SWEEP_DOWN, up first */
    sweep_point *pts[2];      /* n points per direction, in grid order; owned */
    int own_tables;           /* 1: each workspace builds the tables (swept table input) */
    int shard_i, shard_n;     /* shard held (0, 0: not a shard) */
    /* What the last sweep_run did. */
    long computed;            /* points integrated */
    long reused;              /* points taken from the cache */
    long lyap_added;          /* cached points that got their exponent computed */
    long missing;             /* points left without a result (shard, interruption) */
    uint64_t steps;           /* integration intervals (one RK4 step each at rk4) done,
                                 trajectories and exponent copies */
    int threads;              /* threads used */
} sweep;

/* A located change between neighbours (or its bisection bracket). */
typedef struct sweep_transition {
    int dir;                  /* SWEEP_UP or SWEEP_DOWN */
    int i;                    /* grid index of the lower neighbour (points i and i + 1) */
    unsigned what;            /* SWEEP_CH_* */
    double lo, hi;            /* final bracket (values, storage unit) */
    double value;             /* (lo + hi)/2 */
    int bisections;           /* midpoints computed or reused for it (one shared by
                                 two changes of an interval counted with the first) */
    int refined;              /* 1 when the bracket reached the tolerance */
    int chunk_start;          /* 1: the later grid neighbour starts a chunk (from
                                 rest); of several changes in one interval, set on
                                 the last in sweep order */
    sweep_point before;       /* summary (no Poincare points) on the side swept first */
    sweep_point after;        /* summary on the side swept later */
} sweep_transition;

/* ===== Set-up ===== */

/* Validate spec against the registry and base, build the grid and the keys,
 * allocate the points (all missing).  SD_EINVAL says what is wrong. */
int sweep_init(sweep *sw, const sweep_spec *spec, const sd_params *base, sd_err *err);
void sweep_free(sweep *sw);
/* The grid value of point i (0 <= i < n). */
double sweep_value(const sweep *sw, int i);
/* The number of tasks (chunks times directions). */
int sweep_ntasks(const sweep *sw);
/* 1 when task j (of sweep_ntasks) belongs to shard I of N (N = 0: always). */
int sweep_task_in_shard(int j, int shard_i, int shard_n);
/* The task holding point i of direction slot d (0 or 1). */
int sweep_task_of(const sweep *sw, int d, int i);

/* ===== Computing ===== */

/* Compute every missing point of the shard (all when env->shard_n is 0),
 * taking what the cache holds and putting in it what was computed.
 * SD_EINTR when cancelled (finished points kept), SD_ENOMEM.  Points that
 * fail (runaway, non-finite state, a refused gear pair) are stored as
 * SWEEP_PT_FAILED with the reason; they do not fail the sweep. */
int sweep_run(sweep *sw, const sweep_env *env, sd_err *err);

/* The transitions of every direction: between grid neighbours whose motion
 * type, contact states or region differ, each bracket bisected until it is
 * narrower than tol (storage unit; 0: no bisection, the grid bracket).  A
 * midpoint unlike both ends of its bracket holds a change on each side:
 * both halves are followed, so one grid interval may give several
 * transitions (the same i), each located separately; a change that reverts
 * inside a bracket (both ends alike) is not seen.  The list is in grid
 * order per direction, up first, and in order of value within an interval
 * (for down too; before and after are always in sweep order).  In `start
 * continue` the midpoints continue from the side swept first.  The list is
 * malloc'd (free it); *n its length.  SD_EINTR and SD_ENOMEM keep the list
 * with the brackets reached. */
int sweep_transitions(const sweep *sw, const sweep_env *env, double tol,
                      sweep_transition **list, size_t *n, sd_err *err);

/* ===== Reading the result ===== */

/* What changes between two points (SWEEP_CH_*; 0: the same). */
unsigned sweep_compare_points(const sweep_point *a, const sweep_point *b);
/* With both directions: 1 when up and down differ at point i (another
 * motion type, contact or region, or periodic orbits of the same kind
 * whose Poincare points lie apart: coexisting attractors). */
int sweep_dirs_differ(const sweep *sw, int i);
/* Points with a result in direction slot d. */
int sweep_count(const sweep *sw, int d, int status);
/* "P-3", "chaos", "quasi-periodic", "unresolved", "failed", "-". */
void sweep_motion_name(const sweep_point *p, char *buf, size_t n);
/* Contact states as "gap+mesh_d+impact_d" ("-" none). */
void sweep_modes_name(unsigned modes, char *buf, size_t n);
/* Region as "drive-double+back-single" ("-" none). */
void sweep_region_name(unsigned region, char *buf, size_t n);
/* The back-side contact of a set of modes: "back impact" (IMPACT_K, never
 * MESH_K), "back mesh" (MESH_K, no IMPACT_K), "back impact+mesh", or ""
 * when the back flanks never touch. */
void sweep_back_name(unsigned modes, char *buf, size_t n);
/* A change mask as "motion+contact+back-mesh+back-impact+region" (the
 * bits set, in that order). */
void sweep_change_name(unsigned what, char *buf, size_t n);
/* One line: "omega 0.5..2.5, 201 points (step 0.01), up, start continue,
 * transient 300, keep 100, rk4, 512 steps, c_xi 1". */
void sweep_describe(const sweep *sw, char *buf, size_t n);
/* "up", "down", "both"; "continue", "fixed". */
const char *sweep_dir_name(int dirs);
const char *sweep_start_name(int start);
/* The policy named word ("continue", "fixed", "noimpact"), -1 if none. */
int sweep_start_parse(const char *word);

/* ===== The point cache ===== */

/* A cache holding at most max_bytes of points (0: 256 MB); NULL on ENOMEM. */
sweep_cache *sweep_cache_alloc(size_t max_bytes);
void sweep_cache_free(sweep_cache *c);
void sweep_cache_clear(sweep_cache *c);
/* Points and bytes held, lookups that hit and missed since the start. */
void sweep_cache_stats(const sweep_cache *c, size_t *points, size_t *bytes,
                       unsigned long *hits, unsigned long *misses);
/* Put the points of sw (all present ones) in the cache (after sweep_read). */
int sweep_cache_put_all(sweep_cache *c, const sweep *sw, sd_err *err);

/* ===== Files and shards ===== */

/* Write sw (its present points; a shard says which) as text.  SD_EIO. */
int sweep_write(FILE *f, const sweep *sw, sd_err *err);
/* Read a sweep written by sweep_write into sw (initialised here; free it
 * with sweep_free).  SD_EIO / SD_EINVAL with the line that is wrong. */
int sweep_read(FILE *f, sweep *sw, sd_err *err);
/* Join n shards of one sweep into out (initialised here): the same key,
 * the same shard count, each shard once and none missing; otherwise
 * SD_EINVAL saying which part ("file K", counted from 1) differs and how. */
int sweep_merge(sweep *out, const sweep *const *parts, size_t n, sd_err *err);
/* The motion of point i of direction d of a computed sweep in x (the
 * dynamic transmission error is x D_c, MODEL.md 6.7): its extremes, mean
 * and RMS about the mean over one period of the orbit of a periodic point,
 * else over the `keep` periods after its window, integrated again from its
 * end state with the point's own model (samples at every step end and
 * event, as `run` takes them; trapezoids in time).  For a periodic point
 * that is its window's motion (it repeats to period_tol); for any other the
 * same attractor's next window.  SD_EINVAL for a point without a result;
 * the model's or the integration's error otherwise. */
typedef struct sweep_xstats {
    double xmin, xmax, mean, rms;
    int periods;              /* forcing periods integrated */
} sweep_xstats;
int sweep_point_xstats(const sweep *sw, const sweep_env *env, int d, int i, sweep_xstats *out,
                       sd_err *err);
/* The same for every point, out[d * n + i] (ndir * n entries), on
 * env->threads threads; a point without a result, or whose integration
 * fails, gets periods 0 and NaN.  SD_EINTR when cancelled (out then
 * partly filled), else SD_OK. */
int sweep_points_xstats(const sweep *sw, const sweep_env *env, sweep_xstats *out);

/* 1 when two sweeps hold the same points bit for bit (same key, same
 * statuses, every field and Poincare point equal); *ndiff counts points
 * that differ, *nmotion those whose motion type differs (NULL allowed). */
int sweep_equal(const sweep *a, const sweep *b, int *ndiff, int *nmotion);

#endif /* SD_SWEEP_H */
