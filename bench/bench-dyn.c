/*
 * bench-dyn.c - speed of the dynamic engine (`make bench`; not a test).
 *
 * Fixed workload: 2000 forcing periods at the reference point Fm 0.1,
 * omega 1.2, xi 0.15, eps 0.2, D 1, square-wave stiffness (kratio 1.5), rk4
 * with 256 and 512 steps per period and every event on, without and with
 * impacts, after a 200-period warm-up from rest; then the same with the
 * reference pair's mesh tables (k, h with friction, L by the linear law).  Each case is timed three
 * times and the fastest is reported (the machine is shared; the slowest is
 * printed beside it as the spread).  Figures: intervals ("RK4 steps", one
 * classical step each) per second, general-path steps (after events, in
 * event location, with S1 pulses) relative to them, periods per second,
 * the share of wall time in event location (measured with the integrator's
 * timer, which adds two clock reads per located event) and the located
 * state events per period.
 */
#include <config.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <gsl/gsl_errno.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/mesh.h"
#include "core/model.h"
#include "core/integrate.h"
#include "core/trajectory.h"

#define NPER 2000
#define NREP 5

static double
now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static mesh_tables tables;   /* the reference pair's tables (mesh_stiffness table) */

static int
bench_case(const char *label, int impacts, int steps, int kwave, int hist)
{
    sd_params p;
    geom_pair g;
    sd_err e;
    model m;
    double best = 1e300, worst = 0.0, tloc = 0.0;
    uint64_t nstep = 0, nsub = 0, nloc = 0;
    params_default(&p);
    p.Fm = 0.1;
    p.omega = 1.2;
    p.xi = 0.15;
    p.eps = 0.2;
    p.D = 1.0;
    p.mesh_stiffness = kwave;
    p.impacts = impacts;
    p.steps = steps;
    p.keep = hist ? 200 : 1;
    if (geom_compute(&p, &g, &e) != SD_OK) {
        fprintf(stderr, "bench-dyn: %s\n", e.msg);
        return 1;
    }
    model_init(&m);
    if (model_build(&m, &p, &g, kwave == SD_KW_TABLE ? &tables : NULL, &e) != SD_OK) {
        fprintf(stderr, "bench-dyn: %s\n", e.msg);
        return 1;
    }
    for (int r = 0; r < NREP; r++) {
        traj t;
        traj_init(&t);
        if (traj_run(&t, &m, 200, NULL, &e) != SD_OK) {
            fprintf(stderr, "bench-dyn: %s\n", e.msg);
            return 1;
        }
        t.ws.timing = 1;
        double t0 = now();
        int rc = traj_run(&t, &m, NPER, NULL, &e);
        double dt = now() - t0;
        if (rc != SD_OK) {
            fprintf(stderr, "bench-dyn: %s\n", e.msg);
            return 1;
        }
        if (dt < best) {
            best = dt;
            tloc = t.ws.t_loc;
            nstep = t.last.steps;
            nsub = t.last.substeps;
            nloc = t.last.located;
        }
        if (dt > worst)
            worst = dt;
        traj_free(&t);
    }
    printf("%-34s %6d %9.2f %7.1f%% %9.0f %6.1f%% %8.2f  (%.3f-%.3f s)\n", label, steps,
           (double)nstep / best * 1e-6, 100.0 * (double)nsub / (double)nstep,
           NPER / best, 100.0 * tloc / best, (double)nloc / NPER, best, worst);
    model_free(&m);
    return 0;
}

int
main(void)
{
    gsl_set_error_handler_off();
    printf("bench-dyn: %d periods, best of %d, reference point Fm 0.1 omega 1.2 xi 0.15 "
           "eps 0.2 D 1\n", NPER, NREP);
    printf("%-34s %6s %9s %8s %9s %7s %8s\n", "case", "steps", "Msteps/s", "general",
           "periods/s", "locate", "events/T");
    int rc = 0;
    sd_params p;
    geom_pair g;
    sd_err e;
    params_default(&p);
    mesh_tables_init(&tables);
    if (geom_compute(&p, &g, &e) != SD_OK || mesh_build_stiffness(&p, &g, &tables, &e) != SD_OK
        || mesh_build_contact(&p, &g, &tables, &e) != SD_OK) {
        fprintf(stderr, "bench-dyn: mesh tables: %s\n", e.msg);
        return 1;
    }
    rc |= bench_case("square, impacts off, history", SD_IMPACTS_OFF, 256, SD_KW_SQUARE, 1);
    rc |= bench_case("square, impacts off, no history", SD_IMPACTS_OFF, 256, SD_KW_SQUARE, 0);
    rc |= bench_case("square, impacts off, history", SD_IMPACTS_OFF, 512, SD_KW_SQUARE, 1);
    rc |= bench_case("sine, impacts off, history", SD_IMPACTS_OFF, 256, SD_KW_SINE, 1);
    rc |= bench_case("square, impacts boundary, history", SD_IMPACTS_BOUNDARY, 256,
                     SD_KW_SQUARE, 1);
    rc |= bench_case("square, impacts full, history", SD_IMPACTS_FULL, 256, SD_KW_SQUARE, 1);
    rc |= bench_case("table, impacts off, history", SD_IMPACTS_OFF, 256, SD_KW_TABLE, 1);
    rc |= bench_case("table, impacts boundary, history", SD_IMPACTS_BOUNDARY, 256, SD_KW_TABLE,
                     1);
    rc |= bench_case("table, impacts full, history", SD_IMPACTS_FULL, 256, SD_KW_TABLE, 1);
    mesh_tables_free(&tables);
    printf("Msteps/s: integration intervals (one RK4 step each) per second, events on;\n"
           "general: RK4 steps of the general path (after an event, in event location,\n"
           "with S1 pulses) relative to them; locate: share of the time in event\n"
           "location; events/T: located state events per period.\n");
    return rc;
}
