/* sweepui.c - the session's sweep state: the current sweep, the cache,
 * the memory check and the environment handed to the core (see
 * sweepui.h); running them is sweepui-run.c, their words and tables
 * sweepui-table.c, their files sweepui-file.c. */
#include <config.h>
#include "sweepui.h"
#include "sweepui-int.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/pipeline.h"
#include "mpiui.h"
#include "progress.h"
#include "session.h"
#include "util.h"

int
sweepui_ready(struct session *s)
{
    if (s->sweeps.cache != NULL)
        return 0;
    s->sweeps.cache = sweep_cache_alloc(0);
    if (s->sweeps.cache == NULL) {
        sess_error(s, "sweep: out of memory for the sweep cache");
        return -1;
    }
    return 0;
}

int
sweepui_mem_check(struct session *s, const char *what, double npoints, int transient, int keep)
{
    if (keep <= 0)
        keep = s->params.keep;
    if (transient < 0)
        transient = s->params.transient;
    /* The points in flight: each thread's lanes (one without lanes). */
    int threads = sweep_threads(s->jobs, npoints < 1e9 ? (long)npoints : 1000000000L);
    double fly = (double)threads * (double)(s->lanes > 0 ? s->lanes : 1);
    if (fly > npoints)
        fly = npoints;
    double need = sweep_mem_estimate(npoints, keep, (int64_t)transient + keep, fly);
    if (need <= (double)s->params.mem_limit * 1048576.0)
        return 0;
    double logs = fly * traj_point_mem_bound(keep, (int64_t)transient + keep);
    sess_error(s, "%s: %.0f points with keep %d need about %.0f MiB (each with its Poincare "
               "points, and the cache's copy; %.0f MiB of it the event logs of the %.0f "
               "computed at a time), more than mem_limit %d MiB; nothing run (`set mem_limit "
               "N` raises it; fewer threads or lanes, or a smaller keep, need less)", what,
               npoints, keep, need / 1048576.0, logs / 1048576.0, fly, s->params.mem_limit);
    return -1;
}

const sweep *
sweepui_current(const struct session *s)
{
    return s->sweeps.cur;
}

double
sweepui_unit(const sweep *sw)
{
    double f = 1.0;
    if (sw->pd->dim != SD_DIM_NONE && params_unit_factor(sw->pd->dim, sw->pd->unit, &f) != 0)
        f = 1.0;
    return f;
}

void
sweepui_set_current(struct session *s, sweep *sw, double refine)
{
    struct sess_sweeps *w = &s->sweeps;
    if (w->cur != NULL)
        sweep_free(w->cur);
    free(w->cur);
    w->cur = sw;
    w->refine = refine;
    free(w->tr);
    w->tr = NULL;
    w->ntr = 0;
    w->tr_tol = -1.0;
}

/* ===================== The environment of a sweep ===================== */

/* Geometry and tables for sw: the session's when they were built from the
 * same inputs, else tables built here for the sweep's own base (a sweep
 * loaded from a file of other parameters). */
int
sweepui_make_env(struct session *s, const sweep *sw, sweep_env *env, sweep_progress *pg)
{
    memset(env, 0, sizeof *env);
    env->threads = s->jobs;
    env->lanes = s->lanes;
    env->cache = s->sweeps.cache;
    env->cancel = &sd_interrupted;
    env->progress = pg;
    env->dist = sdmpi_sweep_dist();   /* NULL unless several MPI ranks share the runs */
    int same = 1;
    for (int i = 0; i < PIPE_NSTAGES; i++) {
        const pipe_stage *st = pipe_stage_get(&s->pipe, i);
        same &= st->held && st->key == pipe_key(&sw->base, i);
    }
    if (same) {
        env->geom = sess_geom(s);
        env->tables = &s->pipe.mesh;
        return 0;
    }
    sd_err e;
    if (pipe_update(&s->sweeps.pipe, &sw->base, &e) != SD_OK) {
        sess_error(s, "sweep: the sweep's gear pair: %s", e.msg);
        return -1;
    }
    env->geom = &s->sweeps.pipe.geom;
    env->tables = &s->sweeps.pipe.mesh;
    return 0;
}

/* ===================== The cache ===================== */

int
sweepui_cache(struct session *s, int clear)
{
    if (sweepui_ready(s) != 0)
        return -1;
    size_t np, nb;
    unsigned long hits, misses;
    if (clear) {
        sweep_cache_clear(s->sweeps.cache);
        fprintf(s->out, "sweep cache cleared\n");
        return 0;
    }
    sweep_cache_stats(s->sweeps.cache, &np, &nb, &hits, &misses);
    fprintf(s->out, "sweep cache: %zu points, %.3g MB; lookups: %lu hits, %lu misses\n", np,
            (double)nb / 1048576.0, hits, misses);
    return 0;
}

