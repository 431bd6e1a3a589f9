/* test-counts.c - the named counts of consecutive boundary impacts
 * (MODEL.md 7.1: episode, periods, entries) and the back side's impacts
 * apart from its meshing, against free drops with closed forms.
 *
 * A drop: constant load Fm, no forcing (eps 0), constant unit stiffness,
 * friction off (h = 1), from x0 in the gap at rest.  In the gap x'' = Fm,
 * so the flank reaches x = D at v = sqrt(2 Fm (D - x0)), and after a
 * separation at speed v it comes back at the same speed 2 v/Fm later.  In
 * contact the deformation d = x - D obeys d'' + c d' + k d = Fm (c = xi,
 * c_xi = 1; k = 1): with u = d - Fm, u'' + c u' + u = 0, a damped
 * oscillation about the static deflection Fm/k, in closed form.  The flank
 * separates iff the oscillation brings d back to 0 with d' < 0.  With
 * impacts on, contact_index 1 and restitution 1 (lambda-bar = 0) the impact
 * force is the same linear law clamped at 0 (then d'' = Fm, a parabola),
 * with the capture rule (d' turns positive while d > 0).  The sequence of
 * entries is computed here from these closed forms, piece by piece (the
 * event times by bisection on the closed forms, never by the integrator),
 * and the integrator's counts must equal it. */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/model.h"
#include "core/integrate.h"
#include "core/trajectory.h"
#include "tap.h"

static geom_pair G;

#define MAXE 4096

/* The entry sequence of a drop, from the closed forms. */
typedef struct drop {
    int n;                    /* entries before t_end */
    double t[MAXE], v[MAXE];  /* entry times and velocities */
    int in_contact;           /* in contact at t_end */
    int bounces;              /* contacts that ended with a separation */
    double margin;            /* smallest |d| or |d'| at a decision (see below) */
} drop;

enum { P_GAP, P_MESH, P_IMP, P_CLAMP };

/* State s after a phase start (d0, dv0): linear contact or clamped flight. */
static void
phase_state(int ph, double F, double c, double d0, double dv0, double s, double *d, double *dv)
{
    if (ph == P_CLAMP) {
        *d = d0 + dv0 * s + 0.5 * F * s * s;
        *dv = dv0 + F * s;
        return;
    }
    double z = 0.5 * c, wd = sqrt(1.0 - z * z);
    double A = d0 - F, B = (dv0 + z * A) / wd;
    double e = exp(-z * s), cs = cos(wd * s), sn = sin(wd * s);
    *d = F + e * (A * cs + B * sn);
    *dv = e * ((B * wd - z * A) * cs - (A * wd + z * B) * sn);
}

/* Event functions of a contact phase: [0] d (down: separation/bounce),
 * [1] d' (up: capture, impact phases only), [2] d + c d' (down: the clamp
 * engages, P_IMP; up: it releases, P_CLAMP). */
static void
phase_events(int ph, double c, double d, double dv, double g[3])
{
    g[0] = d;
    g[1] = ph == P_MESH ? 1.0 : dv;
    g[2] = ph == P_MESH ? 1.0 : d + c * dv;
}

static int
crossed(int ph, int i, double a, double b)
{
    int up = i == 1 || (i == 2 && ph == P_CLAMP);
    return up ? (a < 0.0 && b >= 0.0) : (a > 0.0 && b <= 0.0);
}

/* Entries of a drop from x0 at rest until t_end.  impacts 0: the no-impact
 * law (contact until d returns to 0); 1: the impact rules above. */
