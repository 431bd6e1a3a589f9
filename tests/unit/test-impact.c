/* test-impact.c - energy, integrated and impulse impacts (MODEL.md 5, 6.4). */
#include <config.h>
#include <math.h>
#include <string.h>
#include "core/impact.h"
#include "tap.h"

#define ME_REF 3.85523e-5      /* kg, MODEL.md 5.2 */
#define K_MI 4.114e8        /* N/m, k_pair(s_Mi), MODEL.md 5.5 */
#define N_LINE (10.0 / 9.0)

static sd_err e;

static imp_spec
spec(double e0, int law)
{
    imp_spec s;
    memset(&s, 0, sizeof s);
    s.m_e = ME_REF;
    s.k = K_MI;
    s.n = N_LINE;
    s.e = e0;
    s.law = law;
    return s;
}

static void
test_constants(void)
{
    /* MODEL.md 5.4 quotes I to 6 digits, 5.5 C_t to 4. */
    is_rel(imp_I(N_LINE), 1.54524, 1e-5, "I(10/9) = 1.54524");
    is_rel(imp_I(1.5), 1.47164, 1e-5, "I(3/2) = 1.47164");
    is_abs(imp_impulse_ct(), 3.218, 5e-4, "C_t = 3.218 (%.6f)", imp_impulse_ct());
}

static void
test_laws(void)
{
    const double k = 2.385e8, e0 = 0.73, v = 1.7;
    const double want[5] = {
        3 * k * (1 - e0 * e0) / (2 * e0 * v), 3 * k * (1 - e0) / (2 * v),
        3 * k * (1 - e0 * e0) / (4 * v), 8 * k * (1 - e0) / (5 * e0 * v),
        3 * k * (1 - e0) / (2 * e0 * v)
    };
    for (int law = SD_DL_PAPER; law <= SD_DL_HUGUO; law++) {
        double lam;
        imp_lambda(law, k, e0, v, &lam, &e);
        /* The same formula in another arrangement: rounding only. */
        is_rel(lam, want[law], 1e-14, "lambda of the %s law", imp_law_name(law));
        is_rel(imp_bar_lambda(law, 1.3, e0, 0.4), imp_lambda_ratio(law, e0) * 1.3 / 0.4, 1e-15,
               "lambda-bar of the %s law", imp_law_name(law));
    }
    ok(imp_bar_lambda(SD_DL_PAPER, 1.0, 0.8, 0.0) == imp_lambda_ratio(SD_DL_PAPER, 0.8) / 1e-9,
       "lambda-bar floors the entry velocity at 1e-9");
    double lam;
    imp_lambda(SD_DL_HUGUO, k, 1.0, v, &lam, &e);
    ok(lam == 0.0, "e = 1: lambda = 0");
}

static void
test_energy(void)
{
    imp_spec s = spec(0.8, SD_DL_PAPER);
    imp_result a, b;
    const double v1 = 1.0, v2 = 2.385;
    imp_energy(&s, v1, &a, &e);
    imp_energy(&s, v2, &b, &e);
    /* Power laws of the closed forms: exact up to rounding, 1e-9. */
    is_rel(b.F_max / a.F_max, pow(v2 / v1, 20.0 / 19.0), 1e-9, "energy F_max ~ v^(20/19)");
    is_rel(b.T_imp / a.T_imp, pow(v2 / v1, -1.0 / 19.0), 1e-9, "energy T_imp ~ v^(-1/19)");
    is_rel(b.T_el / a.T_el, pow(v2 / v1, -1.0 / 19.0), 1e-9, "energy T_el ~ v^(-1/19)");
    is_rel(b.delta_max / a.delta_max, pow(v2 / v1, 18.0 / 19.0), 1e-9,
           "delta_max ~ v^(18/19)");
    is_rel(a.F_max, K_MI * pow((N_LINE + 1) * ME_REF / (2 * K_MI), N_LINE / (N_LINE + 1)), 1e-12,
           "F_max = k[(n+1) m_e v^2/(2k)]^(n/(n+1)) at 1 m/s");
    is_rel(a.T_imp, 1.5 * a.delta_max * (1 + 1 / 0.8), 1e-14, "T_imp = 1.5 d/v + 1.5 d/(e v)");
    is_rel(a.T_el, 2 * imp_I(N_LINE) * a.delta_max, 1e-14, "T_el = 2 I d/v");
    is_rel(a.e_closed, 0.8, 1e-12, "paper law: the recovery balance returns e");
    s.law = SD_DL_HUGUO;
    s.damped_compression = 1;
    imp_energy(&s, v2, &b, &e);
    is_rel(b.e_closed, 0.8, 1e-12, "Hu-Guo with damped compression returns e");
    s = spec(0.8, SD_DL_PAPER);
    s.delta_minus = 3.1e-7;
    imp_energy(&s, v1, &b, &e);
    is_rel(b.delta_max, a.Delta + 3.1e-7, 1e-14, "preload: delta_max = Delta + d- (paper form)");
    is_rel(b.F_max, K_MI * pow(b.delta_max, N_LINE), 1e-14, "preload: F = k delta_max^n");
}

