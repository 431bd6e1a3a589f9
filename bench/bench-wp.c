/*
 * bench-wp.c - the accuracy a second buys (`make bench-wp`; not a test):
 * a work-precision study of the integrator as ODE benchmark suites draw it,
 * error against a converged reference versus the time of one forcing
 * period, for every method and setting:
 *   rk4 with the graded sub-steps at the ends of impact episodes
 *   (impact_steps graded, the default) and without them (plain), at
 *   128 .. 4096 steps per period; rkf45 and rk8pd (GSL, adaptive inside
 *   each interval of the grid, `steps` 16, the least, so that the grid
 *   caps a step at T/16 only) at tolerances 1e-4 .. 1e-12.
 * Three orbits of the reference pair with its tables (Fm 0.1, xi 0.15,
 * eps 0.2, the REPL's defaults otherwise):
 *   mesh    impacts off, omega 1.2 (a P-1 in mesh and gap)
 *   impact  boundary impacts, omega 2.0 (a P-1 with a bounce a period)
 *   chaos   boundary impacts, omega 1.1 (chaotic: the error over 2 periods,
 *           short enough that the exponent has not amplified it much)
 * Every case starts from the same state (300 periods from rest with the
 * reference method); the error is max(|dx|, |dx'|) after the horizon
 * (10 periods, 2 for chaos) against rk8pd at tol 1e-13 on the 512-step
 * grid, itself checked against rk8pd at 1e-12 on a 1024-step grid (printed:
 * the reference's own error scale).  The
 * time is the best of 5 runs of the horizon, per forcing period; a sweep
 * point of the defaults (transient 500 + keep 200) costs 700 of them.
 * Output: a table on stdout, the data for bench/wp.gp as "# case" blocks.
 */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <gsl/gsl_errno.h>
#include "core/params.h"
#include "core/pipeline.h"
#include "core/model.h"
#include "core/integrate.h"

#define NREP 5

static sd_pipeline PL;

static double
now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

struct orbit_case {
    const char *name;
    int impacts;
    double omega;
    int horizon;              /* periods integrated */
};

static const struct orbit_case cases[] = {
    {"mesh", SD_IMPACTS_OFF, 1.2, 10},
    {"impact", SD_IMPACTS_BOUNDARY, 2.0, 10},
    {"chaos", SD_IMPACTS_BOUNDARY, 1.1, 2},
};

struct setting {
    const char *label;        /* the curve */
    int method, istep;
    int steps;
    double tol;
};

static int
build(const struct orbit_case *oc, const struct setting *st, model *m)
{
    sd_params p;
    sd_err e;
    params_default(&p);
    p.Fm = 0.1;
    p.xi = 0.15;
    p.eps = 0.2;
    p.omega = oc->omega;
    p.impacts = oc->impacts;
    p.method = st->method;
    p.impact_steps = st->istep;
    p.steps = st->steps;
    p.tol = st->tol;
    model_init(m);
    if (pipe_update(&PL, &p, &e) != SD_OK || model_build(m, &p, &PL.geom, &PL.mesh, &e) != SD_OK) {
        fprintf(stderr, "bench-wp: %s\n", e.msg);
        return -1;
    }
    return 0;
}

/* n periods from st with the model's method; the time of the fastest of
 * reps runs into *t (NULL: one run, untimed). */
static int
advance(const model *m, integ_state *st, int n, int reps, double *t)
{
    integ_ws ws;
    sd_err e;
    integ_ws_init(&ws);
    ws.no_peaks = 1;
    if (integ_ws_setup(&ws, m->method, m->tol, &e) != SD_OK) {
        fprintf(stderr, "bench-wp: %s\n", e.msg);
        return -1;
    }
    integ_state s0 = *st, s = s0;
    double best = HUGE_VAL;
    for (int r = 0; r < (reps > 0 ? reps : 1); r++) {
        s = s0;
        double t0 = now();
        for (int k = 0; k < n; k++)
            if (integ_period(&ws, m, &s, &e) != SD_OK) {
                fprintf(stderr, "bench-wp: %s\n", e.msg);
                integ_ws_free(&ws);
                return -1;
            }
        best = fmin(best, now() - t0);
    }
    integ_ws_free(&ws);
    *st = s;
    if (t != NULL)
        *t = best;
    return 0;
}

