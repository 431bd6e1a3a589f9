/* test-integrate.c - the integrator against closed forms: the linear forced
 * oscillator, energy conservation with contact changes, single impacts and
 * their restitution, consecutive impacts, the back-side rule, fourth-order
 * convergence with contact loss and rk4 against rk8pd. */
#include <config.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/model.h"
#include "core/integrate.h"
#include "core/trajectory.h"
#include "core/period.h"
#include "tap.h"

static geom_pair G;

static int
build(model *m, const sd_params *p)
{
    sd_err e;
    int rc = model_build(m, p, &G, NULL, &e);
    if (rc != SD_OK)
        printf("# model_build: %s\n", e.msg);
    return rc;
}

/* Run n periods from (x0, v0) of p; return the end state. */
static int
run_to(const sd_params *p, int n, traj *t, model *m)
{
    sd_err e;
    model_init(m);
    if (build(m, p) != SD_OK)
        return -1;
    traj_init(t);
    int rc = traj_run(t, m, n, NULL, &e);
    if (rc != SD_OK)
        printf("# traj_run: %s\n", e.msg);
    return rc;
}

/* ===== (a) the linear forced oscillator ===== */
static void
test_linear(void)
{
    sd_params p;
    model m;
    traj t;
    params_default(&p);
    p.mesh_stiffness = SD_KW_CONSTANT;   /* k = 1 */
    p.D = 0.0;
    p.impacts = SD_IMPACTS_OFF;
    p.Fm = 0.1;
    p.eps = 0.2;
    p.omega = 1.2;
    p.xi = 0.15;
    /* With Fm 0.1 < A ~ 0.61, x crosses 0 twice a period: the drive and
     * back contacts alternate (located events), the equation is the same. */
    ok(run_to(&p, 300, &t, &m) == SD_OK, "linear oscillator: 300 periods");
    double w = p.omega, c = p.xi, F = p.eps * w * w;
    double A = F / sqrt((1.0 - w * w) * (1.0 - w * w) + c * c * w * w);
    double psi = atan2(c * w, 1.0 - w * w);
    /* At tau_m: x = Fm + A cos(psi), x' = A omega sin(psi). */
    const traj_point *pt = traj_points(&t) + traj_npoints(&t) - 1;
    double Ag = hypot(pt->x - p.Fm, pt->v / w), psig = atan2(pt->v / w, pt->x - p.Fm);
    printf("# A = %.15g (closed form %.15g), psi = %.15g (%.15g)\n", Ag, A, psig, psi);
    /* RK4 at 512 steps: global error ~3e-10 here (measured 3.4e-10 at 512,
     * 5e-9 at 256, ratio 16 per halving); 2e-9 leaves a margin. */
    is_rel(Ag, A, 2e-9, "steady amplitude A = eps w^2/sqrt((k-w^2)^2 + (c xi w)^2)");
    is_abs(psig, psi, 2e-9, "phase psi = atan(c xi w/(k - w^2))");
    ok(t.cnt.contact[0] >= 299 && t.cnt.contact[1] >= 299,
       "zero crossings located on both sides (%llu, %llu)",
       (unsigned long long)t.cnt.contact[0], (unsigned long long)t.cnt.contact[1]);
    /* Stroboscopic map: one fixed point.  From four different starts the
     * points meet to 1e-9 after 300 periods (transients decay as
     * exp(-0.075 tau), 1e-51 after 300 periods: only round-off is left). */
    const double starts[4][2] = {{0.0, 0.0}, {3.1, -2.2}, {-1.7, 0.4}, {0.25, 5.0}};
    double maxd = 0.0;
    int p1 = 1;
    for (int s = 0; s < 4; s++) {
        traj u;
        sd_err e;
        traj_init(&u);
        traj_set_state(&u, &m, starts[s][0], starts[s][1], &e);
        traj_run(&u, &m, 300, NULL, &e);
        const traj_point *q = traj_points(&u) + traj_npoints(&u) - 1;
        maxd = tap_worst(maxd, tap_worst(fabs(q->x - pt->x), fabs(q->v - pt->v)));
        if (period_detect(traj_points(&u) + 100, 200, PERIOD_PMAX, 1e-9, NULL) != 1)
            p1 = 0;
        traj_free(&u);
    }
    is_abs(maxd, 0.0, 1e-9, "four starts reach the same fixed point (max distance %.2g)", maxd);
    ok(p1, "the stroboscopic map is period 1 from every start");
    traj_free(&t);
    model_free(&m);
}

/* ===== (b) energy conservation: xi = 0, eps = 0, constant stiffness ===== */
static double
energy(const sd_params *p, double x, double v)
{
    double f = x > p->D ? x - p->D : x < -p->D ? x + p->D : 0.0;
    return 0.5 * v * v + 0.5 * f * f - p->Fm * x;
}

