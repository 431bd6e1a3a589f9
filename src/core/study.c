/* study.c - the three kinds of study behind study.h's interface: each entry
 * adapts its module's typed functions to the object pointer. */
#include <config.h>
#include "study.h"
#include "basins.h"

/* ===== sweep ===== */

static int
sweep_init_obj(void *obj, const void *spec, const sd_params *base, sd_err *err)
{
    return sweep_init(obj, spec, base, err);
}

static const sweep *
sweep_row0_obj(const void *obj)
{
    return obj;
}

static int
sweep_read_obj(FILE *f, void *obj, sd_err *err)
{
    return sweep_read(f, obj, err);
}

static int
sweep_write_obj(FILE *f, const void *obj, sd_err *err)
{
    return sweep_write(f, obj, err);
}

static int
sweep_merge_obj(void *out, const void *const *parts, size_t n, sd_err *err)
{
    return sweep_merge(out, (const sweep *const *)parts, n, err);
}

static void
sweep_free_obj(void *obj)
{
    sweep_free(obj);
}

static int
sweep_run_obj(void *obj, const sweep_env *env, sd_err *err)
{
    return sweep_run(obj, env, err);
}

static void
sweep_describe_obj(const void *obj, char *buf, size_t n)
{
    sweep_describe(obj, buf, n);
}

static int
sweep_equal_obj(const void *a, const void *b, int *ndiff)
{
    return sweep_equal(a, b, ndiff, NULL);
}

const sd_study_kind sd_study_sweep = {
    .name = "sweep", .magic = "spurdyn-sweep", .size = sizeof(sweep), .init = sweep_init_obj,
    .row0 = sweep_row0_obj, .read = sweep_read_obj,
    .write = sweep_write_obj, .merge = sweep_merge_obj, .free = sweep_free_obj,
    .run = sweep_run_obj, .describe = sweep_describe_obj, .equal = sweep_equal_obj,
    .cells = NULL
};

/* ===== map ===== */

static int
map_init_obj(void *obj, const void *spec, const sd_params *base, sd_err *err)
{
    return map_init(obj, spec, base, err);
}

static const sweep *
map_row0_obj(const void *obj)
{
    return &((const map *)obj)->rows[0];
}

static int
map_read_obj(FILE *f, void *obj, sd_err *err)
{
    return map_read(f, obj, err);
}

static int
map_write_obj(FILE *f, const void *obj, sd_err *err)
{
    return map_write(f, obj, err);
}

static int
map_merge_obj(void *out, const void *const *parts, size_t n, sd_err *err)
{
    return map_merge(out, (const map *const *)parts, n, err);
}

static void
map_free_obj(void *obj)
{
    map_free(obj);
}

static int
map_run_obj(void *obj, const sweep_env *env, sd_err *err)
{
    return map_run(obj, env, err);
}

static void
map_describe_obj(const void *obj, char *buf, size_t n)
{
    map_describe(obj, buf, n);
}

static int
map_equal_obj(const void *a, const void *b, int *ndiff)
{
    return map_equal(a, b, ndiff);
}

static const map *
map_cells_obj(const void *obj)
{
    return obj;
}

const sd_study_kind sd_study_map = {
    .name = "map", .magic = "spurdyn-map", .size = sizeof(map), .init = map_init_obj,
    .row0 = map_row0_obj, .read = map_read_obj,
    .write = map_write_obj, .merge = map_merge_obj, .free = map_free_obj, .run = map_run_obj,
    .describe = map_describe_obj, .equal = map_equal_obj, .cells = map_cells_obj
};

/* ===== basins ===== */

static int
basins_init_obj(void *obj, const void *spec, const sd_params *base, sd_err *err)
{
    return basins_init(obj, spec, base, err);
}

static const sweep *
basins_row0_obj(const void *obj)
{
    return &((const basins *)obj)->mp.rows[0];
}

static int
basins_read_obj(FILE *f, void *obj, sd_err *err)
{
    return basins_read(f, obj, err);
}

static int
basins_write_obj(FILE *f, const void *obj, sd_err *err)
{
    return basins_write(f, obj, err);
}

static int
basins_merge_obj(void *out, const void *const *parts, size_t n, sd_err *err)
{
    return basins_merge(out, (const basins *const *)parts, n, err);
}

static void
basins_free_obj(void *obj)
{
    basins_free(obj);
}

static int
basins_run_obj(void *obj, const sweep_env *env, sd_err *err)
{
    return basins_run(obj, env, err);
}

static void
basins_describe_obj(const void *obj, char *buf, size_t n)
{
    basins_describe(obj, buf, n);
}

static int
basins_equal_obj(const void *a, const void *b, int *ndiff)
{
    return basins_equal(a, b, ndiff);
}

static const map *
basins_cells_obj(const void *obj)
{
    return &((const basins *)obj)->mp;
}

const sd_study_kind sd_study_basins = {
    .name = "basins", .magic = "spurdyn-basins", .size = sizeof(basins),
    .init = basins_init_obj, .row0 = basins_row0_obj, .read = basins_read_obj, .write = basins_write_obj, .merge = basins_merge_obj,
    .free = basins_free_obj, .run = basins_run_obj, .describe = basins_describe_obj,
    .equal = basins_equal_obj, .cells = basins_cells_obj
};
