/*
 * test-sweep-accuracy.c - the motion types of a sweep at the default steps
 * against the same sweep with method rk8pd at a tight tolerance (MODEL.md 7:
 * event-located RK4 and DOP853 agree on 98-99 % of the points).
 *
 * The workload is a smaller version of the benchmark sweep (bench-sweep):
 * omega over [0.5, 2.5], Fm 0.1, xi 0.15, eps 0.2, square-wave stiffness,
 * impacts off, 300 transient and 100 kept periods, here in SWEEP_ACC_N
 * points at the default 512 steps per period, with the sweep's default
 * protocol (start continue).  The reference runs rk8pd with tol 1e-9 and
 * its step length capped at a period/64 only (the tolerance sets its
 * accuracy; the cap would only cost time).  Both sweeps' Poincare points
 * are classified again here at the same period tolerance, 1e-6 (the
 * default period_tol; tol is only the integrator's).  The test asks for at least 98 % agreement and
 * prints the figures.
 *
 * Why not start fixed, as the benchmark times it: from rest, many points
 * of this range are still in a chaotic transient after 300 periods, and
 * which attractor they reach (and when) depends on rounding, so the two
 * methods name different motions there (94 % agreement over the 201
 * points, at 256 and at 512 steps; after 1300 periods they agree).  The
 * periodic orbits themselves agree to 1e-9.  bench-sweep prints both.
 */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/period.h"
#include "core/trajectory.h"
#include "core/sweep.h"
#include "tap.h"

#ifndef SWEEP_ACC_N
#define SWEEP_ACC_N 51        /* points: step 0.04 over [0.5, 2.5] */
#endif
#define REF_TOL 1e-9          /* rk8pd tolerance of the reference */
#define PERIOD_TOL 1e-6       /* period tolerance of both classifications (the default) */

/* The motion type of a point with the period found at PERIOD_TOL. */
static void
motion(const sweep_point *p, double lyap_tol, char *buf, size_t n)
{
    traj_point *pts = malloc((size_t)p->npc * sizeof *pts);
    int per = 0;
    if (pts != NULL && p->status == SWEEP_PT_OK) {
        for (int i = 0; i < p->npc; i++) {
            pts[i].m = i;
            pts[i].x = p->x[i];
            pts[i].v = p->v[i];
            pts[i].mode = 0;
        }
        per = period_detect(pts, (size_t)p->npc, PERIOD_PMAX, PERIOD_TOL, NULL);
    }
    free(pts);
    if (p->status != SWEEP_PT_OK)
        snprintf(buf, n, "failed");
    else if (per > 0)
        snprintf(buf, n, "P-%d", per);
    else
        snprintf(buf, n, "%s",
                 period_class_name(period_classify(0, p->have_lambda, p->lambda, lyap_tol)));
}

int
main(void)
{
    sd_params p, q;
    geom_pair g;
    sd_err err;
    gsl_set_error_handler_off();
    params_default(&p);
    p.mesh_stiffness = SD_KW_SQUARE;
    p.impacts = SD_IMPACTS_OFF;
    p.Fm = 0.1;
    p.xi = 0.15;
    p.eps = 0.2;
    if (geom_compute(&p, &g, &err) != SD_OK) {
        printf("Bail out! %s\n", err.msg);
        return 1;
    }
    q = p;
    q.method = SD_METHOD_RK8PD;
    q.tol = REF_TOL;
    q.steps = 64;

    sweep_spec s;
    memset(&s, 0, sizeof s);
    snprintf(s.param, sizeof s.param, "omega");
    s.from = 0.5;
    s.to = 2.5;
    s.n = SWEEP_ACC_N;
    s.dirs = SWEEP_UP;
    s.start = SWEEP_START_CONTINUE;
    s.transient = 300;
    s.keep = 100;
    sweep a, b;
    sweep_env e;
    memset(&e, 0, sizeof e);
    e.geom = &g;
    ok(sweep_init(&a, &s, &p, &err) == SD_OK && sweep_run(&a, &e, &err) == SD_OK,
       "rk4 sweep at %d steps", p.steps);
    ok(sweep_init(&b, &s, &q, &err) == SD_OK && sweep_run(&b, &e, &err) == SD_OK,
       "rk8pd sweep at tol %g", REF_TOL);
    ok(a.computed == s.n && b.computed == s.n, "%d points each", s.n);
    /* computed counts failed points too, and two failed points name the
     * same "motion": every point must have succeeded, and only points that
     * did are counted as agreeing. */
    int okp = 0;
    for (int i = 0; i < s.n; i++)
        okp += a.pts[0][i].status == SWEEP_PT_OK && b.pts[0][i].status == SWEEP_PT_OK;
    ok(okp == s.n, "every point of both sweeps succeeded (%d of %d)", okp, s.n);
    int agree = 0, periodic = 0;
    for (int i = 0; i < s.n; i++) {
        char ma[32], mb[32];
        motion(&a.pts[0][i], p.lyap_tol, ma, sizeof ma);
        motion(&b.pts[0][i], p.lyap_tol, mb, sizeof mb);
        agree += strcmp(ma, mb) == 0 && a.pts[0][i].status == SWEEP_PT_OK
                 && b.pts[0][i].status == SWEEP_PT_OK;
        periodic += ma[0] == 'P';
        if (strcmp(ma, mb) != 0)
            printf("# omega %.4g: rk4 %s, rk8pd %s\n", a.pts[0][i].value, ma, mb);
    }
    double share = 100.0 * agree / s.n;
    printf("# %d of %d points agree (%.1f %%); %d periodic at rk4\n", agree, s.n, share,
           periodic);
    ok(share >= 98.0, "motion types agree on %.1f %% of the points (at least 98 %%)", share);
    sweep_free(&a);
    sweep_free(&b);
    return tap_done();
}
