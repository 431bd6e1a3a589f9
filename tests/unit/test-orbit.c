/* test-orbit.c - periodic orbits by Newton shooting (issue 15): the Meissner
 * closed form of the monodromy, the variational monodromy against central
 * differences of the map, and an unstable P-1 inside a P-2 window. */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/model.h"
#include "core/integrate.h"
#include "core/trajectory.h"
#include "core/period.h"
#include "core/lyapunov.h"
#include "core/orbit.h"
#include "tap.h"
#include "mat2.h"

static geom_pair G;

static int
build(const sd_params *p, model *m)
{
    sd_err e;
    model_init(m);
    if (model_build(m, p, &G, NULL, &e) != SD_OK) {
        printf("# %s\n", e.msg);
        return -1;
    }
    return 0;
}

/* A trajectory after n periods from rest. */
static int
settle(const model *m, int n, traj *t)
{
    sd_err e;
    traj_init(t);
    if (traj_reset(t, m, &e) != SD_OK || traj_run(t, m, n, NULL, &e) != SD_OK) {
        printf("# %s\n", e.msg);
        return -1;
    }
    return 0;
}

/* The Meissner monodromy of w'' + c w' + k(u) w = 0 over one period T, k
 * the square wave k_hi on the phases [0, phi_s), k_lo on [phi_s, 1), phase
 * phi = frac(phase0 + u/T) (h = 1 without contact tables): the product of
 * the segments' exponentials, later on the left. */
static void
meissner(double c, double k_hi, double k_lo, double phi_s, double phase0, double T,
         double M[2][2])
{
    double cut[4] = {0.0, 0.0, 0.0, T};
    int nc = 1;
    double ua = (1.0 - phase0) * T, ub = fmod(phi_s - phase0 + 1.0, 1.0) * T;
    if (ua > 0.0 && ua < T)
        cut[nc++] = ua;
    if (ub > 0.0 && ub < T)
        cut[nc++] = ub;
    if (nc == 3 && cut[1] > cut[2]) {
        double x = cut[1];
        cut[1] = cut[2];
        cut[2] = x;
    }
    cut[nc] = T;
    M[0][0] = M[1][1] = 1.0;
    M[0][1] = M[1][0] = 0.0;
    for (int i = 0; i < nc; i++) {
        double mid = 0.5 * (cut[i] + cut[i + 1]);
        double ph = fmod(phase0 + mid / T, 1.0);
        double k = ph < phi_s ? k_hi : k_lo, E[2][2], P[2][2];
        expm_osc(k, c, cut[i + 1] - cut[i], E);
        mul2(E, M, P);
        for (int r = 0; r < 2; r++)
            for (int q = 0; q < 2; q++)
                M[r][q] = P[r][q];
    }
}

static int
count_mode(const orbit_result *r, int mode)
{
    int n = 0;
    for (int i = 0; i < r->nseg; i++)
        n += r->seg[i].mode == mode;
    return n;
}

