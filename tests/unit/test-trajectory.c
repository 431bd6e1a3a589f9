/* test-trajectory.c - incremental trajectories (300 + 200 == 500 to the
 * last bit), continuation after an omega change, reset, cancellation,
 * runaway and non-finite stops that keep the trajectory, impact runs, the
 * growing event ring (and its rollback). */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/model.h"
#include "core/integrate.h"
#include "core/trajectory.h"
#include "tap.h"

static geom_pair G;

static void
base(sd_params *p)
{
    params_default(p);
    p->mesh_stiffness = SD_KW_SQUARE;
    p->Fm = 0.1;
    p->omega = 1.2;
    p->xi = 0.15;
    p->eps = 0.2;
}

/* Bitwise comparisons field by field (structure padding is not data). */
static int
bits(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

static int
same_state(const integ_state *a, const integ_state *b)
{
    int same = a->m == b->m && a->m_org == b->m_org && bits(a->tau_org, b->tau_org)
               && bits(a->T_org, b->T_org) && bits(a->x, b->x) && bits(a->v, b->v)
               && a->mode == b->mode && a->clamped == b->clamped
               && a->no_capture == b->no_capture && bits(a->lam, b->lam)
               && bits(a->v_in, b->v_in) && bits(a->tau_in, b->tau_in)
               && bits(a->phi_in, b->phi_in) && a->zone_in == b->zone_in
               && bits(a->f_peak, b->f_peak) && bits(a->d_max, b->d_max)
               && a->npulse == b->npulse && bits(a->h_ad, b->h_ad);
    for (int i = 0; same && i < a->npulse; i++) {
        const integ_pulse *p = &a->pulse[i], *q = &b->pulse[i];
        same = bits(p->d, q->d) && bits(p->dv, q->dv) && bits(p->k, q->k)
               && bits(p->lam, q->lam) && bits(p->g, q->g) && p->side == q->side;
    }
    return same;
}

static int
same_point(const traj_point *a, const traj_point *b)
{
    return a->m == b->m && bits(a->x, b->x) && bits(a->v, b->v) && a->mode == b->mode;
}

static int
same_sample(const integ_sample *a, const integ_sample *b)
{
    return bits(a->tau, b->tau) && bits(a->x, b->x) && bits(a->v, b->v) && bits(a->P, b->P)
           && bits(a->k, b->k) && a->mode == b->mode;
}

static int
same_event(const integ_event *a, const integ_event *b)
{
    return a->type == b->type && a->side == b->side && a->zone == b->zone
           && a->pair == b->pair && a->m == b->m && bits(a->tau, b->tau)
           && bits(a->phi, b->phi) && bits(a->x, b->x) && bits(a->v, b->v)
           && bits(a->v_in, b->v_in) && bits(a->v_out, b->v_out)
           && bits(a->f_peak, b->f_peak) && bits(a->dur, b->dur) && bits(a->f_sw, b->f_sw)
           && bits(a->delta, b->delta);
}

/* The last nh samples and ne events of two trajectories are bitwise equal. */
static int
same_tail(const traj *a, const traj *b, size_t nh, size_t ne)
{
    size_t ha = traj_hist_count(a), hb = traj_hist_count(b);
    size_t ea = traj_nevents(a), eb = traj_nevents(b);
    if (ha < nh || hb < nh || ea < ne || eb < ne)
        return 0;
    for (size_t i = 0; i < nh; i++)
        if (!same_sample(traj_hist_at(a, ha - nh + i), traj_hist_at(b, hb - nh + i)))
            return 0;
    for (size_t i = 0; i < ne; i++)
        if (!same_event(traj_event_at(a, ea - ne + i), traj_event_at(b, eb - ne + i)))
            return 0;
    return 1;
}

static void
test_incremental(const char *name, const sd_params *p)
{
    model m;
    traj a, b;
    sd_err e;
    model_init(&m);
    ok(model_build(&m, p, &G, NULL, &e) == SD_OK, "%s: model", name);
    traj_init(&a);
    traj_init(&b);
    /* b counts its periods in progress counters: counting changes no
     * number (the comparisons below are to the last bit). */
    sd_progress pg = {500, 0, 0};
    b.progress = &pg;
    int rc = traj_run(&a, &m, 500, NULL, &e);
    rc |= traj_run(&b, &m, 300, NULL, &e);
    rc |= traj_run(&b, &m, 200, NULL, &e);
    ok(rc == SD_OK, "%s: run 500; run 300 + run 200", name);
    ok(pg.done == 500, "%s: progress counted 500 periods (%ld)", name, pg.done);
    ok(same_state(&a.st, &b.st), "%s: end states equal to the last bit", name);
    int pts = traj_npoints(&a) == 500 && traj_npoints(&b) == 500;
    for (size_t i = 0; pts && i < 500; i++)
        pts = same_point(&traj_points(&a)[i], &traj_points(&b)[i]);
    ok(pts, "%s: all 500 Poincare points equal to the last bit", name);
    size_t nh = traj_hist_count(&a), ne = traj_nevents(&a);
    ok(nh > 0 && same_tail(&a, &b, nh, ne),
       "%s: history (%zu samples) and event log (%zu events) equal", name, nh, ne);
    ok(memcmp(&a.cnt, &b.cnt, sizeof a.cnt) == 0 && a.run_total == b.run_total,
       "%s: counters and runs equal", name);
    traj_free(&a);
    traj_free(&b);
    model_free(&m);
}

/* The history ring holds the whole kept window also when impact episodes
 * write more samples a period than its first size allows (their graded
 * sub-steps): at omega 1.5 with boundary impacts the P-3 orbit bounces in
 * every period.  After 130 periods with keep 50 the oldest sample is the
 * first step's end of period 81 (the window's first period: a run writes
 * to the ring only in its last `keep` periods), the samples run in time
 * order across the growth, and after a second run the ring still holds
 * the whole window (it may hold more: it grew for the largest period). */
static void
test_hist_window(const sd_params *p0)
{
    sd_params p = *p0;
    model m;
    traj t;
    sd_err e;
    p.keep = 50;
    p.omega = 1.5;
    model_init(&m);
    traj_init(&t);
    int rc = model_build(&m, &p, &G, NULL, &e);
    size_t first = (size_t)p.keep * (size_t)(m.nivl + 16);
    rc |= traj_run(&t, &m, 130, NULL, &e);
    size_t nh = traj_hist_count(&t);
    ok(rc == SD_OK && nh > first,
       "impact ring: more samples than its first size hold (%zu > %zu)", nh, first);
    double T = 2.0 * M_PI / m.omega;
    double h = T / (double)p.steps;   /* the longest step of the grid */
    ok(nh > 0 && traj_hist_at(&t, 0)->tau > 80.0 * T
       && traj_hist_at(&t, 0)->tau <= 80.0 * T + 1.000001 * h,
       "impact ring: the oldest sample is period 81's first step (tau/T %.6f, step %.3g T)",
       nh > 0 ? traj_hist_at(&t, 0)->tau / T : NAN, h / T);
    int ordered = 1;
    for (size_t i = 1; i < nh; i++)
        ordered &= traj_hist_at(&t, i)->tau >= traj_hist_at(&t, i - 1)->tau;
    ok(ordered, "impact ring: %zu samples in time order across the growth", nh);
    rc = traj_run(&t, &m, 70, NULL, &e);
    nh = traj_hist_count(&t);
    ok(rc == SD_OK && nh > 0 && traj_hist_at(&t, 0)->tau <= 150.0 * T + 1.000001 * h
       && traj_hist_at(&t, nh - 1)->tau >= 200.0 * T - 1e-9 * T,
       "impact ring: after 70 more periods it holds periods 151..200 whole (from tau/T %.6g)",
       nh > 0 ? traj_hist_at(&t, 0)->tau / T : NAN);
    /* The same window's statistics gathered in two pieces (as a sweep
     * point's are, a period at a time) equal run's two-pass ones: the
     * extremes exactly, the mean and RMS to rounding. */
    traj_hist_stats h2, hx;
    traj_xacc acc;
    traj_xacc_init(&acc);
    integ_ring r1 = t.hist, r2 = t.hist;
    r1.count = nh / 3;
    r1.head = (t.hist.head + t.hist.cap - nh + r1.count) % t.hist.cap;
    r2.count = nh - r1.count;
    traj_xacc_add(&acc, &r1);
    traj_xacc_add(&acc, &r2);
    int got = traj_hist_stats_of(&t, &h2) == 0 && traj_xacc_done(&acc, &hx) == 0;
    ok(got && hx.xmin == h2.xmin
       && hx.xmax == h2.xmax && hx.pmax == h2.pmax && fabs(hx.mean - h2.mean) < 1e-13
       && fabs(hx.rms - h2.rms) < 1e-12 * h2.rms,
       "window statistics in two pieces: extremes equal, mean %.3g and rms %.3g apart",
       got ? hx.mean - h2.mean : NAN, got ? hx.rms - h2.rms : NAN);
    traj_free(&t);
    model_free(&m);
}

/* mem_limit binds what the estimate cannot foresee: the same growing ring
 * under traj_set_budget with a budget that leaves it only its first size
 * stops there (its window is then shorter, and hist_short says so), while
 * a budget of twice the estimate lets it grow as before; bytes <= 0 lifts
 * the bound. */
static void
test_hist_budget(const sd_params *p0)
{
    sd_params p = *p0;
    model m;
    traj t, u;
    sd_err e;
    p.keep = 50;
    p.omega = 1.5;
    model_init(&m);
    traj_init(&t);
    traj_init(&u);
    int rc = model_build(&m, &p, &G, NULL, &e);
    size_t first = (size_t)p.keep * (size_t)(m.nivl + 16);
    double need = traj_mem_estimate(&t, &m, 130, 1);
    traj_set_budget(&t, &m, 130, 1, need);
    rc |= traj_run(&t, &m, 130, NULL, &e);
    ok(rc == SD_OK && t.hist.cap == first && traj_hist_count(&t) == first && t.hist_short,
       "budget: the ring stays at its first size (%zu of %zu samples), and says so",
       t.hist.cap, first);
    traj_set_budget(&u, &m, 130, 1, 2.0 * need);
    rc = traj_run(&u, &m, 130, NULL, &e);
    ok(rc == SD_OK && u.hist.cap > first && !u.hist_short,
       "budget: twice the estimate lets it grow (%zu samples)", u.hist.cap);
    ok(memcmp(&t.st, &u.st, sizeof t.st) == 0, "budget: the motion is the same to the bit");
    traj_set_budget(&t, &m, 70, 0, 0.0);
    ok(t.hist_most == 0 && !t.hist_short, "budget: 0 lifts the bound");
    traj_free(&t);
    traj_free(&u);
    model_free(&m);
}

/* The event ring starts small and doubles while it has not wrapped: it
 * must keep exactly what a ring of its full size keeps.  Two runs that
 * differ only in keep (8: a ring of TRAJ_EVENTS_MIN events; 400: 25600)
 * log the same events; once more than TRAJ_EVENTS_MIN have been logged
 * the small ring holds the last TRAJ_EVENTS_MIN of them, the large one
 * all, bit for bit the same. */
static void
test_event_ring(const sd_params *p0)
{
    sd_params p = *p0;
    model ma, mb;
    traj a, b;
    sd_err e;
    p.keep = 8;
    model_init(&ma);
    model_init(&mb);
    int rc = model_build(&ma, &p, &G, NULL, &e);
    p.keep = 400;
    rc |= model_build(&mb, &p, &G, NULL, &e);
    traj_init(&a);
    traj_init(&b);
    int growing = 1, periods = 0;
    while (rc == SD_OK && a.ev_total <= TRAJ_EVENTS_MIN + 1000 && periods < 40000) {
        rc |= traj_run(&a, &ma, 100, NULL, &e);
        rc |= traj_run(&b, &mb, 100, NULL, &e);
        periods += 100;
        /* Nothing lost while the small ring grows, and it never holds
         * more than it needs. */
        if (a.ev_total <= TRAJ_EVENTS_MIN)
            growing &= traj_nevents(&a) == a.ev_total && a.cap_ev < 2 * a.ev_total + 512;
    }
    ok(rc == SD_OK && a.ev_total > TRAJ_EVENTS_MIN && a.ev_total == b.ev_total,
       "event ring: %llu events in %d periods, the same for keep 8 and 400",
       (unsigned long long)a.ev_total, periods);
    ok(growing, "event ring: while it grows it keeps every event");
    ok(traj_nevents(&a) == TRAJ_EVENTS_MIN && a.cap_ev == TRAJ_EVENTS_MIN
       && traj_nevents(&b) == (b.ev_total < b.max_ev ? b.ev_total : b.max_ev),
       "event ring: %zu and %zu events kept (rings of %zu and %zu)", traj_nevents(&a),
       traj_nevents(&b), a.max_ev, b.max_ev);
    ok(same_tail(&a, &b, 0, TRAJ_EVENTS_MIN),
       "event ring: the last %d events equal bit for bit", TRAJ_EVENTS_MIN);
    traj_free(&a);
    traj_free(&b);
    model_free(&ma);
    model_free(&mb);
}

/* A ring of its full size from the start, as it was before it grew
 * (ensure_buffers leaves an allocated ring alone). */
static int
presize_events(traj *t, size_t max)
{
    t->ev = malloc(max * sizeof *t->ev);
    if (t->ev == NULL)
        return 0;
    t->cap_ev = t->max_ev = max;
    return 1;
}

/* A period that fails (a runaway) is rolled back, events included.  When
 * the ring was full (never wrapped) at the start of that period and grew
 * inside it, the saved write position (0, the wrapped slot of the smaller
 * ring) must be translated to the number of events; traj_event_at reads
 * through it.  Negative damping with impacts runs away; the trajectory is
 * run to the period before, its ring is made to look full at exactly the
 * events it holds (as if it had started at that size: the allocation is at
 * least that large, and growing reallocates it), and the failing period
 * runs.  The rolled-back log must equal that of a ring of full size from
 * the start. */
static void
test_event_ring_rollback(const sd_params *p0)
{
    sd_params p = *p0;
    model m;
    sd_err e;
    int found = 0, same = 0;
    size_t nev = 0;
    double xi_found = 0.0;
    model_init(&m);
    for (int k = 0; k < 50 && !found; k++) {
        p.xi = -0.05 - 0.002 * k;
        if (model_build(&m, &p, &G, NULL, &e) != SD_OK)
            break;
        traj b;
        traj_init(&b);
        if (!presize_events(&b, TRAJ_EVENTS_MIN))
            break;
        int rc = SD_OK;
        while (rc == SD_OK && traj_periods(&b) < 20000)
            rc = traj_run(&b, &m, 1, NULL, &e);
        int64_t good = traj_periods(&b);
        traj a;
        traj_init(&a);
        if (rc == SD_ERUNAWAY && good > 0 && traj_run(&a, &m, good, NULL, &e) == SD_OK
            && a.ev_total == traj_nevents(&a) && a.ev_total > 0) {
            /* If the failing period logs an event, the full ring grows. */
            size_t c = traj_nevents(&a);
            a.cap_ev = c;
            a.ev_head = 0;
            int ra = traj_run(&a, &m, 1, NULL, &e);
            if (ra == SD_ERUNAWAY && a.cap_ev > c) {
                found = 1;
                xi_found = p.xi;
                nev = traj_nevents(&a);
                same = nev == c && a.ev_total == b.ev_total && nev == traj_nevents(&b)
                       && same_tail(&a, &b, 0, nev);
            }
        }
        traj_free(&a);
        traj_free(&b);
    }
    model_free(&m);
    ok(found, "event ring: a full ring grew in a period that ran away (xi %g)", xi_found);
    ok(same, "event ring: rolled back, its %zu events equal a full-size ring's", nev);
}

int
main(void)
{
    sd_params p;
    sd_err e;
    model m;
    traj t;
    gsl_set_error_handler_off();
    params_default(&p);
    if (geom_compute(&p, &G, &e) != SD_OK) {
        printf("Bail out! %s\n", e.msg);
        return 1;
    }

    /* ===== (f) run 300; run 200 == run 500, bitwise ===== */
    /* Chaotic without impacts (lambda ~ 0.09 per unit tau): any difference
     * in a bit would grow by e^(0.09 tau) and show. */
    base(&p);
    p.impacts = SD_IMPACTS_OFF;
    test_incremental("no impacts, chaotic", &p);
    base(&p);
    p.impacts = SD_IMPACTS_BOUNDARY;
    test_incremental("boundary impacts", &p);
    base(&p);
    p.impacts = SD_IMPACTS_FULL;
    p.Fm = 0.5;
    p.xi = 0.05;
    p.eps = 0.12;
    test_incremental("full impacts (S1 pulses)", &p);
    base(&p);
    p.impacts = SD_IMPACTS_OFF;
    p.method = SD_METHOD_RK8PD;
    p.tol = 1e-9;
    test_incremental("rk8pd", &p);
    base(&p);
    p.impacts = SD_IMPACTS_BOUNDARY;
    test_hist_window(&p);
    test_hist_budget(&p);
    base(&p);
    p.impacts = SD_IMPACTS_BOUNDARY;
    test_event_ring(&p);
    base(&p);
    p.impacts = SD_IMPACTS_BOUNDARY;
    test_event_ring_rollback(&p);

    /* ===== Continuation after an omega change; reset ===== */
    base(&p);
    model_init(&m);
    model_build(&m, &p, &G, NULL, &e);
    traj_init(&t);
    traj_run(&t, &m, 50, NULL, &e);
    integ_state end = t.st;
    double tau_end = integ_tau(&t.st, &m);
    p.omega = 1.3;
    ok(model_build(&m, &p, &G, NULL, &e) == SD_OK, "omega 1.2 -> 1.3: model rebuilt");
    ok(traj_run(&t, &m, 10, NULL, &e) == SD_OK && traj_npoints(&t) == 60,
       "the run continues (60 Poincare points)");
    const integ_sample *s0 = NULL;
    for (size_t i = 0; i < traj_hist_count(&t); i++)
        if (traj_hist_at(&t, i)->tau > tau_end) {
            s0 = traj_hist_at(&t, i);
            break;
        }
    ok(s0 != NULL && s0->tau - tau_end < 2.0 * M_PI / 1.3 / 500,
       "tau labels continue across the change (first new sample %.4g after)",
       s0 ? s0->tau - tau_end : -1.0);
    ok(fabs(integ_tau(&t.st, &m) - (tau_end + 10 * 2.0 * M_PI / 1.3)) < 1e-9,
       "ten new periods of 2 pi/1.3");
    /* The new run started from the old end state: redo it from a copy. */
    traj u;
    traj_init(&u);
    traj_set_state(&u, &m, end.x, end.v, &e);
    traj_run(&u, &m, 10, NULL, &e);
    ok(integ_mode_is_impact(end.mode) || (u.st.x == t.st.x && u.st.v == t.st.v),
       "continuation = a new run from the end state (mode %s)", integ_mode_name(end.mode));
    traj_free(&u);
    ok(traj_reset(&t, &m, &e) == SD_OK && traj_npoints(&t) == 0 && traj_periods(&t) == 0
       && t.st.x == p.x0 && t.st.v == p.v0 && traj_nevents(&t) == 0,
       "from rest: state (x0, v0), logs cleared");

    /* ===== Cancellation: polled between periods ===== */
    sd_cancel flag = 1;
    ok(traj_run(&t, &m, 100, &flag, &e) == SD_EINTR && traj_periods(&t) == 0,
       "cancel set: SD_EINTR before the first period (%s)", e.msg);
    flag = 0;
    ok(traj_run(&t, &m, 5, &flag, &e) == SD_OK && traj_periods(&t) == 5,
       "cancel clear: runs");
    traj_free(&t);
    model_free(&m);

    /* ===== (g) runaway and non-finite states stop and keep the trajectory ===== */
    params_default(&p);
    p.mesh_stiffness = SD_KW_CONSTANT;
    p.impacts = SD_IMPACTS_OFF;
    p.D = 0.0;
    p.xi = -0.5;   /* negative damping: growth as exp(0.25 tau), 1e6 in ~13 periods */
    model_init(&m);
    ok(model_build(&m, &p, &G, NULL, &e) == SD_OK, "negative damping model");
    traj_init(&t);
    int rc = traj_run(&t, &m, 100, NULL, &e);
    printf("# %s\n", e.msg);
    ok(rc == SD_ERUNAWAY && strstr(e.msg, "runaway") != NULL, "runaway stops the run");
    int64_t done = traj_periods(&t);
    ok(done > 5 && done < 100 && (size_t)done == traj_npoints(&t),
       "kept the %lld good periods and their Poincare points", (long long)done);
    ok(isfinite(t.st.x) && fabs(t.st.x) <= m.xbound, "the end state is the last good one");
    size_t nh = traj_hist_count(&t);
    ok(nh > 0 && traj_hist_at(&t, nh - 1)->tau <= integ_tau(&t.st, &m) + 1e-9,
       "history ends at the last good period boundary");
    integ_state keep = t.st;
    ok(traj_run(&t, &m, 100, NULL, &e) == SD_ERUNAWAY && same_state(&keep, &t.st),
       "running again fails the same way and keeps the state");
    traj_free(&t);
    /* Non-finite: a velocity near DBL_MAX overflows inside the first step. */
    p.xi = 0.1;
    model_build(&m, &p, &G, NULL, &e);
    traj_init(&t);
    traj_set_state(&t, &m, 0.0, 1.7e308, &e);
    rc = traj_run(&t, &m, 10, NULL, &e);
    printf("# %s\n", e.msg);
    ok(rc == SD_ENOCONV && strstr(e.msg, "non-finite") != NULL,
       "a non-finite state stops with SD_ENOCONV");
    ok(traj_periods(&t) == 0 && t.st.v == 1.7e308 && t.st.x == 0.0,
       "the trajectory stays at its last good state");
    ok(traj_set_state(&t, &m, NAN, 0.0, &e) == SD_EINVAL, "a NaN initial state is refused");
    traj_free(&t);
    model_free(&m);

    /* ===== Impact runs and statistics ===== */
    /* Acceptance point of the issue (square wave here): Fm 0.5, omega 1.2,
     * xi 0.05, eps 0.12. */
    params_default(&p);
    p.mesh_stiffness = SD_KW_SQUARE;
    /* Round 1's impact model (reading `line`: e 0.8, dynamic back side), for
     * which these runs end in captures. */
    p.restitution = 0.8;
    p.backside = SD_BACKSIDE_DYNAMIC;
    model_init(&m);
    model_build(&m, &p, &G, NULL, &e);
    traj_init(&t);
    traj_run(&t, &m, 600, NULL, &e);
    traj_istats is;
    traj_impact_stats(&t, traj_periods(&t) - 200, &is);
    printf("# Fm 0.5: drive impacts %llu + %llu (double, single zone) in 200 periods, "
           "%llu runs (length %d..%d, mean %.2f), %llu captures, back contact %llu, "
           "%llu S0 switches (peak %.4f)\n",
           (unsigned long long)is.impact[0][0], (unsigned long long)is.impact[0][1],
           (unsigned long long)is.runs[0], is.run_min[0], is.run_max[0], is.run_mean[0],
           (unsigned long long)is.capture[0], (unsigned long long)is.back_contact,
           (unsigned long long)is.switches, is.switch_peak);
    ok(is.complete, "the event log covers the window");
    uint64_t nimp = is.impact[0][0] + is.impact[0][1];
    ok(nimp > 0 && is.capture[0] > 0 && is.runs[0] > 0, "drive impacts ending in captures");
    ok(is.runs[0] == is.capture[0] || is.runs[0] + 1 == is.capture[0],
       "one stored run per capture");
    ok(is.switches > 0 && is.switch_peak > 0.0, "S0 switching-impact diagnostics logged");
    /* Each logged S0 event obeys 5.7: F_peak = (dF^(1/n) + F_pre^(1/n))^n. */
    int bad = 0, nsw = 0;
    for (size_t i = 0; i < traj_nevents(&t); i++) {
        const integ_event *ev = traj_event_at(&t, i);
        if (ev->type != INTEG_EV_SWITCH)
            continue;
        double n = p.contact_index;
        double want = pow(pow(ev->dF, 1.0 / n) + pow(ev->f_pre, 1.0 / n), n);
        /* A pass must be shown: a NaN peak (or want) is bad. */
        if (!(fabs(ev->f_sw - want) <= 1e-12 * want) || !(fabs(fabs(ev->dL) - 1.0 / 3.0) <= 1e-12))
            bad++;
        nsw++;
    }
    ok(nsw > 0 && bad == 0, "S0: linear LSR jumps of 1/3 and the peaks of 5.7 (%d checked)", nsw);
    traj_free(&t);

    /* The reference point with impacts is period 2 with one drive impact
     * every other period that never ends in a capture: "no capture". */
    base(&p);
    p.impacts = SD_IMPACTS_BOUNDARY;
    p.restitution = 0.8;      /* round 1's impact model (reading `line`) */
    p.backside = SD_BACKSIDE_DYNAMIC;
    model_build(&m, &p, &G, NULL, &e);
    traj_init(&t);
    traj_run(&t, &m, 600, NULL, &e);
    traj_impact_stats(&t, traj_periods(&t) - 200, &is);
    printf("# Fm 0.1: %.3f drive impacts per period, runs ended %llu, open run %d\n",
           is.per_period[0], (unsigned long long)is.runs[0], is.open_run[0]);
    is_abs(is.per_period[0], 0.5, 1e-12, "one drive impact every second period");
    ok(is.no_capture[0] && is.open_run[0] > 200, "flagged: no run ends (no capture)");
    ok(is.impact[1][0] + is.impact[1][1] == 0 && is.back_contact == 0, "no back-side contact");
    traj_free(&t);
    model_free(&m);
    return tap_done();
}
