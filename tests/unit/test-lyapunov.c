/* test-lyapunov.c - the top Lyapunov exponent (Benettin and variational),
 * period detection, motion type and transient length. */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/model.h"
#include "core/integrate.h"
#include "core/trajectory.h"
#include "core/period.h"
#include "core/lyapunov.h"
#include "tap.h"

static geom_pair G;

/* A trajectory after `transient` periods from rest, its model built. */
static int
settle(const sd_params *p, int transient, model *m, traj *t)
{
    sd_err e;
    model_init(m);
    traj_init(t);
    if (model_build(m, p, &G, NULL, &e) != SD_OK || traj_run(t, m, transient, NULL, &e) != SD_OK) {
        printf("# %s\n", e.msg);
        return -1;
    }
    return 0;
}

static void
square(sd_params *p, double Fm, double omega, double xi, double eps, int impacts)
{
    params_default(p);
    p->mesh_stiffness = SD_KW_SQUARE;
    p->Fm = Fm;
    p->omega = omega;
    p->xi = xi;
    p->eps = eps;
    p->impacts = impacts;
    /* The impact cases were set up with round 1's impact model (reading
     * `line`: e 0.8, dynamic back side). */
    p->restitution = 0.8;
    p->backside = SD_BACKSIDE_DYNAMIC;
}

/* Period of the last `keep` Poincare points of a settled run. */
static int
period_of(const traj *t, const model *m, int keep)
{
    size_t n = traj_npoints(t);
    return period_detect(traj_points(t) + n - (size_t)keep, (size_t)keep, PERIOD_PMAX,
                         period_tol_abs(m), NULL);
}

