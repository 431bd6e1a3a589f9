/* test-order.c - observed order of the fixed-step RK4 on the gear's own mesh
 * tables (issue 10, item 2; MODEL.md 6.5, 7): the tables' cubic splines
 * (pcurve_spline against closed forms), fourth order on periodic points of
 * the default model with impacts off, the order with linear tables (what
 * the splines fixed), and the order with boundary impacts. */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <gsl/gsl_errno.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/mesh.h"
#include "core/model.h"
#include "core/trajectory.h"
#include "core/period.h"
#include "tap.h"

static geom_pair G;
static mesh_tables TAB;

/* ===== the spline of one curve ===== */
static void
test_spline(void)
{
    pcurve c;
    sd_err e;
    const double phis = 0.595011;
    ok(pcurve_alloc(&c, phis, 60, &e) == SD_OK, "curve allocated");
    /* A different cubic on each zone, with a jump at phi_s: the clamped
     * spline with slopes exact for cubics reproduces both to round-off. */
    size_t n = c.n1 + c.n2;
    for (size_t i = 0; i < n; i++) {
        double p = pcurve_node_phi(&c, i);
        c.v[i] = pcurve_node_zone(&c, i) == PC_DOUBLE ? 1.0 + p - 2.0 * p * p + 3.0 * p * p * p
                                                     : 0.5 - p * p * p;
    }
    double lin = pcurve_eval_zone(&c, PC_DOUBLE, 0.3);
    ok(pcurve_spline(&c, &e) == SD_OK, "spline built");
    double maxd = 0.0;
    for (int j = 0; j <= 1000; j++) {
        double p = j / 1000.0;
        double w = p < phis ? 1.0 + p - 2.0 * p * p + 3.0 * p * p * p : 0.5 - p * p * p;
        maxd = tap_worst(maxd, fabs(pcurve_eval(&c, p) - w));
    }
    /* Round-off only: values O(1), 1e-13 allows the elimination's growth. */
    is_abs(maxd, 0.0, 1e-13, "spline reproduces a cubic per zone (max error %.2g)", maxd);
    /* Linear interpolation error at 0.3 (dx = phis/36): f''/2 (p - p_i)
     * (p_{i+1} - p) ~ 2.4e-5. */
    double elin = fabs(lin - (1.0 + 0.3 - 0.18 + 0.081));
    ok(elin > 1e-6 && elin < 1e-4, "before the spline the curve is linear between nodes "
       "(error %.2g)", elin);
    ok(pcurve_eval_zone(&c, PC_DOUBLE, phis) == c.v[c.n1 - 1]
       && pcurve_eval_zone(&c, PC_SINGLE, phis) == c.v[c.n1],
       "the jump at phi_s stays sharp (one-sided limits are the end nodes)");
    /* Exact mean: int_0^s (1 + p - 2p^2 + 3p^3) + int_s^1 (0.5 - p^3). */
    double s = phis;
    double mean = s + s * s / 2 - 2 * s * s * s / 3 + 3 * s * s * s * s / 4
                  + 0.5 * (1 - s) - (1 - s * s * s * s) / 4;
    is_abs(pcurve_mean(&c), mean, 1e-14, "the mean integrates the spline exactly");
    pcurve d;
    ok(pcurve_copy(&d, &c, &e) == SD_OK && d.d2 != NULL
       && pcurve_eval(&d, 0.123) == pcurve_eval(&c, 0.123), "a copy keeps the spline");
    pcurve_free(&d);
    pcurve_free(&c);
}

/* ===== observed order on periodic points ===== */

/* Poincare point after nper periods from rest. */
static int
point(const sd_params *p0, int steps, int nper, double y[2], int *per)
{
    sd_params p = *p0;
    model m;
    traj t;
    sd_err e;
    p.steps = steps;
    p.keep = 40;
    model_init(&m);
    if (model_build(&m, &p, &G, &TAB, &e) != SD_OK) {
        printf("# model_build: %s\n", e.msg);
        return -1;
    }
    traj_init(&t);
    int rc = traj_run(&t, &m, nper, NULL, &e);
    if (rc != SD_OK)
        printf("# traj_run: %s\n", e.msg);
    y[0] = t.st.x;
    y[1] = t.st.v;
    *per = period_detect(traj_points(&t) + traj_npoints(&t) - 40, 40, PERIOD_PMAX, 1e-9, NULL);
    traj_free(&t);
    model_free(&m);
    return rc;
}

