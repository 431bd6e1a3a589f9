/* test-loadshare.c - load sharing laws of MODEL.md 3 and 2.7. */
#include <config.h>
#include <math.h>
#include <string.h>
#include "core/loadshare.h"
#include "core/mesh.h"
#include "core/pcurve.h"
#include "tap.h"

/* The linear law is exact arithmetic on O(1) numbers: 1e-14 absolute. */
#define EXACT 1e-14

static sd_params p;
static geom_pair g;
static sd_err e;

static void
test_positions(void)
{
    const double *s = g.s;
    double eps = 1e-9 * g.pb;   /* a nanometre-scale step across a bound */
    is_abs(lsr_linear(&g, s[GEOM_MI] - eps), 0.0, 0.0, "before Mi: 0");
    is_abs(lsr_linear(&g, s[GEOM_MI]), 1.0 / 3.0, EXACT, "t_Mi: 0 -> 1/3");
    is_abs(lsr_linear(&g, s[GEOM_A] - eps), 2.0 / 3.0, 1e-8, "A-: 2/3");
    is_abs(lsr_linear(&g, s[GEOM_A]), 1.0, 0.0, "t_A: -> 1");
    is_abs(lsr_linear(&g, s[GEOM_P]), 1.0, 0.0, "pitch: 1");
    is_abs(lsr_linear(&g, s[GEOM_C] - eps), 1.0, 0.0, "C-: 1");
    is_abs(lsr_linear(&g, s[GEOM_C]), 2.0 / 3.0, EXACT, "t_C: 1 -> 2/3");
    is_abs(lsr_linear(&g, s[GEOM_MO]), 1.0 / 3.0, EXACT, "Mo-: 1/3");
    is_abs(lsr_linear(&g, s[GEOM_MO] + eps), 0.0, 0.0, "t_Mo: 1/3 -> 0");
    /* L(zeta) + L(zeta + 1) = 1 over the first double zone. */
    double worst = 0.0;
    for (int i = 0; i < 50; i++) {
        double x = s[GEOM_MI] + (s[GEOM_A] - s[GEOM_MI]) * i / 50.0;
        worst = tap_worst(worst, fabs(lsr_linear(&g, x) + lsr_linear(&g, x + g.pb) - 1.0));
    }
    ok(worst < EXACT, "L(zeta) + L(zeta+1) = 1 (worst %.1e)", worst);
}

static void
test_phase(const stiff_model *m)
{
    double phis = g.eps_m - 1.0, L[2], R[2];
    /* Sum to 1 in the double zone, every law, both sides. */
    for (int law = SD_LSR_LINEAR; law <= SD_LSR_COUPLED; law++)
        for (int side = 0; side < 2; side++) {
            double worst = 0.0;
            for (int i = 0; i <= 40; i++) {
                lsr_at(m, &g, law, side, phis * i / 40.0, PC_DOUBLE, L, &e);
                worst = tap_worst(worst, fabs(L[0] + L[1] - 1.0));
            }
            ok(worst < 1e-15, "%s law, %s side: L1 + L2 = 1 in the double zone",
               lsr_name(law), side ? "back" : "drive");
        }

    /* The four mutations on the drive side (linear law).  At phi = 0 pair
     * 1 meshes in and the old pair 1 (L = 1 at phi = 1-) becomes pair 2; at
     * phi_s pair 1 leaves the double zone and pair 2 meshes out. */
    lsr_at(NULL, &g, SD_LSR_LINEAR, STIFF_DRIVE, 0.0, PC_DOUBLE, L, &e);
    lsr_at(NULL, &g, SD_LSR_LINEAR, STIFF_DRIVE, 1.0, PC_SINGLE, R, &e);
    is_abs(L[0], 1.0 / 3.0, EXACT, "t_Mi: incoming pair 0 -> 1/3");
    ok(R[0] == 1.0 && fabs(L[1] - 2.0 / 3.0) < EXACT, "t_C: old pair 1 -> 2/3");
    lsr_at(NULL, &g, SD_LSR_LINEAR, STIFF_DRIVE, phis, PC_DOUBLE, L, &e);
    lsr_at(NULL, &g, SD_LSR_LINEAR, STIFF_DRIVE, phis, PC_SINGLE, R, &e);
    ok(fabs(L[0] - 2.0 / 3.0) < EXACT && R[0] == 1.0, "t_A: pair 1 2/3 -> 1");
    ok(fabs(L[1] - 1.0 / 3.0) < EXACT && R[1] == 0.0, "t_Mo: pair 2 1/3 -> 0");

    /* Back side at the back positions s_k1 = s_Mo - phi pb, s_k2 = s_k1 - pb:
     * pair 1 enters at the pinion tip (falling branch, 1/3), pair 2 is then
     * at s_A (rising branch, left limit 2/3). */
    lsr_at(NULL, &g, SD_LSR_LINEAR, STIFF_BACK, 0.0, PC_DOUBLE, L, &e);
    ok(fabs(L[0] - 1.0 / 3.0) < EXACT && fabs(L[1] - 2.0 / 3.0) < EXACT,
       "back side at phi_k = 0: 1/3, 2/3");
    lsr_at(NULL, &g, SD_LSR_LINEAR, STIFF_BACK, phis, PC_DOUBLE, L, &e);
    ok(fabs(L[0] - 2.0 / 3.0) < EXACT && fabs(L[1] - 1.0 / 3.0) < EXACT,
       "back side at phi_k = phi_s-: 2/3, 1/3");
    lsr_at(NULL, &g, SD_LSR_LINEAR, STIFF_BACK, 0.8, PC_SINGLE, L, &e);
    ok(L[0] == 1.0 && L[1] == 0.0, "back single zone: 1, 0");
    /* Back pair 1 at phi_k carries what drive pair 2 carries at the mirror
     * phase eps_m - 1 - phi_k (the same two positions). */
    double worst = 0.0;
    for (int law = SD_LSR_LINEAR; law <= SD_LSR_COUPLED; law++)
        for (int i = 0; i <= 20; i++) {
            double f = phis * i / 20.0;
            lsr_at(m, &g, law, STIFF_BACK, f, PC_DOUBLE, L, &e);
            lsr_at(m, &g, law, STIFF_DRIVE, phis - f, PC_DOUBLE, R, &e);
            worst = tap_worst(worst, fabs(L[0] - R[1]));
        }
    ok(worst < 1e-10, "back shares mirror the drive shares (worst %.1e)", worst);
}