int
main(void)
{
    sd_params p;
    sd_err e;
    model m;
    traj t;
    lyap_result rb, rv;
    int rc;
    gsl_set_error_handler_off();
    params_default(&p);
    if (geom_compute(&p, &G, &e) != SD_OK) {
        printf("Bail out! %s\n", e.msg);
        return 1;
    }

    /* ===== (c) damped linear case: both exponents are -c_xi xi/2 ===== */
    for (int cx = 1; cx <= 2; cx++) {
        params_default(&p);
        p.mesh_stiffness = SD_KW_CONSTANT;
        p.impacts = SD_IMPACTS_OFF;
        p.D = 0.0;
        p.Fm = 0.1;
        p.eps = 0.2;
        p.omega = 1.2;
        p.xi = 0.15;
        p.xi_factor = cx;
        double want = -cx * p.xi / 2.0;
        settle(&p, 100, &m, &t);
        /* Each method counts its periods in the progress counters. */
        sd_progress pb = {200, 0, 0}, pv = {200, 0, 0};
        ok(lyap_benettin(&m, &t.st, 200, 0.0, NULL, &pb, &rb, &e) == SD_OK,
           "Benettin, c_xi %d", cx);
        ok(lyap_variational(&m, &t.st, 200, NULL, &pv, &rv, &e) == SD_OK,
           "variational, c_xi %d", cx);
        ok(pb.done == 200 && pv.done == 200, "progress counts the 200 periods of each "
           "method (%ld, %ld)", pb.done, pv.done);
        printf("# c_xi %d: Benettin %.12f, variational %.12f, -c_xi xi/2 = %.12f\n", cx,
               rb.lambda, rv.lambda, want);
        /* The tangent map over a period is a fixed 2x2 matrix with complex
         * eigenvalues of modulus exp(-c xi T/2); |w| oscillates within the
         * ratio of its singular values, so the mean over 200 periods
         * carries a bounded error ~ ln(cond)/(200 T) < 1e-3 (measured
         * 6.5e-5 for c_xi 1, 1.4e-4 for c_xi 2).  Tolerance 1e-3 per unit tau. */
        is_abs(rb.lambda, want, 1e-3, "Benettin = -c_xi xi/2 = %.3f (c_xi %d)", want, cx);
        is_abs(rv.lambda, want, 1e-3, "variational = -c_xi xi/2 (c_xi %d)", cx);
        /* The difference of two linear copies obeys the same linear
         * equation: both methods agree far better than either with the
         * limit (d0 = 1e-8: round-off 1e-8 relative per period). */
        is_abs(rb.lambda - rv.lambda, 0.0, 1e-7, "the two methods agree (%.2g)",
               rb.lambda - rv.lambda);
        ok(rb.renorms == 200 && rb.delayed == 0, "one renormalisation per period");
        /* Floquet: the monodromy of the linear map over one period has
         * multipliers of modulus exp(-c xi T/2) exactly; RK4 at 512 steps
         * errs by O((T/512)^4) ~ 1e-9 relative in them (measured below
         * 1e-10), so 1e-8 per unit tau. */
        lyap_floquet fq;
        ok(lyap_floquet_of(&m, &t.st, 1, &fq, &e) == SD_OK, "Floquet, c_xi %d", cx);
        is_abs(fq.lambda, want, 1e-8, "Floquet = -c_xi xi/2 (c_xi %d): %.12f", cx, fq.lambda);
        ok(rb.nbatch == LYAP_NBATCH && isfinite(rb.se) && rv.nbatch == LYAP_NBATCH,
           "standard errors from %d batches (Benettin se %.3g)", rb.nbatch, rb.se);
        if (cx == 1) {
            /* (h) P-1 for the linear case, and its transient. */
            ok(period_of(&t, &m, 50) == 1, "linear case: P-1");
            int64_t tr = period_transient(traj_points(&t), traj_npoints(&t), 1, 1e-6,
                                          PERIOD_WINDOW);
            /* Poincare differences decay as exp(-0.075 T m) = 0.675^m from
             * O(1): below 1e-6 after ~35 periods. */
            printf("# linear case: transient %lld periods\n", (long long)tr);
            ok(tr >= 20 && tr <= 50, "transient length %lld periods (decay 0.675 per period)",
               (long long)tr);
            ok(period_classify(1, 0, 0.0, m.lyap_tol) == PERIOD_PERIODIC, "classified periodic");
            period_info pi;
            traj_run(&t, &m, 200, NULL, &e);   /* the last 200 points are settled */
            rc = period_analyse(&t, &m, &pi, &e);
            printf("# period_analyse: p %d resid %.3g tol %.3g npts %zu transient %lld\n", pi.p,
                   pi.resid, pi.tol, pi.npts, (long long)pi.transient);
            ok(rc == SD_OK && pi.p == 1 && pi.resid < pi.tol
               && pi.npts == 200 && pi.transient == tr + 1,
               "period_analyse: P-1 over the kept points, transient %lld periods",
               (long long)pi.transient);
        }
        traj_free(&t);
        model_free(&m);
    }

    /* ===== Nonlinear periodic orbits with contact loss: the methods agree ===== */
    const struct { double Fm, omega, xi, eps; int period; } orb[] = {
        {0.1, 2.0, 0.3, 0.2, 1}, {0.1, 0.8, 0.3, 0.2, 2}, {0.1, 0.8, 0.2, 0.2, 4}};
    for (size_t i = 0; i < sizeof orb / sizeof orb[0]; i++) {
        square(&p, orb[i].Fm, orb[i].omega, orb[i].xi, orb[i].eps, SD_IMPACTS_OFF);
        settle(&p, 600, &m, &t);
        traj_run(&t, &m, 200, NULL, &e);
        int per = period_of(&t, &m, 200);
        ok(per == orb[i].period, "(Fm %g, omega %g, xi %g, eps %g): P-%d (found %d)",
           orb[i].Fm, orb[i].omega, orb[i].xi, orb[i].eps, orb[i].period, per);
        lyap_benettin(&m, &t.st, 400, 0.0, NULL, NULL, &rb, &e);
        lyap_variational(&m, &t.st, 400, NULL, NULL, &rv, &e);
        printf("# P-%d: Benettin %.8f, variational %.8f, %lld renormalisations delayed\n",
               per, rb.lambda, rv.lambda, (long long)rb.delayed);
        ok(rb.lambda < 0.0 && rv.lambda < 0.0, "P-%d: negative exponent", per);
        /* Benettin is a finite difference at d0 = 1e-8: its copies cross
         * the boundaries at slightly different times, and the difference
         * carries O(d0) nonlinear terms.  Measured agreement 1e-8 (P-1),
         * 1e-8 (P-2), 5e-8 (P-4).  Tolerance 1e-6 absolute.  (With events
         * located to only 1e-10 the P-4 figures differed by 2.7e-5.) */
        is_abs(rb.lambda - rv.lambda, 0.0, 1e-6, "P-%d: Benettin and variational agree", per);
        traj_free(&t);
        model_free(&m);
    }

    /* ===== Chaos at the reference point without impacts ===== */
    square(&p, 0.1, 1.2, 0.15, 0.2, SD_IMPACTS_OFF);
    settle(&p, 500, &m, &t);
    traj_run(&t, &m, 200, NULL, &e);
    int per = period_of(&t, &m, 200);
    lyap_benettin(&m, &t.st, 1000, 0.0, NULL, NULL, &rb, &e);
    lyap_variational(&m, &t.st, 1000, NULL, NULL, &rv, &e);
    printf("# reference point, impacts off: period %d, Benettin %.5f, variational %.5f\n", per,
           rb.lambda, rv.lambda);
    ok(per == 0 && rb.lambda > 0.03 && rv.lambda > 0.03, "no period and a positive exponent");
    /* Chaotic estimates from 1000 periods scatter by ~1e-2. */
    is_abs(rb.lambda - rv.lambda, 0.0, 0.02, "the two methods agree on the chaotic exponent");
    ok(period_classify(per, 1, rb.lambda, m.lyap_tol) == PERIOD_CHAOS, "classified chaos");
    ok(lyap_variational(&m, &t.st, 0, NULL, NULL, &rv, &e) == SD_EINVAL, "0 periods refused");
    traj_free(&t);
    model_free(&m);

    /* ===== With impacts: period 2, Benettin only ===== */
    square(&p, 0.1, 1.2, 0.15, 0.2, SD_IMPACTS_BOUNDARY);
    settle(&p, 500, &m, &t);
    traj_run(&t, &m, 200, NULL, &e);
    per = period_of(&t, &m, 200);
    ok(per == 2, "reference point with impacts: P-2 (found %d)", per);
    rc = lyap_benettin(&m, &t.st, 200, 0.0, NULL, NULL, &rb, &e);
    ok(rc == SD_OK && rb.lambda < 0.0, "negative exponent with impacts (%.5f)", rb.lambda);
    /* The tangent goes through the impact episodes now (saltation matrices
     * at every event): over the same window both methods estimate the same
     * exponent, and both scatter about the orbit's own (Floquet) one within
     * the window's spread (3e-3, as for the windows below). */
    rc = lyap_variational(&m, &t.st, 200, NULL, NULL, &rv, &e);
    ok(rc == SD_OK && rv.lambda < 0.0, "variational with impacts: %.5f", rv.lambda);
    {
        lyap_floquet fq;
        int rf = lyap_floquet_of(&m, &t.st, 2, &fq, &e);
        ok(rf == SD_OK, "Floquet with impacts: %s", rf == SD_OK ? "yes" : e.msg);
        if (rf == SD_OK && rc == SD_OK)
            ok(fabs(rv.lambda - fq.lambda) < 3e-3 && fabs(rb.lambda - fq.lambda) < 3e-3,
               "variational %.6f and Benettin %.6f within 3e-3 of the Floquet exponent %.6f",
               rv.lambda, rb.lambda, fq.lambda);
    }
    sd_cancel stop = 1;
    ok(lyap_benettin(&m, &t.st, 200, 0.0, &stop, NULL, &rb, &e) == SD_EINTR, "cancel honoured");
    traj_free(&t);
    model_free(&m);

    /* S1 pulses alive at nearly every instant: the copies carry the same
     * pulses and the distance includes their states. */
    square(&p, 0.5, 1.2, 0.05, 0.12, SD_IMPACTS_FULL);
    settle(&p, 500, &m, &t);
    rc = lyap_benettin(&m, &t.st, 200, 0.0, NULL, NULL, &rb, &e);
    ok(rc == SD_OK && rb.renorms >= 190,
       "impacts full: %lld renormalisations in 200 periods, lambda %.5f",
       (long long)rb.renorms, rb.lambda);
    traj_free(&t);
    model_free(&m);
    /* D = 0 with impacts: every bounce on one flank is an impact on the
     * other, the orbit is always inside an impact episode; after a period
     * of waiting the copies are renormalised inside the episode. */
    params_default(&p);
    p.mesh_stiffness = SD_KW_SQUARE;
    p.impacts = SD_IMPACTS_BOUNDARY;
    p.D = 0.0;
    p.Fm = 0.24;
    p.omega = 2.5;
    p.xi = 0.55;
    p.eps = 0.455;
    p.impact_damping = 0.0;
    p.restitution = 0.8;      /* round 1's impact model (reading `line`) */
    p.backside = SD_BACKSIDE_DYNAMIC;
    settle(&p, 300, &m, &t);
    ok(integ_mode_is_impact(t.st.mode), "D = 0 with impacts: the orbit is in an impact");
    rc = lyap_benettin(&m, &t.st, 200, 0.0, NULL, NULL, &rb, &e);
    ok(rc == SD_OK && rb.inside > 0 && isfinite(rb.lambda),
       "D = 0 with impacts: %lld renormalisations inside impacts, lambda %.5f",
       (long long)rb.inside, rb.lambda);
    traj_free(&t);
    model_free(&m);

    /* ===== Item 6: the P-3 at omega 1.43, window start vs Floquet ===== */
    params_default(&p);
    p.mesh_stiffness = SD_KW_SQUARE;
    p.kratio = 1.5;
    p.backside_phase = SD_BSPHASE_ZERO;
    p.phase0 = 0.0;
    p.xi_factor = 1;
    p.impacts = SD_IMPACTS_OFF;
    p.friction = SD_OFF;
    p.Fm = 0.1;
    p.xi = 0.15;
    p.eps = 0.2;
    p.omega = 1.43;
    {
        geom_pair g3;
        lyap_floquet f1, f2;
        lyap_result w1, w2;
        geom_compute(&p, &g3, &e);
        model_init(&m);
        traj_init(&t);
        rc = model_build(&m, &p, &g3, NULL, &e) == SD_OK && traj_run(&t, &m, 700, NULL, &e) == SD_OK
             && period_of(&t, &m, 200) == 3
             && lyap_variational(&m, &t.st, 200, NULL, NULL, &w1, &e) == SD_OK
             && lyap_floquet_of(&m, &t.st, 3, &f1, &e) == SD_OK
             && traj_run(&t, &m, 37, NULL, &e) == SD_OK
             && lyap_variational(&m, &t.st, 200, NULL, NULL, &w2, &e) == SD_OK
             && lyap_floquet_of(&m, &t.st, 3, &f2, &e) == SD_OK;
        ok(rc, "omega 1.43: P-3, windowed and Floquet exponents at two window starts");
        printf("# omega 1.43: windows %.6f %.6f (se %.2g), Floquet %.10f %.10f\n", w1.lambda,
               w2.lambda, w1.se, f1.lambda, f2.lambda);
        /* The windows differ by 1.2e-3 (the 200-period window does not hold a
         * whole number of the tangent's oscillations); the multipliers of
         * the same orbit from another point on it agree to the orbit's
         * recurrence (1e-14) times the conditioning: 1e-9 is ample. */
        ok(fabs(w1.lambda - w2.lambda) > 1e-4, "the windowed estimates depend on the start "
           "(%.3g)", fabs(w1.lambda - w2.lambda));
        is_abs(f1.lambda - f2.lambda, 0.0, 1e-9, "Floquet does not (%.3g)",
               f1.lambda - f2.lambda);
        /* The windowed estimates scatter about it within their spread. */
        ok(fabs(w1.lambda - f1.lambda) < 3e-3 && fabs(w2.lambda - f1.lambda) < 3e-3,
           "windowed estimates within 3e-3 of the Floquet exponent %.6f", f1.lambda);
        p.impacts = SD_IMPACTS_FULL;
        model_build(&m, &p, &g3, NULL, &e);
        ok(lyap_floquet_of(&m, &t.st, 3, &f1, &e) == SD_EINVAL,
           "with switching-impact pulses the Floquet path is refused: %s", e.msg);
        traj_free(&t);
        model_free(&m);
    }

    /* ===== Period detection on synthetic points ===== */
    traj_point pts[300];
    for (int i = 0; i < 300; i++) {
        pts[i].m = i;
        pts[i].x = sin(2.0 * M_PI * (i % 7) / 7.0);
        pts[i].v = (i % 7) * 0.1;
        pts[i].mode = 0;
    }
    ok(period_detect(pts, 300, PERIOD_PMAX, 1e-6, NULL) == 7, "synthetic P-7");
    pts[299].x += 1e-3;
    double res;
    ok(period_detect(pts, 300, PERIOD_PMAX, 1e-6, &res) == 0 && fabs(res - 1e-3) < 1e-9,
       "one point off by 1e-3: no period, residual 1e-3");
    ok(period_detect(pts, 10, PERIOD_PMAX, 1e-6, NULL) == 0, "too few points for P-7");
    for (int i = 0; i < 300; i++) {
        pts[i].x = (i % 64) * 0.01;
        pts[i].v = 0.0;
    }
    ok(period_detect(pts, 300, PERIOD_PMAX, 1e-6, NULL) == 64, "P-64 is the longest detected");
    ok(period_classify(0, 1, 0.001, 0.01) == PERIOD_QUASI, "|lambda| <= lyap_tol: quasi-periodic");

    /* ===== (k) the method choice: Benettin at a fixed step only ===== */
    static const struct {
        int asked, method, impacts, want, unreliable;
    } choice[] = {
        {LYAP_BENETTIN, SD_METHOD_RK4, SD_IMPACTS_OFF, LYAP_BENETTIN, 0},
        {LYAP_BENETTIN, SD_METHOD_RK4, SD_IMPACTS_BOUNDARY, LYAP_BENETTIN, 0},
        {LYAP_BENETTIN, SD_METHOD_RK4, SD_IMPACTS_FULL, LYAP_BENETTIN, 0},
        {LYAP_BENETTIN, SD_METHOD_RKF45, SD_IMPACTS_OFF, LYAP_VARIATIONAL, 0},
        {LYAP_BENETTIN, SD_METHOD_RK8PD, SD_IMPACTS_OFF, LYAP_VARIATIONAL, 0},
        {LYAP_BENETTIN, SD_METHOD_RKF45, SD_IMPACTS_BOUNDARY, LYAP_VARIATIONAL, 0},
        {LYAP_BENETTIN, SD_METHOD_RK8PD, SD_IMPACTS_FULL, LYAP_BENETTIN, 1},
        {LYAP_VARIATIONAL, SD_METHOD_RK4, SD_IMPACTS_OFF, LYAP_VARIATIONAL, 0},
        {LYAP_VARIATIONAL, SD_METHOD_RK8PD, SD_IMPACTS_OFF, LYAP_VARIATIONAL, 0},
        {LYAP_VARIATIONAL, SD_METHOD_RKF45, SD_IMPACTS_BOUNDARY, LYAP_VARIATIONAL, 0},
    };
    for (size_t i = 0; i < sizeof choice / sizeof choice[0]; i++) {
        int unrel = -1;
        int got = lyap_method_for(choice[i].asked, choice[i].method, choice[i].impacts, &unrel);
        ok(got == choice[i].want && unrel == choice[i].unreliable,
           "choice: %s asked, %s, impacts %d -> %s%s", choice[i].asked == LYAP_BENETTIN
           ? "Benettin" : "variational", model_method_name(choice[i].method),
           choice[i].impacts, got == LYAP_BENETTIN ? "Benettin" : "variational",
           unrel ? " (unreliable)" : "");
    }
    ok(lyap_method_for(LYAP_BENETTIN, SD_METHOD_RK8PD, SD_IMPACTS_OFF, NULL)
       == LYAP_VARIATIONAL, "choice: the flag may be NULL");
    /* The chosen method, run: in the damped linear case (impacts off) it
     * gives -xi/2 at every numerics method (tolerance 1e-3 per unit tau as
     * in (c): the bounded oscillation of |w| over 200 periods); with
     * impacts on it is never the variational method, which would refuse. */
    for (int meth = SD_METHOD_RK4; meth <= SD_METHOD_RK8PD; meth++) {
        params_default(&p);
        p.mesh_stiffness = SD_KW_CONSTANT;
        p.impacts = SD_IMPACTS_OFF;
        p.D = 0.0;
        p.Fm = 0.1;
        p.eps = 0.2;
        p.omega = 1.2;
        p.xi = 0.15;
        p.method = meth;
        settle(&p, 100, &m, &t);
        int k = lyap_method_for(LYAP_BENETTIN, m.method, m.impacts, NULL);
        rc = k == LYAP_VARIATIONAL ? lyap_variational(&m, &t.st, 200, NULL, NULL, &rv, &e)
                                   : lyap_benettin(&m, &t.st, 200, 0.0, NULL, NULL, &rv, &e);
        ok(rc == SD_OK, "chosen method runs at %s, impacts off", model_method_name(meth));
        is_abs(rv.lambda, -p.xi / 2.0, 1e-3, "chosen method at %s: -xi/2 (%.6f)",
               model_method_name(meth), rv.lambda);
        traj_free(&t);
        model_free(&m);
        square(&p, 0.1, 1.2, 0.15, 0.2, SD_IMPACTS_BOUNDARY);
        p.method = meth;
        settle(&p, 20, &m, &t);
        k = lyap_method_for(LYAP_BENETTIN, m.method, m.impacts, NULL);
        rc = k == LYAP_VARIATIONAL ? lyap_variational(&m, &t.st, 20, NULL, NULL, &rv, &e)
                                   : lyap_benettin(&m, &t.st, 20, 0.0, NULL, NULL, &rv, &e);
        ok(k == (meth == SD_METHOD_RK4 ? LYAP_BENETTIN : LYAP_VARIATIONAL) && rc == SD_OK,
           "chosen method runs at %s, impacts on",
           model_method_name(meth));
        traj_free(&t);
        model_free(&m);
    }
    return tap_done();
}
