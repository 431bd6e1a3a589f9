/* test-start.c - start protocols (start.h) and the physical steady-state
 * criterion (period_settle), MODEL.md 7.5.
 *
 * Steady state against a closed form: constant unit stiffness, friction
 * off (h = 1), impacts off, and a start in mesh that never leaves it, so
 * u = x - D - Fm obeys the linear oscillator u'' + xi u' + u =
 * eps omega^2 cos(omega tau).  Its periodic solution is
 * u_p = Re(U e^(i omega tau)), U = eps omega^2/(1 - omega^2 + i xi omega),
 * so the attractor's extents are 2|U| in x and 2 omega |U| in x', and at
 * tau = m T the Poincare point's distance from the fixed point is the
 * homogeneous solution's (u_h, u_h') there, in closed form from the start
 * state.  The first period from which every later point is within the
 * band follows from that, and the program's must equal it. */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/model.h"
#include "core/period.h"
#include "core/start.h"
#include "core/trajectory.h"
#include "tap.h"

static geom_pair G;

static void
lin_params(sd_params *p)
{
    params_default(p);
    p->mesh_stiffness = SD_KW_CONSTANT;
    p->friction = SD_OFF;
    p->impacts = SD_IMPACTS_OFF;
    p->Fm = 0.5;
    p->eps = 0.02;
    p->omega = 0.7;
    p->xi = 0.1;
    p->keep = 100;
}

/* The homogeneous solution of u'' + c u' + u = 0 at s from (u0, v0). */
static void
hom(double c, double u0, double v0, double s, double *u, double *v)
{
    double z = 0.5 * c, wd = sqrt(1.0 - z * z);
    double B = (v0 + z * u0) / wd, e = exp(-z * s), cs = cos(wd * s), sn = sin(wd * s);
    *u = e * (u0 * cs + B * sn);
    *v = e * ((B * wd - z * u0) * cs - (u0 * wd + z * B) * sn);
}

static void
test_settle(double band)
{
    sd_params p;
    lin_params(&p);
    double w = p.omega, c = p.xi, T = 2.0 * M_PI / w;
    /* U = A/(a + i b): u_p(0) = Re U, u_p'(0) = Re(i omega U) = -omega Im U. */
    double A = p.eps * w * w, a = 1.0 - w * w, b = c * w, q2 = a * a + b * b;
    double up0 = A * a / q2, vp0 = w * A * b / q2, absU = A / sqrt(q2);
    double ax = 2.0 * absU, av = 2.0 * w * absU;
    double u0 = 0.3, v0 = 0.0;                        /* start: x = D + Fm + 0.3, at rest */
    model m;
    traj t;
    sd_err e;
    model_init(&m);
    traj_init(&t);
    int64_t n = 400;
    int rc = model_build(&m, &p, &G, NULL, &e);
    if (rc == SD_OK)
        rc = traj_set_state(&t, &m, p.D + p.Fm + u0, v0, &e);
    if (rc == SD_OK)
        rc = traj_run(&t, &m, n, NULL, &e);
    ok(rc == SD_OK && ((t.cnt.modes >> INTEG_GAP) & 1u) == 0, "linear oscillator: %lld periods "
       "in mesh throughout (%s)", (long long)n, rc == SD_OK ? "ok" : e.msg);
    /* The closed form's answer: the last m before the window whose point is
     * outside the band, plus one; the margin is how near a decision came
     * to the band. */
    size_t nref = (size_t)p.keep;
    int64_t want = 0;
    double margin = HUGE_VAL;
    for (int64_t k = 0; k < n - (int64_t)nref; k++) {
        double uh, vh;
        hom(c, u0 - up0, v0 - vp0, (double)k * T, &uh, &vh);
        double d = fmax(fabs(uh) / ax, fabs(vh) / av);
        if (d > band)
            want = k + 1;
        margin = fmin(margin, fabs(d - band) / band);
    }
    period_settle_info si;
    rc = period_settle(&t, &m, band, &si, &e);
    ok(rc == SD_OK, "period_settle at band %g: %s", band, rc == SD_OK ? "ok" : e.msg);
    /* Extents from the step ends (512 a period): the sampled peak of a
     * sinusoid is low by at most 1 - cos(pi/512) = 1.9e-5. */
    is_rel(si.ax, ax, 5e-5, "band %g: the attractor's extent in x is 2|U| = %.6g", band, ax);
    is_rel(si.av, av, 5e-5, "band %g: its extent in x' is 2 omega |U| = %.6g", band, av);
    ok(si.nref == nref, "band %g: the reference window is the last keep = %zu periods", band,
       nref);
    /* Relative margin 1e-3 against the extents' 5e-5 and the integrator's
     * error (below 1e-9 at 512 steps). */
    if (margin > 1e-3)
        ok(si.m == want, "band %g: steady state from period %lld (closed form %lld, margin "
           "%.2g)", band, (long long)si.m, (long long)want, margin);
    else
        skip("a decision within 1e-3 of the band", "band %g: closed form %lld", band,
             (long long)want);
    traj_free(&t);
    model_free(&m);
}