static void
drop_sequence(double F, double c, double D, double x0, int impacts, double t_end, drop *out)
{
    memset(out, 0, sizeof *out);
    out->margin = HUGE_VAL;
    double t = 0.0, x = x0, v = 0.0;
    for (;;) {
        /* Gap: x + v s + F s^2/2 = D. */
        double s = (-v + sqrt(v * v + 2.0 * F * (D - x))) / F;
        if (t + s >= t_end) {
            out->in_contact = 0;
            return;
        }
        t += s;
        v += F * s;
        if (out->n < MAXE) {
            out->t[out->n] = t;
            out->v[out->n] = v;
        }
        out->n++;
        /* Contact, piece by piece, from d = 0, d' = v. */
        int ph = impacts ? P_IMP : P_MESH;
        double d0 = 0.0, dv0 = v;
        const double h = 1e-3;
        for (;;) {
            double ga[3], gb[3], d, dv, s_ev = -1.0;
            int which = -1;
            phase_state(ph, F, c, d0, dv0, 0.0, &d, &dv);
            phase_events(ph, c, d, dv, ga);
            for (double sa = 0.0; t + sa < t_end && which < 0; sa += h) {
                phase_state(ph, F, c, d0, dv0, sa + h, &d, &dv);
                phase_events(ph, c, d, dv, gb);
                for (int i = 0; i < 3; i++) {
                    if (!crossed(ph, i, ga[i], gb[i]))
                        continue;
                    /* Bisection on the closed form to round-off. */
                    double lo = sa, hi = sa + h, gl = ga[i];
                    for (int it = 0; it < 200 && hi - lo > 1e-15; it++) {
                        double mid = 0.5 * (lo + hi), g[3];
                        phase_state(ph, F, c, d0, dv0, mid, &d, &dv);
                        phase_events(ph, c, d, dv, g);
                        if (crossed(ph, i, gl, g[i]))
                            hi = mid;
                        else {
                            lo = mid;
                            gl = g[i];
                        }
                    }
                    if (which < 0 || hi < s_ev) {
                        which = i;
                        s_ev = hi;
                    }
                }
                memcpy(ga, gb, sizeof ga);
            }
            if (which < 0) {          /* still in contact at t_end */
                out->in_contact = 1;
                return;
            }
            phase_state(ph, F, c, d0, dv0, s_ev, &d, &dv);
            t += s_ev;
            if (which == 0) {         /* separation (MESH) or bounce (IMP/CLAMP) */
                out->bounces++;
                out->margin = fmin(out->margin, fabs(dv));
                x = D;
                v = dv;
                break;
            }
            if (which == 1) {         /* capture: linear unclamped law from here */
                out->margin = fmin(out->margin, fabs(d));
                ph = P_MESH;
            } else {
                ph = ph == P_IMP ? P_CLAMP : P_IMP;
            }
            d0 = d;
            dv0 = dv;
        }
    }
}

/* The counts the integrator must report, from a sequence: the streaks of
 * periods (forcing period T) holding an entry. */
typedef struct want {
    int64_t p_first, p_max;   /* first streak, longest streak in [m_from, m_to) */
    int p_first_open, p_max_open;
    double tmargin;           /* smallest distance of an entry to a period boundary */
} want;

static void
streaks(const drop *q, double T, int64_t m_from, int64_t m_to, want *w)
{
    memset(w, 0, sizeof *w);
    w->tmargin = HUGE_VAL;
    int64_t prev = -1, cur = 0, first = 0, nstreak = 0;
    int64_t wprev = -1, wcur = 0;
    for (int i = 0; i < q->n && i < MAXE; i++) {
        double r = q->t[i] / T;
        int64_t m = (int64_t)floor(r);
        w->tmargin = fmin(w->tmargin, fmin(r - (double)m, (double)m + 1.0 - r) * T);
        if (m != prev) {
            if (nstreak > 0 && m == prev + 1)
                cur++;
            else {
                if (nstreak == 1)
                    first = cur;
                nstreak++;
                cur = 1;
            }
        }
        prev = m;
        if (m >= m_from && m != wprev) {
            wcur = wcur > 0 && m == wprev + 1 ? wcur + 1 : 1;
            wprev = m;
            if (wcur > w->p_max)
                w->p_max = wcur;
        }
    }
    if (nstreak == 1) {
        w->p_first = cur;
        w->p_first_open = prev == m_to - 1;
    } else {
        w->p_first = first;
    }
    w->p_max_open = wprev == m_to - 1 && wcur == w->p_max && w->p_max > 0;
}

static void
drop_params(sd_params *p, double Fm, double xi, double omega, int impacts)
{
    params_default(p);
    p->mesh_stiffness = SD_KW_CONSTANT;   /* k = 1 */
    p->friction = SD_OFF;                 /* h = sum of the load shares = 1 */
    p->eps = 0.0;
    p->Fm = Fm;
    p->xi = xi;
    p->omega = omega;
    p->impacts = impacts ? SD_IMPACTS_BOUNDARY : SD_IMPACTS_OFF;
    p->contact_index = 1.0;               /* linear contact law */
    p->restitution = 1.0;                 /* lambda-bar = 0: only the viscous loss */
    p->impact_damping = 1.0;              /* c_v = 1: the same c xi d' as in mesh */
    p->x0 = 0.0;
    p->v0 = 0.0;
    p->keep = 20;
}

