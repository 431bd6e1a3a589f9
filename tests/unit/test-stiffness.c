/* test-stiffness.c - potential-energy mesh stiffness against MODEL.md 2.8. */
#include <config.h>
#include <math.h>
#include <string.h>
#include "core/stiffness.h"
#include "core/mesh.h"
#include "core/pcurve.h"
#include "tap.h"

/*
 * Tolerances.  MODEL.md 2.8 quotes 3 significant digits: rounding alone
 * leaves up to 0.13 % at these mantissas, and the page's own numerics (it
 * notes that sample means move by ~1e-3 with the table size) add about as
 * much, so 3-digit values are checked to 0.5 % (R3) and 2-digit values to
 * 3 % (R2).  A wrong or missing term (root section, Sainsot, Hertz) moves
 * the stiffness by 5 % or more, far outside either.  The 4-digit values of
 * 5.5 are checked to 2e-4.
 */
#define R3 5e-3
#define R2 3e-2
#define R4 2e-4

static sd_params p;
static geom_pair g;
static sd_err e;

/* Extremes of the total stiffness over a zone on a grid of n + 1 points. */
static void
zone_range(const stiff_model *m, int side, int zone, int coupled, int n, double *lo,
           double *hi, double *maxstep)
{
    double phis = g.eps_m - 1.0;
    double a = zone == PC_DOUBLE ? 0.0 : phis, b = zone == PC_DOUBLE ? phis : 1.0;
    double prev = 0.0;
    *lo = INFINITY;
    *hi = -INFINITY;
    *maxstep = 0.0;
    for (int i = 0; i <= n; i++) {
        stiff_mesh k;
        stiff_mesh_at(m, side, a + (b - a) * i / n, zone, &k, NULL);
        double v = coupled ? k.k_cpl : k.k_unc;
        if (v < *lo)
            *lo = v;
        if (v > *hi)
            *hi = v;
        if (i > 0 && fabs(v - prev) / v > *maxstep)
            *maxstep = fabs(v - prev) / v;
        prev = v;
    }
}

static void
test_components(const stiff_model *m)
{
    stiff_comp c;
    is_rel(m->kh, 7.149e9, R4, "Hertz kh = 7.149e9 N/m (2.4)");
    ok(stiff_components(m, g.s[GEOM_MI], &c, &e) == SD_OK, "components at Mi");
    is_rel(c.kb[0], 3.85e10, R3, "pinion kb at Mi 3.85e10");
    is_rel(c.ks[0], 6.80e9, R3, "pinion ks at Mi 6.80e9");
    is_rel(c.ka[0], 2.1e13, R2, "pinion ka at Mi 2.1e13");
    is_rel(c.kf[0], 2.45e9, R3, "pinion kf at Mi 2.45e9");
    is_rel(c.kb[1], 1.81e9, R3, "gear kb at Mi 1.81e9");
    is_rel(c.ks[1], 2.36e9, R3, "gear ks at Mi 2.36e9");
    is_rel(c.ka[1], 2.7e10, R2, "gear ka at Mi 2.7e10");
    is_rel(c.kf[1], 1.44e9, R3, "gear kf at Mi 1.44e9");
    /* The parts add up as compliances (2.6), exactly up to rounding. */
    double sum = 1.0 / c.kh;
    for (int l = 0; l < 2; l++)
        sum += 1.0 / c.kb[l] + 1.0 / c.ks[l] + 1.0 / c.ka[l] + 1.0 / c.kf[l];
    is_rel(c.c_pair, sum, 1e-13, "c_pair is the sum of the component compliances");
    ok(isfinite(c.kb_r[0]) && c.kb_r[0] > c.kb[0], "root-to-base section present (rf < rb)");

    double k;
    const int pos[4] = {GEOM_MI, GEOM_A, GEOM_C, GEOM_MO};
    const double k4[4] = {4.114e8, 5.807e8, 5.723e8, 3.827e8};
    for (int i = 0; i < 4; i++) {
        stiff_pair(m, g.s[pos[i]], &k, &e);
        is_rel(k, k4[i], R4, "k_pair at %s = %.4g (5.5)", geom_pos_names[pos[i]], k4[i]);
    }
    stiff_pair(m, g.s[GEOM_P], &k, &e);
    is_rel(k, 5.91e8, R3, "k_pair at the pitch point 5.91e8");
}

