/*
 * bench-map-setup.h - the workload of bench-map and bench-map-mpi (issue
 * 14, item 4): an n1 x n2 map of omega in [0.5, 2.5] times Fm in [0, 0.2]
 * at xi 0.15, eps 0.2, D 1, boundary impacts, the reference pair's contact
 * tables and geometric stiffness (what the REPL's `map` computes), 300
 * transient + 100 kept periods per cell, rk4 at 256 steps per period, start
 * continue along the rows.
 */
#ifndef SD_BENCH_MAP_SETUP_H
#define SD_BENCH_MAP_SETUP_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/mesh.h"
#include "core/map.h"

static double
clock_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The command line [FLAG V] [N1 N2] (FLAG "-j" or "-r"): *v, *n1, *n2 as
 * given, kept when absent. */
static void
bench_map_args(int argc, char **argv, const char *flag, int *v, int *n1, int *n2)
{
    int k = 1;
    if (k + 1 < argc && strcmp(argv[k], flag) == 0) {
        *v = atoi(argv[k + 1]);
        k += 2;
    }
    if (k + 1 < argc) {
        *n1 = atoi(argv[k]);
        *n2 = atoi(argv[k + 1]);
    }
}

/* An environment of the map's run over G and T with threads threads (0:
 * all cores); the rest zero. */
static void
bench_map_env(sweep_env *env, const geom_pair *G, const mesh_tables *T, int threads)
{
    memset(env, 0, sizeof *env);
    env->geom = G;
    env->tables = T;
    env->threads = threads;
}

/* The parameters, geometry, tables (T initialised here; free them) and the
 * map's spec; SD_OK or the reason in e. */
static int
bench_map_setup(int n1, int n2, sd_params *P, geom_pair *G, mesh_tables *T, map_spec *s,
                sd_err *e)
{
    params_default(P);
    P->xi = 0.15;
    P->eps = 0.2;
    P->D = 1.0;
    P->steps = 256;
    P->impacts = SD_IMPACTS_BOUNDARY;
    mesh_tables_init(T);
    int rc;
    if ((rc = geom_compute(P, G, e)) != SD_OK || (rc = mesh_build_stiffness(P, G, T, e)) != SD_OK
        || (rc = mesh_build_contact(P, G, T, e)) != SD_OK)
        return rc;
    memset(s, 0, sizeof *s);
    snprintf(s->row.param, sizeof s->row.param, "omega");
    s->row.from = 0.5;
    s->row.to = 2.5;
    s->row.n = n1;
    s->row.dirs = SWEEP_UP;
    s->row.start = SWEEP_START_CONTINUE;
    s->row.transient = 300;
    s->row.keep = 100;
    s->row.tables = 1;
    snprintf(s->param2, sizeof s->param2, "Fm");
    s->from2 = 0.0;
    s->to2 = 0.2;
    s->n2 = n2;
    return SD_OK;
}

#endif /* SD_BENCH_MAP_SETUP_H */