static void
test_energy(void)
{
    for (int k = 0; k < 2; k++) {
        sd_params p;
        model m;
        traj t;
        params_default(&p);
        p.mesh_stiffness = SD_KW_CONSTANT;
        p.impacts = SD_IMPACTS_OFF;
        p.xi = 0.0;
        p.eps = 0.0;
        p.Fm = 0.05;
        p.D = k == 0 ? 0.0 : 1.0;
        p.x0 = 0.0;
        p.v0 = 0.6;
        p.keep = 100;
        ok(run_to(&p, 100, &t, &m) == SD_OK, "energy, D = %g: 100 periods", p.D);
        double E0 = energy(&p, p.x0, p.v0), dmax = 0.0;
        for (size_t i = 0; i < traj_hist_count(&t); i++) {
            const integ_sample *s = traj_hist_at(&t, i);
            dmax = tap_worst(dmax, fabs(energy(&p, s->x, s->v) - E0));
        }
        uint64_t changes = t.cnt.contact[0] + t.cnt.contact[1] + t.cnt.separate[0]
                           + t.cnt.separate[1];
        printf("# D = %g: max |E - E0|/E0 = %.3g over 100 periods (%zu samples, %llu contact "
               "changes)\n", p.D, dmax / E0, traj_hist_count(&t), (unsigned long long)changes);
        /* RK4 damps a linear oscillator by h^6/72 in energy per step (its
         * amplification factor is 1 - h^6/144): h = T/512 = 0.0102 gives
         * 1.6e-14 per step, 8e-10 over the 51200 steps of 100 periods in
         * contact (D = 0, measured 8.1e-10); with D = 1 the flank spends
         * half its time in the gap, where x'' = Fm is integrated exactly
         * (measured 4.0e-10).  Stated tolerance: 2e-9 of E0 per 100 periods. */
        is_abs(dmax / E0, 0.0, 2e-9, "energy conserved to 2e-9 per 100 periods, D = %g",
               p.D);
        if (k == 1)
            ok(changes >= 100, "with backlash the contact changes (%llu times)",
               (unsigned long long)changes);
        traj_free(&t);
        model_free(&m);
    }
}

/* ===== (d) single impacts and consecutive impacts ===== */
static const integ_event *
first_event(const traj *t, int type)
{
    for (size_t i = 0; i < traj_nevents(t); i++)
        if (traj_event_at(t, i)->type == type)
            return traj_event_at(t, i);
    return NULL;
}

/* The first run's length at xi 0.01, 0.03, 0.1, 0.3 (p otherwise as
 * given), integrated for `periods`, must fall as xi grows. */
static void
runs_shorten(sd_params *p, int periods, const char *label)
{
    const double xis[4] = {0.01, 0.03, 0.1, 0.3};
    int len[4];
    traj t;
    model m;
    for (int i = 0; i < 4; i++) {
        p->xi = xis[i];
        run_to(p, periods, &t, &m);
        len[i] = traj_nruns(&t) > 0 ? traj_run_at(&t, 0)->n : -1;
        traj_free(&t);
        model_free(&m);
    }
    printf("# %srun lengths at xi 0.01, 0.03, 0.1, 0.3: %d %d %d %d\n", label, len[0], len[1],
           len[2], len[3]);
    ok(len[0] > len[1] && len[1] > len[2] && len[2] >= len[3] && len[3] >= 1,
       "%sthe run of consecutive impacts shortens as xi grows", label);
}

