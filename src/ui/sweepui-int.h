/*
 * sweepui-int.h - what the three files of the sweep commands share
 * (sweepui.c runs, sweepui-table.c words and tables, sweepui-file.c
 * files); not for other modules, which use sweepui.h.
 */
#ifndef SD_SWEEPUI_INT_H
#define SD_SWEEPUI_INT_H

#include "core/sweep.h"

struct session;
struct table;

/* Allocate the session's point cache on first use; 0 or -1 after
 * reporting. */
int sweepui_ready(struct session *s);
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

/* The end of `spurdyn merge` (sweepui-file.c): report a refusal (rc not
 * SD_OK) naming its file among files[0..n), else write merged with write to
 * out (NULL: standard output).  Returns the exit status, 0 or 1. */
int sweepui_merge_finish(int rc, const sd_err *e, char *const *files, size_t n, const char *out,
                         int (*write)(FILE *, const void *, sd_err *), const void *merged);

#endif /* SD_SWEEPUI_INT_H */
