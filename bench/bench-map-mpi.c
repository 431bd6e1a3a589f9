/*
 * bench-map-mpi.c - the map benchmark across MPI ranks against threads at
 * equal cores (`make bench` in a --with-mpi build, which runs it as
 * `mpirun --bind-to none -np 2 bench/bench-map-mpi`; not a test).
 *
 * The workload of bench-map (bench-map-setup.h) on a smaller grid by
 * default, 50 x 25 cells over the same ranges (`bench-map-mpi N1 N2` for
 * another; 200 x 100 is issue 14's), run in rounds: the map across the
 * ranks, one thread each, through the session's own MPI transport
 * (src/ui/mpiui.c), then the same map in rank 0 alone on as many threads as
 * there are ranks (`-j 2` against `mpirun -np 2`), the other ranks asleep.
 * The rounds alternate the two, and which goes first, so that a load that
 * comes and goes (other jobs on the machine) falls on both.
 *
 * Figures per round: the wall time and the CPU time of each run (the CPU
 * time of every rank summed, for the MPI run), RK4 steps per CPU second and
 * per core-second of wall time, and the ratio MPI/-j of steps per CPU
 * second (what a core's second of work yields either way; the goal
 * is >= 0.95), with the wall-time ratio beside it.  A rank that has
 * finished its share sleeps in the exchange (mpiui.c), so the CPU time is
 * the work and the exchange, not a busy wait; the wall-time ratio also
 * counts the wait for the slowest rank.  At the end, the ratios' median
 * and range over the rounds (the noise), and whether both runs gave the
 * same cells bit for bit.
 */
#include <config.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <gsl/gsl_errno.h>
#include "bench-map-setup.h"
#include "mpiui.h"

#define ROUNDS_MAX 20

/* A barrier the ranks wait at asleep (MPI_Barrier would spin a core). */
static void
sleepy_barrier(void)
{
    MPI_Request r;
    MPI_Ibarrier(MPI_COMM_WORLD, &r);
    for (;;) {
        int done = 0;
        MPI_Test(&r, &done, MPI_STATUS_IGNORE);
        if (done)
            return;
        struct timespec ts = {0, 1000000};
        nanosleep(&ts, NULL);
    }
}

static int
cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