static void
test_zones(const stiff_model *m)
{
    double lo, hi, step, lo2, hi2, step2;
    zone_range(m, STIFF_DRIVE, PC_SINGLE, 0, 400, &lo, &hi, &step);
    is_rel(lo, 5.73e8, R3, "single zone min 5.73e8");
    is_rel(hi, 5.91e8, R3, "single zone max 5.91e8");
    zone_range(m, STIFF_DRIVE, PC_SINGLE, 1, 400, &lo2, &hi2, &step2);
    ok(lo2 == lo && hi2 == hi, "single zone identical with and without coupling");
    /* Continuity: at 400 steps per zone a smooth k moves < 0.1 % per step,
     * while the zone switches jump by 30 % or more. */
    ok(step < 1e-3, "single zone continuous (max relative step %.2e)", step);

    zone_range(m, STIFF_DRIVE, PC_DOUBLE, 0, 400, &lo, &hi, &step);
    is_rel(hi, 1.016e9, 1e-3, "double zone uncoupled max 1.016e9");
    ok(step < 1e-3, "double zone uncoupled continuous (max step %.2e)", step);
    zone_range(m, STIFF_DRIVE, PC_DOUBLE, 1, 400, &lo2, &hi2, &step2);
    is_rel(lo2, 6.68e8, R3, "double zone coupled min 6.68e8");
    is_rel(hi2, 6.82e8, R3, "double zone coupled max 6.82e8");
    ok(step2 < 1e-3, "double zone coupled continuous (max step %.2e)", step2);

    stiff_mesh k0, ks;
    stiff_mesh_at(m, STIFF_DRIVE, 0.0, PC_DOUBLE, &k0, &e);
    is_rel(k0.k_cpl, 6.74e8, R3, "coupled at Mi 6.74e8");
    stiff_mesh_at(m, STIFF_DRIVE, g.eps_m - 1.0, PC_DOUBLE, &ks, &e);
    is_rel(ks.k_cpl, 6.68e8, R3, "coupled at A- 6.68e8 (the minimum)");

    /* Coupled below uncoupled at every double-zone point. */
    int below = 1;
    for (int i = 0; i <= 200; i++) {
        stiff_mesh k;
        stiff_mesh_at(m, STIFF_DRIVE, (g.eps_m - 1.0) * i / 200.0, PC_DOUBLE, &k, NULL);
        below &= k.k_cpl < k.k_unc;
    }
    ok(below, "coupled double zone below the uncoupled one everywhere");

    /* The switches are sharp: both one-sided limits differ by > 30 %. */
    stiff_mesh a, b;
    stiff_mesh_at(m, STIFF_DRIVE, 1.0, PC_SINGLE, &a, &e);
    stiff_mesh_at(m, STIFF_DRIVE, 0.0, PC_DOUBLE, &b, &e);
    ok(b.k_unc / a.k_unc > 1.3, "jump at phi = 0 (uncoupled x%.3f)", b.k_unc / a.k_unc);
    stiff_mesh_at(m, STIFF_DRIVE, g.eps_m - 1.0, PC_SINGLE, &a, &e);
    ok(ks.k_unc / a.k_unc > 1.3, "jump at phi = eps_m - 1 (uncoupled x%.3f)",
       ks.k_unc / a.k_unc);

    double mu, mc;
    stiff_mean(m, STIFF_DRIVE, 0.0, &mu, &e);
    stiff_mean(m, STIFF_DRIVE, -1.0, &mc, &e);
    is_rel(mu, 8.34e8, R3, "mean over a period, uncoupled 8.34e8");
    is_rel(mc, 6.41e8, R3, "mean over a period, coupled 6.41e8");
}