static void
test_drop(void)
{
    /* Free flight in the gap (Fm = eps = xi = 0, k = 1, h = 1), so inside
     * the impact the EOM is exactly d'' = -(d^n + lam d^n d'): the realised
     * restitution of each law must reproduce the table of MODEL.md 5.3
     * (quoted to 3 decimals: tolerance 6e-4). */
    const struct { int law; const char *name; double e09, e08, e06; } tab[] = {
        {SD_DL_PAPER, "paper", 0.825, 0.687, 0.470}, {SD_DL_LN, "ln", 0.913, 0.847, 0.756},
        {SD_DL_HC, "hc", 0.909, 0.833, 0.712}, {SD_DL_FLORES, "flores", 0.894, 0.789, 0.577},
        {SD_DL_HUGUO, "huguo", 0.900, 0.799, 0.594}};
    for (size_t l = 0; l < 5; l++) {
        for (int ie = 0; ie < 3; ie++) {
            const double es[3] = {0.9, 0.8, 0.6};
            double want = ie == 0 ? tab[l].e09 : ie == 1 ? tab[l].e08 : tab[l].e06;
            sd_params p;
            model m;
            traj t;
            params_default(&p);
            p.mesh_stiffness = SD_KW_CONSTANT;
            p.Fm = p.eps = p.xi = 0.0;
            p.impacts = SD_IMPACTS_BOUNDARY;
            p.damping_law = tab[l].law;
            p.restitution = es[ie];
            p.x0 = 0.0;
            p.v0 = 0.5;
            run_to(&p, 3, &t, &m);
            const integ_event *im = first_event(&t, INTEG_EV_IMPACT);
            const integ_event *b = first_event(&t, INTEG_EV_BOUNCE);
            ok(im && b && im->side == MODEL_DRIVE && b->side == MODEL_DRIVE,
               "%s e %.1f: a drive impact that bounces", tab[l].name, es[ie]);
            if (im && b) {
                double er = b->v_out / b->v_in;
                is_abs(er, want, 6e-4, "%s e %.1f: realised restitution %.6f (table %.3f)",
                       tab[l].name, es[ie], er, want);
                /* Hu-Guo is the law meant to honour e (MODEL.md 5.3: 0.900,
                 * 0.799; at e = 0.6 it gives 0.594, 1.1 % low). */
                if (tab[l].law == SD_DL_HUGUO && ie < 2)
                    is_rel(er, es[ie], 0.01, "huguo honours e = %.1f within 1%%", es[ie]);
            }
            traj_free(&t);
            model_free(&m);
        }
    }

    /* e = 1: elastic impact, closed forms of 5.3/5.4 with v = 0.5, k = 1. */
    sd_params p;
    model m;
    traj t;
    params_default(&p);
    p.mesh_stiffness = SD_KW_CONSTANT;
    p.Fm = p.eps = p.xi = 0.0;
    p.impacts = SD_IMPACTS_BOUNDARY;
    p.restitution = 1.0;
    p.x0 = 0.0;
    p.v0 = 0.5;
    run_to(&p, 3, &t, &m);
    const integ_event *im = first_event(&t, INTEG_EV_IMPACT);
    const integ_event *b = first_event(&t, INTEG_EV_BOUNCE);
    double n = p.contact_index;
    double dmax = pow((n + 1.0) * 0.25 / 2.0, 1.0 / (n + 1.0));
    ok(im && b, "elastic drop: impact and bounce");
    if (im && b) {
        /* Free flight over D = 1 at 0.5: the crossing is at tau = 2 exactly. */
        is_abs(im->tau, 2.0, 1e-10, "impact begins at tau = D/v = 2 (located to 1e-10)");
        is_abs(im->v_in, 0.5, 1e-12, "approach velocity 0.5");
        /* RK4 through the contact (n = 10/9: its RHS is only C^1 at d = 0):
         * measured 4.5e-9 relative. */
        is_rel(b->v_out, 0.5, 2e-8, "e = 1: separation velocity = approach velocity");
        /* The duration is located exactly; the peak is sampled at step
         * ends (h = T/512 ~ 0.01, error ~ (h/2)^2 k/2 ~ 1e-5). */
        is_rel(b->dur, 2.0 * m.I_el * dmax / 0.5, 1e-8,
               "contact time 2 I(n) d_max/v = %.9f", 2.0 * m.I_el * dmax / 0.5);
        is_rel(b->f_peak, pow(dmax, n), 1e-4, "peak force k d_max^n = %.6f", pow(dmax, n));
        is_rel(b->d_max, dmax, 1e-4, "maximum deformation [(n+1) v^2/(2k)]^(1/(n+1))");
    }
    traj_free(&t);
    model_free(&m);

    /* Consecutive impacts: Fm pulls the flank into the drive boundary from
     * the gap; with damping each impact is weaker than the previous one until
     * the flank is captured.  xi = 0.1 acts during the impacts (c_v = 1). */
    params_default(&p);
    p.mesh_stiffness = SD_KW_CONSTANT;
    p.eps = 0.0;
    p.Fm = 0.05;
    p.xi = 0.1;
    p.impacts = SD_IMPACTS_BOUNDARY;
    p.damping_law = SD_DL_HUGUO;
    /* Written for a contact with its own loss: e = 0.8 (round 1's default,
     * reading `line`); the default e = 1 is checked below. */
    p.restitution = 0.8;
    p.x0 = -0.5;
    p.v0 = 0.0;
    run_to(&p, 100, &t, &m);
    int nimp = 0, falling = 1, bounces = 0;
    double vprev = HUGE_VAL, fprev = HUGE_VAL;
    for (size_t i = 0; i < traj_nevents(&t); i++) {
        const integ_event *e = traj_event_at(&t, i);
        if (e->type == INTEG_EV_IMPACT) {
            if (!(e->v_in < vprev))
                falling = 0;
            vprev = e->v_in;
            nimp++;
        }
        if (e->type == INTEG_EV_BOUNCE || e->type == INTEG_EV_CAPTURE) {
            if (!(e->f_peak < fprev))
                falling = 0;
            fprev = e->f_peak;
            bounces += e->type == INTEG_EV_BOUNCE;
        }
    }
    printf("# consecutive impacts: %d, %d bounces, first v- = %.6f, last v- = %.3g\n", nimp,
           bounces, first_event(&t, INTEG_EV_IMPACT)->v_in, vprev);
    ok(nimp >= 3 && bounces == nimp - 1, "a run of %d drive impacts, all but the last bounce",
       nimp);
    ok(falling, "approach velocities and peak forces fall impact after impact");
    ok(t.cnt.capture[MODEL_DRIVE] == 1 && t.st.mode == INTEG_MESH_D,
       "the run ends with a capture into drive-side meshing");
    ok(traj_nruns(&t) == 1 && traj_run_at(&t, 0)->n == nimp
       && traj_run_at(&t, 0)->end == TRAJ_RUN_CAPTURE,
       "one run of %d stored, ended by the capture", nimp);
    const integ_event *cap = first_event(&t, INTEG_EV_CAPTURE);
    if (cap != NULL)
        is_rel(cap->jump, 1.0 - pow(cap->delta, n - 1.0), 1e-12,
               "capture logs d = %.4f and the force jump 1 - d^(1/9) = %.4f", cap->delta,
               cap->jump);
    /* Settles at the static deflection x = D + Fm/k (the rest decays as
     * exp(-0.05 tau): below 1e-9 after 100 periods). */
    is_abs(t.st.x, 1.0 + p.Fm, 1e-6, "at rest at x = D + Fm");
    traj_free(&t);
    model_free(&m);

    /* More damping, shorter runs (the paper's trend): with e = 0.8, and with
     * the default e = 1, where the mesh damping is the only loss, so the
     * runs are longer and need more periods to end (400; measured 75, 25, 8,
     * 3 bounces), but shorten with xi all the same. */
    runs_shorten(&p, 100, "");
    p.restitution = 1.0;
    runs_shorten(&p, 400, "e = 1: ");
}

