/* test-geometry.c - geometry of the reference pair against MODEL.md 1.4. */
#include <config.h>
#include <math.h>
#include <string.h>
#include "core/geometry.h"
#include "tap.h"

int
main(void)
{
    sd_params p;
    geom_pair g;
    sd_err e;
    gsl_set_error_handler_off();
    params_default(&p);
    ok(geom_compute(&p, &g, &e) == SD_OK, "reference pair accepted");

    /* MODEL.md 1.4 quotes 7 significant digits; 1e-6 relative holds them. */
    is_rel(g.eps_m, 1.595011, 1e-6, "eps_m = 1.595011");
    is_rel(g.r[0], 52.5e-3, 1e-12, "r_p");
    is_rel(g.r[1], 65.0e-3, 1e-12, "r_g");
    is_rel(g.rb[0], 49.33386e-3, 1e-6, "rb_p");
    is_rel(g.rb[1], 61.08002e-3, 1e-6, "rb_g");
    is_rel(g.ra[0], 57.5e-3, 1e-12, "ra_p");
    is_rel(g.ra[1], 70.0e-3, 1e-12, "ra_g");
    is_rel(g.rf[0], 46.25e-3, 1e-12, "rf_p");
    is_rel(g.rf[1], 58.75e-3, 1e-12, "rf_g");
    is_rel(g.a, 117.5e-3, 1e-12, "centre distance");
    is_rel(g.pb, 14.76066e-3, 1e-6, "base pitch");
    is_rel(g.N1N2, 40.18737e-3, 1e-6, "N1N2");
    is_rel(g.s[GEOM_MO] - g.s[GEOM_MI], 23.54341e-3, 1e-6, "path of contact");
    is_rel(g.alpha2[0], 0.0897042, 1e-6, "alpha2_p");
    is_rel(g.alpha2[1], 0.0753196, 1e-6, "alpha2_g");

    /* The zeta values are quoted to 5 decimals: 1e-5 absolute. */
    const double zeta[GEOM_NPOS] = {0.40604, 1.00105, 1.21648, 1.40604, 2.00105};
    const double s_mm[GEOM_NPOS] = {5.99335, 14.77610, 17.95606, 20.75400, 29.53676};
    for (int i = 0; i < GEOM_NPOS; i++) {
        is_abs(geom_zeta(&g, g.s[i]), zeta[i], 1e-5, "zeta_%s", geom_pos_names[i]);
        is_abs(g.s[i] * 1e3, s_mm[i], 1e-5, "s_%s (mm)", geom_pos_names[i]);
    }
    is_abs(geom_contact_radius(&g, 0, g.s[GEOM_MI]) * 1e3, 49.697, 1e-3, "pinion r at Mi");
    is_abs(geom_contact_radius(&g, 1, g.s[GEOM_A]) * 1e3, 66.155, 1e-3, "gear r at A");
    is_abs(geom_alpha1(&g, 0, g.s[GEOM_MI]), 0.0318, 1e-4, "alpha1_p at Mi");
    is_abs(geom_alpha1(&g, 1, g.s[GEOM_MI]), 0.4845, 1e-4, "alpha1_g at Mi");
    is_abs(geom_alpha1(&g, 0, g.s[GEOM_MO]), 0.5090, 1e-4, "alpha1_p at Mo");
    is_abs(geom_pressure_angle(&g, 0, g.s[GEOM_C]) * 180 / M_PI, 22.816, 1e-3,
           "pinion pressure angle at C");
    ok(g.s[GEOM_A] < g.s[GEOM_P] && g.s[GEOM_P] < g.s[GEOM_C], "pitch point in the single zone");
    is_abs(g.dphi_k, 0.47412, 1e-5, "back-side phase offset");
    ok(!g.root_above_base[0] && !g.root_above_base[1], "both roots below the base circle");

    /* Timing law of 1.5: T at 1000 r/min. */
    is_rel(geom_mesh_period(&g, 1000.0), 2857.143e-6, 1e-6, "T at 1000 rpm");
    is_rel(g.eps_m * geom_mesh_period(&g, 6000.0), 759.529e-6, 1e-6, "eps_m T at 6000 rpm");

    /* Error paths, provoked on purpose. */
    sd_params q = p;
    q.z1 = 12;
    ok(geom_compute(&q, &g, &e) == SD_EGEOM && strstr(e.msg, "interference") != NULL,
       "z1 = 12 against 26 interferes: %s", e.msg);
    q = p;
    q.z1 = 80; q.z2 = 80; q.addendum_coef = 1.4;
    ok(geom_compute(&q, &g, &e) == SD_EGEOM && strstr(e.msg, "contact ratio") != NULL,
       "80/80 with ha* = 1.4 has eps_m > 2: %s", e.msg);
    q = p;
    q.alpha = 35 * M_PI / 180; q.addendum_coef = 0.5;
    ok(geom_compute(&q, &g, &e) == SD_EGEOM && strstr(e.msg, "contact ratio") != NULL,
       "35 deg with ha* = 0.5 has eps_m < 1: %s", e.msg);
    q = p;
    q.addendum_coef = 1.5; q.z1 = 13;
    ok(geom_compute(&q, &g, &e) == SD_EGEOM, "ha* = 1.5 on 13 teeth refused: %s", e.msg);
    q = p;
    q.tip_mode = SD_TIP_VALUE; q.tip_radius = 0.5;
    ok(geom_compute(&q, &g, &e) == SD_EGEOM && strstr(e.msg, "tip_radius") != NULL,
       "oversized tip radius refused: %s", e.msg);
    q = p;
    q.backside_phase = SD_BSPHASE_ZERO;
    /* backside_phase is the model's choice (model_build zeroes the offset,
     * test-model checks it): the geometry gives the derived offset always. */
    ok(geom_compute(&q, &g, &e) == SD_OK && fabs(g.dphi_k - 0.47412) < 1e-5,
       "backside_phase zero: the geometry keeps the derived offset");
    return tap_done();
}
