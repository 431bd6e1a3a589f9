/* test-meshforce.c - the dimensional meshing cycle (MODEL.md 1.5, 5.7). */
#include <config.h>
#include <math.h>
#include <string.h>
#include "core/meshforce.h"
#include "core/impact.h"
#include "tap.h"

static sd_params p;
static geom_pair g;
static stiff_model m;
static sd_err e;

/* The closed-form switching peak of 5.7 for the linear law. */
static double
switch_peak(double F, double n)
{
    return pow(pow(F / 3.0, 1.0 / n) + pow(F, 1.0 / n), n);
}

static void
test_cycle(void)
{
    mforce_setup su;
    mforce_cycle c;
    ok(mforce_prepare(&su, &p, &m, &e) == SD_OK, "setup from the reference parameters");
    ok(mforce_cycle_at(&su, 1000.0, 800.0, &c, &e) == SD_OK, "cycle at 1000 r/min, 800 W");
    double T = geom_mesh_period(&g, 1000.0);
    is_rel(c.T, 2857.143e-6, 1e-6, "T = 2857.143 us");
    is_rel(c.F, 154.85, 1e-4, "F = 154.85 N");
    /* The zone durations are the timing law of 1.5 itself: exact to rounding. */
    is_rel(c.dur[MF_PH_DOUBLE1], (g.eps_m - 1.0) * T, 1e-15, "first double zone (eps_m-1)T");
    is_rel(c.dur[MF_PH_SINGLE], (2.0 - g.eps_m) * T, 1e-15, "single zone (2-eps_m)T");
    is_rel(c.dur[MF_PH_DOUBLE2], (g.eps_m - 1.0) * T, 1e-15, "second double zone (eps_m-1)T");
    is_rel(c.dur[MF_PH_DOUBLE1] + c.dur[MF_PH_SINGLE] + c.dur[MF_PH_DOUBLE2], g.eps_m * T,
           1e-14, "zones add up to eps_m T");
    is_rel(c.dur[MF_PH_DOUBLE1], 1700.03e-6, 1e-6, "(eps_m-1)T = 1700.03 us (1.5)");
    double sumimp = 0.0, sumsh = 0.0;
    for (int i = 0; i < MF_NEVENTS; i++)
        sumimp += c.ev[i].T_imp;
    for (int i = 0; i < MF_NPHASES; i++)
        sumsh += c.share[i];
    is_rel(c.total, g.eps_m * T + sumimp, 1e-14, "total = eps_m T + sum T_imp");
    is_rel(sumsh, 100.0, 1e-13, "shares add up to 100 %%");
    ok(c.dur[MF_PH_IN] == c.ev[MF_EV_IN].T_imp && c.dur[MF_PH_OUT] == c.ev[MF_EV_OUT].T_imp,
       "impact phases last T_imp");

    /* Peaks with the linear law and the preload on (5.7): closed forms. */
    is_rel(c.ev[MF_EV_IN].F_peak, c.F / 3.0, 1e-12, "meshing-in peak F/3");
    is_rel(c.ev[MF_EV_OUT].F_peak, c.F / 3.0, 1e-12, "meshing-out peak F/3");
    is_rel(c.ev[MF_EV_DS].F_peak, switch_peak(c.F, su.n), 1e-12,
           "double-to-single peak ((F/3)^(9/10) + F^(9/10))^(10/9)");
    is_rel(c.ev[MF_EV_SD].F_peak, switch_peak(c.F, su.n), 1e-12, "single-to-double peak");
    is_rel(c.ev[MF_EV_DS].F_peak / (c.F / 3.0), 4.26, 1e-3, "switching peak about 4.26 F/3");
    is_rel(c.ev[MF_EV_DS].F_inc, c.ev[MF_EV_DS].F_peak - c.F, 1e-14,
           "increment over the preload F");
    is_rel(c.ev[MF_EV_IN].dF, 51.62, 1e-4, "mutation F/3 = 51.62 N");
    /* MODEL.md 5.7 quotes v- to 3 digits: 1e-3 absolute. */
    is_abs(c.ev[MF_EV_IN].v_minus, 0.883, 1e-3, "v- = 0.883 m/s at meshing-in (%.5f)",
           c.ev[MF_EV_IN].v_minus);
    is_rel(su.k[MF_EV_IN], 4.114e8, 2e-4, "impact_k event: k_pair(s_Mi)");
    is_rel(su.k[MF_EV_DS], 5.807e8, 2e-4, "impact_k event: k_pair(s_A)");
    is_rel(su.k[MF_EV_SD], 5.723e8, 2e-4, "impact_k event: k_pair(s_C)");
    is_rel(su.k[MF_EV_OUT], 3.827e8, 2e-4, "impact_k event: k_pair(s_Mo)");
    const mforce_event *ev = &c.ev[MF_EV_IN];
    is_rel(ev->T_imp, 1.5 * ev->delta0 / ev->v_minus * (1.0 + 1.0 / p.restitution), 1e-14,
           "T_imp of 5.4 with Delta");
    is_rel(ev->T_el, 2.0 * imp_I(su.n) * ev->delta0 / ev->v_minus, 1e-14, "T_el of 5.4");
}