static int
run_traj(const sd_params *p, int64_t n, traj *t, model *m)
{
    sd_err e;
    model_init(m);
    traj_init(t);
    if (model_build(m, p, &G, NULL, &e) != SD_OK) {
        printf("# model_build: %s\n", e.msg);
        return -1;
    }
    int rc = traj_run(t, m, n, NULL, &e);
    if (rc != SD_OK)
        printf("# traj_run: %s\n", e.msg);
    return rc;
}

/* A drop that ends captured: the integrator's counts against the sequence. */
static void
test_drop(const char *name, double Fm, double xi, double omega, int impacts, int64_t n,
          int64_t m_from)
{
    sd_params p;
    model m;
    traj t;
    drop q;
    want w;
    drop_params(&p, Fm, xi, omega, impacts);
    double T = 2.0 * M_PI / omega;
    drop_sequence(Fm, p.xi, p.D, p.x0, impacts, (double)n * T, &q);
    streaks(&q, T, m_from, n, &w);
    int64_t m_last = q.n > 0 ? (int64_t)floor(q.t[q.n - 1] / T) : -1;
    int settled = q.in_contact && n - 1 - m_last >= p.keep;
    printf("# %s: closed form: %d entries (%d bounces), first v %.6f, last v %.6g, last "
           "entry in period %lld, streaks %lld / %lld in [%lld, %lld); margins: d or d' %.3g, "
           "tau %.3g\n", name, q.n, q.bounces, q.v[0], q.v[q.n - 1], (long long)m_last,
           (long long)w.p_first, (long long)w.p_max, (long long)m_from, (long long)n,
           q.margin, w.tmargin);
    /* The integrator places each event to 1e-13 in tau and its state is
     * right to about 1e-9 (RK4 at 512 steps per period, MODEL.md 7), so a
     * count is exact when every decision of the sequence is clear by more
     * than that: check the margins first, so that the test means something. */
    ok(q.margin > 1e-6 && w.tmargin > 1e-6,
       "%s: every bounce/capture and period decision is clear by > 1e-6 (%.3g, %.3g)", name,
       q.margin, w.tmargin);
    ok(q.n >= 3 && settled, "%s: several entries, then the pair stays in contact", name);
    ok(run_traj(&p, n, &t, &m) == SD_OK, "%s: %lld periods", name, (long long)n);
    traj_ncounts nc;
    traj_named_counts(&t, m_from, p.keep, &nc);
    /* Approach velocity of the first entry: free fall, v = sqrt(2 Fm (D - x0)).
     * RK4 integrates x'' = Fm exactly (a quadratic); the crossing is placed
     * to 1e-13 in tau, so v is right to round-off: 1e-12. */
    const integ_event *first = NULL;
    for (size_t i = 0; i < traj_nevents(&t) && first == NULL; i++) {
        const integ_event *e = traj_event_at(&t, i);
        if (e->type == INTEG_EV_IMPACT || e->type == INTEG_EV_CONTACT)
            first = e;
    }
    ok(first != NULL && first->side == MODEL_DRIVE, "%s: the first entry is on the drive side",
       name);
    if (first != NULL) {
        double v = impacts ? first->v_in : first->v;
        is_abs(v, sqrt(2.0 * Fm * (p.D - p.x0)), 1e-12, "%s: first entry at v = sqrt(2 Fm D)",
               name);
    }
    ok(nc.entries[0].n == q.n && !nc.entries[0].open && nc.settled
       && nc.settled_side == MODEL_DRIVE,
       "%s: entries = %d until the pair stays in drive contact (got %lld%s)", name, q.n,
       (long long)nc.entries[0].n, nc.entries[0].open ? "+" : "");
    ok(nc.entries[1].n == 0, "%s: no back-side entry", name);
    ok(nc.periods_startup[0].n == w.p_first && nc.periods_startup[0].open == w.p_first_open,
       "%s: periods_startup = %lld (got %lld)", name, (long long)w.p_first,
       (long long)nc.periods_startup[0].n);
    ok(nc.periods_max[0].n == w.p_max && nc.periods_max[0].open == w.p_max_open,
       "%s: periods_max over [%lld, %lld) = %lld (got %lld)", name, (long long)m_from,
       (long long)n, (long long)w.p_max, (long long)nc.periods_max[0].n);
    if (impacts) {
        /* One run: every entry up to the capture, ended by the capture. */
        ok(nc.episode_startup[0].n == q.n && !nc.episode_startup[0].open,
           "%s: episode_startup = %d bounces + the capture = %d (got %lld)", name, q.bounces,
           q.n, (long long)nc.episode_startup[0].n);
        int64_t want_max = m_last >= m_from ? q.n : 0;
        ok(nc.episode_max[0].n == want_max && !nc.episode_max[0].open,
           "%s: episode_max in the window = %lld (got %lld)", name, (long long)want_max,
           (long long)nc.episode_max[0].n);
        ok(t.cnt.bounce[0] == (uint64_t)q.bounces && t.cnt.capture[0] == 1,
           "%s: %d bounces and one capture", name, q.bounces);
    } else {
        ok(t.cnt.separate[0] == (uint64_t)q.bounces, "%s: %d separations", name, q.bounces);
    }
    ok(nc.back_impacts == 0 && !nc.back_meshing, "%s: back side: no impact, no meshing", name);
    traj_free(&t);
    model_free(&m);
}

