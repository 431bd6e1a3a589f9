/* test-s1.c - the switching-impact pulses (S1, `impacts full`, MODEL.md 6.4) must not add
 * energy the mesh does not supply (issue 23 item 3).
 *
 * Set-up in which the mesh supplies none: mesh_stiffness constant (k = 1), friction off
 * (h = L1 + L2 = 1 at every phase, f_c = 1), linear LSR, eps = 0, xi = 0.  In drive mesh the
 * equation of motion is x'' + (x - D) = Fm whatever the mesh phase, so
 *     E = x'^2/2 + (x - D)^2/2 - Fm (x - D)
 * is conserved and x = D + Fm, x' = 0 is an exact equilibrium.  At a switching instant the
 * load only moves from one pair to the other (dL_1 = -dL_2 = 1/3): k, h and P do not jump,
 * the mesh's strain energy (x - D)^2/2 does not change, so the energy available to the
 * pulses is zero and any change of E across an instant is energy from nowhere.
 *
 * Checks, for `impacts full` (the property) and `impacts boundary` (S0, the control):
 *  1. from rest at the equilibrium, one switching instant: |E_after - E_before| <= 1e-9
 *     (RK4 keeps a state at rest exactly; the tolerance is 1e-8 of Fm^2/2);
 *  2. from a free oscillation of amplitude 0.1 about the equilibrium, every one of the
 *     first 20 instants: |dE| <= 1e-6 (S0: the RK4 drift at 512 steps per period,
 *     omega 0.23, is below 1e-9 per instant; 1e-6 leaves a margin of 1000);
 *  3. from rest, xi = 0, omega = 1.2 (the paper's), 700 periods: the pair stays in drive
 *     mesh and max |E - E_eq| <= 1e-6;
 *  4. the same with the paper's xi = 0.05: no boundary impact in 700 periods;
 *  5. the net elastic impulse of the pulses of one instant, 2 sum_c sgn(dL_c) f_c v-_c
 *     (an elastic pulse Delta'' = -k Delta^n returns with -v-, so its impulse is 2 v-),
 *     vanishes to 1e-12 of its terms: a load transfer inside the mesh exerts no net
 *     force on x (the records are the S0 diagnostics, which S1 turns into pulses).
 * Omega 0.23 in checks 1, 2 and 5 keeps the instants about 11 and 16 tau apart, longer
 * than any pulse (T_el <= 5.7 tau at Fm 0.5), so each instant's work is measured alone;
 * 0.23 is not a subharmonic 1/j of the natural frequency 1.
 *
 *
 * S1 as built fails checks 1-5 (MODEL.md 6.6, "The S1 pulses are not coherent"): its
 * points are TODO, so that they are reported and a fix that makes them pass shows up
 * (an unexpected pass fails the suite: then drop the TODO).  The S0 points are asserted. */
#include <config.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/model.h"
#include "core/integrate.h"
#include "tap.h"

/* The TODO of the S1 points (NULL: asserted). */
static const char *todo;

#ifdef __GNUC__
__attribute__((format(printf, 2, 3)))
#endif
static int
check(int pass, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (todo == NULL)
        tap_vreport(pass, fmt, ap);
    else {
        tap_n++;
        printf("%s %d - ", pass ? "ok" : "not ok", tap_n);
        vprintf(fmt, ap);
        printf(" # TODO %s\n", todo);
        fflush(stdout);
    }
    va_end(ap);
    return pass;
}

static geom_pair G;

#define MAXSW 16
typedef struct rec {
    int nsw;                  /* switching records since the last reset */
    integ_event sw[MAXSW];
    long impacts;             /* boundary impacts */
} rec;

static void
sink(void *ctx, const integ_event *ev)
{
    rec *r = ctx;
    if (ev->type == INTEG_EV_SWITCH && r->nsw < MAXSW)
        r->sw[r->nsw++] = *ev;
    if (ev->type == INTEG_EV_IMPACT)
        r->impacts++;
}

typedef struct run {
    sd_params p;
    model m;
    integ_ws ws;
    integ_state st;
    rec r;
} run;