static void
test_stiffness_laws(const stiff_model *m)
{
    double phis = g.eps_m - 1.0, L[2];
    /* MODEL.md 3 and 2.8 quote 3 decimals: 1e-3 absolute. */
    lsr_at(m, &g, SD_LSR_STIFFNESS, STIFF_DRIVE, 0.0, PC_DOUBLE, L, &e);
    is_abs(L[0], 0.418, 1e-3, "stiffness-based LSR at Mi 0.418");
    lsr_at(m, &g, SD_LSR_STIFFNESS, STIFF_DRIVE, phis, PC_DOUBLE, L, &e);
    is_abs(L[0], 0.603, 1e-3, "stiffness-based LSR at A- 0.603");
    lsr_at(m, &g, SD_LSR_COUPLED, STIFF_DRIVE, 0.0, PC_DOUBLE, L, &e);
    is_abs(L[0], 0.345, 1e-3, "coupled LSR at Mi 0.345");
    lsr_at(m, &g, SD_LSR_COUPLED, STIFF_DRIVE, phis, PC_DOUBLE, L, &e);
    is_abs(L[0], 0.690, 1e-3, "coupled LSR at A- 0.690");
    /* "within 0.025 of the linear model" (MODEL.md 3). */
    double worst = 0.0;
    for (int i = 0; i <= 40; i++) {
        double R[2];
        lsr_at(m, &g, SD_LSR_COUPLED, STIFF_DRIVE, phis * i / 40.0, PC_DOUBLE, L, &e);
        lsr_at(m, &g, SD_LSR_LINEAR, STIFF_DRIVE, phis * i / 40.0, PC_DOUBLE, R, &e);
        worst = tap_worst(worst, fabs(L[0] - R[0]));
    }
    ok(worst < 0.025, "coupled LSR within 0.025 of the linear law (%.4f)", worst);
    lsr_at(m, &g, SD_LSR_COUPLED, STIFF_DRIVE, 0.7, PC_SINGLE, L, &e);
    ok(L[0] == 1.0 && L[1] == 0.0, "coupled law in the single zone: 1, 0");
    is_abs(stiff_double_L1(2.0, 3.0, 0.0), 0.6, EXACT, "uncoupled compliance split");
}

static void
test_tables(void)
{
    mesh_tables t;
    mesh_tables_init(&t);
    for (int law = SD_LSR_LINEAR; law <= SD_LSR_COUPLED; law++) {
        sd_params q = p;
        q.lsr = law;
        ok(mesh_build_contact(&q, &g, &t, &e) == SD_OK, "%s contact tables", lsr_name(law));
        size_t n1 = t.drive.L1.n1, n = n1 + t.drive.L1.n2;
        double worst = 0.0;
        for (size_t i = 0; i < n1; i++)
            worst = tap_worst(worst, fabs(t.drive.L1.v[i] + t.drive.L2.v[i] - 1.0));
        ok(worst < 1e-15, "table: L1 + L2 = 1 on the double-zone nodes");
        ok(t.drive.L1.v[n1] == 1.0 && t.drive.L2.v[n1] == 0.0 && t.drive.L1.v[n - 1] == 1.0,
           "table: single zone 1, 0");
    }
    double phis = g.eps_m - 1.0;
    ok(fabs(pcurve_eval_zone(&t.drive.L1, PC_DOUBLE, phis) - 0.690) < 1e-3
       && pcurve_eval_zone(&t.drive.L1, PC_SINGLE, phis) == 1.0,
       "coupled table keeps the jump at phi_s sharp");
    mesh_tables_free(&t);
}

static void
test_errors(void)
{
    double L[2];
    ok(lsr_at(NULL, &g, SD_LSR_STIFFNESS, STIFF_DRIVE, 0.1, PC_DOUBLE, L, &e) == SD_EINVAL,
       "stiffness law without a model: %s", e.msg);
    ok(lsr_at(NULL, &g, 7, STIFF_DRIVE, 0.1, PC_DOUBLE, L, &e) == SD_EINVAL,
       "unknown law: %s", e.msg);
    ok(strcmp(lsr_name(SD_LSR_COUPLED), "coupled") == 0, "law names");
}

int
main(void)
{
    stiff_model m;
    gsl_set_error_handler_off();
    params_default(&p);
    geom_compute(&p, &g, &e);
    ok(stiff_init(&m, &p, &g, &e) == SD_OK, "reference pair and stiffness model");
    test_positions();
    test_phase(&m);
    test_stiffness_laws(&m);
    test_tables();
    test_errors();
    stiff_free(&m);
    return tap_done();
}
