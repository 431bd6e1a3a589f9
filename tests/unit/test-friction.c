/* test-friction.c - Xu et al. friction and the factors of h (MODEL.md 4, 6.2). */
#include <config.h>
#include <math.h>
#include <string.h>
#include "core/friction.h"
#include "core/loadshare.h"
#include "core/mesh.h"
#include "core/pcurve.h"
#include "tap.h"

static sd_params p;
static geom_pair g;
static fric_op op;
static sd_err e;

static double
mu_at(int pos, double L)
{
    fric_point f;
    fric_eval(&op, STIFF_DRIVE, g.s[pos], L, &f, &e);
    return f.mu;
}

static void
test_values(void)
{
    /* MODEL.md 4.2 quotes 2 significant digits (3 for 0.0115).  The check is
     * one unit in the last quoted digit: rounding of the page's values plus
     * the rounding of its intermediate numbers. */
    is_abs(mu_at(GEOM_MI, 1.0 / 3.0), 0.034, 0.001, "mu(Mi+) = 0.034");
    is_abs(mu_at(GEOM_A, 2.0 / 3.0), 0.0096, 0.0001, "mu(A-) = 0.0096");
    is_abs(mu_at(GEOM_A, 1.0), 0.0115, 0.0001, "mu(A+) = 0.0115");
    ok(mu_at(GEOM_P, 1.0) < 1e-12, "mu(P) = 0 (%.2e)", mu_at(GEOM_P, 1.0));
    is_abs(mu_at(GEOM_C, 1.0), 0.0093, 0.0001, "mu(C-) = 0.0093");
    is_abs(mu_at(GEOM_C, 2.0 / 3.0), 0.0078, 0.0001, "mu(C+) = 0.0078");
    is_abs(mu_at(GEOM_MO, 1.0 / 3.0), 0.022, 0.001, "mu(Mo-) = 0.022");
    ok(mu_at(GEOM_MI, 1.0 / 3.0) > mu_at(GEOM_MO, 1.0 / 3.0), "mu(Mi) > mu(Mo)");

    /* The operating point and the 4.1 constants (quoted to 5 digits). */
    is_rel(op.F, 154.85, 1e-4, "F = W/(Omega_p rb_p) = 154.85 N at 1000 r/min, 800 W");
    is_rel(op.Estar, 1.0114e11, 1e-4, "E* = 1.0114e11 Pa");
    fric_point f;
    fric_eval(&op, STIFF_DRIVE, g.s[GEOM_A], 1.0, &f, &e);
    ok(f.Ph > 0.07e9 && f.Ph < 0.11e9, "Ph in 0.07..0.11 GPa (%.4g GPa)", f.Ph * 1e-9);
    ok(f.SR < 0.0 && f.sigma == -1.0, "approach: SR < 0, sigma = -1");
    is_rel(f.R, f.rho[0] * f.rho[1] / (f.rho[0] + f.rho[1]), 1e-15, "R = rho_p rho_g/sum");
    is_rel(f.Ve, 0.5 * (f.u[0] + f.u[1]), 1e-15, "Ve");
    fric_eval(&op, STIFF_DRIVE, g.s[GEOM_C], 1.0, &f, &e);
    ok(f.SR > 0.0 && f.sigma == 1.0, "recess: SR > 0, sigma = +1");
    ok(fric_xu(0.1, 0.0, 2.0, 30.0, 0.01, 0.4) == 0.0, "Xu's law is 0 at SR = 0");
    /* Xu's formula by hand for one point: Ph 0.1 GPa, SR 0.5, Ve 2, 30 cP,
     * R 0.01 m, S 0.4 um (an independent re-evaluation of the printed
     * formula; 1e-12 is rounding). */
    const double *b = fric_xu_b;
    double x = 0.5 * 0.1 * log10(30.0);
    double want = exp(b[0] + b[3] * x + b[4] * exp(-x) + b[8] * exp(0.4)) * pow(0.1, b[1])
                  * pow(0.5, b[2]) * pow(2.0, b[5]) * pow(30.0, b[6]) * pow(0.01, b[7]);
    is_rel(fric_xu(0.1, -0.5, 2.0, 30.0, 0.01, 0.4), want, 1e-12, "Xu's formula, |SR|");
}