static int
run_setup(run *u, int impacts, double omega, double xi, double x0off)
{
    sd_err e;
    memset(u, 0, sizeof *u);
    params_default(&u->p);
    u->p.mesh_stiffness = SD_KW_CONSTANT;
    u->p.friction = SD_OFF;
    u->p.lsr = SD_LSR_LINEAR;
    u->p.eps = 0.0;
    u->p.xi = xi;
    u->p.Fm = 0.5;
    u->p.omega = omega;
    u->p.impacts = impacts;
    model_init(&u->m);
    if (model_build(&u->m, &u->p, &G, NULL, &e) != SD_OK) {
        printf("# model_build: %s\n", e.msg);
        return -1;
    }
    integ_ws_init(&u->ws);
    u->ws.sink = sink;
    u->ws.sink_ctx = &u->r;
    integ_state_init(&u->st, &u->m, u->m.D + u->p.Fm + x0off, 0.0);
    return 0;
}

static void
run_free(run *u)
{
    integ_ws_free(&u->ws);
    model_free(&u->m);
}

static double
energy(const run *u)
{
    double d = u->st.x - u->m.D;
    return 0.5 * u->st.v * u->st.v + 0.5 * d * d - u->p.Fm * d;
}

/* Integrate interval by interval to the next switching instant and past its pulses.
 * Returns 0 and the energy change across the instant (and its records in u->r), or -1. */
static int
next_instant(run *u, int *ivl, double *dE)
{
    sd_err e;
    double Eb = NAN;
    int armed = 0;
    u->r.nsw = 0;
    for (int guard = 0; guard < 4 * u->m.nivl; guard++) {
        int i = *ivl;
        if (integ_interval(&u->ws, &u->m, &u->st, i, NULL, &e) != SD_OK) {
            printf("# integ_interval: %s\n", e.msg);
            return -1;
        }
        *ivl = (i + 1) % u->m.nivl;
        if (u->st.mode != INTEG_MESH_D)
            return -1;
        if (!armed && u->r.nsw > 0) {
            armed = 1;
            Eb = energy(u);   /* at the instant: the pulses have just been created */
        } else if (armed && u->st.npulse == 0) {
            *dE = energy(u) - Eb;
            return 0;
        }
    }
    return -1;
}

static void
test_rest(int impacts, const char *name)
{
    run u;
    int ivl = 0;
    double dE = NAN;
    if (run_setup(&u, impacts, 0.23, 0.0, 0.0) != 0) {
        check(0, "%s: model", name);
        return;
    }
    int rc = next_instant(&u, &ivl, &dE);
    double avail = 0.0;
    for (int j = 0; j < u.r.nsw; j++)
        avail += 0.5 * u.r.sw[j].v_in * u.r.sw[j].v_in;
    printf("# %s: first instant (phi = eps_m - 1) from rest: dE = %.9g; S0's sum of "
           "v-^2/2 = %.6g; Fm^2/2 = %.6g\n", name, dE, avail, 0.5 * u.p.Fm * u.p.Fm);
    check(rc == 0 && fabs(dE) <= 1e-9,
       "%s: from rest at the equilibrium, one switching instant adds |dE| <= 1e-9 (got %.3g)",
       name, dE);
    run_free(&u);
}

static void
test_moving(int impacts, const char *name)
{
    run u;
    int ivl = 0, bad = -1;
    double worst = 0.0;
    if (run_setup(&u, impacts, 0.23, 0.0, 0.1) != 0) {
        check(0, "%s: model", name);
        return;
    }
    for (int k = 0; k < 20; k++) {
        double dE = NAN;
        if (next_instant(&u, &ivl, &dE) != 0) {
            bad = k;
            break;
        }
        if (fabs(dE) > fabs(worst))
            worst = dE;
    }
    printf("# %s: oscillation of amplitude 0.1 (E - E_eq = 0.005): largest |dE| of 20 "
           "instants %.6g\n", name, worst);
    check(bad < 0 && fabs(worst) <= 1e-6,
       "%s: moving flank, 20 switching instants, each |dE| <= 1e-6 (worst %.3g%s)", name,
       worst, bad >= 0 ? ", left drive mesh" : "");
    run_free(&u);
}

