/*
 * study.h - the studies the sweep runner computes (a sweep, a map, a basins
 * grid) behind one interface, so that whoever reads, writes, merges, runs,
 * describes or compares them needs no knowledge of which one it holds.
 * Each kind's operations are its module's own functions (sweep.h, map.h,
 * basins.h) on an object of `size` bytes; the object's pointer is the
 * study's (a `sweep *`, a `map *`, a `basins *`).
 */
#ifndef SD_STUDY_H
#define SD_STUDY_H

#include <stddef.h>
#include <stdio.h>
#include "sd.h"
#include "sweep.h"
#include "map.h"

typedef struct sd_study_kind {
    const char *name;         /* "sweep", "map", "basins": what its messages start with */
    const char *magic;        /* the first word of its files */
    size_t size;              /* of the object */
    /* Set obj (size bytes, zeroed) up for the study of spec, a const
     * sweep_spec *, map_spec * or basins_spec * as the kind is, from the
     * parameters base (free it with free). */
    int (*init)(void *obj, const void *spec, const sd_params *base, sd_err *err);
    /* Its first sweep: whose gear pair and tables its environment is made
     * for (the sweep itself, a map's or a grid's first row). */
    const sweep *(*row0)(const void *obj);
    /* Read a file into obj (initialised here; free it with free). */
    int (*read)(FILE *f, void *obj, sd_err *err);
    int (*write)(FILE *f, const void *obj, sd_err *err);
    /* Join n shards into out (initialised here). */
    int (*merge)(void *out, const void *const *parts, size_t n, sd_err *err);
    void (*free)(void *obj);  /* what obj holds (not obj itself) */
    int (*run)(void *obj, const sweep_env *env, sd_err *err);
    void (*describe)(const void *obj, char *buf, size_t n);
    /* 1 when equal bit for bit; *ndiff the cells that differ (< 0: not
     * the same study at all). */
    int (*equal)(const void *a, const void *b, int *ndiff);
    /* Its cells as a map (a map, a basins grid's cells); NULL for a sweep. */
    const map *(*cells)(const void *obj);
} sd_study_kind;

extern const sd_study_kind sd_study_sweep, sd_study_map, sd_study_basins;

#endif /* SD_STUDY_H */
