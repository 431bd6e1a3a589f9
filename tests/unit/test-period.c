/* test-period.c - period detection that does not mistake a slow
 * convergence for a period (issue 10, item 3), and the adaptive methods'
 * clean recurrence with `period_tol` apart from `tol` (item 4). */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <gsl/gsl_errno.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/model.h"
#include "core/trajectory.h"
#include "core/period.h"
#include "core/pipeline.h"
#include "tap.h"

static geom_pair G;

/* Points of a P-2 (x alternating between 0 and 1) with a spiral of radius
 * r rho^m and angle 2 pi m / 14 around it. */
static void
spiral(traj_point *pts, int n, double r, double rho)
{
    for (int i = 0; i < n; i++) {
        double a = r * pow(rho, i), th = 2.0 * M_PI * i / 14.0;
        pts[i].m = i;
        pts[i].x = (i % 2) + a * cos(th);
        pts[i].v = a * sin(th);
        pts[i].mode = 0;
    }
}

/* Run the square-wave model from (x0, v0) for n periods and analyse. */
static int
analyse(const sd_params *p, const mesh_tables *tb, int n, model *m, traj *t, period_info *pi)
{
    sd_err e;
    geom_pair g;
    if (geom_compute(p, &g, &e) != SD_OK || model_build(m, p, &g, tb, &e) != SD_OK || traj_run(t, m, n, NULL, &e) != SD_OK
        || period_analyse(t, m, pi, &e) != SD_OK) {
        printf("# %s\n", e.msg);
        return -1;
    }
    return 0;
}