int
main(int argc, char **argv)
{
    int n1 = 50, n2 = 25, rounds = 4;
    bench_map_args(argc, argv, "-r", &rounds, &n1, &n2);
    if (n1 < 2 || n2 < 2 || rounds < 1 || rounds > ROUNDS_MAX) {
        fprintf(stderr, "usage: mpirun -np 2 bench-map-mpi [-r ROUNDS] [N1 N2]\n");
        return 2;
    }
    gsl_set_error_handler_off();
    if (sdmpi_start() != 0)
        return 1;
    const sweep_dist *dist = sdmpi_sweep_dist();
    if (dist == NULL) {
        fprintf(stderr, "bench-map-mpi: run it under mpirun with 2 ranks or more "
                        "(mpirun --bind-to none -np 2 %s)\n", argv[0]);
        sdmpi_finish();
        return 2;
    }
    int size = dist->size, rank = dist->rank;
    if (size > 64) {
        if (rank == 0)
            fprintf(stderr, "bench-map-mpi: at most 64 ranks\n");
        sdmpi_finish();
        return 2;
    }
    sd_params P;
    geom_pair G;
    mesh_tables T;
    map_spec s;
    sd_err e;
    if (bench_map_setup(n1, n2, &P, &G, &T, &s, &e) != SD_OK) {
        fprintf(stderr, "bench-map-mpi: %s\n", e.msg);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    sd_cancel never = 0;
    double ratio_cpu[ROUNDS_MAX], ratio_wall[ROUNDS_MAX];
    int identical = 1;
    for (int round = 0; round < rounds; round++) {
        map a, b;
        if (map_init(&a, &s, &P, &e) != SD_OK || (rank == 0 && map_init(&b, &s, &P, &e) != SD_OK)) {
            fprintf(stderr, "bench-map-mpi: %s\n", e.msg);
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
        if (round == 0 && rank == 0) {
            char desc[600];
            map_describe(&a, desc, sizeof desc);
            printf("bench-map-mpi: %s,\nxi 0.15 eps 0.2 D 1, impacts boundary, contact tables, "
                   "geometric stiffness\n", desc);
        }
        /* Odd rounds MPI first, even rounds threads first. */
        double wall_mpi = 0.0, cpu_mpi = 0.0, wall_j = 0.0, cpu_j = 0.0, cpu_rank[64];
        int threads = 0;
        for (int half = 0; half < 2; half++) {
            if ((half == 0) == (round % 2 == 0)) {
                /* Across the ranks, one thread each. */
                sweep_env env;
                bench_map_env(&env, &G, &T, 1);
                env.cancel = &never;
                env.dist = dist;
                sleepy_barrier();
                double t0 = MPI_Wtime(), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
                int rc = map_run(&a, &env, &e);
                double cpu_me = clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
                sleepy_barrier();
                wall_mpi = MPI_Wtime() - t0;
                MPI_Allreduce(&cpu_me, &cpu_mpi, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
                MPI_Gather(&cpu_me, 1, MPI_DOUBLE, cpu_rank, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
                if (rc != SD_OK) {
                    fprintf(stderr, "bench-map-mpi: %s\n", e.msg);
                    MPI_Abort(MPI_COMM_WORLD, 1);
                }
            } else {
                /* Rank 0 alone on as many threads; the others wait asleep. */
                if (rank == 0) {
                    sweep_env env;
                    bench_map_env(&env, &G, &T, size);
                    env.cancel = &never;
                    double w0 = clock_s(CLOCK_MONOTONIC), q0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
                    int rc = map_run(&b, &env, &e);
                    cpu_j = clock_s(CLOCK_PROCESS_CPUTIME_ID) - q0;
                    wall_j = clock_s(CLOCK_MONOTONIC) - w0;
                    threads = b.threads;
                    if (rc != SD_OK) {
                        fprintf(stderr, "bench-map-mpi: %s\n", e.msg);
                        MPI_Abort(MPI_COMM_WORLD, 1);
                    }
                }
                sleepy_barrier();
            }
        }
        if (rank == 0) {
            identical &= map_equal(&a, &b, NULL);
            double st = (double)a.steps;
            ratio_cpu[round] = (st / cpu_mpi) / (st / cpu_j);
            ratio_wall[round] = wall_j / wall_mpi;
            printf("round %d: mpirun -np %d, 1 thread a rank: %.2f s, CPU %.2f s, %.2f M steps "
                   "per CPU s, %.2f per core\n", round + 1, size, wall_mpi, cpu_mpi,
                   st / cpu_mpi * 1e-6, st / wall_mpi / size * 1e-6);
            printf("round %d: CPU time of each rank:", round + 1);
            for (int r = 0; r < size && r < 64; r++)
                printf(" %.2f s", cpu_rank[r]);
            printf("\n");
            printf("round %d: one process, -j %d:          %.2f s, CPU %.2f s, %.2f M steps "
                   "per CPU s, %.2f per core\n", round + 1, threads, wall_j, cpu_j,
                   st / cpu_j * 1e-6, st / wall_j / threads * 1e-6);
            printf("round %d: MPI/-j %.3f per CPU second, %.3f in wall time (%.3g steps; %s "
                   "first)\n", round + 1, ratio_cpu[round], ratio_wall[round], st,
                   round % 2 == 0 ? "MPI" : "-j");
            fflush(stdout);
            map_free(&b);
        }
        map_free(&a);
    }
    if (rank == 0) {
        qsort(ratio_cpu, (size_t)rounds, sizeof *ratio_cpu, cmp_double);
        qsort(ratio_wall, (size_t)rounds, sizeof *ratio_wall, cmp_double);
        int lo = (rounds - 1) / 2, hi = rounds / 2;   /* the median: one or two middle rounds */
        printf("MPI/-j at %d cores over %d rounds: %.3f per CPU second (%.3f..%.3f), %.3f in "
               "wall time (%.3f..%.3f); the same cells bit for bit: %s\n", size, rounds,
               0.5 * (ratio_cpu[lo] + ratio_cpu[hi]), ratio_cpu[0], ratio_cpu[rounds - 1],
               0.5 * (ratio_wall[lo] + ratio_wall[hi]), ratio_wall[0], ratio_wall[rounds - 1],
               identical ? "yes" : "NO");
        printf("goal (issue 14): MPI/-j >= 0.95 at equal cores\n");
    }
    mesh_tables_free(&T);
    sdmpi_finish();
    return 0;
}
