/*
 * mapui.h - the two-parameter maps of a session (`map`): running one with
 * the session's parameters, threads, shard and point cache (shared with the
 * sweeps), the categorical heat map in the terminal, the "map" table that
 * `export map` and `plot map` read, map files, and the map side of
 * `spurdyn merge`.  The current map lives in the session's struct
 * sess_sweeps (map, map_show), freed by sess_free.
 *
 * The heat map: a row of cells per P2 value (the largest on top), a column
 * per P1 value, each cell one symbol of its class (a digit or letter;
 * blank: not computed), on a coloured background when s->out is a terminal
 * (not -b, NO_COLOR unset, TERM not "dumb"), and a legend "SYMBOL class
 * (cells)" below.  What a cell's class is (MAPUI_SHOW_*):
 *   motion    the motion type: P-n (symbol n, then a..z for 10..35, & above),
 *             Q quasi-periodic, C chaos, V converging, U unresolved;
 *   lyap      the top exponent against lyap_tol: - below -tol, 0 within,
 *             + above, ? not computed (periodic cells without --lyap);
 *   impacts   the sides with boundary impacts in the kept window: - none,
 *             d drive, k back, b both;
 *   force     the peak contact force in 8 equal bins over the map's range,
 *             0 (lowest) to 7;
 *   contacts  the set of contact states visited, A, B, ... in order of the
 *             mode bits;
 * and X for a failed cell in every view.
 */
#ifndef SD_MAPUI_H
#define SD_MAPUI_H

#include <stdio.h>
#include "core/map.h"

struct session;

enum {
    MAPUI_SHOW_MOTION, MAPUI_SHOW_LYAP, MAPUI_SHOW_IMPACTS, MAPUI_SHOW_FORCE,
    MAPUI_SHOW_CONTACTS, MAPUI_SHOW_KV, MAPUI_SHOW_DTE, MAPUI_NSHOW
};

/* "motion" ... "contacts" and back (-1: unknown). */
const char *mapui_show_name(int show);
int mapui_show_parse(const char *word);

/* The frame of a categorical heat map, the map's and the basins' alike: a
 * row of nx cells per row j (the last on top) labelled row_value(ctx, j),
 * each cell the symbol cell() gives on the background of its legend entry
 * (cell()'s value; -1: none, no colour), a rule, and the first and last
 * column values with x_name under the first and last cells. */
struct mapui_grid {
    int nx, ny;
    const void *ctx;
    double (*row_value)(const void *ctx, int j);
    int (*cell)(const void *ctx, int i, int j, char *sym);
    double x_first, x_last;
    const char *x_name;
};
void mapui_print_grid(FILE *o, const struct mapui_grid *g, int colour);
/* 1 when the heat maps of s are coloured (see above). */
int mapui_colour(const struct session *s);
/* sym on the background of legend entry k (k < 0 or !colour: plain). */
void mapui_print_key(FILE *o, int k, char sym, int colour);
/* The legend's "(blank: not computed...)" line when have < total. */
void mapui_print_blank(FILE *o, long have, long total, int shard_n);

/* Run spec with the session's parameters, threads, shard and cache; keep
 * it as the current map shown as show; print the heat map.  With a shard,
 * write it to out (NULL: map-P1-P2-KEY-IofN.map); without, to out when
 * given.  0, or -1 after reporting. */
int mapui_run(struct session *s, const map_spec *spec, int show, const char *out);
/* `map` (the current map again), `map show WHAT`. */
int mapui_summary(struct session *s);
int mapui_show(struct session *s, int show);
/* Map files: load (the cells join the cache), save, compare bit for bit. */
int mapui_load(struct session *s, const char *path);
int mapui_save(struct session *s, const char *path);
int mapui_compare(struct session *s, const char *path);

#endif /* SD_MAPUI_H */