/* A trajectory's end state after n periods of the model of p from (x, v). */
static int
end_state(const sd_params *p, int64_t n, double *x, double *v)
{
    model m;
    traj t;
    sd_err e;
    model_init(&m);
    traj_init(&t);
    int rc = model_build(&m, p, &G, NULL, &e);
    if (rc == SD_OK)
        rc = traj_set_state(&t, &m, *x, *v, &e);
    if (rc == SD_OK)
        rc = traj_run(&t, &m, n, NULL, &e);
    *x = t.st.x;
    *v = t.st.v;
    traj_free(&t);
    model_free(&m);
    return rc;
}

static void
test_protocols(void)
{
    sd_params p;
    params_default(&p);
    p.mesh_stiffness = SD_KW_SQUARE;   /* no mesh tables in the unit tests */
    p.friction = SD_OFF;
    p.Fm = 0.005;
    p.omega = 1.2;
    p.xi = 0.9;
    p.eps = 0.9;
    sd_err e;
    double x, v;
    sd_start s = {.kind = SD_START_REST};
    ok(sd_start_state(&s, &p, &G, NULL, NULL, &x, &v, &e) == SD_OK && x == p.x0 && v == p.v0,
       "rest: (x0, v0)");
    s = (sd_start){.kind = SD_START_STATE, .x = 1.25, .v = -0.5};
    ok(sd_start_state(&s, &p, &G, NULL, NULL, &x, &v, &e) == SD_OK && x == 1.25 && v == -0.5,
       "state: the given state");
    /* noimpact: the impacts-off model's end state from rest, bit for bit. */
    s = (sd_start){.kind = SD_START_NOIMPACT, .periods = 60};
    int rc = sd_start_state(&s, &p, &G, NULL, NULL, &x, &v, &e);
    sd_params q = p;
    q.impacts = SD_IMPACTS_OFF;
    double x1 = p.x0, v1 = p.v0;
    end_state(&q, 60, &x1, &v1);
    ok(rc == SD_OK && x == x1 && v == v1, "noimpact: the no-impact model's state after 60 "
       "periods from rest (%.9g, %.9g)", x, v);
    double xi = p.x0, vi = p.v0;
    end_state(&p, 60, &xi, &vi);
    ok(x != xi || v != vi, "noimpact: not the impact model's own state (%.9g, %.9g)", xi, vi);
    /* ramp: from rest at from, then the stages, the state carried over. */
    const param_desc *d = params_lookup("omega", &e);
    s = (sd_start){.kind = SD_START_RAMP, .param = d, .from = 1.0, .stages = 2, .periods = 30};
    rc = sd_start_state(&s, &p, &G, NULL, NULL, &x, &v, &e);
    x1 = p.x0;
    v1 = p.v0;
    for (int i = 0; i <= 2; i++) {
        q = p;
        q.omega = i == 2 ? p.omega : 1.0 + i * (p.omega - 1.0) / 2.0;
        end_state(&q, 30, &x1, &v1);
    }
    ok(rc == SD_OK && x == x1 && v == v1, "ramp omega 1 -> 1.2 in 2 stages of 30 periods: the "
       "stages run by hand, bit for bit");
    s.param = params_lookup("z1", &e);
    ok(s.param == NULL || sd_start_state(&s, &p, &G, NULL, NULL, &x, &v, &e) == SD_EINVAL,
       "ramp of a gear parameter is refused: %s", s.param ? e.msg : "(no z1)");
    s.param = d;
    s.from = -1.0;
    ok(sd_start_state(&s, &p, &G, NULL, NULL, &x, &v, &e) == SD_EINVAL,
       "ramp from a value out of range is refused: %s", e.msg);
}

int
main(void)
{
    sd_params p;
    sd_err e;
    params_default(&p);
    if (geom_compute(&p, &G, &e) != SD_OK) {
        printf("Bail out! %s\n", e.msg);
        return 1;
    }
    test_settle(PERIOD_SETTLE_BAND);
    test_settle(0.05);
    test_settle(0.005);
    test_protocols();
    return tap_done();
}