static void
test_long(int impacts, double xi, const char *name)
{
    run u;
    sd_err e;
    if (run_setup(&u, impacts, 1.2, xi, 0.0) != 0) {
        check(0, "%s: model", name);
        return;
    }
    const double E0 = energy(&u);
    double dmax = 0.0;
    long left = -1;
    for (long per = 0; per < 700 && left < 0; per++) {
        for (int i = 0; i < u.m.nivl; i++) {
            if (integ_interval(&u.ws, &u.m, &u.st, i, NULL, &e) != SD_OK) {
                printf("# integ_interval: %s\n", e.msg);
                left = per;
                break;
            }
            if (u.st.mode != INTEG_MESH_D) {
                left = per;
                break;
            }
            if (fabs(energy(&u) - E0) > dmax)
                dmax = fabs(energy(&u) - E0);
        }
    }
    if (xi == 0.0) {
        printf("# %s: omega 1.2, xi 0: max |E - E_eq| %.6g in drive mesh; %s\n", name, dmax,
               left >= 0 ? "left drive mesh" : "stayed in drive mesh 700 periods");
        if (left >= 0)
            printf("# %s: left drive mesh in period %ld\n", name, left);
        check(left < 0 && dmax <= 1e-6,
           "%s: from rest, xi 0, 700 periods: stays in drive mesh, |E - E_eq| <= 1e-6", name);
    } else {
        /* go on to 700 periods whatever the mode, counting boundary impacts */
        if (left >= 0) {
            for (long per = u.st.m; per < 700; per++)
                if (integ_period(&u.ws, &u.m, &u.st, &e) != SD_OK)
                    break;
        }
        printf("# %s: omega 1.2, xi %g, from rest: %ld boundary impacts in 700 periods\n",
               name, xi, u.r.impacts);
        check(u.r.impacts == 0, "%s: from rest, xi %g, 700 periods: no boundary impact (got %ld)",
           name, xi, u.r.impacts);
    }
    run_free(&u);
}

static void
test_impulse(void)
{
    run u;
    int ivl = 0;
    if (run_setup(&u, SD_IMPACTS_FULL, 0.23, 0.0, 0.0) != 0) {
        check(0, "impulse: model");
        return;
    }
    for (int k = 0; k < 2; k++) {
        double dE, net = 0.0, scale = 0.0;
        int at = -1;
        if (next_instant(&u, &ivl, &dE) != 0 && u.r.nsw == 0) {
            check(0, "impulse: instant %d", k);
            break;
        }
        for (int j = 0; j < u.r.nsw; j++) {
            const integ_event *s = &u.r.sw[j];
            double term = 2.0 * (s->dL > 0.0 ? 1.0 : -1.0) * s->v_in;   /* f_c = 1 */
            net += term;
            scale += fabs(term);
            at = s->at_switch;
            printf("# impulse: instant %d pair %d dL %+.4f k_pair %.4f v- %.6f\n", k, s->pair,
                   s->dL, s->k_pair, s->v_in);
        }
        check(fabs(net) <= 1e-12 * scale,
           "impulse: the pulses of the instant at phi = %s cancel: 2 sum sgn(dL) v- = %.6g "
           "(terms %.6g)", at == 0 ? "0" : "eps_m - 1", net, scale);
    }
    run_free(&u);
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
    test_rest(SD_IMPACTS_BOUNDARY, "S0");
    test_moving(SD_IMPACTS_BOUNDARY, "S0");
    test_long(SD_IMPACTS_BOUNDARY, 0.0, "S0");
    test_long(SD_IMPACTS_BOUNDARY, 0.05, "S0");
    todo = "S1 is not coherent (MODEL.md 6.6)";
    test_rest(SD_IMPACTS_FULL, "S1");
    test_moving(SD_IMPACTS_FULL, "S1");
    test_long(SD_IMPACTS_FULL, 0.0, "S1");
    test_long(SD_IMPACTS_FULL, 0.05, "S1");
    test_impulse();
    return tap_done();
}