/* No damping: the flank bounces for ever with the same speed; the cycle is
 * the contact time 2 atan2(v, -Fm) (undamped oscillation about Fm, back to
 * d = 0) plus the flight 2 v/Fm.  The entries never settle. */
static void
test_undamped(void)
{
    sd_params p;
    model m;
    traj t;
    drop q;
    want w;
    const double Fm = 0.5, omega = 0.7;
    const int64_t n = 60;
    drop_params(&p, Fm, 0.0, omega, 1);
    double T = 2.0 * M_PI / omega, v = sqrt(2.0 * Fm * p.D);
    double Tc = 2.0 * atan2(v, -Fm) + 2.0 * v / Fm;
    drop_sequence(Fm, 0.0, p.D, p.x0, 1, (double)n * T, &q);
    /* The piecewise sequence against the cycle in closed form: a check of
     * this file's own arithmetic (bisection to 1e-15, 60 cycles). */
    is_abs(q.t[q.n - 1] - q.t[0], (q.n - 1) * Tc, 1e-9,
           "undamped: closed-form cycle %.9f = contact 2 atan2(v, -Fm) + flight 2 v/Fm", Tc);
    int64_t ncl = (int64_t)floor(((double)n * T - sqrt(2.0 * p.D / Fm)) / Tc) + 1;
    ok(q.n == ncl, "undamped: %d entries in %lld periods (closed form %lld)", q.n,
       (long long)n, (long long)ncl);
    streaks(&q, T, n - p.keep, n, &w);
    printf("# undamped: cycle %.6f < period %.6f: an entry every period; margin tau %.3g\n", Tc,
           T, w.tmargin);
    ok(Tc < T && w.tmargin > 1e-6, "undamped: an entry in every period, decisions clear");
    ok(run_traj(&p, n, &t, &m) == SD_OK, "undamped: %lld periods", (long long)n);
    traj_ncounts nc;
    traj_named_counts(&t, n - p.keep, p.keep, &nc);
    ok(nc.entries[0].n == q.n && nc.entries[0].open && !nc.settled,
       "undamped: entries %d+ (unsettled; got %lld%s)", q.n, (long long)nc.entries[0].n,
       nc.entries[0].open ? "+" : "");
    is_rel(nc.entry_rate[0], (double)q.n / (double)n, 1e-15, "undamped: entry rate %.6f per period",
           (double)q.n / (double)n);
    /* The first streak starts in the first period with an entry and is still
     * open; in the window every period has one: keep+ . */
    ok(nc.periods_startup[0].n == w.p_first && nc.periods_startup[0].open
       && w.p_first == n - (int64_t)floor(q.t[0] / T),
       "undamped: periods_startup %lld+ = every period from the first entry (got %lld%s)",
       (long long)w.p_first, (long long)nc.periods_startup[0].n,
       nc.periods_startup[0].open ? "+" : "");
    ok(nc.periods_max[0].n == p.keep && nc.periods_max[0].open,
       "undamped: periods_max %d+ over the window (got %lld%s)", p.keep,
       (long long)nc.periods_max[0].n, nc.periods_max[0].open ? "+" : "");
    /* Never captured: one open run of every entry. */
    ok(nc.episode_startup[0].n == q.n && nc.episode_startup[0].open
       && nc.episode_max[0].n == q.n && nc.episode_max[0].open,
       "undamped: episode %d+ (one open run, no capture)", q.n);
    traj_free(&t);
    model_free(&m);
}