static void
test_quadrature(stiff_model *m)
{
    /* 64-node Gauss-Legendre against adaptive Gauss-Kronrod at 1e-13: the
     * integrands are smooth, so both agree to ~1e-12; 1e-10 leaves room. */
    double worst = 0.0;
    for (int i = 0; i <= 10; i++) {
        double s = g.s[GEOM_MI] + (g.s[GEOM_MO] - g.s[GEOM_MI]) * i / 10.0;
        double kg, kq;
        m->quad = STIFF_QUAD_GL;
        stiff_pair(m, s, &kg, &e);
        m->quad = STIFF_QUAD_QAG;
        stiff_pair(m, s, &kq, &e);
        if (fabs(kg - kq) / kq > worst)
            worst = fabs(kg - kq) / kq;
    }
    m->quad = STIFF_QUAD_GL;
    ok(worst < 1e-10, "Gauss-Legendre = adaptive quadrature (worst %.2e)", worst);
}

static void
test_back(const stiff_model *m)
{
    /* MODEL.md 6.3: k_k(phi_k) = k_d(eps_m - 1 - phi_k) in the double zone,
     * k_d(eps_m - phi_k) in the single zone (left limits on the jumps).
     * The same positions reached by two roundings: 1e-10. */
    double phis = g.eps_m - 1.0, worst = 0.0;
    for (int i = 0; i <= 20; i++) {
        stiff_mesh kb, kd;
        double f = phis * i / 20.0;
        stiff_mesh_at(m, STIFF_BACK, f, PC_DOUBLE, &kb, NULL);
        stiff_mesh_at(m, STIFF_DRIVE, phis - f, PC_DOUBLE, &kd, NULL);
        worst = tap_worst(worst, fabs(kb.k_cpl - kd.k_cpl) / kd.k_cpl);
        f = phis + (1.0 - phis) * i / 20.0;
        stiff_mesh_at(m, STIFF_BACK, f, PC_SINGLE, &kb, NULL);
        stiff_mesh_at(m, STIFF_DRIVE, g.eps_m - f, PC_SINGLE, &kd, NULL);
        worst = tap_worst(worst, fabs(kb.k_cpl - kd.k_cpl) / kd.k_cpl);
    }
    ok(worst < 1e-10, "back side mirrors the drive side (worst %.2e)", worst);
    stiff_mesh k;
    stiff_mesh_at(m, STIFF_BACK, 0.0, PC_DOUBLE, &k, &e);
    is_rel(k.s[0], g.s[GEOM_MO], 1e-15, "back pair 1 enters at s_Mo");
    is_rel(k.s[1], g.s[GEOM_A], 1e-12, "back pair 2 at s_Mo - pb = s_A");
}