/* ===== Back-side rule 5 (backside literal) ===== */
static void
test_backside_rule(void)
{
    /* Closed form: F_ikmax/F_k = (19/18)^(10/19) k^(-1/38) v^(1/19); the
     * rule fires iff v < (18/19)^10 sqrt(k) = 0.5824 (k = 1). */
    const double vs[2] = {0.3, 0.8};
    for (int i = 0; i < 2; i++) {
        sd_params p;
        model m;
        traj t;
        params_default(&p);
        p.mesh_stiffness = SD_KW_CONSTANT;
        p.Fm = p.eps = p.xi = 0.0;
        p.impacts = SD_IMPACTS_BOUNDARY;
        p.backside = SD_BACKSIDE_LITERAL;
        p.x0 = 0.0;
        p.v0 = -vs[i];
        run_to(&p, 2, &t, &m);
        const integ_event *im = first_event(&t, INTEG_EV_IMPACT);
        ok(im != NULL && im->side == MODEL_BACK, "v = %.1f: a back-side impact", vs[i]);
        if (im == NULL)
            continue;
        double ratio = pow(19.0 / 18.0, 10.0 / 19.0) * pow(vs[i], 1.0 / 19.0);
        is_rel(im->f_ikmax / im->f_k, ratio, 1e-12, "v = %.1f: F_ikmax/F_k = %.6f", vs[i],
               ratio);
        ok(im->no_capture == (vs[i] < pow(18.0 / 19.0, 10.0)),
           "v = %.1f: capture %s by rule 5 (threshold 0.5824)", vs[i],
           im->no_capture ? "disabled" : "allowed");
        traj_free(&t);
        model_free(&m);
    }
}

/* ===== (e) fourth-order convergence with contact loss; rk4 vs rk8pd ===== */
static int
poincare(sd_params p, int method, int steps, double tol, int nper, double y[2],
         uint64_t *sep)
{
    model m;
    traj t;
    p.method = method;
    p.steps = steps;
    p.tol = tol;
    int rc = run_to(&p, nper, &t, &m);
    y[0] = t.st.x;
    y[1] = t.st.v;
    *sep = t.cnt.separate[0] + t.cnt.separate[1];
    traj_free(&t);
    model_free(&m);
    return rc;
}

static void
convergence_case(const char *name, double Fm, double omega, double xi, double eps,
                 double rk8_vs_rk4)
{
    sd_params p;
    params_default(&p);
    p.mesh_stiffness = SD_KW_SQUARE;
    p.impacts = SD_IMPACTS_OFF;
    p.Fm = Fm;
    p.omega = omega;
    p.xi = xi;
    p.eps = eps;
    /* The Poincare point after 20 periods from rest. */
    const int steps[4] = {64, 128, 256, 512};
    double y[4][2], yr[2], yf[2];
    uint64_t sep = 0;
    for (int i = 0; i < 4; i++)
        poincare(p, SD_METHOD_RK4, steps[i], 1e-6, 20, y[i], &sep);
    ok(sep >= 10, "%s: contact is lost and regained (%llu separations in 20 periods)", name,
       (unsigned long long)sep);
    for (int i = 0; i < 2; i++) {
        double d1 = hypot(y[i][0] - y[i + 1][0], y[i][1] - y[i + 1][1]);
        double d2 = hypot(y[i + 1][0] - y[i + 2][0], y[i + 1][1] - y[i + 2][1]);
        double order = log2(d1 / d2);
        is_abs(order, 4.0, 0.5, "%s: observed order %.3f from steps %d, %d, %d", name, order,
               steps[i], steps[i + 1], steps[i + 2]);
    }
    /* rk8pd at 1e-14 (steps 64 caps its step at T/64) is the reference. */
    poincare(p, SD_METHOD_RK8PD, 64, 1e-14, 20, yr, &sep);
    double d512 = hypot(y[3][0] - yr[0], y[3][1] - yr[1]);
    printf("# %s: |rk4(512) - rk8pd(1e-14)| = %.3g\n", name, d512);
    is_abs(d512, 0.0, rk8_vs_rk4, "%s: rk4 at 512 steps agrees with rk8pd at 1e-14 to %.0e",
           name, rk8_vs_rk4);
    /* Four times the steps, 256 times closer, down to the reference's own
     * error: the gap must shrink by more than 50. */
    poincare(p, SD_METHOD_RK4, 2048, 1e-6, 20, yf, &sep);
    double d2048 = hypot(yf[0] - yr[0], yf[1] - yr[1]);
    printf("# %s: |rk4(2048) - rk8pd(1e-14)| = %.3g\n", name, d2048);
    ok(d2048 < d512 / 50.0, "%s: the gap shrinks with h^4 (%.2g at 2048 steps)", name, d2048);
    double yk[2];
    poincare(p, SD_METHOD_RKF45, 64, 1e-10, 20, yk, &sep);
    double dk = hypot(yk[0] - yr[0], yk[1] - yr[1]);
    printf("# %s: |rkf45(1e-10) - rk8pd(1e-14)| = %.3g\n", name, dk);
    ok(dk < 1e3 * rk8_vs_rk4, "%s: rkf45 with the same events agrees (%.2g)", name, dk);
}