/* Hertzian contact (n = 10/9), undamped (xi 0, restitution 1) under a small
 * load: from x0 = -D/2 the flank arrives at v = sqrt(2 Fm 1.5 D) (not from
 * -D: the elastic rebound would come back to graze x = -D), and the energy
 * balance v^2/2 + Fm d = d^(n+1)/(n+1) gives the largest deformation; for
 * Fm -> 0 it is MODEL.md 5.3's [(n+1) v^2/(2k)]^(1/(n+1)). */
static void
test_hertz(void)
{
    sd_params p;
    model m;
    traj t;
    drop_params(&p, 0.01, 0.0, 1.2, 1);
    p.contact_index = 10.0 / 9.0;
    p.x0 = -0.5 * p.D;
    double n = p.contact_index, v = sqrt(2.0 * p.Fm * (p.D - p.x0));
    double d0 = pow((n + 1.0) * v * v / 2.0, 1.0 / (n + 1.0)), d = d0;
    for (int it = 0; it < 50; it++)     /* Newton on d^(n+1)/(n+1) - Fm d - v^2/2 */
        d -= (pow(d, n + 1.0) / (n + 1.0) - p.Fm * d - 0.5 * v * v) / (pow(d, n) - p.Fm);
    ok(run_traj(&p, 10, &t, &m) == SD_OK, "hertz: 10 periods");
    const integ_event *im = NULL, *b = NULL;
    for (size_t i = 0; i < traj_nevents(&t); i++) {
        const integ_event *e = traj_event_at(&t, i);
        if (e->type == INTEG_EV_IMPACT && im == NULL)
            im = e;
        if (e->type == INTEG_EV_BOUNCE && b == NULL)
            b = e;
    }
    ok(im != NULL && b != NULL, "hertz: an impact and its bounce");
    if (im != NULL && b != NULL) {
        is_abs(im->v_in, v, 1e-12, "hertz: approach velocity sqrt(2 Fm (D - x0)) = %.6f", v);
        printf("# hertz: d_max %.9f (small-load form %.9f)\n", d, d0);
        /* d_max is the extreme of the cubic Hermite interpolant of the step
         * that holds it (integrate-fast.c, -general.c, -step.c), not a step
         * end's sample: measured 7.8e-11 relative.  (This check once allowed
         * 1e-4, as for a step end's sample, and passed with the interpolation
         * switched off, 4.8e-7.) */
        is_rel(b->d_max, d, 1e-9, "hertz: largest deformation from the energy balance");
        /* The load's work Fm d deepens it, to first order by the fraction
         * e1 = Fm d0/((n+1) v^2/2) of the small-load form (6 % here). */
        double e1 = p.Fm * d0 / ((n + 1.0) * 0.5 * v * v), r = b->d_max / d0 - 1.0;
        ok(r > 0.5 * e1 && r < 1.5 * e1,
           "hertz: the small-load form [(n+1) v^2/(2k)]^(1/(n+1)) = %.6f, deepened by the "
           "load by %.4f (first order %.4f)", d0, r, e1);
        is_rel(b->v_out, v, 1e-7, "hertz: undamped: leaves at the approach speed");
    }
    traj_ncounts nc;
    traj_named_counts(&t, 0, p.keep, &nc);
    ok(!nc.settled && nc.entries[0].open && nc.entries[0].n >= 1,
       "hertz: undamped bounces never settle (%lld+ entries)", (long long)nc.entries[0].n);
    traj_free(&t);
    model_free(&m);
}

/* Back side: impacts are not meshing.  Rule 5 (backside literal) fires at
 * v < (18/19)^10 sqrt(k) = 0.5824 sqrt(k) (MODEL.md 6.4): a free flank
 * sent at 0.3 into the back boundary bounces off and never meshes. */
