/* test-orbit-impact.c - the variational monodromy through impact episodes
 * (issue 21 item 1): a linear impact oscillator against the closed form of
 * matrix exponentials and saltation matrices, and four impacting orbits of
 * the default reading against Richardson-extrapolated finite differences of
 * the map and against Liouville's formula. */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/pipeline.h"
#include "core/model.h"
#include "core/integrate.h"
#include "core/trajectory.h"
#include "core/period.h"
#include "core/lyapunov.h"
#include "core/orbit.h"
#include "core/reading.h"
#include "tap.h"
#include "mat2.h"

static sd_pipeline PL;

/* The model of p with the REPL's tables (p->mesh_stiffness table needs them). */
static int
build(const sd_params *p, model *m)
{
    sd_err e;
    model_init(m);
    if (pipe_update(&PL, p, &e) != SD_OK || model_build(m, p, &PL.geom, &PL.mesh, &e) != SD_OK) {
        printf("# %s\n", e.msg);
        return -1;
    }
    return 0;
}

/* The orbit of period N of the attractor reached from rest after n periods. */
static int
settled_orbit(const model *m, int n, int N, orbit_result *r)
{
    sd_err e;
    traj t;
    traj_init(&t);
    int rc = traj_reset(&t, m, &e);
    if (rc == SD_OK)
        rc = traj_run(&t, m, n, NULL, &e);
    if (rc == SD_OK)
        rc = orbit_shoot(m, &t.st, N, NULL, NULL, r, &e);
    if (rc != SD_OK)
        printf("# %s\n", e.msg);
    traj_free(&t);
    return rc;
}

/* exp(A t) of a segment: the damped oscillator's (mat2.h), and free
 * flight, a = b = 0, [[1, t], [0, 1]]. */
static void
expm(double a, double b, double t, double E[2][2])
{
    if (a == 0.0 && b == 0.0) {
        E[0][0] = E[1][1] = 1.0;
        E[0][1] = t;
        E[1][0] = 0.0;
        return;
    }
    expm_osc(a, b, t, E);
}

static double
det2(const double A[2][2])
{
    return A[0][0] * A[1][1] - A[0][1] * A[1][0];
}

/* The forcing F at local time u of a period. */
static double
forcing(const model *m, double u)
{
    return m->Fm + m->famp * cos(m->omega * u);
}

/* In contact with a force: the linear regime of the step that ends at the
 * sample (a clamped impact has P = 0 exactly, the gap too). */
static int
in_contact(const integ_sample *s)
{
    return s->mode != INTEG_GAP && s->P != 0.0;
}

/* The orbit's samples from its period start, walked as a piecewise-linear
 * system with h = 1 (friction off) and unit mass: each step a segment of
 * free flight or of the spring-dashpot (k of the sample, c), and at two
 * samples of one instant with different modes the saltation matrix
 * I + (f+ - f-) grad g^T / (grad g . f-) from the samples' forces: a
 * crossing of x = +-D (grad g = (1, 0)) unless the change is a capture
 * (impact to mesh on the surface x' = 0, grad g = (0, 1)).  Also returns
 * the time in contact and the product of the capture determinants, the
 * two factors of Liouville's formula for this model. */