static void
test_impulse(void)
{
    imp_impulse_result a, b;
    const double v1 = 1.0, v2 = 3.17;
    imp_impulse(ME_REF, K_MI, v1, &a, &e);
    imp_impulse(ME_REF, K_MI, v2, &b, &e);
    is_rel(b.F_max / a.F_max, pow(v2 / v1, 1.2), 1e-9, "impulse F_max ~ v^(6/5)");
    is_rel(b.t_imp / a.t_imp, pow(v2 / v1, -0.2), 1e-9, "impulse t_imp ~ v^(-1/5)");
    is_rel(a.F_max, K_MI * pow(a.delta_max, 1.5), 1e-12, "impulse F = K delta^(3/2)");
    /* Energy against impulse over 1..4 m/s (MODEL.md 8): several times. */
    int ok_all = 1;
    for (double v = 1.0; v <= 4.0; v += 1.0) {
        imp_spec s = spec(0.8, SD_DL_PAPER);
        imp_result r;
        imp_energy(&s, v, &r, &e);
        imp_impulse(ME_REF, K_MI, v, &a, &e);
        ok_all &= r.F_max > 3.0 * a.F_max && a.t_imp > 3.0 * r.T_imp;
    }
    ok(ok_all, "energy peaks > 3x and durations < 1/3 of the impulse method's, 1..4 m/s");
}

static void
test_integrated(void)
{
    /* MODEL.md 5.3 table, 3 decimals: 6e-4 = rounding (5e-4) plus margin;
     * the integration itself is good to ~1e-12. */
    const double e0[3] = {0.9, 0.8, 0.6};
    const double tab[3][5] = {
        {0.825, 0.909, 0.913, 0.894, 0.900},   /* paper hc ln flores huguo */
        {0.687, 0.833, 0.847, 0.789, 0.799},
        {0.470, 0.712, 0.756, 0.577, 0.594},
    };
    for (int i = 0; i < 3; i++)
        for (int law = SD_DL_PAPER; law <= SD_DL_HUGUO; law++) {
            imp_spec s = spec(e0[i], law);
            imp_ode_result r;
            int st = imp_integrate(&s, 1.3, &r, &e);
            ok(st == SD_OK, "integration %s e = %.1f", imp_law_name(law), e0[i]);
            is_abs(r.e_real, tab[i][law], 6e-4, "realised restitution, %s, e = %.1f",
                   imp_law_name(law), e0[i]);
        }

    /* The realised restitution depends on the law and e only: other k, v. */
    imp_spec s = spec(0.8, SD_DL_FLORES);
    imp_ode_result a, b;
    imp_integrate(&s, 0.5, &a, &e);
    s.k = 6.3e8;
    s.m_e = 2.2e-4;
    imp_integrate(&s, 3.7, &b, &e);
    is_abs(a.e_real, b.e_real, 1e-9, "realised e independent of k, m_e and v");

    /* e = 1: lambda = 0 and the contact conserves energy.  rk8pd at 1e-13
     * per step over ~3000 steps keeps the energy to < 1e-10; the test allows
     * 1e-9. */
    s = spec(1.0, SD_DL_PAPER);
    imp_integrate(&s, 2.1, &a, &e);
    imp_result c;
    imp_energy(&s, 2.1, &c, &e);
    is_abs(a.e_real, 1.0, 1e-9, "e = 1: rebound velocity equals approach velocity");
    ok(a.energy_drift < 1e-9, "e = 1: energy conserved along the path (%.1e)",
       a.energy_drift);
    is_rel(a.delta_max, c.delta_max, 1e-9, "e = 1: delta_max as the closed form");
    is_rel(a.F_max, c.F_max, 1e-8, "e = 1: F_max as the closed form");
    is_rel(a.duration, c.T_el, 1e-8, "e = 1: contact time = 2 I delta_max/v");
}

