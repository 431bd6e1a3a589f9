/*
 * sweepui.h - the sweeps of a session: the current sweep, the point cache
 * of every sweep run so far and the transitions (all held in the session's
 * struct sess_sweeps, freed by sess_free), the glue to the core (tables,
 * threads from -j, shards from --shard, Ctrl-C), the progress line on
 * stderr, the tables that `export` and `plot` read ("sweep",
 * "bifurcation", "transitions"), the sweep pane of `view`, sweep files, and
 * `spurdyn merge`.  sweepui.c holds the state, sweepui-run.c runs
 * sweeps, sweepui-table.c words and tables them, sweepui-file.c reads,
 * writes, compares and merges files.
 *
 * Values shown to the user are in the swept parameter's display unit
 * (the unit `show` prints); the core works in the storage unit.
 */
#ifndef SD_SWEEPUI_H
#define SD_SWEEPUI_H

#include <stddef.h>
#include "core/sweep.h"

struct session;

/* The session's current sweep, or NULL. */
const sweep *sweepui_current(const struct session *s);
/* In engineering units (a backlash under mapping operating or units
 * engineering, a sweep that keeps the gear): the factor from the Poincare
 * x-bar to um (use_v 0) or from x-bar' to m/s (1) for sw's points, its
 * own D_c and w_n; 0 otherwise. */
double sweepui_eng_factor(struct session *s, const sweep *sw, int use_v);
/* Factor from the storage unit to the display unit of the swept parameter. */
double sweepui_unit(const sweep *sw);

/* A point in words: "P-1 gap+mesh_d+impact_k drive-single [back impact]"
 * (motion, contact states, region, and the back-side contact when the
 * back flanks touch: impacts and meshing named apart); a failed point
 * "failed: WHY". */
void sweepui_point_words(const sweep_point *p, char *buf, size_t n);

/* What the sweep pane of `view` draws: the Poincare x of the kept
 * bifurcation table against the swept parameter.  The points live in the
 * session's pane buffers until the next call. */
typedef struct sweepui_pane {
    const double *x, *y;      /* n points */
    size_t n;
    int style;                /* TPLOT_DENSITY */
    char title[96];           /* what was swept, over which range */
} sweepui_pane;
/* Fills *out and returns 1 when the session has a current sweep, else 0. */
int sweepui_pane_get(struct session *s, sweepui_pane *out);

/* Run spec with the session's parameters, threads and shard; print the
 * summary; keep the tables.  With a shard, write it to out (NULL: the
 * default name); without, write the sweep to out when given.  refine is
 * the bisection tolerance for `sweep transitions` in the display unit
 * (0: the step / 32; < 0: no bisection).  0, or -1 after
 * reporting an error (an interruption keeps the finished points). */
int sweepui_run(struct session *s, const sweep_spec *spec, double refine, const char *out);

/* The transitions of the current sweep, bisected to tol (display unit;
 * < 0: the sweep's --refine).  The list stays valid until the next sweep
 * command.  0 or -1 after reporting. */
int sweepui_transitions(struct session *s, double tol, const sweep_transition **list,
                        size_t *n);

/* Print the current sweep (`sweep table`), its summary (`sweep`). */
int sweepui_table(struct session *s);
int sweepui_summary(struct session *s);

/* Sweep files: load one as the current sweep (its points join the cache),
 * save the current one, compare the current one with a file (-1 when
 * they differ).  0 or -1 after reporting. */
int sweepui_load(struct session *s, const char *path);
int sweepui_save(struct session *s, const char *path);
int sweepui_compare(struct session *s, const char *path);
/* `sweep cache [clear]`. */
int sweepui_cache(struct session *s, int clear);

/* `spurdyn merge [-o FILE] FILE...` (argv[0] is "merge"): the exit status. */
int sweepui_merge_main(int argc, char **argv);

#endif /* SD_SWEEPUI_H */
