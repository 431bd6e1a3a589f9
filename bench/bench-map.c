/*
 * bench-map.c - speed of two-parameter maps (`make bench`; not a test: it
 * prints, takes about a minute on two cores, and its figures depend on the
 * machine and on what else runs on it).
 *
 * The workload (issue 14, item 4): a 200 x 100 map of omega in [0.5, 2.5]
 * times Fm in [0, 0.2] at xi 0.15, eps 0.2, D 1, boundary impacts, the
 * reference pair's contact tables and geometric stiffness (what the REPL's
 * `map` computes), 300 transient + 100 kept periods per cell, rk4 at 256
 * steps per period with every event located, start continue along the
 * rows: 20000 cells, 400 periods each, about 2e9 RK4 steps.  It runs once
 * on all cores (OMP_NUM_THREADS, or `bench-map -j N`); `bench-map N1 N2`
 * runs a smaller grid over the same ranges.
 *
 * Figures: the wall time, cells per second, RK4 steps per second and per
 * core (the integration intervals of the trajectories and of the exponent
 * copies, divided by the wall time and the threads), the same per second
 * of CPU time (what the work costs whatever else runs), and the census of
 * the motion types.  The goals on a 2-core machine: under 30 s (issue 14),
 * under 25 s (issue 22).
 */
#include <config.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <gsl/gsl_errno.h>
#include "core/period.h"
#include "bench-map-setup.h"

int
main(int argc, char **argv)
{
    int n1 = 200, n2 = 100, threads = 0, lanes = SWEEP_LANES;
    /* -l LANES first (0: one point at a time), then bench_map_args's. */
    if (argc > 2 && strcmp(argv[1], "-l") == 0) {
        lanes = atoi(argv[2]);
        argv[2] = argv[0];
        argv += 2;
        argc -= 2;
    }
    bench_map_args(argc, argv, "-j", &threads, &n1, &n2);
    if (n1 < 2 || n2 < 2 || threads < 0 || lanes < 0) {
        fprintf(stderr, "usage: bench-map [-l LANES] [-j THREADS] [N1 N2]\n");
        return 2;
    }
    sd_params P;
    geom_pair G;
    mesh_tables T;
    map_spec s;
    sd_err e;
    gsl_set_error_handler_off();
    if (bench_map_setup(n1, n2, &P, &G, &T, &s, &e) != SD_OK) {
        fprintf(stderr, "bench-map: %s\n", e.msg);
        return 1;
    }
    sweep_env env;
    bench_map_env(&env, &G, &T, threads);
    env.lanes = lanes;
    map mp;
    if (map_init(&mp, &s, &P, &e) != SD_OK) {
        fprintf(stderr, "bench-map: %s\n", e.msg);
        return 1;
    }
    char desc[600];
    map_describe(&mp, desc, sizeof desc);
    printf("bench-map: %s,\nxi 0.15 eps 0.2 D 1, impacts boundary, contact tables, geometric "
           "stiffness\n", desc);
    double t0 = clock_s(CLOCK_MONOTONIC), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    int rc = map_run(&mp, &env, &e);
    double dt = clock_s(CLOCK_MONOTONIC) - t0, cpu = clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
    if (rc != SD_OK) {
        fprintf(stderr, "bench-map: %s\n", e.msg);
        map_free(&mp);
        return 1;
    }
    long cells = (long)n1 * n2;
    printf("%d lanes a thread; ", lanes);
    printf("%ld cells on %d thread%s: %.2f s, %.1f cells/s, %.2f M RK4 steps/s, %.2f per core "
           "(%.3g steps)\n", cells, mp.threads, mp.threads == 1 ? "" : "s", dt, cells / dt,
           (double)mp.steps / dt * 1e-6, (double)mp.steps / dt / mp.threads * 1e-6,
           (double)mp.steps);
    long per = 0, quasi = 0, chaos = 0, other = 0, failed = 0;
    for (int j = 0; j < n2; j++)
        for (int i = 0; i < n1; i++) {
            const sweep_point *p = map_cell(&mp, i, j);
            if (p->status == SWEEP_PT_FAILED)
                failed++;
            else if (p->period > 0)
                per++;
            else if (p->cls == PERIOD_QUASI)
                quasi++;
            else if (p->cls == PERIOD_CHAOS)
                chaos++;
            else
                other++;
        }
    /* On a loaded machine the wall-time figures fall with the share of the
     * cores this process gets; the CPU time says what the work costs. */
    printf("CPU time %.2f s (%.0f %% of %d cores): %.2f M RK4 steps per CPU second\n", cpu,
           100.0 * cpu / dt / mp.threads, mp.threads, (double)mp.steps / cpu * 1e-6);
    printf("cells: %ld periodic, %ld quasi-periodic, %ld chaotic, %ld other (converging, "
           "unresolved), %ld failed\n", per, quasi, chaos, other, failed);
    printf("goal (2 cores, 200 x 100): under 30 s (issue 14), under 25 s (issue 22)\n");
    map_free(&mp);
    mesh_tables_free(&T);
    return 0;
}
