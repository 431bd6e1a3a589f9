/*
 * basinsui.h - the basins of attraction of a session (`basins`): a grid of
 * initial states (x0, v0) run with the session's parameters, threads,
 * shard and point cache (core/basins.h), its heat map in the terminal,
 * the attractor list, the "basins" table that `export basins` and `plot
 * basins` read, basins files, and the basins side of `spurdyn merge`.
 * The current grid lives in the session's struct sess_sweeps (basins),
 * freed by sess_free.
 *
 * The heat map: a row of cells per v0 value (the largest on top), a column
 * per x0 value, each cell the letter of its attractor (A, B, ... in label
 * order; X failed; blank not computed), on a coloured background when
 * s->out is a terminal.  Below it, one line per attractor:
 *   "  A P-1  0.6406 (410 cells, 371 early)  x 0.03411 x' 0.1402  from x0 -1 v0 -1"
 * (letter, motion, fraction of the cells present, cells and how many of
 * them exited early, the canonical Poincare point, the representative
 * cell's initial state; " lambda L" when the representative has an
 * exponent).
 */
#ifndef SD_BASINSUI_H
#define SD_BASINSUI_H

#include "core/basins.h"

struct session;

/* Run spec with the session's parameters, threads, shard and cache; keep
 * it as the current grid; print the heat map and the attractors.  With a
 * shard, write it to out (NULL: basins-KEY-IofN.basins); without, to out
 * when given.  0, or -1 after reporting. */
int basinsui_run(struct session *s, const basins_spec *spec, const char *out);
/* `basins`: the current grid again. */
int basinsui_summary(struct session *s);
/* `basins sample N [SEED]`: N initial states drawn uniformly over the
 * grid's box, each integrated in full and given the label of the
 * attractor it reaches; the counts beside the grid's fractions. */
int basinsui_sample(struct session *s, long n, long seed);
/* Files: load (the cells join the cache), save, compare bit for bit. */
int basinsui_load(struct session *s, const char *path);
int basinsui_save(struct session *s, const char *path);
int basinsui_compare(struct session *s, const char *path);

#endif /* SD_BASINSUI_H */