int
main(void)
{
    sd_params p;
    sd_err e;
    model m;
    traj t;
    period_info pi;
    period_fit f;
    int rc;
    gsl_set_error_handler_off();
    params_default(&p);
    if (geom_compute(&p, &G, &e) != SD_OK) {
        printf("Bail out! %s\n", e.msg);
        return 1;
    }

    /* ===== Synthetic: a spiral into a P-2 ===== */
    traj_point pts[200];
    /* r 4e-6, rho 0.99: after 14 periods the spiral returns to the same
     * angle, radius smaller by 1 - 0.99^14 = 0.131, so the lag-14 residual
     * is at most 4e-6 * 0.131 = 5.2e-7 < 1e-6, while at lag 2 it is
     * |rho^2 e^(i 2pi/7) - 1| r ~ 0.87 r = 3.5e-6 > 1e-6 and falls by
     * 0.99^100 = 0.37 between the halves: converging toward the P-2. */
    spiral(pts, 200, 4e-6, 0.99);
    period_fit_points(pts, 200, PERIOD_PMAX, 1e-6, &f);
    printf("# spiral: p %d cand %d toward %d resid %.3g resid2 %.3g first %.3g last %.3g\n",
           f.p, f.cand, f.toward, f.resid, f.resid2, f.r_first, f.r_last);
    ok(f.p == 0 && f.converging && f.cand == 14 && f.toward == 2,
       "spiral into a P-2: no P-14, converging toward P-2");
    ok(period_detect(pts, 200, PERIOD_PMAX, 1e-6, NULL) == 0, "period_detect: no period");
    /* A spiral of radius 5e-7 much faster (rho 0.5): every residual at
     * lags 2 and 4 is below 1e-6 and falls below rounding within the
     * points; its geometric remainder is tiny: a P-2 (the decay of a
     * settled transient must not be reported as converging). */
    spiral(pts, 200, 5e-7, 0.5);
    period_fit_points(pts, 200, PERIOD_PMAX, 1e-6, &f);
    ok(f.p == 2 && !f.converging, "a fast transient into a P-2: P-2 (found %d)", f.p);
    /* A P-2 with noise at 1e-9 (a deterministic hash in [-1e-9, 1e-9]):
     * flat residuals, no trend: P-2. */
    for (int i = 0; i < 200; i++) {
        unsigned h = (unsigned)i * 2654435761u;
        pts[i].x = (i % 2) + 1e-9 * ((double)(h >> 8) / (double)(1u << 24) * 2.0 - 1.0);
        pts[i].v = 0.0;
    }
    period_fit_points(pts, 200, PERIOD_PMAX, 1e-6, &f);
    ok(f.p == 2 && !f.converging, "a noisy P-2: P-2 (found %d)", f.p);
    /* A slow geometric approach of a P-1: x = r rho^m, r 4e-6, rho 0.995.
     * The lag-1 residual r rho^m (1 - rho) <= 2e-8 passes 1e-6 and falls
     * only by 0.6 between the halves (not halving), but steadily; its
     * geometric remainder at the end, 2e-8 rho^100 / (1 - rho) = 2.4e-6, says
     * the points are still about 1.5e-6 from their limit: converging. */
    for (int i = 0; i < 200; i++) {
        pts[i].x = 4e-6 * pow(0.995, i);
        pts[i].v = 0.0;
    }
    period_fit_points(pts, 200, PERIOD_PMAX, 1e-6, &f);
    ok(f.p == 0 && f.converging && f.toward == 1,
       "a slow approach of a P-1 still 1.5e-6 away: converging (p %d)", f.p);
    ok(period_classify(0, 0, NAN, 0.01) == PERIOD_NONE
       && period_class_name(PERIOD_CONVERGING)[0] == 'c', "the class is named converging");

    /* ===== The reproducer of item 3 ===== */
    params_default(&p);
    p.mesh_stiffness = SD_KW_SQUARE;
    p.kratio = 1.5;
    p.backside_phase = SD_BSPHASE_ZERO;
    p.phase0 = 0.0;
    p.xi_factor = 1;
    p.impacts = SD_IMPACTS_OFF;
    p.friction = SD_OFF;
    p.Fm = 0.08;
    p.omega = 1.2;
    p.xi = 0.01;
    p.eps = 0.2;
    p.x0 = 1.826222;
    p.v0 = -0.609861;
    model_init(&m);
    traj_init(&t);
    if (analyse(&p, NULL, 700, &m, &t, &pi) == 0) {
        printf("# item 3 at 700: p %d cand %d toward %d resid %.3g resid2 %.3g\n", pi.p,
               pi.fit.cand, pi.fit.toward, pi.fit.resid, pi.fit.resid2);
        ok(pi.p == 0 && pi.fit.converging && pi.fit.cand == 14,
           "700 periods: not P-14 but converging (lag-14 residual %.3g)", pi.fit.resid);
    } else {
        ok(0, "item 3 trajectory");
    }
    if (analyse(&p, NULL, 2500, &m, &t, &pi) == 0)
        ok(pi.p == 2 && !pi.fit.converging && pi.resid < 1e-12,
           "3200 periods: P-2, residual %.3g", pi.resid);
    else
        ok(0, "item 3 trajectory, continued");
    traj_free(&t);

    /* ===== Item 4: rk8pd at tol 1e-12, reading line: a clean P-3 ===== */
    params_default(&p);
    p.restitution = 0.8;      /* reading `line` (round 1's defaults) */
    p.backside = SD_BACKSIDE_DYNAMIC;
    p.Fm = 0.5;
    p.omega = 1.2;
    p.xi = 0.05;
    p.eps = 0.12;
    p.method = SD_METHOD_RK8PD;
    p.tol = 1e-12;
    /* The default model: the gear's own tables. */
    sd_pipeline pl;
    pipe_init(&pl);
    if (pipe_update(&pl, &p, &e) != SD_OK) {
        printf("Bail out! %s\n", e.msg);
        return 1;
    }
    traj_init(&t);
    double r3 = NAN;   /* the P-3's own residual */
    if (analyse(&p, &pl.mesh, 700, &m, &t, &pi) == 0) {
        printf("# item 4: p %d resid %.3g (period_tol %.3g)\n", pi.p, pi.resid, pi.tol);
        ok(pi.p == 3, "rk8pd tol 1e-12: P-3 at the default period_tol");
        /* With the step size restarted at every interval the points recur
         * to the integrator's precision: 9.7e-13 measured (1.7e-10 when the
         * step carried over).  1e-11 leaves a factor 10 and fails the old
         * behaviour by a factor 17. */
        ok(pi.resid < 1e-11, "the P-3 recurs to %.3g < 1e-11", pi.resid);
        if (pi.p == 3)
            r3 = pi.resid;
    } else {
        ok(0, "item 4 trajectory");
    }
    /* period_tol is the period tolerance, tol is not.  With the spline
     * tables this P-3 recurs to round-off (4.4e-16 measured; 2.3e-15 with
     * a first guess of the event locator that differed in its last bits;
     * 9.7e-13 with the linear tables), at or below the smallest
     * period_tols, so the check is that the decision follows period_tol:
     * the tolerance applied is period_tol D whatever tol says, and P-3 is
     * reported exactly when its own residual r3 is below it.  Two
     * period_tols on either side of round-off: the test held for one only
     * while r3 happened to fall below 1e-15. */
    const double ptol[2] = {1e-15, 1e-13};
    for (int k = 0; k < 2; k++) {
        p.period_tol = ptol[k];
        p.tol = 1e-3;             /* the integrator's tolerance: not read here */
        rc = model_build(&m, &p, &pl.geom, &pl.mesh, &e);
        if (rc == SD_OK)
            rc = period_analyse(&t, &m, &pi, &e);
        printf("# period_tol %g: rc %d p %d tol %.3g resid %.3g converging %d (P-3's %.3g)\n",
               ptol[k], rc, pi.p, pi.tol, pi.resid, pi.fit.converging, r3);
        ok(rc == SD_OK && pi.tol == ptol[k] * m.D && isfinite(r3) && (pi.p == 3) == (r3 < pi.tol),
           "period_tol %g (tol 1e-3) is the tolerance applied; P-3 iff its residual %.3g is "
           "below it (found %d)", ptol[k], r3, pi.p);
    }
    p.period_tol = 0.0;
    ok(model_build(&m, &p, &pl.geom, &pl.mesh, &e) == SD_EINVAL, "period_tol 0 refused: %s", e.msg);
    traj_free(&t);
    model_free(&m);
    pipe_free(&pl);
    return tap_done();
}
