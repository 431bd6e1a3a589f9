/*
 * sweepui-int.h - what the four files of the sweep commands share, from
 * the bottom up: sweepui.c the state, sweepui-table.c words and tables,
 * sweepui-file.c files, sweepui-run.c runs (each uses only those below
 * it); not for other modules, which use sweepui.h.
 */
#ifndef SD_SWEEPUI_INT_H
#define SD_SWEEPUI_INT_H

#include "core/sweep.h"
#include "core/study.h"

struct map;
struct session;
struct table;

/* Allocate the session's point cache on first use; 0 or -1 after
 * reporting. */
int sweepui_ready(struct session *s);
/* Refuse (an error naming what, 0 or -1) a grid of npoints points of
 * transient + keep periods (transient < 0, keep <= 0: the session's)
 * whose estimate (sweep_mem_estimate, with the points -j and --lanes
 * compute at a time) exceeds mem_limit. */
int sweepui_mem_check(struct session *s, const char *what, double npoints, int transient,
                      int keep);
/* Make sw (owned from now on) the session's current sweep with bisection
 * tolerance refine (storage unit); the old one and its transitions go. */
void sweepui_set_current(struct session *s, sweep *sw, double refine);

/* x of the swept parameter in its display unit. */
double sweepui_disp(const sweep *sw, double x);
/* Keep the "sweep" and "bifurcation" tables of sw in the session. */
void sweepui_keep_tables(struct session *s, const sweep *sw);
/* The summary lines of sw: description, census per direction, where up
 * and down differ. */
void sweepui_print_summary(struct session *s, const sweep *sw);
/* The "transitions" table of n transitions of sw bisected to tol. */
struct table *sweepui_table_transitions(const sweep *sw, const sweep_transition *tr, size_t n,
                                        double tol);

/* The environment of a run of sw (and of the rows of a map, given its
 * first row): the session's geometry and tables when they were built from
 * the same inputs, else tables built for sw's base; threads, cache, Ctrl-C
 * and the progress counters pg.  0 or -1 after reporting. */
int sweepui_make_env(struct session *s, const sweep *sw, sweep_env *env, sweep_progress *pg);

/* Write sw to path atomically; 0 or -1 after reporting. */
int sweepui_write_file(struct session *s, const sweep *sw, const char *path);


/* The object in the file path (allocated), or NULL with the reason in
 * msg[0..n). */
void *sweepui_read_kind(const sd_study_kind *k, const char *path, char *msg, size_t n);
/* Free obj and what it holds (NULL: nothing). */
void sweepui_free_kind(const sd_study_kind *k, void *obj);
/* Write obj to path atomically ("NAME: ..." on an error); 0 or -1 after
 * reporting. */
/* The --out FILE of a study (NULL: none) can be written: checked before
 * the study runs (out_probe), so that an unwritable name is refused at
 * once, not after every point is computed.  0, or -1 with the error. */
int sweepui_out_check(struct session *s, const char *who, const char *out);
int sweepui_write_kind(struct session *s, const sd_study_kind *k, const void *obj,
                       const char *path);
/* `spurdyn merge` of the kind's shards files[0..n) into out (NULL:
 * standard output), a file that cannot be read named in a message cut at
 * msg_max - 1 (at most 799) characters.  The exit status, 0 or 1. */
int sweepui_merge_kind(const sd_study_kind *k, const char *out, char *const *files, int n,
                       size_t msg_max);

/* A study of kind k made for spec from the session's parameters (k->init)
 * and run (k->run) with the session's environment (sweepui_make_env, for
 * its first sweep k->row0), shard and a progress line counting unit
 * ("points", "cells"): the run's status in *rc, its wall time (s) in *dt,
 * and the study, allocated, whatever the status.  NULL after reporting
 * that it could not be made (bad spec, no environment: nothing run). */
void *sweepui_run_kind(struct session *s, const sd_study_kind *k, const void *spec,
                       const char *unit, int *rc, double *dt, sd_err *err);

/* A kind kept as the session's current result, one at a time (a map, a
 * basins grid; mapui.c, basinsui.c), for its load, save and compare
 * (sweepui-file.c). */
struct sweepui_result {
    const sd_study_kind *kind;
    const char *noun;         /* "map", "grid": "the current map" */
    const char *none;         /* what `NAME ...` says without one ("no map yet: ...") */
    void *(*current)(struct session *s);            /* NULL: none yet */
    void (*keep)(struct session *s, void *obj);     /* make obj (owned) current, print it */
};
/* 0 when the session has a current r, else -1 after "WHAT: NONE". */
int sweepui_no_result(struct session *s, const struct sweepui_result *r, const char *what);
/* `NAME load PATH` (the cells join the cache), `NAME save PATH`, `NAME
 * compare PATH` (bit for bit); 0 or -1 after reporting. */
int sweepui_load_result(struct session *s, const struct sweepui_result *r, const char *path);
int sweepui_save_result(struct session *s, const struct sweepui_result *r, const char *path);
int sweepui_compare_result(struct session *s, const struct sweepui_result *r, const char *path);
/* After a study over speed, torque or power (d, a map's other axis d2 or
 * NULL) under mapping dimensionless: the note that only friction moves. */
void sweepui_op_note(struct session *s, const sd_params *base, const param_desc *d,
                     const param_desc *d2);
/* After a run of a map or grid (its status rc, error e; have of total
 * cells kept, computed of them now): 0 when rc is SD_OK, else -1 after
 * reporting the interruption or e. */
int sweepui_run_status(struct session *s, const struct sweepui_result *r, int rc,
                       const sd_err *e, long have, long total, long computed);
/* After a run of obj (have of total cells): with a shard, write it to out
 * or else to name (owned; freed here) and say so; without, to out when
 * given.  0 or -1 after reporting. */
int sweepui_write_run(struct session *s, const sd_study_kind *k, const void *obj,
                      const char *out, char *name, long have, long total);

/* The end of `spurdyn merge` (sweepui-file.c): report a refusal (rc not
 * SD_OK) naming its file among files[0..n), else write merged with write to
 * out (NULL: standard output).  Returns the exit status, 0 or 1. */
int sweepui_merge_finish(int rc, const sd_err *e, char *const *files, size_t n, const char *out,
                         int (*write)(FILE *, const void *, sd_err *), const void *merged);

#endif /* SD_SWEEPUI_INT_H */