static void
test_tables(void)
{
    mesh_tables t;
    stiff_model m;
    mesh_tables_init(&t);
    ok(mesh_build_stiffness(&p, &g, &t, &e) == SD_OK && t.have_stiffness, "stiffness tables");
    stiff_init(&m, &p, &g, &e);
    double kav;
    stiff_mean(&m, STIFF_DRIVE, -1.0, &kav, &e);
    is_rel(t.k_av, kav, 1e-15, "k_av is the Gauss-Legendre mean");
    is_rel(t.m_e, 3.85523e-5, 1e-6, "m_e = 3.85523e-5 kg (5.2)");
    is_rel(t.omega_n, 4.08e6, R3, "omega_n about 4.08e6 rad/s (6.1)");
    /* The table is a spline whose exact integral (pcurve_mean, with the
     * spline's correction to the trapezoid sum) is the Gauss-Legendre mean
     * to rounding: measured 1.1e-14.  (The tolerance was 1e-4, from the
     * days of a linear table, and let a mean without the correction, off by
     * 2.3e-7, pass.) */
    is_rel(pcurve_mean(&t.drive.k), t.k_av, 1e-12, "table mean equals k_av");
    size_t n1 = t.drive.k.n1;
    ok(t.drive.k.n1 + t.drive.k.n2 >= (size_t)p.table_size, "at least table_size nodes");
    stiff_mesh a, b;
    stiff_mesh_at(&m, STIFF_DRIVE, g.eps_m - 1.0, PC_DOUBLE, &a, &e);
    stiff_mesh_at(&m, STIFF_DRIVE, g.eps_m - 1.0, PC_SINGLE, &b, &e);
    ok(t.drive.k.v[n1 - 1] == a.k_cpl && t.drive.k.v[n1] == b.k_cpl,
       "both limits at phi = eps_m - 1 are nodes");
    ok(pcurve_eval_zone(&t.drive.k, PC_DOUBLE, g.eps_m - 1.0) == a.k_cpl
       && pcurve_eval_zone(&t.drive.k, PC_SINGLE, g.eps_m - 1.0) == b.k_cpl,
       "zone evaluation returns the one-sided limits");
    ok(t.drive.kp2.v[n1] == 0.0 && t.drive.kp2.v[0] > 0.0, "pair 2 only in the double zone");
    stiff_mesh_at(&m, STIFF_BACK, 0.3, PC_DOUBLE, &a, &e);
    /* A cubic spline on the table's nodes: error O(h^4), about 1e-11 at
     * 500 nodes; measured 7.8e-14 at this phase (was checked to 1e-4). */
    is_rel(pcurve_eval(&t.back.k, 0.3), a.k_cpl, 1e-10, "back table interpolates k_k");

    /* Failure leaves the tables as they were. */
    sd_params q = p;
    double k0 = t.drive.k.v[0];
    q.hub_ratio = 0.0;
    ok(mesh_build_stiffness(&q, &g, &t, &e) == SD_EINVAL && t.drive.k.v[0] == k0,
       "bad hub_ratio refused, tables intact: %s", e.msg);
    q = p;
    q.table_size = 3;
    ok(mesh_build_stiffness(&q, &g, &t, &e) == SD_EINVAL, "tiny table refused: %s", e.msg);
    stiff_free(&m);
    mesh_tables_free(&t);
    ok(t.drive.k.v == NULL && !t.have_stiffness, "tables freed");
}

static void
test_variants(void)
{
    sd_params q = p;
    geom_pair gq;
    stiff_model m;
    double k, mu, mc;

    /* MODEL.md 2.8 sensitivity to r_int (2-digit values). */
    q.hub_ratio = 0.3;
    stiff_init(&m, &q, &g, &e);
    stiff_pair(&m, g.s[GEOM_MI], &k, &e);
    is_rel(k, 3.55e8, R3, "r_int = 0.3 rf: k_pair(Mi) 3.55e8");
    stiff_mean(&m, STIFF_DRIVE, 0.0, &mu, &e);
    stiff_mean(&m, STIFF_DRIVE, 1.0, &mc, &e);
    is_rel(mu, 6.9e8, R2, "r_int = 0.3 rf: mean uncoupled 6.9e8");
    is_rel(mc, 5.1e8, R2, "r_int = 0.3 rf: mean coupled 5.1e8");
    stiff_free(&m);

    /* kappa = 0 is the classical sum. */
    q = p;
    q.coupling = 0.0;
    stiff_init(&m, &q, &g, &e);
    stiff_mesh km;
    stiff_mesh_at(&m, STIFF_DRIVE, 0.2, PC_DOUBLE, &km, &e);
    ok(km.k_cpl == km.k_unc && km.c12 == 0.0, "kappa = 0: coupled = uncoupled");
    stiff_free(&m);

    /* Roots above the base circle (z >= 42): alpha3 replaces alpha2 and
     * the root-to-base section is omitted. */
    q = p;
    q.z1 = 45;
    q.z2 = 60;
    ok(geom_compute(&q, &gq, &e) == SD_OK && gq.root_above_base[0] && gq.root_above_base[1],
       "45/60 teeth: both roots above the base circle");
    ok(stiff_init(&m, &q, &gq, &e) == SD_OK, "model for 45/60");
    ok(m.hr[0] == 0.0 && m.alpha_up[0] < gq.alpha2[0], "alpha3 < alpha2, no root section");
    stiff_comp c;
    int st = stiff_components(&m, gq.s[GEOM_MI], &c, &e);
    ok(st == SD_OK && c.k_pair > 1e8 && c.k_pair < 1e9 && isinf(c.kb_r[0]),
       "45/60 k_pair(Mi) = %.4g N/m, no root part", c.k_pair);
    double lo = INFINITY, hi = 0.0, step = 0.0, prev = 0.0;
    for (int i = 0; i <= 200; i++) {
        stiff_mesh kk;
        stiff_mesh_at(&m, STIFF_DRIVE, (gq.eps_m - 1.0) + (2.0 - gq.eps_m) * i / 200.0,
                      PC_SINGLE, &kk, NULL);
        lo = fmin(lo, kk.k_unc);
        hi = fmax(hi, kk.k_unc);
        if (i > 0)
            step = tap_worst(step, fabs(kk.k_unc - prev) / kk.k_unc);
        prev = kk.k_unc;
    }
    ok(step < 2e-3 && lo > 0.0, "45/60 single zone smooth and positive");
    stiff_free(&m);
}