static int
closed_form(const model *m, const orbit_result *r, double Mc[2][2], double *tcon,
            double *dsalt, int *nsalt)
{
    sd_err e;
    integ_sample *smp;
    size_t ns;
    orbit_result tr = *r;
    if (orbit_trace(m, &r->st, r->N, &tr, &smp, &ns, &e) != SD_OK) {
        printf("# %s\n", e.msg);
        return -1;
    }
    const double c = m->c, tau0 = integ_tau(&r->st, m);
    Mc[0][0] = Mc[1][1] = 1.0;
    Mc[0][1] = Mc[1][0] = 0.0;
    *tcon = 0.0;
    *dsalt = 1.0;
    *nsalt = 0;
    for (size_t i = 1; i < ns; i++) {
        const integ_sample *a = &smp[i - 1], *b = &smp[i];
        double dt = b->tau - a->tau, E[2][2];
        if (dt == 0.0 && a->mode != b->mode) {
            double S[2][2] = {{1.0, 0.0}, {0.0, 1.0}};
            double u = fmod(b->tau - tau0, m->T);
            double am = forcing(m, u) - a->P, ap = forcing(m, u) - b->P;
            int capture = integ_mode_is_impact(a->mode) && !integ_mode_is_impact(b->mode)
                          && b->mode != INTEG_GAP;
            if (capture)
                S[1][1] = ap / am;
            else
                S[1][0] = (ap - am) / b->v;
            *dsalt *= det2(S);
            (*nsalt)++;
            mul2(S, Mc, Mc);
            continue;
        }
        if (!(dt > 0.0))
            continue;
        if (in_contact(b)) {
            expm(b->k, c, dt, E);
            *tcon += dt;
        } else {
            expm(0.0, 0.0, dt, E);
        }
        mul2(E, Mc, Mc);
    }
    free(smp);
    return 0;
}

/* The orbit's contact modes over its period, as text, and whether one is held. */
static int
has_mode(const orbit_result *r, int mode)
{
    for (int i = 0; i < r->nseg; i++)
        if (r->seg[i].mode == mode)
            return 1;
    return 0;
}

static int
episodes(const orbit_result *r)
{
    int n = 0;
    for (int i = 0; i < r->nseg; i++)
        n += integ_mode_is_impact(r->seg[i].mode)
             && (i == 0 || !integ_mode_is_impact(r->seg[i - 1].mode));
    /* An episode across the period start is one, not two. */
    if (r->nseg > 1 && integ_mode_is_impact(r->seg[0].mode)
        && integ_mode_is_impact(r->seg[r->nseg - 1].mode))
        n--;
    return n;
}