static void
test_bar(void)
{
    /* Rule 5 of 6.4: F_ikmax/F_k = (19/18)^(10/19) k^(-1/38) v^(1/19). */
    const double k = 1.37, v = 0.41, n = N_LINE;
    is_rel(imp_bar_fmax(k, v, n) / imp_bar_flin(k, v),
           pow(19.0 / 18.0, 10.0 / 19.0) * pow(k, -1.0 / 38.0) * pow(v, 1.0 / 19.0), 1e-12,
           "F_ikmax/F_k closed form");
    /* The threshold of rule 5, v = (18/19)^10 sqrt(k) = 0.5824 sqrt(k) (the
     * paper's figure): there the two peaks are equal.  (This check once
     * divided the test's own vt by sqrt(k) and called no library code.) */
    double vt = pow(18.0 / 19.0, 10.0) * sqrt(k);
    is_rel(imp_bar_fmax(k, vt, n) / imp_bar_flin(k, vt), 1.0, 1e-12,
           "at v = (18/19)^10 sqrt(k) = %.4f sqrt(k) the two peaks are equal", vt / sqrt(k));
    ok(imp_bar_rule5(k, vt * 0.999, n) && !imp_bar_rule5(k, vt * 1.001, n),
       "rule 5 fires below the threshold only");
}

static void
test_errors(void)
{
    imp_spec s = spec(0.8, SD_DL_PAPER);
    imp_result r;
    imp_ode_result o;
    imp_impulse_result ir;
    double lam;
    ok(imp_energy(&s, 0.0, &r, &e) == SD_EINVAL && strstr(e.msg, "velocity"),
       "v = 0: %s", e.msg);
    ok(imp_energy(&s, -1.0, &r, &e) == SD_EINVAL && strstr(e.msg, "velocity"),
       "v = -1: %s", e.msg);
    ok(imp_integrate(&s, -1.0, &o, &e) == SD_EINVAL, "integrate v = -1: %s", e.msg);
    ok(imp_impulse(ME_REF, K_MI, 0.0, &ir, &e) == SD_EINVAL, "impulse v = 0: %s", e.msg);
    s.k = 0.0;
    ok(imp_energy(&s, 1.0, &r, &e) == SD_EINVAL && strstr(e.msg, "stiffness"),
       "k = 0: %s", e.msg);
    ok(imp_impulse(ME_REF, -3.0, 1.0, &ir, &e) == SD_EINVAL && strstr(e.msg, "stiffness"),
       "impulse K = -3: %s", e.msg);
    ok(imp_lambda(SD_DL_HC, -1.0, 0.8, 1.0, &lam, &e) == SD_EINVAL, "lambda k < 0: %s", e.msg);
    s = spec(0.0, SD_DL_PAPER);
    ok(imp_energy(&s, 1.0, &r, &e) == SD_EINVAL && strstr(e.msg, "restitution"),
       "e = 0: %s", e.msg);
    s = spec(1.2, SD_DL_PAPER);
    ok(imp_integrate(&s, 1.0, &o, &e) == SD_EINVAL, "e = 1.2: %s", e.msg);
    s = spec(0.8, 9);
    ok(imp_energy(&s, 1.0, &r, &e) == SD_EINVAL && strstr(e.msg, "law"),
       "unknown law: %s", e.msg);
    s = spec(0.8, SD_DL_PAPER);
    s.m_e = 0.0;
    ok(imp_energy(&s, 1.0, &r, &e) == SD_EINVAL && strstr(e.msg, "mass"), "m_e = 0: %s",
       e.msg);
    ok(imp_impulse(0.0, K_MI, 1.0, &ir, &e) == SD_EINVAL, "impulse m_e = 0: %s", e.msg);
    s = spec(0.8, SD_DL_PAPER);
    s.delta_minus = 1e-7;
    ok(imp_integrate(&s, 1.0, &o, &e) == SD_EINVAL, "integration takes no preload: %s",
       e.msg);

    sd_params p;
    params_default(&p);
    imp_spec_from_params(&s, &p, ME_REF, K_MI);
    ok(s.n == p.contact_index && s.e == p.restitution && s.law == p.damping_law
       && s.delta_minus == 0.0, "spec from the parameters");
}

int
main(void)
{
    gsl_set_error_handler_off();
    test_constants();
    test_laws();
    test_energy();
    test_impulse();
    test_integrated();
    test_bar();
    test_errors();
    return tap_done();
}