/* ===== restitution_law viscous and capture_rule load (MODEL.md 6.4) ===== */

/* A free drop onto the drive boundary: k = 1, h = 1, no load, no forcing,
 * from x = 0 at velocity v0 (the gap is crossed at tau = 1/v0). */
static void
drop_params(sd_params *p, double xi, double v0)
{
    params_default(p);
    p->mesh_stiffness = SD_KW_CONSTANT;
    p->Fm = p->eps = 0.0;
    p->xi = xi;
    p->x0 = 0.0;
    p->v0 = v0;
}

static void
test_viscous_restitution(void)
{
    sd_params p;
    model m;
    traj t;
    const double xis[3] = {0.05, 0.2, 0.6};
    for (int i = 0; i < 3; i++) {
        /* The closed form is the restitution of the mesh law itself: with
         * impacts off, MESH_D is the unclamped linear spring-dashpot
         * d'' = -(d + c d'), which leaves d = 0 after half a damped period
         * at exp(-pi zeta/sqrt(1 - zeta^2)) times the entry speed.  RK4 at
         * h ~ 0.01 on a smooth linear ODE: error ~1e-10 (measured below
         * 1e-9); tolerance 1e-8. */
        drop_params(&p, xis[i], 0.5);
        p.impacts = SD_IMPACTS_OFF;
        run_to(&p, 3, &t, &m);
        double z = 0.5 * xis[i], ew = exp(-M_PI * z / sqrt(1.0 - z * z));
        double ev = model_visc_restitution(&m, 1.0, 1.0);
        is_abs(ev, ew, 1e-15, "xi %.2f: e = exp(-pi zeta/sqrt(1-zeta^2)) = %.6f", xis[i], ew);
        const integ_event *c = first_event(&t, INTEG_EV_CONTACT);
        const integ_event *s = first_event(&t, INTEG_EV_SEPARATE);
        ok(c && s, "xi %.2f: the linear mesh law: contact and separation", xis[i]);
        if (c && s)
            is_rel(fabs(s->v) / fabs(c->v), ev, 1e-8,
                   "xi %.2f: linear spring-dashpot rebound %.9f = viscous restitution",
                   xis[i], fabs(s->v) / fabs(c->v));
        traj_free(&t);
        model_free(&m);

        /* The impact law with that restitution and no viscous term
         * (impact_damping 0): Hu-Guo realises its nominal e within 1 % for
         * e >= 0.8 and 1.1 % low at 0.6 (MODEL.md 5.3); tolerance 1.5 %,
         * checked for e >= 0.6 only (at xi 0.6, e = 0.372, it realises
         * 0.349, 6 % low: the law's own drift, not the switch's). */
        drop_params(&p, xis[i], 0.5);
        p.impacts = SD_IMPACTS_BOUNDARY;
        p.restitution_law = SD_RL_VISCOUS;
        p.damping_law = SD_DL_HUGUO;
        p.impact_damping = 0.0;
        run_to(&p, 3, &t, &m);
        const integ_event *im = first_event(&t, INTEG_EV_IMPACT);
        const integ_event *b = first_event(&t, INTEG_EV_BOUNCE);
        ok(im && b, "xi %.2f: viscous restitution: an impact that bounces", xis[i]);
        if (im && b) {
            is_rel(im->lam, 1.5 * (1.0 - ev) / ev / 0.5, 1e-12,
                   "xi %.2f: lambda of the episode from e = %.4f (Hu-Guo)", xis[i], ev);
            if (ev >= 0.6)
                is_rel(b->v_out / b->v_in, ev, 0.015,
                       "xi %.2f: realised restitution %.5f within 1.5 %% of %.5f", xis[i],
                       b->v_out / b->v_in, ev);
        }
        traj_free(&t);
        model_free(&m);
    }

    /* Stiffness and h enter as the spring-dashpot h(k d + c d'):
     * zeta = c sqrt(h/k)/2. */
    drop_params(&p, 0.3, 0.5);
    model_init(&m);
    build(&m, &p);
    double z = 0.15 * sqrt(1.2 / 0.7);
    is_abs(model_visc_restitution(&m, 0.7, 1.2), exp(-M_PI * z / sqrt(1.0 - z * z)), 1e-15,
           "zeta = c sqrt(h/k)/2 at k 0.7, h 1.2");
    ok(model_visc_restitution(&m, 0.0225, 1.0) == 0.0, "zeta = 1: no rebound (e = 0)");
    model_free(&m);

    /* Overdamped (zeta = 1.25 at k = 1): the entry is a capture at once. */
    drop_params(&p, 2.5, 0.5);
    p.impacts = SD_IMPACTS_BOUNDARY;
    p.restitution_law = SD_RL_VISCOUS;
    run_to(&p, 3, &t, &m);
    const integ_event *im = first_event(&t, INTEG_EV_IMPACT);
    const integ_event *cap = first_event(&t, INTEG_EV_CAPTURE);
    ok(im && cap && cap->tau == im->tau && cap->dur == 0.0 && !first_event(&t, INTEG_EV_BOUNCE),
       "overdamped contact: the impact is a capture at the crossing, no bounce");
    ok(t.st.mode == INTEG_MESH_D, "and the pair meshes (mode %s)", integ_mode_name(t.st.mode));
    traj_free(&t);
    model_free(&m);
}