int
main(void)
{
    sd_params p;
    sd_err e;
    model m;
    orbit_result r;
    gsl_set_error_handler_off();
    pipe_init(&PL);

    /* ===== 1. A linear impact oscillator: closed form =====
     * contact_index 1, constant stiffness, friction off (h = 1), the default
     * elastic reading (e = 1: no lambda-bar, the viscous term kept in
     * contact): the contact is the spring-dashpot k d + c d' clamped to
     * compression, the gap free flight, so the tangent of each segment is a
     * matrix exponential and each event a saltation matrix of the samples'
     * forces.  RK4 at 4096 steps errs by about 1e-13 on each smooth piece
     * (test-orbit's Meissner case), and the events are located to 1e-13 in
     * tau, so 1e-10 holds with room.  Cases: a P-1 with one drive episode
     * per period (a bounce), a P-1 with a drive and a back episode, and a
     * P-3 with a drive and a back episode that both end in captures. */
    struct {
        double Fm, eps, omega;
        int N, nep;
        int capture;
    } lin[3] = {{0.1, 0.3, 0.6, 1, 1, 0}, {0.1, 0.3, 0.4, 1, 2, 0}, {0.1, 0.3, 1.5, 3, 2, 1}};
    for (int k = 0; k < 3; k++) {
        params_default(&p);
        p.contact_index = 1.0;
        p.mesh_stiffness = SD_KW_CONSTANT;
        p.friction = SD_OFF;
        p.Fm = lin[k].Fm;
        p.xi = 0.15;
        p.eps = lin[k].eps;
        p.omega = lin[k].omega;
        p.steps = 4096;
        if (build(&p, &m) != 0 || settled_orbit(&m, 600, lin[k].N, &r) != SD_OK) {
            ok(0, "linear oscillator, omega %g: orbit", lin[k].omega);
            model_free(&m);
            continue;
        }
        ok(r.jac == ORBIT_JAC_VAR, "omega %g: the monodromy is the variational one", p.omega);
        ok(episodes(&r) == lin[k].nep && (!lin[k].capture || has_mode(&r, INTEG_MESH_D)),
           "omega %g: P-%d with %d impact episodes over its period (%d)%s", p.omega, r.N,
           lin[k].nep, episodes(&r), lin[k].capture ? ", ending in captures" : "");
        double Mc[2][2], tc, ds;
        int nsalt;
        if (closed_form(&m, &r, Mc, &tc, &ds, &nsalt) != 0) {
            ok(0, "closed form");
            model_free(&m);
            continue;
        }
        /* The walk starts at the period start; the monodromy is taken at
         * the section (the first interval start outside an episode): equal
         * matrices at section 0, similar ones otherwise. */
        double Mv[2][2];
        int rc = lyap_monodromy(&m, &r.sec_st, r.sec, r.N, Mv, NULL, &e);
        ok(rc == SD_OK, "variational monodromy at the section: %s", rc == SD_OK ? "yes" : e.msg);
        printf("# omega %g: section %d, %d saltations; closed [%.14f %.14f; %.14f %.14f]\n",
               p.omega, r.sec, nsalt, Mc[0][0], Mc[0][1], Mc[1][0], Mc[1][1]);
        printf("#   variational [%.14f %.14f; %.14f %.14f]\n", Mv[0][0], Mv[0][1], Mv[1][0],
               Mv[1][1]);
        if (r.sec == 0) {
            double d = mat_dist(Mv, Mc);
            is_abs(d, 0.0, 1e-10, "omega %g: monodromy = closed form (%.3g)", p.omega, d);
        }
        is_abs(Mv[0][0] + Mv[1][1], Mc[0][0] + Mc[1][1], 1e-10,
               "omega %g: trace = closed form's %.14f", p.omega, Mc[0][0] + Mc[1][1]);
        is_abs(det2(Mv), det2(Mc), 1e-10, "omega %g: determinant = closed form's %.14f",
               p.omega, det2(Mc));
        /* Liouville for this model: det = exp(-c t_contact) times the
         * capture determinants (the crossings' are 1). */
        is_abs(det2(Mc), exp(-m.c * tc) * ds, 1e-10,
               "omega %g: closed-form det = exp(-c %.6f) x %.10f", p.omega, tc, ds);
        model_free(&m);
    }

    /* ===== 2. The default reading: variational against finite differences =====
     * d^(10/9) contact on the geometric tables, friction on.  The check is
     * central differences at relative steps h = 1e-4 and h/2, Richardson-
     * extrapolated (their O(h^2) terms cancel, leaving O(h^4) ~ 1e-16 and the
     * map's noise over h, rounding and 1e-13 event location, about 1e-9).
     * Both are converged to well below 1e-8 at 2048 steps (the map's
     * discretisation, measured: 2.5e-7 at 512, 1e-9 at 2048), so they
     * must agree to 1e-8 of the monodromy's size.  Orbits: a P-1 with one
     * bounce per period, a P-3 whose drive episodes end in a capture, a
     * P-3 with back-side impacts, and the README's P-2 (unstable here)
     * close to its grazing, with a drive margin of 1.5e-3.  There the map's
     * higher derivatives grow as the margin shrinks, and the differences
     * need a step small against the margin: 2e-5 and 1e-5 (measured: the
     * pair 1e-4, 5e-5 leaves 3.4e-7, this pair 4.7e-10). */
    struct {
        double Fm, xi, eps, omega;
        int N;
        double x0, v0;   /* start (0 0: from rest, settled) */
        double h;        /* the differences' relative step */
        const char *what;
        const char *reading;   /* NULL: the default */
    } dr[5] = {{0.1, 0.15, 0.2, 2.0, 1, 0, 0, 1e-4, "P-1, one bounce a period", NULL},
               {0.05, 0.1, 0.5, 1.5, 3, 0, 0, 1e-4, "P-3 with a capture", NULL},
               {0.1, 0.15, 0.2, 1.4, 3, 0, 0, 1e-4, "P-3 with back-side impacts", NULL},
               {0.1, 0.15, 0.2, 0.869, 2, 0.158376591991, 0.0301329614459, 2e-5,
                "P-2 near grazing", NULL},
               /* reading line: e = 0.8, so lambda-bar(v-, k_j(tau0)) is not 0 and
                * its variation from the entry enters the episode's tangent. */
               {0.1, 0.15, 0.2, 2.0, 1, 0, 0, 1e-4, "reading line, P-1 with lambda-bar", "line"}};
    for (int k = 0; k < 5; k++) {
        params_default(&p);
        if (dr[k].reading != NULL) {
            const reading *rd = reading_lookup(dr[k].reading, &e);
            if (rd == NULL || reading_apply(rd, &p, &e) != SD_OK) {
                ok(0, "reading %s: %s", dr[k].reading, e.msg);
                continue;
            }
        }
        p.Fm = dr[k].Fm;
        p.xi = dr[k].xi;
        p.eps = dr[k].eps;
        p.omega = dr[k].omega;
        p.steps = 2048;
        int rc;
        if (build(&p, &m) != 0) {
            ok(0, "%s: model", dr[k].what);
            continue;
        }
        if (dr[k].x0 != 0.0) {
            integ_state st;
            integ_state_init(&st, &m, dr[k].x0, dr[k].v0);
            rc = orbit_shoot(&m, &st, dr[k].N, NULL, NULL, &r, &e);
        } else {
            rc = settled_orbit(&m, 700, dr[k].N, &r);
        }
        ok(rc == SD_OK && r.jac == ORBIT_JAC_VAR, "%s: orbit with the variational monodromy",
           dr[k].what);
        if (k == 4)
            ok(rc == SD_OK && m.e < 1.0 && has_mode(&r, INTEG_IMPACT_D),
               "%s: impact episodes with e = %g", dr[k].what, m.e);
        if (rc != SD_OK) {
            model_free(&m);
            continue;
        }
        if (k == 1)
            ok(has_mode(&r, INTEG_MESH_D), "%s: an episode ends in drive mesh", dr[k].what);
        if (k == 2)
            ok(has_mode(&r, INTEG_IMPACT_K), "%s: back-side impact episodes", dr[k].what);
        if (k == 3) {
            printf("# drive margin %.3g\n", r.graze_dist[MODEL_DRIVE]);
            ok(r.graze_dist[MODEL_DRIVE] < 2e-3, "%s: a turning point within 2e-3 of x = D",
               dr[k].what);
        }
        double M1[2][2], M2[2][2], Mr[2][2];
        const double h = dr[k].h;
        rc = orbit_monodromy(&m, &r.sec_st, r.sec, r.N, ORBIT_JAC_FD, h, M1, &e);
        if (rc == SD_OK)
            rc = orbit_monodromy(&m, &r.sec_st, r.sec, r.N, ORBIT_JAC_FD, h / 2, M2, &e);
        if (rc != SD_OK) {
            ok(0, "%s: finite differences: %s", dr[k].what, e.msg);
            model_free(&m);
            continue;
        }
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++)
                Mr[i][j] = (4.0 * M2[i][j] - M1[i][j]) / 3.0;
        double d = mat_dist(r.M, Mr), s = fmax(1.0, mat_max(r.M));
        printf("# %s: variational [%.12g %.12g; %.12g %.12g]\n", dr[k].what, r.M[0][0],
               r.M[0][1], r.M[1][0], r.M[1][1]);
        printf("#   Richardson  [%.12g %.12g; %.12g %.12g], |dM| %.3g\n", Mr[0][0], Mr[0][1],
               Mr[1][0], Mr[1][1], d);
        ok(d <= 1e-8 * s, "%s: variational = Richardson differences to %.2g of %.3g",
           dr[k].what, d, s);
        /* Liouville: det M = exp(int tr J) x the saltation determinants,
         * the integral and the capture determinants accumulated on the way
         * (w[3]); RK4's error on the trace's integral is of the state's
         * order, 1e-10 at this step.  It holds where lambda-bar is 0 (e = 1):
         * otherwise an episode maps (x, x') through its entry's lambda-bar,
         * a third coordinate, and the (x, x') determinant has no such form. */
        if (m.e < 1.0) {
            model_free(&m);
            continue;
        }
        double Mv[2][2], ld;
        rc = lyap_monodromy(&m, &r.sec_st, r.sec, r.N, Mv, &ld, &e);
        ok(rc == SD_OK && fabs(det2(Mv) - exp(ld)) <= 1e-9 * fabs(det2(Mv)),
           "%s: det M %.12g = exp(int tr J) x prod det S %.12g", dr[k].what, det2(Mv),
           exp(ld));
        model_free(&m);
    }

    /* ===== 3. Closer still: 2.3e-6 from grazing (the point) =====
     * At omega 0.870175 the README's P-2 has a turning point 2.3e-6 from
     * x = D.  Differences with relative steps 1e-4 straddle the grazing
     * (the issue's: a saddle with a multiplier of 919); with 1e-8 they do
     * not, and their noise is about 1e-13 / 1e-8 = 1e-5.  The variational
     * monodromy needs no step: a flip instability, both multipliers of
     * modest size, and the small-step differences agree to 1e-4. */
    params_default(&p);
    p.Fm = 0.1;
    p.xi = 0.15;
    p.eps = 0.2;
    p.omega = 0.870175;
    if (build(&p, &m) == 0) {
        integ_state st;
        integ_state_init(&st, &m, 0.1594208453, 0.0299509142);
        int rc = orbit_shoot(&m, &st, 2, NULL, NULL, &r, &e);
        ok(rc == SD_OK && r.graze_dist[MODEL_DRIVE] < 1e-5,
           "omega 0.870175: the P-2, drive margin %.3g", rc == SD_OK ? r.graze_dist[0] : -1.0);
        if (rc == SD_OK) {
            ok(r.mu_im[0] == 0.0 && r.mu_re[0] < -1.0 && r.mu_re[0] > -10.0
                   && fabs(r.mu_re[1]) < 1.0,
               "omega 0.870175: a flip, multipliers %.6f and %.6f", r.mu_re[0], r.mu_re[1]);
            double Mf[2][2];
            rc = orbit_monodromy(&m, &r.sec_st, r.sec, 2, ORBIT_JAC_FD, 1e-8, Mf, &e);
            double d = rc == SD_OK ? mat_dist(r.M, Mf) : HUGE_VAL;
            printf("# differences at 1e-8 [%.8g %.8g; %.8g %.8g], |dM| %.3g\n", Mf[0][0],
                   Mf[0][1], Mf[1][0], Mf[1][1], d);
            ok(d < 1e-4 * fmax(1.0, mat_max(r.M)), "omega 0.870175: differences at step 1e-8 "
               "agree (%.2g)", d);
        }
    } else
        ok(0, "omega 0.870175 model");
    model_free(&m);

    /* Impacts full: pulses carry states with no tangent, refused. */
    params_default(&p);
    p.impacts = SD_IMPACTS_FULL;
    if (build(&p, &m) == 0) {
        integ_state st;
        double M[2][2];
        integ_state_init(&st, &m, 0.5, 0.0);
        ok(lyap_monodromy(&m, &st, 0, 1, M, NULL, &e) == SD_EINVAL,
           "impacts full: the variational monodromy refused: %s", e.msg);
        ok(orbit_jac_auto(&m) == ORBIT_JAC_FD, "impacts full: orbit differences the map");
    } else
        ok(0, "impacts full model");
    model_free(&m);
    pipe_free(&PL);
    return tap_done();
}
