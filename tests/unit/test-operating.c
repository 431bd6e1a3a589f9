/* test-operating.c - the operating point in the model's variables
 * (MODEL.md 6.7) and the solid-blank inertias (5.2), against values worked
 * out by hand for the reference pair, and their round trips. */
#include <config.h>
#include <math.h>
#include <string.h>
#include "core/operating.h"
#include "core/pipeline.h"
#include "tap.h"

static int
rel(double a, double b, double tol)
{
    return fabs(a - b) <= tol * fabs(b);
}

int
main(void)
{
    sd_params p;
    sd_pipeline pl;
    sd_err e;
    params_default(&p);
    pipe_init(&pl);
    if (pipe_update(&pl, &p, &e) != SD_OK) {
        printf("Bail out! %s\n", e.msg);
        return 1;
    }
    const geom_pair *g = &pl.geom;
    const mesh_tables *t = &pl.mesh;

    /* By hand: rb_p = (m z1/2) cos(20 deg) = 0.0525 m x 0.93969262078590838. */
    const double rb = 0.0525 * cos(20.0 * M_PI / 180.0);
    ok(rel(g->rb[0], rb, 1e-15), "rb_p = %.15g m (by hand %.15g)", g->rb[0], rb);
    /* omega = z1 (2 pi n/60)/w_n: 1000 rpm is 2199.1148575128552 rad/s of
     * mesh frequency. */
    const double wh = 21.0 * 2.0 * M_PI * 1000.0 / 60.0;
    ok(rel(wh, 2199.1148575128552, 1e-15), "w_h at 1000 rpm: %.17g rad/s", wh);
    double om = op_omega_of_speed(g, t->omega_n, 1000.0);
    ok(rel(om, wh / t->omega_n, 1e-12), "omega at 1000 rpm = w_h/w_n = %.10g", om);
    ok(rel(op_speed_of_omega(g, t->omega_n, om), 1000.0, 1e-14),
       "speed of that omega: 1000 rpm again");
    ok(rel(op_speed_of_omega(g, t->omega_n, 1.2), 1.2 * t->omega_n * 60.0 / (2.0 * M_PI * 21.0),
           1e-12),
       "speed meant by omega 1.2: %.8g rpm", op_speed_of_omega(g, t->omega_n, 1.2));
    /* Fm = T/(rb k_av D_c): 100 N m over 40 um of half backlash. */
    const double D_c = 40e-6;
    double Fm = op_Fm_of_torque(g, t->k_av, D_c, 100.0);
    ok(rel(Fm, 100.0 / rb / (t->k_av * D_c), 1e-12), "Fm of 100 N m, D_c 40 um: %.10g", Fm);
    ok(rel(op_torque_of_Fm(g, t->k_av, D_c, Fm), 100.0, 1e-14), "and back: 100 N m");
    /* The default operating point: 800 W at 1000 rpm is 7.639437268410976 N m. */
    ok(rel(op_torque(&p), 800.0 / (2.0 * M_PI * 1000.0 / 60.0), 1e-15)
       && rel(op_torque(&p), 7.639437268410976, 1e-14), "torque derived: P/Omega = %.15g N m",
       op_torque(&p));

    /* op_resolve: dimensionless leaves everything; operating needs a backlash. */
    sd_params q = p;
    ok(op_resolve(&q, g, t, &e) == SD_OK && memcmp(&q, &p, sizeof q) == 0,
       "mapping dimensionless: nothing changes");
    q.mapping = SD_MAP_OPERATING;
    ok(op_resolve(&q, g, t, &e) == SD_EPOINT && strstr(e.msg, "needs a backlash") != NULL
       && q.omega == p.omega, "mapping operating without backlash: refused, nothing changes");
    /* The reference pair's own inertias make 1000 rpm omega 5.4e-4: below
     * the parameter's range, refused by name. */
    q.backlash_mode = SD_BACKLASH_VALUE;
    q.backlash = 80e-6;
    ok(op_resolve(&q, g, t, &e) == SD_EPOINT && strstr(e.msg, "speed 1000 rpm gives omega") != NULL,
       "1000 rpm on the paper's inertias: omega out of range, named (%s)", e.msg);
    q.speed = 2e6;
    q.torque_mode = SD_TORQUE_VALUE;
    q.torque = 50.0;
    q.ste_mode = SD_STE_VALUE;
    q.ste = 8e-6;
    sd_params r = q;
    ok(op_resolve(&r, g, t, &e) == SD_OK, "2e6 rpm, 50 N m, ste 8 um, backlash 80 um: resolved");
    ok(rel(r.omega, 21.0 * 2.0 * M_PI * 2e6 / 60.0 / t->omega_n, 1e-12)
       && rel(r.Fm, 50.0 / rb / (t->k_av * 40e-6), 1e-12) && rel(r.eps, 0.2, 1e-14),
       "omega %.10g, Fm %.10g, eps %.10g as the relations give", r.omega, r.Fm, r.eps);
    r.ste_mode = SD_STE_UNSET;
    r.eps = 0.12;
    ok(op_resolve(&r, g, t, &e) == SD_OK && r.eps == 0.12, "without ste, eps stays as set");
    ok(op_follows(&q, params_lookup("omega", NULL)) && op_follows(&q, params_lookup("Fm", NULL))
       && op_follows(&q, params_lookup("eps", NULL)) && !op_follows(&r, params_lookup("eps", NULL))
       && !op_follows(&p, params_lookup("omega", NULL)),
       "what follows: omega, Fm, and eps with ste given, under mapping operating only");
    /* Forces: pbar k_av D_c, K_v = pbar/Fm. */
    ok(rel(op_force_N(&r, t, 0.5), 0.5 * t->k_av * 40e-6, 1e-15) && rel(op_kv(&r, 2.0 * r.Fm), 2.0, 1e-15),
       "peak force in N and K_v");
    /* Real time: the forcing frequency of omega is the mesh frequency z1 n/60
     * (21 teeth at 2e6 rpm: 7e5 Hz); 3 impacts a period are 3 f_h per s. */
    ok(rel(op_hz(t, r.omega), 21.0 * 2e6 / 60.0, 1e-12)
       && rel(op_rate_per_s(&r, t, 3.0), 3.0 * 21.0 * 2e6 / 60.0, 1e-12),
       "omega in Hz is the mesh frequency z1 n/60 (%.12g), rates per s", op_hz(t, r.omega));
    /* Mesh damping C: the model's term c_xi xi x' is C x' over m_e D_c w_n^2,
     * so xi = C/(c_xi m_e w_n), for either convention; out of range named. */
    sd_params c = q;
    c.cmesh_mode = SD_CMESH_VALUE;
    c.cmesh = 1000.0;
    int crc = op_resolve(&c, g, t, &e);
    ok(crc == SD_OK && rel(c.xi, 1000.0 / (t->m_e * t->omega_n), 1e-14)
       && op_follows(&c, params_lookup("xi", NULL)) && !op_follows(&q, params_lookup("xi", NULL)),
       "mesh_damping 1000 N s/m, c_xi 1: xi = C/(m_e w_n) = %.10g, and xi follows (%s)", c.xi,
       crc == SD_OK ? "resolved" : e.msg);
    c = q;
    c.cmesh_mode = SD_CMESH_VALUE;
    c.cmesh = 2000.0;
    c.xi_factor = 2;
    ok(op_resolve(&c, g, t, &e) == SD_OK && rel(c.xi, 1000.0 / (t->m_e * t->omega_n), 1e-14),
       "c_xi 2, 2000 N s/m: xi = C/(2 m_e w_n), the textbook ratio, the same xi");
    c.cmesh = 1e9;
    const double xi_was = c.xi;
    ok(op_resolve(&c, g, t, &e) == SD_EPOINT && strstr(e.msg, "mesh_damping 1e+09 N s/m gives xi")
       && c.xi == xi_was, "a C whose xi is out of range: refused, named, p unchanged (%s)", e.msg);
    ok(strcmp(op_input_of(params_lookup("xi", NULL)), "mesh_damping") == 0,
       "what to set instead of xi: mesh_damping");
    ok(strcmp(op_input_of(params_lookup("omega", NULL)), "speed") == 0
       && strcmp(op_input_of(params_lookup("Fm", NULL)), "torque or power") == 0
       && strcmp(op_input_of(params_lookup("eps", NULL)), "static_te") == 0,
       "what to set instead of what follows: speed, torque or power, static_te");

    /* Solid blanks: I = pi rho B (r^4 - r_int^4)/2, r the pitch radius,
     * r_int = hub_ratio r_f (r_f = r - 1.25 m). Pinion: r 52.5 mm,
     * r_f 46.25 mm, B 50 mm. */
    sd_params s = p;
    s.inertia = SD_INERTIA_SOLID;
    double I[2];
    stiff_inertia(&s, g, I);
    const double r1 = 0.0525, ri1 = 0.5 * 0.04625;
    const double I1 = 0.5 * M_PI * 7850.0 * 0.05 * (pow(r1, 4) - pow(ri1, 4));
    const double r2 = 0.065, ri2 = 0.5 * (0.065 - 0.00625);
    const double I2 = 0.5 * M_PI * 7850.0 * 0.045 * (pow(r2, 4) - pow(ri2, 4));
    ok(rel(I[0], I1, 1e-12) && rel(I[1], I2, 1e-12),
       "solid blanks: I1 %.6g, I2 %.6g kg m^2 (by hand %.6g, %.6g)", I[0], I[1], I1, I2);
    ok(rel(I[0], 4.5e-3, 0.05), "the pinion's about 2e4 times the paper's 0.21 kg mm^2 (%.3g)",
       I[0] / 0.21e-6);
    stiff_inertia(&p, g, I);
    ok(I[0] == p.I1 && I[1] == p.I2, "inertia given: I1, I2 as set");
    /* The tables follow: m_e of the solid blanks, w_n = sqrt(k_av/m_e). */
    if (pipe_update(&pl, &s, &e) != SD_OK) {
        printf("Bail out! %s\n", e.msg);
        return 1;
    }
    stiff_inertia(&s, g, I);
    double me = 1.0 / (g->rb[0] * g->rb[0] / I[0] + g->rb[1] * g->rb[1] / I[1]);
    ok(rel(t->m_e, me, 1e-14) && rel(t->omega_n, sqrt(t->k_av / me), 1e-14),
       "tables of solid blanks: m_e %.6g kg, w_n %.6g rad/s", t->m_e, t->omega_n);
    pipe_free(&pl);
    return tap_done();
}
