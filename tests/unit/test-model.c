/* test-model.c - the dimensionless model: waveforms, load sharing, impact
 * constants, the period grid and its time events, the mesh tables. */
#include <config.h>
#include <math.h>
#include <string.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/mesh.h"
#include "core/model.h"
#include "tap.h"

/* Mean of k over one period of side j by the trapezoid rule on each zone
 * (n points per zone, zone ends included: the jumps cost nothing). */
static double
mean_k(const model *m, int side, int n)
{
    double s = 0.0;
    for (int z = 0; z < 2; z++) {
        double a = z == PC_DOUBLE ? 0.0 : m->phi_s, b = z == PC_DOUBLE ? m->phi_s : 1.0;
        double acc = 0.0;
        for (int i = 0; i <= n; i++) {
            double w = (i == 0 || i == n) ? 0.5 : 1.0;
            acc += w * model_k(m, side, z, a + (b - a) * i / n);
        }
        s += acc * (b - a) / n;
    }
    return s;
}

static void
check_grid(const model *m, const char *what)
{
    int bad_join = 0, bad_zone = 0, bad_phase = 0, count[5] = {0, 0, 0, 0, 0};
    double sum = 0.0;
    for (int i = 0; i < m->nivl; i++) {
        const model_ivl *iv = &m->ivl[i];
        sum += iv->h;
        if (i + 1 < m->nivl && fabs(iv->u0 + iv->h - m->ivl[i + 1].u0) > 1e-14 * m->T)
            bad_join++;
        if (!(iv->h > 0.0))
            bad_join++;
        /* The zones hold at the interval midpoint. */
        double um = iv->u0 + 0.5 * iv->h;
        int zd = model_phase(m, MODEL_DRIVE, um) < m->phi_s ? PC_DOUBLE : PC_SINGLE;
        int zk = model_phase(m, MODEL_BACK, um) < m->phi_s ? PC_DOUBLE : PC_SINGLE;
        if (zd != iv->zd || zk != iv->zk)
            bad_zone++;
        /* Each time event sits where its phase is reached (1e-12 of a period). */
        double ue = iv->u0 + iv->h;
        double pd = model_phase(m, MODEL_DRIVE, ue), pk = model_phase(m, MODEL_BACK, ue);
        for (int b = 0; b < 5; b++)
            if (iv->ev & (1u << b))
                count[b]++;
        if ((iv->ev & MODEL_EV_D0) && fmin(pd, 1.0 - pd) > 1e-12)
            bad_phase++;
        if ((iv->ev & MODEL_EV_DS) && fabs(pd - m->phi_s) > 1e-12)
            bad_phase++;
        if ((iv->ev & MODEL_EV_K0) && fmin(pk, 1.0 - pk) > 1e-12)
            bad_phase++;
        if ((iv->ev & MODEL_EV_KS) && fabs(pk - m->phi_s) > 1e-12)
            bad_phase++;
    }
    ok(bad_join == 0, "%s: intervals are contiguous and non-empty", what);
    is_rel(sum, m->T, 1e-13, "%s: intervals add up to the period", what);
    ok(m->ivl[0].u0 == 0.0 && m->ivl[m->nivl - 1].u0 + m->ivl[m->nivl - 1].h == m->T,
       "%s: the grid starts at 0 and ends exactly at T", what);
    ok(bad_zone == 0, "%s: each interval lies in one zone of each side", what);
    ok(bad_phase == 0, "%s: time events at their phases", what);
    ok(count[0] == 1 && count[1] == 1 && count[2] == 1 && count[3] == 1 && count[4] == 1,
       "%s: each time event once per period (%d %d %d %d %d)", what, count[0], count[1],
       count[2], count[3], count[4]);
    ok(m->ivl[m->nivl - 1].ev & MODEL_EV_PERIOD, "%s: the last interval ends the period", what);
    ok(m->nivl >= m->steps && m->nivl <= m->steps + 4, "%s: %d intervals for %d steps", what,
       m->nivl, m->steps);
}