static void
test_lambda(void)
{
    double worst = 0.0;
    for (int i = 0; i <= 10; i++) {
        double s = g.s[GEOM_MI] + (g.s[GEOM_MO] - g.s[GEOM_MI]) * i / 10.0;
        worst = tap_worst(worst, fabs(fric_lambda(&g, p.I1, p.I2, s) - tan(g.alpha0)));
    }
    ok(worst < 1e-12, "Lambda = tan(alpha0) = 0.36397 along the path (%.1e)", worst);
    double a = fric_lambda(&g, 2.0 * p.I1, p.I2, g.s[GEOM_MI]);
    double b = fric_lambda(&g, 2.0 * p.I1, p.I2, g.s[GEOM_MO]);
    ok(fabs(a - b) > 1e-3, "with I_p/rb_p != I_g/rb_g Lambda varies (%.4f .. %.4f)", a, b);
}

static void
test_factors(void)
{
    fric_point d, k;
    fric_eval(&op, STIFF_DRIVE, g.s[GEOM_MI], 1.0 / 3.0, &d, &e);
    fric_eval(&op, STIFF_BACK, g.s[GEOM_MI], 1.0 / 3.0, &k, &e);
    is_rel(d.factor, 1.0 + d.mu * d.sigma * d.Lambda, 1e-15, "drive factor 1 + mu sigma Lambda");
    is_rel(k.factor, 1.0 - k.mu * k.sigma * k.Lambda, 1e-15, "back factor 1 - mu sigma Lambda");
    ok(d.factor < 1.0 && k.factor > 1.0, "approach: drive factor < 1, back factor > 1");
    ok(fabs(d.factor - 1.0) < 0.02, "factors are about 1 +- 0.01 (%.4f)", d.factor);

    sd_params q = p;
    fric_op off;
    q.friction = SD_OFF;
    fric_op_init(&off, &q, &g, &e);
    fric_eval(&off, STIFF_DRIVE, g.s[GEOM_MI], 1.0 / 3.0, &d, &e);
    ok(d.mu == 0.0 && d.factor == 1.0 && d.SR < 0.0, "friction off: mu 0, factor 1");
}