static void
test_load_capture(void)
{
    /* capture_rule load: no capture in an episode whose closed-form peak
     * k[(n+1)v^2/(2k)]^(n/(n+1)) (k = h = 1) exceeds the load F = Fm at the
     * crossing.  Entry speeds chosen so that the peak is 2 Fm and Fm/2;
     * a narrow gap (D = 0.001) so that the load barely changes them. */
    const double Fm = 0.05, n = 10.0 / 9.0, D = 0.001;
    for (int j = 0; j < 2; j++) {
        double f = j == 0 ? 2.0 * Fm : 0.5 * Fm;
        /* v with k[(n+1)v^2/2]^(n/(n+1)) = f; Fm accelerates the flank over
         * the gap from x = 0: v^2 = v0^2 + 2 Fm D. */
        double v = sqrt(2.0 * pow(f, (n + 1.0) / n) / (n + 1.0));
        double v0 = sqrt(v * v - 2.0 * Fm * D);
        sd_params p;
        model m;
        traj t;
        drop_params(&p, 0.05, v0);
        p.Fm = Fm;
        p.D = D;
        p.impacts = SD_IMPACTS_BOUNDARY;
        p.damping_law = SD_DL_HUGUO;
        /* A lossy contact (e 0.8, reading `line`), whose rebound clamps. */
        p.restitution = 0.8;
        p.capture_rule = SD_CAP_LOAD;
        run_to(&p, 20, &t, &m);
        const integ_event *im = first_event(&t, INTEG_EV_IMPACT);
        ok(im != NULL, "load rule, peak %.2f Fm: an impact", f / Fm);
        if (im != NULL) {
            is_rel(im->v_in, v, 1e-9, "entry speed %.6f", v);
            is_rel(im->f_ikmax, f, 1e-9, "closed-form peak %.6f", f);
            ok(im->no_capture == (j == 0), "peak %s the load: capture %s", j == 0 ? ">" : "<",
               j == 0 ? "disabled" : "allowed");
        }
        const integ_event *end = NULL;
        for (size_t i = 0; i < traj_nevents(&t) && end == NULL; i++) {
            const integ_event *e = traj_event_at(&t, i);
            if (e->type == INTEG_EV_BOUNCE || e->type == INTEG_EV_CAPTURE)
                end = e;
        }
        /* Peak above the load: under the constant load the flank does not
         * leave (the clamp lets it turn inside the contact), so without a
         * capture the episode goes on under the impact law (MODEL.md 6.4,
         * capture_rule).  Below: captured at the first turn, as rule 3. */
        if (j == 0)
            ok(end == NULL && t.st.mode == INTEG_IMPACT_D,
               "peak > load: no capture, the episode goes on (mode %s)",
               integ_mode_name(t.st.mode));
        else
            ok(end && end->type == INTEG_EV_CAPTURE && t.st.mode == INTEG_MESH_D,
               "peak < load: the first episode ends in a capture");
        traj_free(&t);
        model_free(&m);
    }
}

/* ===== Grazing contact loss and exact peaks (issue 10, items 1 and 5) =====
 *
 * k = 1, no backlash side reached: in drive mesh the steady orbit is
 * x - D = Fm + A cos(phi), phi = omega tau - psi, with A and psi of
 * test_linear.  Its minimum x - D = Fm - A: with Fm = A (1 - r) the mesh
 * orbit dips below the boundary by r A for a time 2 sqrt(2 r)/omega, and
 * the true motion loses contact once a period; with Fm = A (1 + r) it stays
 * in mesh.  For r = 1e-6 the dip lasts 2.4e-3 against steps of 2.0e-2 and
 * 1.0e-2 at 256 and 512 steps: invisible at the step ends. */
static void
graze_params(sd_params *p)
{
    params_default(p);
    p->mesh_stiffness = SD_KW_CONSTANT;
    p->impacts = SD_IMPACTS_OFF;
    p->D = 1.0;
    p->omega = 1.2;
    p->xi = 0.15;
    p->eps = 0.2;
    p->transient = 0;
}

/* The closed-form steady mesh orbit of graze_params: A, psi (damping c). */
static void
graze_orbit(const sd_params *p, double c, double *A, double *psi)
{
    double w = p->omega, F = p->eps * w * w;
    *A = F / sqrt((1.0 - w * w) * (1.0 - w * w) + c * c * w * w);
    *psi = atan2(c * w, 1.0 - w * w);
}

