/*
 * bench-batch.c - the lanes against the scalar path (`make bench`; issue
 * 22): the reference sweep, omega 0.5..2.5 in 200 points, Fm 0.1, xi 0.15,
 * eps 0.2, D 1, 300 + 100 periods at 256 steps, the square-wave stand-in,
 * every point from rest (start fixed), one thread, whole process, with
 * impacts off and with boundary impacts (the default reading), each run
 * one point at a time (lanes 0, the scalar path) and with L lanes, in turn
 * NREP times so that a change of the machine's load falls on all alike;
 * best of the runs, CPU time of the process (one thread: the sweep's own
 * work).  Every lanes run is compared with the scalar run of its case
 * through the sweep file's text (sweep_equal: %.17g round-trips every
 * double): they must be the same, point for point.
 *
 * Usage: bench-batch [-q|-Q] [LANES...]   (default: 1 8 16 32; -q: one run
 * of each, impacts off only, for a profiler; -Q: the same with boundary
 * impacts only)
 */
#include <config.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <gsl/gsl_errno.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/integrate.h"
#include "core/sweep.h"

#define NREP 3
#define MAXL 8

static double
cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static sd_params P;
static geom_pair G;

/* The reference sweep with `lanes` lanes into sw; CPU seconds, < 0 on error. */
static double
run(sweep *sw, int impacts, int lanes)
{
    sd_params p = P;
    p.impacts = impacts;
    sweep_spec s;
    memset(&s, 0, sizeof s);
    snprintf(s.param, sizeof s.param, "omega");
    s.from = 0.5;
    s.to = 2.5;
    s.n = 200;
    s.dirs = SWEEP_UP;
    s.start = SWEEP_START_FIXED;
    s.transient = 300;
    s.keep = 100;
    sweep_env e;
    sd_err err;
    memset(&e, 0, sizeof e);
    e.geom = &G;
    e.threads = 1;
    e.lanes = lanes;
    if (sweep_init(sw, &s, &p, &err) != SD_OK) {
        fprintf(stderr, "bench-batch: %s\n", err.msg);
        return -1.0;
    }
    double t0 = cpu_now();
    int rc = sweep_run(sw, &e, &err);
    double dt = cpu_now() - t0;
    if (rc != SD_OK) {
        fprintf(stderr, "bench-batch: %s\n", err.msg);
        sweep_free(sw);
        return -1.0;
    }
    return dt;
}

int
main(int argc, char **argv)
{
    int lanes[MAXL] = {0, 1, 8, 16, 32}, nl = 5, nrep = NREP, c0 = 0, ncase = 2, k0 = 1;
    double Fm = 0.1;
    if (argc > 1 && (strcmp(argv[1], "-q") == 0 || strcmp(argv[1], "-Q") == 0)) {
        nrep = 1;
        c0 = argv[1][1] == 'Q';
        ncase = c0 + 1;
        k0 = 2;
    }
    if (argc > k0 + 1 && strcmp(argv[k0], "-F") == 0) {
        Fm = atof(argv[k0 + 1]);   /* another load (a run without separations: 1) */
        k0 += 2;
    }
    if (argc > k0) {
        nl = 1;
        for (int k = k0; k < argc && nl < MAXL; k++)
            lanes[nl++] = atoi(argv[k]);
    }
    gsl_set_error_handler_off();
    params_default(&P);
    P.Fm = Fm;
    P.xi = 0.15;
    P.eps = 0.2;
    P.D = 1.0;
    P.steps = 256;
    P.mesh_stiffness = SD_KW_SQUARE;
    sd_err e;
    if (geom_compute(&P, &G, &e) != SD_OK) {
        fprintf(stderr, "bench-batch: %s\n", e.msg);
        return 1;
    }
    int width;
    const char *isa = integ_batch_isa(&width);
    printf("bench-batch: the reference sweep (200 omega, 300 + 100 periods at 256 steps, "
           "square wave,\nstart fixed), one thread, CPU time, best of %d; vector code %s "
           "(%d doubles a vector)\n",
           nrep, isa, width);
    static const int imp[2] = {SD_IMPACTS_OFF, SD_IMPACTS_BOUNDARY};
    static const char *const name[2] = {"impacts off", "impacts boundary"};
    double best[2][MAXL];
    uint64_t steps[2] = {0, 0};
    int same[2][MAXL];
    for (int c = 0; c < 2; c++)
        for (int l = 0; l < nl; l++) {
            best[c][l] = 1e300;
            same[c][l] = 1;
        }
    for (int r = 0; r < nrep; r++)
        for (int c = c0; c < ncase; c++) {
            sweep ref;
            for (int l = 0; l < nl; l++) {
                sweep sw;
                double dt = run(l == 0 ? &ref : &sw, imp[c], lanes[l]);
                if (dt < 0)
                    return 1;
                if (dt < best[c][l])
                    best[c][l] = dt;
                if (l == 0) {
                    steps[c] = ref.steps;
                    continue;
                }
                int nd, nm;
                if (!sweep_equal(&ref, &sw, &nd, &nm) || nd != 0)
                    same[c][l] = 0;
                sweep_free(&sw);
            }
            sweep_free(&ref);
        }
    printf("%-18s %6s %8s %9s %8s %s\n", "case", "lanes", "s", "Msteps/s", "speed-up",
           "points");
    for (int c = c0; c < ncase; c++)
        for (int l = 0; l < nl; l++)
            printf("%-18s %6d %8.3f %9.1f %7.2fx %s\n", l == 0 ? name[c] : "", lanes[l],
                   best[c][l], steps[c] / best[c][l] * 1e-6, best[c][0] / best[c][l],
                   l == 0 ? "(the scalar path)" : same[c][l] ? "the same" : "DIFFERENT");
    if (c0 == 0 && ncase == 2) {
        printf("impacts boundary / impacts off, same lanes:");
        for (int l = 0; l < nl; l++)
            printf(" %d: %.2fx", lanes[l], best[1][l] / best[0][l]);
        printf("\n");
        /* Issue 22's goals, against the best lanes of the run. */
        int lb = 0;
        for (int l = 1; l < nl; l++)
            if (lb == 0 || best[0][l] < best[0][lb])
                lb = l;
        if (lb > 0)
            printf("goals (issue 22, one thread): impacts off >= 3x the scalar path "
                   "(%d lanes: %.2fx); boundary impacts <= 1.5x impacts off (%d lanes: %.2fx)\n",
                   lanes[lb], best[0][0] / best[0][lb], lanes[lb], best[1][lb] / best[0][lb]);
    }
    for (int c = c0; c < ncase; c++)
        for (int l = 1; l < nl; l++)
            if (!same[c][l])
                return 1;
    return 0;
}