int
main(void)
{
    sd_params p;
    sd_err e;
    model m;
    traj t;
    orbit_result r;
    gsl_set_error_handler_off();
    params_default(&p);
    if (geom_compute(&p, &G, &e) != SD_OK) {
        printf("Bail out! %s\n", e.msg);
        return 1;
    }

    /* ===== 1. Meissner: square-wave stiffness in permanent contact =====
     * Fm 1, D 0 and a small forcing keep x > 0 (MESH_D) all the time; the
     * tangent obeys w'' + c w' + k(u) w = 0 with the two-level k.  The
     * variational monodromy is RK4 on the grid, whose intervals end at the
     * zone switches, so its error is the RK4 error over each smooth piece:
     * O(h^4 a^2) per unit time, below 1e-12 at 4096 steps, well inside the
     * 1e-10 asked for. */
    const double phases[2] = {0.0, 0.37};
    for (int ph = 0; ph < 2; ph++) {
        params_default(&p);
        p.mesh_stiffness = SD_KW_SQUARE;
        p.impacts = SD_IMPACTS_OFF;
        p.kratio = 1.6;
        p.D = 0.0;
        p.Fm = 1.0;
        p.eps = 0.05;
        p.xi = 0.07;
        p.omega = 1.3;
        p.phase0 = phases[ph];
        p.steps = 4096;
        if (build(&p, &m) != 0) {
            ok(0, "Meissner model");
            continue;
        }
        integ_state st;
        integ_state_init(&st, &m, 1.0, 0.0);
        int rc = orbit_shoot(&m, &st, 1, NULL, NULL, &r, &e);
        ok(rc == SD_OK, "Meissner (phase0 %g): Newton converges: %s", p.phase0,
           rc == SD_OK ? "yes" : e.msg);
        if (rc != SD_OK) {
            model_free(&m);
            continue;
        }
        ok(r.nseg_total == 1 && r.seg[0].mode == INTEG_MESH_D,
           "the orbit stays in drive contact (%d segments)", r.nseg_total);
        ok(r.jac == ORBIT_JAC_VAR, "impacts off: the variational monodromy");
        double k_lo = 1.0 / (1.0 + (p.kratio - 1.0) * m.phi_s), k_hi = p.kratio * k_lo;
        double c = p.xi_factor * p.xi, Mc[2][2], re[2], im[2];
        meissner(c, k_hi, k_lo, m.phi_s, p.phase0, m.T, Mc);
        lyap_eig2(Mc, re, im);
        double dM = mat_dist(r.M, Mc);
        printf("# closed form [%.15f %.15f; %.15f %.15f], |M - Mc| = %.3g\n", Mc[0][0],
               Mc[0][1], Mc[1][0], Mc[1][1], dM);
        is_abs(dM, 0.0, 1e-10, "monodromy = the product of the exponentials (%.3g)", dM);
        is_abs(r.mu_re[0], re[0], 1e-10, "mu1 real part %.15f", r.mu_re[0]);
        is_abs(r.mu_re[1], re[1], 1e-10, "mu2 real part %.15f", r.mu_re[1]);
        is_abs(fabs(r.mu_im[0]), fabs(im[0]), 1e-10, "imaginary part %.15f", r.mu_im[0]);
        /* Liouville: mu1 mu2 = det M = exp(-trace of the damping) = exp(-c T). */
        double prod = r.mu_re[0] * r.mu_re[1] - r.mu_im[0] * r.mu_im[1];
        is_abs(prod, exp(-c * m.T), 1e-10, "Liouville: mu1 mu2 = exp(-c_xi xi T) = %.15f (%.15f)",
               exp(-c * m.T), prod);
        model_free(&m);
    }

    /* ===== 2. Variational monodromy against central differences =====
     * With impacts off, orbits with gap, drive-contact and back-contact
     * segments (each contact entry and exit a saltation).  The map is the
     * rk4 integrator: the central difference errs by h^2/6 |P'''| plus the
     * map's noise over h (rounding and the event location, INTEG_TLOC =
     * 1e-13 in tau, a few 1e-13 in x'): at h = 1e-5 both near 1e-8, so the
     * difference must be below 1e-6 of the monodromy's size; the saltation
     * matrices missing would be an O(c) = O(0.1) error. */
    const double om[3] = {0.6, 1.35, 1.5};
    for (int k = 0; k < 3; k++) {
        params_default(&p);
        p.mesh_stiffness = SD_KW_SQUARE;
        p.impacts = SD_IMPACTS_OFF;
        p.Fm = 0.1;
        p.xi = 0.05;
        p.eps = 0.6;
        p.omega = om[k];
        if (build(&p, &m) != 0 || settle(&m, 1200, &t) != 0) {
            ok(0, "omega %g: settled", om[k]);
            continue;
        }
        size_t np = traj_npoints(&t);
        int per = period_detect(traj_points(&t) + np - 200, 200, PERIOD_PMAX,
                                period_tol_abs(&m), NULL);
        int rc = per > 0 ? orbit_shoot(&m, &t.st, per, NULL, NULL, &r, &e) : SD_EFAILED;
        ok(rc == SD_OK, "omega %g: P-%d orbit shot: %s", om[k], per, rc == SD_OK ? "yes" : e.msg);
        if (rc == SD_OK) {
            int ng = count_mode(&r, INTEG_GAP), nd = count_mode(&r, INTEG_MESH_D),
                nk = count_mode(&r, INTEG_MESH_K);
            printf("# omega %g: P-%d, segments gap %d, mesh_d %d, mesh_k %d\n", om[k], per, ng,
                   nd, nk);
            ok(ng > 0 && nd > 0 && nk > 0, "omega %g: gap, drive and back segments", om[k]);
            double Mf[2][2];
            rc = orbit_monodromy(&m, &r.st, 0, per, ORBIT_JAC_FD, 1e-5, Mf, &e);
            double d = rc == SD_OK ? mat_dist(r.M, Mf) : HUGE_VAL, s = mat_max(r.M);
            printf("# variational [%.12g %.12g; %.12g %.12g], |M - Mfd| = %.3g\n", r.M[0][0],
                   r.M[0][1], r.M[1][0], r.M[1][1], d);
            ok(d < 1e-6 * (s > 1.0 ? s : 1.0), "omega %g: variational = central differences "
               "(%.3g of %.3g)", om[k], d, s);
        }
        traj_free(&t);
        model_free(&m);
    }

    /* With impacts the monodromy is variational too (test-orbit-impact
     * checks it against differences); its exponent ln|mu1|/(N T) must agree
     * with the Benettin exponent
     * (rk4, the same event logic in both copies) on a stable impacting orbit
     * within the latter's statistical error (4 standard errors). */
    {
        params_default(&p);
        p.mesh_stiffness = SD_KW_SQUARE;
        p.Fm = 0.1;
        p.xi = 0.15;
        p.eps = 0.2;
        p.omega = 0.75;
        if (build(&p, &m) == 0 && settle(&m, 700, &t) == 0) {
            int rc = orbit_shoot(&m, &t.st, 2, NULL, NULL, &r, &e);
            ok(rc == SD_OK && r.jac == ORBIT_JAC_VAR && count_mode(&r, INTEG_IMPACT_D) > 0,
               "impacting P-2 shot with the variational monodromy: %s",
               rc == SD_OK ? "yes" : e.msg);
            lyap_result lb;
            int rb = lyap_benettin(&m, &t.st, 4000, 0.0, NULL, NULL, &lb, &e);
            ok(rb == SD_OK, "Benettin exponent");
            if (rc == SD_OK && rb == SD_OK) {
                printf("# orbit lambda %.6f, Benettin %.6f (se %.2g)\n", r.lambda, lb.lambda,
                       lb.se);
                is_abs(r.lambda, lb.lambda, 4.0 * lb.se, "orbit exponent %.6f = Benettin %.6f",
                       r.lambda, lb.lambda);
            }
            traj_free(&t);
        } else
            ok(0, "impacting P-2 settled");
        model_free(&m);
    }

    /* ===== 4. An unstable P-1 inside a P-2 window =====
     * With the square-wave stand-in at Fm 0.1, xi 0.15, eps 0.2, omega 0.75 the attractor is a P-2 (with
     * impacts, and as well with impacts off).  orbit 1 from a point of it
     * finds the P-1 the P-2 doubled from: a fixed point of the map (checked
     * by mapping it once more) with a multiplier below -1. */
    for (int imp = 0; imp < 2; imp++) {
        params_default(&p);
        p.mesh_stiffness = SD_KW_SQUARE;
        p.Fm = 0.1;
        p.xi = 0.15;
        p.eps = 0.2;
        p.omega = 0.75;
        p.impacts = imp ? SD_IMPACTS_BOUNDARY : SD_IMPACTS_OFF;
        if (build(&p, &m) != 0 || settle(&m, 700, &t) != 0) {
            ok(0, "P-2 window settled");
            continue;
        }
        size_t np = traj_npoints(&t);
        int per = period_detect(traj_points(&t) + np - 200, 200, PERIOD_PMAX,
                                period_tol_abs(&m), NULL);
        ok(per == 2, "impacts %s: the attractor is a P-2 (P-%d)", imp ? "on" : "off", per);
        int rc = orbit_shoot(&m, &t.st, 1, NULL, NULL, &r, &e);
        ok(rc == SD_OK, "orbit 1 converges: %s", rc == SD_OK ? "yes" : e.msg);
        if (rc == SD_OK) {
            printf("# P-1 at x %.12f v %.12f, %.3g from the state; mu %.10f %.10f\n", r.st.x,
                   r.st.v, r.dz, r.mu_re[0], r.mu_re[1]);
            ok(r.mu_im[0] == 0.0 && r.mu_re[0] < -1.0 && !r.stable,
               "a multiplier below -1: %.6f (unstable)", r.mu_re[0]);
            ok(r.dz > 1e-3, "a different orbit from the P-2 the state was on (%.3g away)", r.dz);
            integ_state img;
            rc = orbit_map(&m, &r.st, 0, r.st.x, r.st.v, 1, &img, NULL, NULL, &e);
            double d = rc == SD_OK ? fmax(fabs(img.x - r.st.x), fabs(img.v - r.st.v)) : HUGE_VAL;
            ok(d < 1e-9, "P(z) = z to %.3g (Newton tolerance 1e-10, and one more map)", d);
        }
        /* The P-2 itself: stable, its points those of the run. */
        rc = orbit_shoot(&m, &t.st, 2, NULL, NULL, &r, &e);
        ok(rc == SD_OK && r.stable && r.iters == 0
               && fabs(r.x[0] - t.st.x) < 1e-9 && fabs(r.v[0] - t.st.v) < 1e-9,
           "orbit 2 is the run's P-2 (stable, %d Newton steps)", rc == SD_OK ? r.iters : -1);
        traj_free(&t);
        model_free(&m);
    }

    /* A start inside an impact episode: the map runs from the first
     * interval start outside it, and the multipliers are those of the
     * orbit whatever the section (similar monodromies; central differences
     * at h 1e-5 agree to about 1e-8, so 1e-6). */
    {
        params_default(&p);
        p.mesh_stiffness = SD_KW_SQUARE;
        p.Fm = 0.1;
        p.xi = 0.15;
        p.eps = 0.2;
        p.omega = 1.4;
        if (build(&p, &m) == 0 && settle(&m, 1200, &t) == 0) {
            ok(integ_mode_is_impact(t.st.mode), "omega 1.4: the state is inside an impact (%s)",
               integ_mode_name(t.st.mode));
            orbit_result r2;
            int rc = orbit_shoot(&m, &t.st, 3, NULL, NULL, &r, &e);
            ok(rc == SD_OK && r.sec > 0, "P-3 shot from a later section (interval %d, u %.6g): %s",
               r.sec, r.sec_u, rc == SD_OK ? "yes" : e.msg);
            ok(rc == SD_OK && r.dz < 1e-8 && integ_mode_is_impact(r.st.mode),
               "the orbit is the settled one, reported at the start's phase (%.3g away)", r.dz);
            /* The next Poincare point, outside the episode or not, as a second start. */
            integ_state nx;
            int rc2 = orbit_map(&m, &t.st, 0, t.st.x, t.st.v, 1, &nx, NULL, NULL, &e);
            if (rc2 == SD_OK)
                rc2 = orbit_shoot(&m, &nx, 3, NULL, NULL, &r2, &e);
            ok(rc2 == SD_OK, "the same orbit from its next point: %s", rc2 == SD_OK ? "yes" : e.msg);
            if (rc == SD_OK && rc2 == SD_OK) {
                printf("# sections %d and %d: mu %.10f%+.10fi, %.10f%+.10fi\n", r.sec, r2.sec,
                       r.mu_re[0], r.mu_im[0], r2.mu_re[0], r2.mu_im[0]);
                is_abs(r.mu_re[0], r2.mu_re[0], 1e-6, "mu1 independent of the section");
                is_abs(r.mu_re[1], r2.mu_re[1], 1e-6, "mu2 independent of the section");
                is_abs(fabs(r.mu_im[0]), fabs(r2.mu_im[0]), 1e-6, "|Im mu| likewise");
            }
            traj_free(&t);
        } else
            ok(0, "omega 1.4 settled");
        model_free(&m);
    }

    /* Bad input changes nothing and says why. */
    {
        params_default(&p);
        p.mesh_stiffness = SD_KW_SQUARE;
        if (build(&p, &m) == 0) {
            integ_state st;
            integ_state_init(&st, &m, 0.0, 0.0);
            ok(orbit_shoot(&m, &st, 0, NULL, NULL, &r, &e) == SD_EINVAL, "N 0 refused: %s",
               e.msg);
            ok(orbit_shoot(&m, &st, ORBIT_NMAX + 1, NULL, NULL, &r, &e) == SD_EINVAL,
               "N past %d refused", ORBIT_NMAX);
            orbit_opts o;
            orbit_opts_default(&o);
            o.jac = ORBIT_JAC_VAR;
            model mf;
            p.impacts = SD_IMPACTS_FULL;
            if (build(&p, &mf) == 0)
                ok(orbit_shoot(&mf, &st, 1, &o, NULL, &r, &e) == SD_EINVAL,
                   "variational with impacts full refused: %s", e.msg);
            else
                ok(0, "model with impacts full");
            model_free(&mf);
            ok(orbit_map(&m, &st, m.nivl, 0.0, 0.0, 1, &st, NULL, NULL, &e) == SD_EINVAL,
               "a section past the grid refused: %s", e.msg);
        } else
            ok(0, "model for the bad input");
        model_free(&m);
    }
    return tap_done();
}