static void
test_any_k(void)
{
    /* Whatever k is, the peaks are the same closed forms. */
    const double kv[3] = {1.0e7, 2.9e8, 3.3e9};
    for (int mode = 0; mode < 2; mode++)
        for (int i = 0; i < 3; i++) {
            sd_params q = p;
            mforce_setup su;
            mforce_cycle c;
            if (mode == 0) {
                q.impact_k_mode = SD_IMPK_VALUE;
                q.impact_k = kv[i];
            } else {
                q.impact_k_mode = SD_IMPK_MI;
            }
            mforce_prepare(&su, &q, &m, &e);
            mforce_cycle_at(&su, 2000.0 + 1000.0 * i, 800.0, &c, &e);
            int good = fabs(c.ev[MF_EV_IN].F_peak / (c.F / 3.0) - 1.0) < 1e-12
                       && fabs(c.ev[MF_EV_OUT].F_peak / (c.F / 3.0) - 1.0) < 1e-12
                       && fabs(c.ev[MF_EV_DS].F_peak / switch_peak(c.F, su.n) - 1.0) < 1e-12
                       && fabs(c.ev[MF_EV_SD].F_peak / switch_peak(c.F, su.n) - 1.0) < 1e-12;
            if (mode == 0)
                ok(good && su.k[MF_EV_DS] == kv[i], "impact_k %.3g: closed-form peaks", kv[i]);
            else if (i == 0)
                ok(good && su.k[MF_EV_DS] == su.k[MF_EV_IN], "impact_k mi: closed-form peaks");
        }

    sd_params q = p;
    mforce_setup su;
    mforce_cycle c;
    q.preload = SD_OFF;
    mforce_prepare(&su, &q, &m, &e);
    mforce_cycle_at(&su, 1000.0, 800.0, &c, &e);
    int good = 1;
    for (int i = 0; i < MF_NEVENTS; i++)
        good &= fabs(c.ev[i].F_peak / c.ev[i].dF - 1.0) < 1e-12 && c.ev[i].F_pre == 0.0
                && c.ev[i].F_inc == c.ev[i].F_peak;
    ok(good, "preload off: every peak is the mutation dF");
}