int
main(void)
{
    gsl_set_error_handler_off();
    pipe_init(&PL);
    static const int steps[] = {128, 256, 512, 1024, 2048, 4096};
    static const double tols[] = {1e-4, 1e-6, 1e-8, 1e-10, 1e-12};
    const struct setting ref = {"ref", SD_METHOD_RK8PD, SD_ISTEP_GRADED, 512, 1e-13};
    const struct setting chk = {"chk", SD_METHOD_RK8PD, SD_ISTEP_GRADED, 1024, 1e-12};
    printf("# bench-wp: error after the horizon against rk8pd tol 1e-13, time per forcing "
           "period (best of %d)\n", NREP);
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const struct orbit_case *oc = &cases[c];
        model m;
        integ_state st0, a, b;
        /* The common start: 300 periods from rest with the reference. */
        if (build(oc, &ref, &m) != 0)
            return 1;
        integ_state_init(&st0, &m, 0.0, 0.0);
        if (advance(&m, &st0, 300, 1, NULL) != 0)
            return 1;
        a = st0;
        if (advance(&m, &a, oc->horizon, 1, NULL) != 0)
            return 1;
        model_free(&m);
        if (build(oc, &chk, &m) != 0)
            return 1;
        b = st0;
        if (advance(&m, &b, oc->horizon, 1, NULL) != 0)
            return 1;
        model_free(&m);
        printf("\n\n# case %s (omega %g, %s, %d periods); reference vs rk8pd 1e-12: %.3g\n",
               oc->name, oc->omega, oc->impacts == SD_IMPACTS_OFF ? "impacts off" : "impacts",
               oc->horizon, fmax(fabs(a.x - b.x), fabs(a.v - b.v)));
        printf("# %-14s %8s %12s %14s %14s\n", "method", "setting", "error", "s/period",
               "s/sweep point");
        struct setting sets[40];
        int ns = 0;
        /* Each method's rows together (the figure draws each as a line). */
        for (size_t i = 0; i < sizeof steps / sizeof steps[0]; i++)
            sets[ns++] = (struct setting){"rk4-graded", SD_METHOD_RK4, SD_ISTEP_GRADED, steps[i], 1e-6};
        for (size_t i = 0; oc->impacts != SD_IMPACTS_OFF && i < sizeof steps / sizeof steps[0]; i++)
            sets[ns++] = (struct setting){"rk4-plain", SD_METHOD_RK4, SD_ISTEP_PLAIN, steps[i], 1e-6};
        /* steps 16 (the least): the grid then caps a step at T/16 only, and
         * the tolerance decides (at 512 every interval passed in one step at
         * any tolerance down to 1e-8). */
        for (size_t i = 0; i < sizeof tols / sizeof tols[0]; i++)
            sets[ns++] = (struct setting){"rkf45", SD_METHOD_RKF45, SD_ISTEP_GRADED, 16, tols[i]};
        for (size_t i = 0; i < sizeof tols / sizeof tols[0]; i++)
            sets[ns++] = (struct setting){"rk8pd", SD_METHOD_RK8PD, SD_ISTEP_GRADED, 16, tols[i]};
        for (int i = 0; i < ns; i++) {
            double t;
            if (build(oc, &sets[i], &m) != 0)
                return 1;
            integ_state s = st0;
            if (advance(&m, &s, oc->horizon, NREP, &t) != 0)
                return 1;
            model_free(&m);
            double err = fmax(fabs(s.x - a.x), fabs(s.v - a.v)), tp = t / oc->horizon;
            char set[32];
            if (sets[i].method == SD_METHOD_RK4)
                snprintf(set, sizeof set, "%d", sets[i].steps);
            else
                snprintf(set, sizeof set, "%.0e", sets[i].tol);
            printf("  %-14s %8s %12.3e %14.3e %14.3e\n", sets[i].label, set, err, tp, 700.0 * tp);
        }
    }
    pipe_free(&PL);
    return 0;
}