#define NST 5
static const int STEPS[NST] = {128, 256, 512, 1024, 2048};

/* Errors at STEPS against 8192 steps; the orders per halving in ord[]. */
static int
orders(const sd_params *p, int nper, int want_per, const char *name, double err[NST],
       double ord[NST - 1])
{
    double yr[2], y[2];
    int per;
    if (point(p, 8192, nper, yr, &per) != SD_OK)
        return -1;
    ok(per == want_per, "%s: P-%d at 8192 steps (%d)", name, want_per, per);
    for (int i = 0; i < NST; i++) {
        if (point(p, STEPS[i], nper, y, &per) != SD_OK)
            return -1;
        err[i] = hypot(y[0] - yr[0], y[1] - yr[1]);
    }
    printf("# %s:", name);
    for (int i = 0; i < NST; i++)
        printf(" %d: %.3g", STEPS[i], err[i]);
    printf("\n# orders:");
    for (int i = 0; i + 1 < NST; i++) {
        ord[i] = log2(err[i] / err[i + 1]);
        printf(" %.3f", ord[i]);
    }
    printf("\n");
    return 0;
}

/* Fourth order: each halving 128 -> 2048 gives an order in [3.8, 4.3].
 * RK4 is fourth order once every function the equation reads is C2 between
 * the time events (the splines, MODEL.md 6.5); the reference's own error is
 * 1/256 of the 2048-step error, which biases the last order by < 0.01.
 * Halvings whose finer error is below 2e-13 are skipped: the points are
 * O(1) and 300 periods of round-off sum to ~1e-14, so below 2e-13 the
 * order measures round-off as much as the step. */
static void
fourth_order(const sd_params *p, int nper, int want_per, const char *name, double *err512)
{
    double err[NST], ord[NST - 1];
    if (orders(p, nper, want_per, name, err, ord) != 0) {
        ok(0, "%s: runs", name);
        return;
    }
    if (err512 != NULL)
        *err512 = err[2];
    for (int i = 0; i + 1 < NST; i++) {
        if (err[i + 1] < 2e-13)
            continue;
        ok(ord[i] >= 3.8 && ord[i] <= 4.3, "%s: order %.3f from %d to %d steps", name, ord[i],
           STEPS[i], STEPS[i + 1]);
    }
}

/* Turn the splined curves back into linear ones (what the tables were
 * before: the slope of the interpolant jumps at every node). */
static void
linearise(mesh_tables *t)
{
    mesh_side *sd[2] = {&t->drive, &t->back};
    for (int j = 0; j < 2; j++) {
        pcurve *c[] = {&sd[j]->k, &sd[j]->kp1, &sd[j]->kp2, &sd[j]->L1, &sd[j]->L2,
                       &sd[j]->f1, &sd[j]->f2, &sd[j]->h};
        for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
            free(c[i]->d2);
            c[i]->d2 = NULL;
        }
    }
}