/* Separations in n periods from the mesh orbit's point at tau = 0. */
static int
graze_run(double r, int method, int steps, int n, uint64_t *sep, double *pmax, double *pmin)
{
    sd_params p;
    model m;
    traj t;
    sd_err e;
    graze_params(&p);
    p.method = method;
    p.steps = steps;
    p.tol = 1e-11;
    model_init(&m);
    if (build(&m, &p) != SD_OK)
        return -1;
    double A, psi;
    graze_orbit(&p, m.c, &A, &psi);
    p.Fm = A * (1.0 + r);   /* r < 0: a dip of |r| A below D */
    p.x0 = p.D + p.Fm + A * cos(psi);
    p.v0 = A * p.omega * sin(psi);
    model_free(&m);
    model_init(&m);
    if (build(&m, &p) != SD_OK)
        return -1;
    traj_init(&t);
    int rc = traj_run(&t, &m, n, NULL, &e);
    if (rc != SD_OK)
        printf("# traj_run: %s\n", e.msg);
    *sep = t.cnt.separate[0] + t.cnt.separate[1];
    *pmax = t.last.pmax;
    *pmin = t.last.pmin;
    traj_free(&t);
    model_free(&m);
    return rc;
}

static void
test_grazing(void)
{
    /* The dip is found from the step's own data when it exceeds the cubic
     * Hermite interpolant's error bound (s^4 |x''''| / 384 ~ 2e-9 A at 256
     * steps) and the RK4 error of the orbit (~1e-9 at 256 steps): relative
     * depths from 1e-2 down to 1e-6 (6e-7 in x) are above both. */
    static const double rs[] = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
    static const int steps[] = {256, 512, 2048, 8192};
    const int n = 5;
    for (size_t i = 0; i < sizeof rs / sizeof rs[0]; i++)
        for (int sg = -1; sg <= 1; sg += 2) {
            double r = sg * rs[i], pmax, pmin;
            uint64_t sep;
            int same = 1;
            char what[128] = "";
            for (size_t j = 0; j < sizeof steps / sizeof steps[0] + 1; j++) {
                int rk8 = j == sizeof steps / sizeof steps[0];
                if (graze_run(r, rk8 ? SD_METHOD_RK8PD : SD_METHOD_RK4, rk8 ? 512 : steps[j], n,
                              &sep, &pmax, &pmin) != SD_OK) {
                    same = 0;
                    break;
                }
                size_t len = strlen(what);
                snprintf(what + len, sizeof what - len, " %llu", (unsigned long long)sep);
                /* One contact loss per period when the orbit dips (r < 0). */
                if (sep != (r < 0.0 ? (uint64_t)n : 0))
                    same = 0;
            }
            ok(same, "%s %.0e A: separations in %d periods (rk4 256, 512, 2048, 8192 steps, "
               "rk8pd):%s", r < 0.0 ? "dip below D by" : "clearance", fabs(r), n, what);
        }
}

/* ===== (h) the fast loops against the general RK4 =====
 *
 * The integrator has one RK4 for the general path (rk4_from in
 * integrate-step.c) and the same step written out per mode in the fast
 * loops (fast_run, fast_impact in integrate-fast.c),
 * kept for speed (bench/bench-sweep: the mesh loop does an interval in
 * about a quarter of the general path's instructions).  They order the
 * arithmetic differently (the loops use the products h k and h c of the
 * stage table, the impact loop the deformation d = x -+ D), so they agree
 * to rounding, not bit for bit.  integ_interval with a tangent vector takes
 * the general path, without one the fast loop: every interval of an orbit
 * that has no event either way is compared.  One step from the same state
 * differs by a few rounding errors of its terms, which are of the size of
 * |x| + D and |x'| + |x''| h: 8 ulp of that is the bound (measured: under 1), far below the
 * RK4 truncation error (~1e-10 per step here). */