static void
test_errors(void)
{
    sd_params q = p;
    stiff_model m;
    q.hub_ratio = 1.0;
    ok(stiff_init(&m, &q, &g, &e) == SD_EINVAL && strstr(e.msg, "hub_ratio"),
       "hub_ratio 1 refused: %s", e.msg);
    q = p;
    q.E1 = 0.0;
    ok(stiff_init(&m, &q, &g, &e) == SD_EINVAL, "E1 = 0 refused: %s", e.msg);
    q = p;
    q.coupling = 1.5;
    ok(stiff_init(&m, &q, &g, &e) == SD_EINVAL, "coupling 1.5 refused: %s", e.msg);
    stiff_init(&m, &p, &g, &e);
    double k;
    ok(stiff_pair(&m, -1e-3, &k, &e) == SD_EINVAL && strstr(e.msg, "line of action"),
       "position off the line of action: %s", e.msg);
    ok(stiff_pair(&m, g.N1N2 + 1e-3, &k, &e) == SD_EINVAL, "position beyond N2");
    stiff_mesh km;
    ok(stiff_mesh_at(&m, STIFF_DRIVE, 1.5, PC_SINGLE, &km, &e) == SD_EINVAL,
       "phase 1.5 refused: %s", e.msg);
    stiff_free(&m);
    ok(m.gl == NULL && m.ws == NULL, "stiff_free releases the quadrature tables");
    stiff_free(&m);   /* twice: nothing left to free (ASan and valgrind would say) */
    ok(m.gl == NULL && m.ws == NULL, "stiff_free twice is harmless");
}

/*
 * mesh_derive against closed forms on a hand-made pair: rb = 20 and 30 mm,
 * z_p = 20, I = 1e-4 and 2e-4 kg m^2 give m_e = 1/(4 + 4.5) = 2/17 kg;
 * k_av = 1e8 m_e makes w_n = 1e4 rad/s; 3000 r/min and 1000 W give
 * Omega_p = 100 pi rad/s, T_p = 10/pi N m, F = 500/pi N, a mesh period of
 * 1 ms and w_h = 2000 pi rad/s.  Each value is a few roundings of double
 * arithmetic away from its closed form, so 1e-14 relative; a wrong factor
 * (2, pi, the wrong gear's radius or teeth) fails by far more.
 */