int
main(void)
{
    sd_params p;
    sd_err e;
    gsl_set_error_handler_off();
    test_spline();

    params_default(&p);
    mesh_tables_init(&TAB);
    if (geom_compute(&p, &G, &e) != SD_OK || mesh_build_stiffness(&p, &G, &TAB, &e) != SD_OK
        || mesh_build_contact(&p, &G, &TAB, &e) != SD_OK) {
        printf("Bail out! %s\n", e.msg);
        return 1;
    }
    ok(TAB.drive.k.d2 != NULL && TAB.back.h.d2 != NULL && TAB.drive.mu1.d2 == NULL
       && TAB.drive.sig1.d2 == NULL, "k, h splined; mu and sigma linear");

    /* Default model (gear tables, friction on, linear LSR), impacts off.
     * Transients: 300-500 periods decay the start below 1e-15. */
    p.impacts = SD_IMPACTS_OFF;
    sd_params q = p;   /* the default load point: P-1, in drive mesh */
    fourth_order(&q, 400, 1, "Fm 0.5 omega 1.2 xi 0.05 eps 0.12, impacts off", NULL);
    q.omega = 1.5;
    q.xi = 0.1;
    fourth_order(&q, 300, 1, "Fm 0.5 omega 1.5 xi 0.1 eps 0.12, impacts off", NULL);
    q = p;             /* P-1 with a contact loss and a located re-entry each period */
    q.Fm = 0.1;
    q.omega = 2.0;
    q.xi = 0.3;
    q.eps = 0.2;
    fourth_order(&q, 300, 1, "Fm 0.1 omega 2.0 xi 0.3 eps 0.2, impacts off", NULL);

    /* Boundary impacts with a linear contact law (contact_index 1): the
     * episode's entry, capture and separation are located events, and the
     * order stays 4. */
    sd_params r = q;
    r.impacts = SD_IMPACTS_BOUNDARY;
    r.contact_index = 1.0;
    fourth_order(&r, 300, 1, "same with boundary impacts, contact_index 1", NULL);

    /* Boundary impacts with the default law delta^(10/9) (reading elastic).
     * The force k delta^n (and lambda delta^n delta') is only C1 in the
     * state at delta = 0, and an episode starts (and may end) at delta = 0:
     * there the force behaves like z^(10/9) in the distance z from the end,
     * and plain RK4 steps err by O(h^(19/9)) per episode end (the step at
     * the end and its neighbours alike), a global order of about 2
     * (measured before the grading: 1.1e-7 at 128 steps, 3.0e-9 at 512,
     * 1.1e-10 at 2048, halvings 1.6 to 3.2).  The integrator grades the
     * steps over 1/32 of a period at each episode end (integrate-general.c,
     * "Graded sub-steps"), which makes the error O(h^4) again; measured
     * 2.6e-9, 1.5e-10, 8.4e-12, 5.1e-13 at 128 .. 1024 steps, orders 4.04
     * to 4.14.  Same bounds as without impacts. */
    sd_params s = q;
    s.impacts = SD_IMPACTS_BOUNDARY;
    double e512 = HUGE_VAL;
    fourth_order(&s, 300, 1, "same with boundary impacts, contact_index 10/9", &e512);
    /* Was within 1e-8 (3.0e-9) before the grading; now 8.4e-12. */
    is_abs(e512, 0.0, 1e-10, "boundary impacts: 512 steps within 1e-10 of 8192 (%.2g)", e512);
    double err[NST], ord[NST - 1];

    /* `impact_steps plain`: the same without the grading, the faster choice
     * for sweeps.  Its order is that of the z^(10/9) ends, about n + 1: some
     * halving below 3.5, and the 512-step error above the graded one (both
     * measured above; the bounds leave a factor 3 either way). */
    sd_params pl = s;
    pl.impact_steps = SD_ISTEP_PLAIN;
    if (orders(&pl, 300, 1, "plain impact steps, contact_index 10/9", err, ord) == 0) {
        double lo = ord[0];
        for (int i = 1; i + 1 < NST; i++)
            lo = fmin(lo, ord[i]);
        ok(lo < 3.5 && err[2] > 3.0 * e512 && err[2] < 1e-8,
           "plain impact steps: lowest order %.3f < 3.5, 512-step error %.2g (graded %.2g)", lo,
           err[2], e512);
    } else {
        ok(0, "plain impact steps: runs");
    }

    /* What the splines fixed: with the same tables interpolated linearly
     * the default load point converges at second order or worse (measured
     * 1.3 to 3.0 per halving, 1.7e-9 at 512 steps against 3.0e-10). */
    linearise(&TAB);
    q = p;
    if (orders(&q, 400, 1, "linear tables: Fm 0.5 omega 1.2 xi 0.05 eps 0.12", err, ord) == 0) {
        double lo = ord[0];
        for (int i = 1; i + 1 < NST; i++)
            lo = fmin(lo, ord[i]);
        ok(lo < 3.0, "linear tables: some halving has order %.3f < 3 (the slope jumps at "
           "every node inside the steps)", lo);
    } else {
        ok(0, "linear tables: runs");
    }
    mesh_tables_free(&TAB);
    return tap_done();
}