int
main(void)
{
    sd_params p;
    geom_pair g;
    sd_err e;
    model m;
    gsl_set_error_handler_off();
    params_default(&p);
    ok(geom_compute(&p, &g, &e) == SD_OK, "reference geometry");
    model_init(&m);

    /* ===== Validation waveforms, normalised to mean 1 (MODEL.md 6.5) ===== */
    p.mesh_stiffness = SD_KW_SQUARE;
    p.kratio = 1.7;
    ok(model_build(&m, &p, &g, NULL, &e) == SD_OK, "square wave without mesh tables");
    is_rel(m.k_hi / m.k_lo, 1.7, 1e-15, "square: double/single ratio kratio");
    is_rel(m.k_hi * m.phi_s + m.k_lo * (1.0 - m.phi_s), 1.0, 1e-15, "square: mean 1");
    /* The trapezoid rule is exact for piecewise constants. */
    is_rel(mean_k(&m, MODEL_DRIVE, 8), 1.0, 1e-14, "square: sampled mean 1");
    is_rel(model_k(&m, MODEL_DRIVE, PC_DOUBLE, 0.3), m.k_hi, 1e-15, "square: double zone");
    is_rel(model_k(&m, MODEL_BACK, PC_SINGLE, 0.7), m.k_lo, 1e-15, "square: back single zone");
    p.mesh_stiffness = SD_KW_SINE;
    p.kamp = 0.35;
    ok(model_build(&m, &p, &g, NULL, &e) == SD_OK, "sine wave");
    /* Trapezoid on 4000 points per zone: error ~ 1e-8 for this smooth curve. */
    is_abs(mean_k(&m, MODEL_DRIVE, 4000), 1.0, 1e-7, "sine: mean 1");
    is_rel(model_k(&m, MODEL_DRIVE, PC_DOUBLE, 0.0), 1.35, 1e-15, "sine: 1 + kamp at phi 0");
    p.mesh_stiffness = SD_KW_CONSTANT;
    ok(model_build(&m, &p, &g, NULL, &e) == SD_OK, "constant stiffness");
    is_rel(model_k(&m, MODEL_BACK, PC_DOUBLE, 0.2), 1.0, 0.0, "constant: k = 1");
    is_rel(model_h(&m, MODEL_DRIVE, PC_SINGLE, 0.8), 1.0, 0.0, "no tables: h = 1");

    /* ===== Linear load sharing in phase (MODEL.md 3) ===== */
    model_pairs pr;
    int bad = 0;
    for (int i = 0; i <= 100; i++) {
        double ph = m.phi_s * i / 100.0;
        model_pairs_at(&m, MODEL_DRIVE, PC_DOUBLE, ph, &pr);
        if (fabs(pr.L[0] + pr.L[1] - 1.0) > 1e-15)
            bad++;
    }
    ok(bad == 0, "double zone: L1 + L2 = 1");
    model_pairs_at(&m, MODEL_DRIVE, PC_DOUBLE, 0.0, &pr);
    is_rel(pr.L[0], 1.0 / 3.0, 1e-15, "L1(0+) = 1/3");
    is_rel(pr.L[1], 2.0 / 3.0, 1e-15, "L2(0+) = 2/3");
    is_rel(pr.kp[0], pr.L[0], 1e-15, "validation waveform: kp_c = L_c k");
    model_pairs_at(&m, MODEL_BACK, PC_DOUBLE, m.phi_s, &pr);
    is_rel(pr.L[0], 2.0 / 3.0, 1e-15, "L1(phi_s-) = 2/3 (back side alike)");
    is_rel(pr.L[1], 1.0 / 3.0, 1e-15, "L2(phi_s-) = 1/3");
    model_pairs_at(&m, MODEL_DRIVE, PC_SINGLE, 0.8, &pr);
    ok(pr.L[0] == 1.0 && pr.L[1] == 0.0, "single zone: L1 = 1, L2 = 0");

    /* ===== Impact-law constants (MODEL.md 5.3, 5.4) ===== */
    const struct { int law; double ratio; } laws[] = {
        {SD_DL_PAPER, (1 - 0.64) / 0.8 * 1.5}, {SD_DL_HC, 1.5 * 0.2},
        {SD_DL_LN, 0.75 * 0.36}, {SD_DL_FLORES, 1.6 * 0.2 / 0.8},
        {SD_DL_HUGUO, 1.5 * 0.2 / 0.8}};
    for (size_t i = 0; i < 5; i++) {
        p.damping_law = laws[i].law;
        p.restitution = 0.8;
        model_build(&m, &p, &g, NULL, &e);
        /* lambda v/k from the table of 5.3, evaluated at k = 2.3, v = 0.37. */
        is_rel(model_lambda(&m, 2.3, 0.37) * 0.37 / 2.3, laws[i].ratio, 1e-14,
               "damping law %d: lambda v/k", laws[i].law);
    }
    is_rel(model_lambda(&m, 1.0, 0.0), m.lam_coef * 1e9, 1e-15, "grazing entry: v floored at 1e-9");
    /* I(n) quoted to 6 digits in MODEL.md 5.4. */
    is_rel(m.I_el, 1.54524, 5e-6, "I(10/9) = 1.54524");
    p.contact_index = 1.5;
    model_build(&m, &p, &g, NULL, &e);
    is_rel(m.I_el, 1.47164, 5e-6, "I(3/2) = 1.47164");
    params_default(&p);

    /* ===== The period grid ===== */
    p.mesh_stiffness = SD_KW_SQUARE;
    p.steps = 256;
    p.omega = 1.2;
    ok(model_build(&m, &p, &g, NULL, &e) == SD_OK, "grid, phase0 0");
    check_grid(&m, "phase0 0");
    /* With phase0 = 0 the drive meshing-in falls on the period end. */
    ok(m.ivl[m.nivl - 1].ev & MODEL_EV_D0, "phase0 0: drive meshing-in at the period end");
    is_rel(m.T, 2.0 * M_PI / 1.2, 1e-15, "T = 2 pi/omega");
    p.phase0 = 0.37;
    p.omega = 0.731;
    p.steps = 300;
    ok(model_build(&m, &p, &g, NULL, &e) == SD_OK, "grid, phase0 0.37, omega 0.731");
    check_grid(&m, "phase0 0.37");
    /* Stage tables against direct evaluation; F = Fm + eps w^2 cos(w u). */
    int badst = 0;
    for (int i = 0; i < m.nivl; i += 7) {
        const model_ivl *iv = &m.ivl[i];
        for (int s = 0; s < 3; s++) {
            model_stage c;
            double u = iv->u0 + 0.5 * s * iv->h;
            model_eval(&m, iv, u, &c);
            double F = p.Fm + p.eps * p.omega * p.omega * cos(p.omega * u);
            if (fabs(c.F - iv->s[s].F) > 1e-14 || fabs(c.F - F) > 1e-14
                || fabs(c.Ad - iv->s[s].Ad) > 1e-14 || fabs(c.Bk - iv->s[s].Bk) > 1e-14)
                badst++;
        }
    }
    ok(badst == 0, "stage coefficients equal direct evaluation");
    p.backside_phase = SD_BSPHASE_ZERO;
    geom_pair g0;
    geom_compute(&p, &g0, &e);
    ok(model_build(&m, &p, &g0, NULL, &e) == SD_OK, "backside_phase zero");
    ok(m.dphi_k == 0.0 && g0.dphi_k > 0.4, "backside_phase zero: the model zeroes the "
       "geometry's offset %g", g0.dphi_k);
    check_grid(&m, "dphi_k 0");
    int merged = 0;
    for (int i = 0; i < m.nivl; i++)
        if ((m.ivl[i].ev & MODEL_EV_D0) && (m.ivl[i].ev & MODEL_EV_K0))
            merged = 1;
    ok(merged, "dphi_k 0: back switches merged with the drive switches");
    /* phi_d = 0 falls at q = 1 - 0.37 = 189/300, a grid point: it is merged
     * into it; phi_d = eps_m - 1 cuts a step.  So one extra interval. */
    ok(m.nivl == m.steps + 1, "dphi_k 0: an event on a grid point is merged (%d)", m.nivl);
    params_default(&p);

    /* ===== Errors; a failed build leaves the model as it was ===== */
    p.mesh_stiffness = SD_KW_CONSTANT;
    model_build(&m, &p, &g, NULL, &e);
    int nivl = m.nivl;
    double T = m.T;
    sd_params q = p;
    q.mesh_stiffness = SD_KW_TABLE;
    ok(model_build(&m, &q, &g, NULL, &e) == SD_EINVAL && strstr(e.msg, "table") != NULL,
       "mesh_stiffness table without tables refused: %s", e.msg);
    q = p;
    q.omega = 0.0;
    ok(model_build(&m, &q, &g, NULL, &e) == SD_EINVAL, "omega 0 refused: %s", e.msg);
    q = p;
    q.D = -0.1;
    ok(model_build(&m, &q, &g, NULL, &e) == SD_EINVAL, "negative D refused: %s", e.msg);
    q = p;
    q.eps = NAN;
    ok(model_build(&m, &q, &g, NULL, &e) == SD_EINVAL, "NaN refused: %s", e.msg);
    q = p;
    q.steps = 2;
    ok(model_build(&m, &q, &g, NULL, &e) == SD_EINVAL, "2 steps refused: %s", e.msg);
    ok(m.nivl == nivl && m.T == T, "model unchanged after the failures");

    /* ===== Mesh tables plugged in ===== */
    mesh_tables t;
    mesh_tables_init(&t);
    params_default(&p);
    int rc = mesh_build_stiffness(&p, &g, &t, &e);
    if (rc == SD_OK)
        rc = mesh_build_contact(&p, &g, &t, &e);
    ok(rc == SD_OK, "reference mesh tables built%s%s", rc ? ": " : "", rc ? e.msg : "");
    if (rc == SD_OK) {
        ok(model_build(&m, &p, &g, &t, &e) == SD_OK, "model on the tables");
        ok(m.tab_k && m.tab_c, "stiffness and contact tables in use");
        /* 2000 trapezoid points per zone reproduce the table mean to ~1e-6
         * (k_av itself is a Gauss-Legendre mean of the exact curve):
         * measured 3.3e-9, checked to the 1e-6 this comment always gave
         * (the code said 1e-4). */
        is_abs(mean_k(&m, MODEL_DRIVE, 2000), 1.0, 1e-6, "table: drive k/k_av has mean 1");
        double hmin = 1e9, hmax = -1e9;
        for (int i = 0; i < 200; i++) {
            double ph = (i + 0.5) / 200.0;
            int z = ph < m.phi_s ? PC_DOUBLE : PC_SINGLE;
            for (int s = 0; s < 2; s++) {
                double h = model_h(&m, s, z, ph);
                hmin = fmin(hmin, h);
                hmax = fmax(hmax, h);
            }
        }
        ok(hmin > 0.98 && hmax < 1.02, "friction factor h within 1 +- 0.02 (%.5f .. %.5f)",
           hmin, hmax);
        /* A new omega rebuilds only the model: the tables are read, never
         * written, and stay the same object. */
        double before = pcurve_mean(&t.drive.k) + pcurve_mean(&t.back.h);
        p.omega = 1.7;
        ok(model_build(&m, &p, &g, &t, &e) == SD_OK && m.tab == &t, "omega changed on the tables");
        ok(pcurve_mean(&t.drive.k) + pcurve_mean(&t.back.h) == before, "tables untouched");
        p.mesh_stiffness = SD_KW_SQUARE;
        ok(model_build(&m, &p, &g, &t, &e) == SD_OK && !m.tab_k && m.tab_c,
           "square wave with the contact tables: k from the wave, h from the tables");
    }
    mesh_tables_free(&t);
    model_free(&m);
    return tap_done();
}