static void
test_derived(void)
{
    geom_pair gh;
    mesh_tables t;
    sd_params q;
    mesh_derived d;
    memset(&gh, 0, sizeof gh);
    gh.rb[0] = 0.02;
    gh.rb[1] = 0.03;
    gh.z[0] = 20;
    gh.z[1] = 30;
    mesh_tables_init(&t);
    t.m_e = stiff_m_e(&gh, 1e-4, 2e-4);
    is_rel(t.m_e, 2.0 / 17.0, 1e-15, "m_e = 2/17 kg for the hand-made pair");
    t.k_av = 1e8 * t.m_e;
    t.omega_n = sqrt(t.k_av / t.m_e);
    params_default(&q);
    q.speed = 3000.0;
    q.power = 1000.0;
    q.omega = 0.2 * M_PI;
    q.xi = 0.1;
    q.Fm = 0.5;
    q.eps = 0.25;
    q.backlash_mode = SD_BACKLASH_VALUE;
    q.backlash = 40e-6;
    mesh_derive(&q, &gh, &t, &d);
    is_rel(d.m_e, 2.0 / 17.0, 1e-14, "derived m_e");
    is_rel(d.omega_n, 1e4, 1e-14, "derived w_n = sqrt(k_av/m_e)");
    is_rel(d.torque, 10.0 / M_PI, 1e-14, "T_p = P/Omega_p = 10/pi N m");
    is_rel(d.force, 500.0 / M_PI, 1e-14, "F = T_p/rb_p = 500/pi N");
    is_rel(d.T, 1e-3, 1e-14, "mesh period 60/(n_p z_p) = 1 ms");
    is_rel(d.w_h, 2000.0 * M_PI, 1e-14, "w_h = z_p Omega_p = 2000 pi rad/s");
    is_rel(d.w_h * d.T, 2.0 * M_PI, 1e-14, "w_h T = 2 pi");
    is_rel(d.omega_here, 0.2 * M_PI, 1e-14, "omega at this speed = w_h/w_n = 0.2 pi");
    is_rel(d.speed_of_omega, 3000.0, 1e-14, "omega = 0.2 pi means 3000 r/min");
    is_rel(d.C, 4000.0 / 17.0, 1e-14, "C = 2 m_e w_n xi = 4000/17 N s/m");
    ok(d.have_backlash, "backlash given");
    is_rel(d.D_c, 20e-6, 1e-14, "D_c = backlash/2");
    is_rel(d.F_m, 2000.0 / 17.0, 1e-14, "F_m = Fm k_av D_c = 2000/17 N");
    is_rel(d.Fm_here, 17.0 / (8.0 * M_PI), 1e-14, "Fm at this power = F/(k_av D_c) = 17/(8 pi)");
    is_rel(d.e_a, 5e-6, 1e-14, "e_a = eps D_c = 5 um");
    q.backlash_mode = SD_BACKLASH_UNSET;
    mesh_derive(&q, &gh, &t, &d);
    ok(!d.have_backlash && isnan(d.D_c) && isnan(d.F_m) && isnan(d.Fm_here) && isnan(d.e_a),
       "backlash unset: no dimensional Fm, eps, D");

    /* The reference pair: the tables' m_e is stiff_m_e's, and the damping
     * is 2 xi sqrt(k_av m_e) (w_n = sqrt(k_av/m_e)); both a rounding apart. */
    mesh_tables_init(&t);
    ok(mesh_build_stiffness(&p, &g, &t, &e) == SD_OK, "reference tables");
    mesh_derive(&p, &g, &t, &d);
    is_rel(d.m_e, stiff_m_e(&g, p.I1, p.I2), 1e-15, "reference: m_e from the inertias");
    is_rel(d.C, 2.0 * p.xi * sqrt(t.k_av * t.m_e), 1e-14, "reference: C = 2 xi sqrt(k_av m_e)");
    mesh_tables_free(&t);
}

int
main(void)
{
    stiff_model m;
    gsl_set_error_handler_off();
    params_default(&p);
    ok(geom_compute(&p, &g, &e) == SD_OK, "reference pair");
    ok(stiff_init(&m, &p, &g, &e) == SD_OK, "stiffness model");
    is_rel(stiff_m_e(&g, p.I1, p.I2), 3.85523e-5, 1e-6, "m_e from the inertias");
    test_components(&m);
    test_zones(&m);
    test_quadrature(&m);
    test_back(&m);
    stiff_free(&m);
    test_tables();
    test_variants();
    test_errors();
    test_derived();
    return tap_done();
}