static void
fast_vs_general(const char *name, int impacts, double Fm, double omega, double xi, double eps)
{
    sd_params p;
    params_default(&p);
    p.impacts = impacts;
    p.impact_steps = SD_ISTEP_PLAIN;   /* graded sub-steps are the general path's alone */
    p.mesh_stiffness = SD_KW_SQUARE;   /* stiffness jumps: time events inside the period */
    p.Fm = Fm;
    p.omega = omega;
    p.xi = xi;
    p.eps = eps;
    p.steps = 256;
    model m;
    traj t;
    if (run_to(&p, 50, &t, &m) != SD_OK) {
        ok(0, "%s: 50 periods", name);
        return;
    }
    integ_ws wf, wg;
    integ_ws_init(&wf);
    integ_ws_init(&wg);
    integ_state st = t.st;
    sd_err e;
    int nmode[INTEG_NMODES] = {0}, rc = SD_OK;
    double worst = 0.0;
    for (int k = 0; k < 20 && rc == SD_OK; k++)
        for (int i = 0; i < m.nivl && rc == SD_OK; i++) {
            integ_state a = st, b = st;
            double w[INTEG_TAN] = {1.0, 0.0, 0.0, 0.0};
            uint64_t lf = wf.n_loc, lg = wg.n_loc;
            rc = integ_interval(&wf, &m, &a, i, NULL, &e);
            if (rc == SD_OK)
                rc = integ_interval(&wg, &m, &b, i, w, &e);
            if (rc == SD_OK && a.mode == st.mode && b.mode == st.mode && wf.n_loc == lf
                && wg.n_loc == lg && a.clamped == st.clamped && b.clamped == st.clamped) {
                double h = m.ivl[i].h, sx = fabs(st.x) + m.D, sv = fabs(st.v) + 4.0 * h * sx;
                double ex = fabs(a.x - b.x) / (8.0 * DBL_EPSILON * sx);
                double ev = fabs(a.v - b.v) / (8.0 * DBL_EPSILON * sv);
                worst = tap_worst(worst, tap_worst(ex, ev));
                nmode[st.mode]++;
            }
            st = a;
        }
    ok(rc == SD_OK, "%s: 20 periods interval by interval", name);
    char what[160];
    snprintf(what, sizeof what, "gap %d, mesh_d %d, mesh_k %d, impact_d %d, impact_k %d",
             nmode[INTEG_GAP], nmode[INTEG_MESH_D], nmode[INTEG_MESH_K], nmode[INTEG_IMPACT_D],
             nmode[INTEG_IMPACT_K]);
    int covered = impacts == SD_IMPACTS_OFF
                      ? nmode[INTEG_GAP] > 0 && nmode[INTEG_MESH_D] > 0 && nmode[INTEG_MESH_K] > 0
                      : nmode[INTEG_IMPACT_D] > 0 && nmode[INTEG_IMPACT_K] > 0;
    ok(covered && worst <= 1.0, "%s: fast loop and general RK4 agree to %.2g of 8 ulp (%s)",
       name, worst, what);
    integ_ws_free(&wf);
    integ_ws_free(&wg);
    traj_free(&t);
    model_free(&m);
}

/* The peak force of the same orbit away from grazing (r = 0.5): P = (x - D)
 * + c x' = Fm + A sqrt(1 + (c omega)^2) cos(phi + beta), so pmax and pmin
 * are Fm +- A sqrt(1 + (c omega)^2).  Sampled at step ends it is low by up
 * to P'' (s/2)^2 / 2 ~ 1e-5 at 512 steps; from the interpolant the error is
 * s^4 |P''''| / 384 ~ 2e-11 plus the orbit's RK4 error (3e-10 at 512
 * steps, test_linear): 2e-9 leaves a margin. */
static void
test_exact_peak(void)
{
    static const double oms[] = {0.7, 1.2, 1.9};
    for (size_t i = 0; i < sizeof oms / sizeof oms[0]; i++) {
        sd_params p;
        model m;
        traj t;
        sd_err e;
        graze_params(&p);
        p.omega = oms[i];
        p.steps = 512;
        model_init(&m);
        if (build(&m, &p) != SD_OK)
            return;
        double A, psi;
        graze_orbit(&p, m.c, &A, &psi);
        double c = m.c;
        p.Fm = 1.5 * A;
        p.x0 = p.D + p.Fm + A * cos(psi);
        p.v0 = A * p.omega * sin(psi);
        model_free(&m);
        model_init(&m);
        if (build(&m, &p) != SD_OK)
            return;
        traj_init(&t);
        ok(traj_run(&t, &m, 3, NULL, &e) == SD_OK, "peak, omega %.1f: 3 periods", oms[i]);
        double amp = A * sqrt(1.0 + c * c * p.omega * p.omega);
        ok(t.cnt.separate[0] == 0, "peak, omega %.1f: the orbit stays in mesh", oms[i]);
        is_abs(t.last.pmax, p.Fm + amp, 2e-9, "peak, omega %.1f: pmax = Fm + A sqrt(1 + (c w)^2)",
               oms[i]);
        is_abs(t.last.pmin, p.Fm - amp, 2e-9, "peak, omega %.1f: pmin = Fm - A sqrt(1 + (c w)^2)",
               oms[i]);
        traj_free(&t);
        model_free(&m);
    }
}

int
main(void)
{
    sd_params p;
    sd_err e;
    gsl_set_error_handler_off();
    params_default(&p);
    if (geom_compute(&p, &G, &e) != SD_OK) {
        printf("Bail out! %s\n", e.msg);
        return 1;
    }
    test_linear();
    test_energy();
    test_drop();
    test_backside_rule();
    test_viscous_restitution();
    test_load_capture();
    test_grazing();
    test_exact_peak();
    fast_vs_general("impacts off", SD_IMPACTS_OFF, 0.1, 1.2, 0.15, 0.2);
    fast_vs_general("impacts boundary", SD_IMPACTS_BOUNDARY, 0.1, 1.2, 0.15, 0.2);
    /* The reference point of the issue (chaotic without impacts, so 20
     * periods amplify the step error by ~1e2: measured 2.0e-7 at 512
     * steps) and a period-1 orbit with contact loss (measured 4.6e-10). */
    convergence_case("Fm 0.1 omega 1.2 xi 0.15 eps 0.2", 0.1, 1.2, 0.15, 0.2, 1e-6);
    convergence_case("Fm 0.1 omega 2.0 xi 0.3 eps 0.2", 0.1, 2.0, 0.3, 0.2, 3e-9);
    return tap_done();
}