static void
test_backside(void)
{
    sd_params p;
    model m;
    traj t;
    traj_ncounts nc;
    params_default(&p);
    p.mesh_stiffness = SD_KW_CONSTANT;
    p.Fm = p.eps = p.xi = 0.0;
    p.impacts = SD_IMPACTS_BOUNDARY;
    p.backside = SD_BACKSIDE_LITERAL;
    p.x0 = 0.0;
    p.v0 = -0.3;
    ok(run_traj(&p, 2, &t, &m) == SD_OK, "backside v = 0.3: 2 periods");
    traj_named_counts(&t, 0, 1, &nc);
    ok(nc.back_impacts == 1 && !nc.back_meshing && nc.back_mesh_entries == 0,
       "backside v = 0.3: impacts 1, meshing no (got %llu, %d, %llu entries)",
       (unsigned long long)nc.back_impacts, nc.back_meshing,
       (unsigned long long)nc.back_mesh_entries);
    ok(nc.entries[1].n == 1 && nc.entries[0].n == 0, "backside v = 0.3: one back entry");
    traj_free(&t);
    model_free(&m);

    /* The paper's case 3 (Fm 0.005, omega 1.2, xi 0.3, eps 0.12; square-wave
     * stiffness, friction off: the unit tests have no mesh tables): with the
     * dynamic back-side rule the back flank is hit and captured into mesh;
     * with the literal rule it is hit as often but never meshes. */
    for (int lit = 0; lit < 2; lit++) {
        params_default(&p);
        p.mesh_stiffness = SD_KW_SQUARE;
        p.friction = SD_OFF;
        p.Fm = 0.005;
        p.omega = 1.2;
        p.xi = 0.3;
        p.eps = 0.12;
        p.backside = lit ? SD_BACKSIDE_LITERAL : SD_BACKSIDE_DYNAMIC;
        ok(run_traj(&p, 700, &t, &m) == SD_OK, "case 3, backside %s: 700 periods",
           lit ? "literal" : "dynamic");
        traj_named_counts(&t, 500, p.keep, &nc);
        uint64_t caps = 0;
        for (size_t i = 0; i < traj_nevents(&t); i++) {
            const integ_event *e = traj_event_at(&t, i);
            caps += e->m >= 500 && e->side == MODEL_BACK && e->type == INTEG_EV_CAPTURE;
        }
        ok(nc.back_impacts > 0, "case 3, backside %s: back-side impacts (%llu)",
           lit ? "literal" : "dynamic", (unsigned long long)nc.back_impacts);
        ok(nc.back_meshing == !lit && nc.back_mesh_entries == caps && (caps > 0) == !lit,
           "case 3, backside %s: back-side meshing %s (%llu captures into it)",
           lit ? "literal" : "dynamic", lit ? "no" : "yes", (unsigned long long)caps);
        ok(((t.cnt.modes >> INTEG_MESH_K) & 1u) == (unsigned)!lit,
           "case 3, backside %s: the MESH_K mode %s visited", lit ? "literal" : "dynamic",
           lit ? "never" : "was");
        traj_free(&t);
        model_free(&m);
    }

    /* Without impacts a back-side contact is meshing, and no impact. */
    params_default(&p);
    p.mesh_stiffness = SD_KW_CONSTANT;
    p.Fm = p.eps = p.xi = 0.0;
    p.impacts = SD_IMPACTS_OFF;
    p.x0 = 0.0;
    p.v0 = -0.3;
    ok(run_traj(&p, 4, &t, &m) == SD_OK, "backside, impacts off: 4 periods");
    traj_named_counts(&t, 0, 1, &nc);
    ok(nc.back_impacts == 0 && nc.back_meshing && nc.back_mesh_entries == 1,
       "impacts off: back side meshing yes (one contact entry), impacts 0");
    /* A window that starts after the contact ended sees no meshing. */
    int64_t m_sep = -1;
    for (size_t i = 0; i < traj_nevents(&t); i++) {
        const integ_event *e = traj_event_at(&t, i);
        if (e->type == INTEG_EV_SEPARATE && e->side == MODEL_BACK)
            m_sep = e->m;
    }
    traj_named_counts(&t, m_sep + 1, 1, &nc);
    ok(m_sep >= 0 && m_sep < 3 && t.st.mode != INTEG_MESH_K && !nc.back_meshing,
       "impacts off: the window after the separation (period %lld) has no back meshing",
       (long long)m_sep);
    traj_free(&t);
    model_free(&m);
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
    /* Linear Kelvin-Voigt contact, c = 0.1 (zeta 0.05), Fm 0.02: the first
     * entry at v = 0.2, the bounces stop when v falls to about
     * Fm sqrt(1/e^2 - 1) with e ~ exp(-zeta pi): a dozen and more entries,
     * spread over tens of periods, the late ones in consecutive periods. */
    test_drop("no impacts, linear", 0.02, 0.1, 1.2, 0, 120, 0);
    test_drop("no impacts, linear, window", 0.02, 0.1, 1.2, 0, 120, 15);
    test_drop("impacts, linear", 0.02, 0.1, 1.2, 1, 120, 0);
    test_drop("impacts, linear, window", 0.02, 0.1, 1.2, 1, 120, 15);
    test_drop("impacts, linear, xi 0.3", 0.02, 0.3, 1.2, 1, 120, 0);
    test_undamped();
    test_hertz();
    test_backside();
    return tap_done();
}