static void
test_tables(void)
{
    mesh_tables t;
    mesh_tables_init(&t);
    ok(mesh_build_contact(&p, &g, &t, &e) == SD_OK && t.have_contact, "contact tables");
    const mesh_side *d = &t.drive;
    size_t n1 = d->mu1.n1, n = n1 + d->mu1.n2;
    double phis = g.eps_m - 1.0;
    /* Jumps at t_A (pair 1 at phi_s: L 2/3 -> 1) and t_C (the pair at s_C:
     * pair 1 at phi = 1- with L = 1 becomes pair 2 at phi = 0+ with 2/3). */
    double muA0 = pcurve_eval_zone(&d->mu1, PC_DOUBLE, phis);
    double muA1 = pcurve_eval_zone(&d->mu1, PC_SINGLE, phis);
    double muC0 = pcurve_eval_zone(&d->mu1, PC_SINGLE, 1.0);
    double muC1 = pcurve_eval_zone(&d->mu2, PC_DOUBLE, 0.0);
    ok(muA1 > muA0 * 1.1, "jump up at t_A: %.5f -> %.5f", muA0, muA1);
    ok(muC1 < muC0 / 1.1, "jump down at t_C: %.5f -> %.5f", muC0, muC1);
    is_abs(muA0, 0.0096, 0.0001, "table mu(A-)");
    is_abs(muC1, 0.0078, 0.0001, "table mu(C+)");
    ok(d->mu1.v[0] > d->mu2.v[n1 - 1], "table: mu(Mi+) > mu(Mo-)");
    ok(d->mu2.v[n1] == 0.0 && d->f2.v[n1] == 0.0 && d->sig2.v[n - 1] == 0.0,
       "pair 2 curves are 0 in the single zone");
    double worst = 0.0;
    for (size_t i = 0; i < n; i++)
        worst = tap_worst(worst, fabs(d->h.v[i] - (d->L1.v[i] * d->f1.v[i]
                                              + d->L2.v[i] * d->f2.v[i])));
    ok(worst < 1e-15, "h = L1 f1 + L2 f2 on every node");
    is_rel(t.Lambda, tan(g.alpha0), 1e-12, "mesh Lambda = tan(alpha0)");
    /* Sliding sign flips where pair 1 passes the pitch point. */
    double fp = mesh_pitch_phase(&g, MESH_DRIVE), fk = mesh_pitch_phase(&g, MESH_BACK);
    is_abs(fp, 0.81045, 1e-5, "drive pitch phase 0.81045 (1.5)");
    is_abs(fk, 0.78457, 1e-5, "back pitch phase 0.78457 (6.3)");
    ok(pcurve_eval(&d->sig1, fp - 0.01) == -1.0 && pcurve_eval(&d->sig1, fp + 0.01) == 1.0,
       "drive sigma -1 -> +1 at the pitch point");
    ok(pcurve_eval(&t.back.sig1, 0.0) == 1.0 && pcurve_eval(&t.back.sig1, fk - 0.01) == 1.0
       && pcurve_eval(&t.back.sig1, fk + 0.01) == -1.0,
       "back sigma +1 at entry, flips at phi_k = 0.78457");

    sd_params q = p;
    q.friction = SD_OFF;
    ok(mesh_build_contact(&q, &g, &t, &e) == SD_OK, "contact tables, friction off");
    worst = 0.0;
    for (size_t i = 0; i < n; i++)
        worst = tap_worst(worst, fabs(t.drive.h.v[i] - 1.0) + fabs(t.back.h.v[i] - 1.0)
                                + t.drive.mu1.v[i]);
    ok(worst < 1e-15, "friction off: mu = 0 and h = 1 (linear law)");
    /* A failed rebuild leaves the curves untouched. */
    q = p;
    q.power = 0.0;
    ok(mesh_build_contact(&q, &g, &t, &e) == SD_EINVAL && t.drive.h.v[0] == 1.0,
       "power 0 refused, tables intact: %s", e.msg);
    mesh_tables_free(&t);
}

static void
test_errors(void)
{
    sd_params q = p;
    fric_op o;
    fric_point f;
    q.speed = 0.0;
    ok(fric_op_init(&o, &q, &g, &e) == SD_EINVAL && strstr(e.msg, "speed"),
       "speed 0: %s", e.msg);
    q = p;
    q.power = -1.0;
    ok(fric_op_init(&o, &q, &g, &e) == SD_EINVAL && strstr(e.msg, "power"),
       "power -1: %s", e.msg);
    q = p;
    q.viscosity = 0.0;
    ok(fric_op_init(&o, &q, &g, &e) == SD_EINVAL, "viscosity 0: %s", e.msg);
    ok(fric_eval(&op, STIFF_DRIVE, -1e-3, 0.5, &f, &e) == SD_EINVAL, "off the LOA: %s",
       e.msg);
    ok(fric_eval(&op, STIFF_DRIVE, g.s[GEOM_P], 1.5, &f, &e) == SD_EINVAL,
       "load share 1.5: %s", e.msg);
}

int
main(void)
{
    gsl_set_error_handler_off();
    params_default(&p);
    geom_compute(&p, &g, &e);
    ok(fric_op_init(&op, &p, &g, &e) == SD_OK, "operating point 1000 r/min, 800 W");
    test_values();
    test_lambda();
    test_factors();
    test_tables();
    test_errors();
    return tap_done();
}