static void
test_scaling(void)
{
    /* Constant power: F ~ 1/n_p and every peak is homogeneous of degree 1
     * in F, so the peaks scale as 1/h exactly (rounding, 1e-12); the
     * durations scale as h^(1/20) (Delta ~ F^(9/10), v- ~ F^(19/20)). */
    mforce_setup su;
    mforce_cycle c0, c;
    const double speeds[4] = {1000.0, 2000.0, 4000.0, 6000.0};
    mforce_prepare(&su, &p, &m, &e);
    mforce_cycle_at(&su, speeds[0], 800.0, &c0, &e);
    for (int j = 1; j < 4; j++) {
        double h = speeds[j] / speeds[0];
        mforce_cycle_at(&su, speeds[j], 800.0, &c, &e);
        double wp = 0.0, wt = 0.0;
        for (int i = 0; i < MF_NEVENTS; i++) {
            wp = tap_worst(wp, fabs(c.ev[i].F_peak * h / c0.ev[i].F_peak - 1.0));
            wt = tap_worst(wt, fabs(c.ev[i].T_imp / c0.ev[i].T_imp / pow(h, 0.05) - 1.0));
        }
        ok(wp < 1e-12, "%g r/min: peaks x 1/%g (worst %.1e)", speeds[j], h, wp);
        ok(wt < 1e-12, "%g r/min: durations x %g^(1/20) (worst %.1e)", speeds[j], h, wt);
    }
    mforce_cycle_at(&su, 6000.0, 800.0, &c, &e);
    /* Quoted to 3 decimals in us: half a unit, 5e-4 us. */
    is_abs(c.T * 1e6, 476.190, 5e-4, "T at 6000 r/min = 476.190 us");
}

static void
test_other_law(void)
{
    sd_params q = p;
    mforce_setup su;
    q.lsr = SD_LSR_COUPLED;
    ok(mforce_prepare(&su, &q, &m, &e) == SD_OK, "setup with the coupled law");
    is_abs(su.L_plus[MF_EV_IN], 0.345, 1e-3, "coupled: meshing-in 0 -> 0.345");
    is_abs(su.L_minus[MF_EV_DS], 0.690, 1e-3, "coupled: double-to-single from 0.690");
    is_abs(su.L_plus[MF_EV_SD] + su.L_plus[MF_EV_IN], 1.0, 1e-15,
           "coupled: shares at phi = 0 add to 1");
}

static void
test_errors(void)
{
    mforce_setup su;
    mforce_cycle c;
    mforce_event ev;
    mforce_prepare(&su, &p, &m, &e);
    ok(mforce_cycle_at(&su, 1000.0, 0.0, &c, &e) == SD_EINVAL && strstr(e.msg, "power"),
       "power 0: %s", e.msg);
    ok(mforce_cycle_at(&su, 1000.0, -5.0, &c, &e) == SD_EINVAL, "power -5: %s", e.msg);
    ok(mforce_cycle_at(&su, 0.0, 800.0, &c, &e) == SD_EINVAL && strstr(e.msg, "speed"),
       "speed 0: %s", e.msg);
    ok(mforce_cycle_at(&su, -100.0, 800.0, &c, &e) == SD_EINVAL, "speed -100: %s", e.msg);
    ok(mforce_cycle_at(&su, NAN, 800.0, &c, &e) == SD_EINVAL, "speed NaN: %s", e.msg);
    ok(mforce_event_eval(100.0, 0.0, 1.0 / 3.0, 0.0, 3.8e-5, 10.0 / 9.0, 0.8, SD_ON, &ev, &e)
       == SD_EINVAL, "k = 0: %s", e.msg);
    sd_params q = p;
    q.impact_k_mode = SD_IMPK_VALUE;
    q.impact_k = 0.0;
    ok(mforce_prepare(&su, &q, &m, &e) == SD_EINVAL, "impact_k 0: %s", e.msg);
    double k;
    ok(mforce_study_k(&p, &m, GEOM_MI, &k, &e) == SD_OK && fabs(k / 4.114e8 - 1) < 2e-4,
       "impact command k = k_pair(s_Mi)");
    ok(strcmp(mforce_phase_names[MF_PH_SINGLE], "single zone") == 0, "phase names");
}

int
main(void)
{
    gsl_set_error_handler_off();
    params_default(&p);
    geom_compute(&p, &g, &e);
    ok(stiff_init(&m, &p, &g, &e) == SD_OK, "stiffness model");
    test_cycle();
    test_any_k();
    test_scaling();
    test_other_law();
    test_errors();
    stiff_free(&m);
    return tap_done();
}
