/* trajectory.c - incremental trajectories, logs and impact runs (see trajectory.h). */
#include <config.h>
#include "trajectory.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The history ring holds keep (nivl + TRAJ_HIST_SLACK) samples: one per
 * interval and up to TRAJ_HIST_SLACK event points per period on average,
 * but never more than TRAJ_HIST_MAX samples (about 200 MB).  A period
 * with more (the graded sub-steps of impact episodes write about 64 a
 * bounce) grows it while it is written (hist_room), so that the kept
 * window is whole in it: a phase portrait of the last `keep` periods
 * draws all of them. */
#define TRAJ_HIST_SLACK 16
#define TRAJ_HIST_MAX ((size_t)1 << 22)
#define TRAJ_RUNS_MIN 4096
/* The event ring (at least TRAJ_EVENTS_MIN events, about 4 MB) starts at
 * TRAJ_EVENTS_FIRST and doubles when it fills before it has ever wrapped,
 * so it keeps exactly the events a ring of its full size would keep.  A
 * run with few events never touches the rest: under ASan (the sanitizer
 * build, the fuzzers) each first run of a session spent about 3 ms
 * poisoning and faulting in the full 4 MB. */
#define TRAJ_EVENTS_FIRST 256

void
traj_init(traj *t)
{
    memset(t, 0, sizeof *t);
    integ_ws_init(&t->ws);
}

void
traj_free(traj *t)
{
    if (t == NULL)
        return;
    integ_ws_free(&t->ws);
    free(t->hist.buf);
    free(t->pts);
    free(t->ev);
    free(t->runs);
    traj_init(t);
}

static void
clear_logs(traj *t)
{
    t->hist.head = t->hist.count = 0;
    t->hist.total = 0;
    t->hist_marked = 0;
    t->npts = 0;
    t->ev_head = t->ev_count = 0;
    t->ev_total = 0;
    t->nfirst = 0;
    t->run_head = t->run_count = 0;
    t->run_total = 0;
    memset(t->run_n, 0, sizeof t->run_n);
    memset(t->run_zone, 0, sizeof t->run_zone);
    memset(&t->cnt, 0, sizeof t->cnt);
    memset(&t->last, 0, sizeof t->last);
}

int
traj_set_state(traj *t, const model *m, double x, double v, sd_err *err)
{
    if (!isfinite(x) || !isfinite(v))
        return sd_err_set(err, SD_EINVAL, "initial state (%g, %g) is not finite", x, v);
    integ_state_init(&t->st, m, x, v);
    clear_logs(t);
    t->cnt.modes = 1u << t->st.mode;
    t->cnt.p_last[0] = t->cnt.p_last[1] = -1;
    t->cnt.in_contact_m = -1;
    t->cnt.mesh_k_last = -1;
    t->started = 1;
    return SD_OK;
}

int
traj_reset(traj *t, const model *m, sd_err *err)
{
    return traj_set_state(t, m, m->x0, m->v0, err);
}

/* ===== Logs ===== */

/* Doubles a full ring that has never wrapped (its events are then in
 * order from slot 0); no change when memory is short, and the ring then
 * wraps at its present size. */
static void
grow_events(traj *t)
{
    size_t cap = t->cap_ev * 2 < t->max_ev ? t->cap_ev * 2 : t->max_ev;
    integ_event *p = realloc(t->ev, cap * sizeof *p);
    if (p == NULL) {
        t->max_ev = t->cap_ev;
        return;
    }
    t->ev = p;
    t->ev_head = t->ev_count;
    t->cap_ev = cap;
}

static void
log_event(traj *t, const integ_event *e)
{
    if (t->cap_ev == 0)
        return;
    if (t->ev_count == t->cap_ev && t->cap_ev < t->max_ev && t->ev_total == t->ev_count)
        grow_events(t);
    t->ev[t->ev_head] = *e;
    if (++t->ev_head == t->cap_ev)
        t->ev_head = 0;
    if (t->ev_count < t->cap_ev)
        t->ev_count++;
    t->ev_total++;
}

static void
store_run(traj *t, int side, int end, const integ_event *e)
{
    traj_run_rec r;
    r.side = side;
    r.n = t->run_n[side];
    r.n_zone[0] = t->run_zone[side][0];
    r.n_zone[1] = t->run_zone[side][1];
    r.end = end;
    r.m_start = t->run_m0[side];
    r.m_end = e->m;
    r.tau_start = t->run_tau0[side];
    r.tau_end = e->tau;
    if (t->nfirst < TRAJ_FIRST_RUNS)
        t->first_runs[t->nfirst++] = r;
    if (t->cap_runs > 0) {
        t->runs[t->run_head] = r;
        if (++t->run_head == t->cap_runs)
            t->run_head = 0;
        if (t->run_count < t->cap_runs)
            t->run_count++;
    }
    t->run_total++;
    if (t->cnt.runs[side] == 0) {
        t->cnt.first_run_n[side] = r.n;
        t->cnt.first_run_m[side] = r.m_end;
    }
    t->cnt.runs[side]++;
    t->run_n[side] = 0;
    t->run_zone[side][0] = t->run_zone[side][1] = 0;
}

/* A contact entry on side j in period m (GAP -> IMPACT_j or GAP -> MESH_j):
 * the streaks of periods with an entry, and the start of the contact. */
static void
note_entry(traj_counts *c, int j, int64_t m)
{
    if (c->p_streaks[j] > 0 && m == c->p_last[j] + 1) {
        c->p_len[j]++;
    } else if (c->p_streaks[j] == 0 || m != c->p_last[j]) {
        if (c->p_streaks[j] == 1)
            c->p_first[j] = c->p_len[j];   /* the first streak has ended */
        c->p_streaks[j]++;
        c->p_len[j] = 1;
    }
    c->p_last[j] = m;
    c->in_contact_m = m;
}

/* The integrator's event sink: log, count, and follow the runs. */
static void
traj_sink(void *ctx, const integ_event *e)
{
    traj *t = ctx;
    int j = e->side, o = 1 - e->side;
    log_event(t, e);
    switch (e->type) {
    case INTEG_EV_IMPACT:
        note_entry(&t->cnt, j, e->m);
        t->cnt.impact[j][e->zone]++;
        t->last.impacts[j]++;
        if (e->no_capture)
            t->cnt.nocap[j]++;
        if (t->run_n[o] > 0)
            store_run(t, o, TRAJ_RUN_OTHER, e);
        if (t->run_n[j] == 0) {
            t->run_m0[j] = e->m;
            t->run_tau0[j] = e->tau;
        }
        t->run_n[j]++;
        t->run_zone[j][e->zone]++;
        break;
    case INTEG_EV_BOUNCE:
        t->cnt.bounce[j]++;
        break;
    case INTEG_EV_CAPTURE:
        t->cnt.capture[j]++;
        if (j == MODEL_BACK)
            t->cnt.mesh_k_last = e->m;
        if (t->run_n[j] > 0)
            store_run(t, j, TRAJ_RUN_CAPTURE, e);
        break;
    case INTEG_EV_CONTACT:
        t->cnt.contact[j]++;
        note_entry(&t->cnt, j, e->m);
        if (j == MODEL_BACK)
            t->cnt.mesh_k_last = e->m;
        break;
    case INTEG_EV_SEPARATE:
        t->cnt.separate[j]++;
        if (j == MODEL_BACK)
            t->cnt.mesh_k_last = e->m;
        t->run_n[j] = 0;   /* a MESH_j exit restarts the count (nothing to store) */
        t->run_zone[j][0] = t->run_zone[j][1] = 0;
        break;
    case INTEG_EV_SWITCH:
        t->cnt.switches++;
        if (e->f_sw > t->cnt.switch_peak)
            t->cnt.switch_peak = e->f_sw;
        break;
    default:
        break;
    }
}

/* ===== Buffers ===== */

static int
ensure_buffers(traj *t, const model *m, sd_err *err)
{
    int keep = m->keep > 0 ? m->keep : 1;
    if (!t->no_hist && (t->hist.buf == NULL || t->hist_keep != keep || t->hist_nivl != m->nivl)) {
        size_t cap = (size_t)keep * (size_t)(m->nivl + TRAJ_HIST_SLACK);
        if (cap > TRAJ_HIST_MAX)
            cap = TRAJ_HIST_MAX;
        integ_sample *b = malloc(cap * sizeof *b);
        if (b == NULL)
            return sd_err_set(err, SD_ENOMEM, "out of memory for a %zu-sample history", cap);
        free(t->hist.buf);
        t->hist.buf = b;
        t->hist.cap = cap;
        t->hist.head = t->hist.count = 0;
        t->hist.total = 0;
        t->hist_keep = keep;
        t->hist_nivl = m->nivl;
        t->hist_pp = 0;
        t->hist_marked = 0;
    }
    if (t->ev == NULL) {
        size_t max = (size_t)keep * 64;
        if (max < TRAJ_EVENTS_MIN)
            max = TRAJ_EVENTS_MIN;
        size_t cap = max < TRAJ_EVENTS_FIRST ? max : TRAJ_EVENTS_FIRST;
        t->ev = malloc(cap * sizeof *t->ev);
        if (t->ev == NULL)
            return sd_err_set(err, SD_ENOMEM, "out of memory for the event log");
        t->cap_ev = cap;
        t->max_ev = max;
        t->ev_head = t->ev_count = 0;
    }
    if (t->runs == NULL) {
        size_t cap = (size_t)keep * 8;
        if (cap < TRAJ_RUNS_MIN)
            cap = TRAJ_RUNS_MIN;
        t->runs = malloc(cap * sizeof *t->runs);
        if (t->runs == NULL)
            return sd_err_set(err, SD_ENOMEM, "out of memory for the impact runs");
        t->cap_runs = cap;
        t->run_head = t->run_count = 0;
    }
    return SD_OK;
}

double
traj_mem_estimate(const traj *t, const model *m, int64_t n, int from_rest)
{
    /* The same sizes as ensure_buffers and grow_points. */
    double keep = m->keep > 0 ? m->keep : 1;
    double bytes = 0.0;
    if (t->hist.buf == NULL || t->hist_keep != (int)keep || t->hist_nivl != m->nivl) {
        double cap = keep * ((double)m->nivl + TRAJ_HIST_SLACK);
        if (cap > (double)TRAJ_HIST_MAX)
            cap = (double)TRAJ_HIST_MAX;
        bytes += cap * (double)sizeof(integ_sample);
    } else
        bytes += (double)t->hist.cap * (double)sizeof(integ_sample);
    double ev = t->ev != NULL ? (double)t->max_ev : fmax(keep * 64, TRAJ_EVENTS_MIN);
    bytes += ev * (double)sizeof(integ_event);
    double runs = t->runs != NULL ? (double)t->cap_runs : fmax(keep * 8, TRAJ_RUNS_MIN);
    bytes += runs * (double)sizeof(traj_run_rec);
    double need = (from_rest || !t->started ? 0.0 : (double)t->npts) + (double)n + 1.0;
    double cap = t->cap_pts ? (double)t->cap_pts : 1024.0;
    while (cap < need)
        cap *= 2;
    bytes += cap * (double)sizeof(traj_point);
    /* The model's period grid, already held (at most about 300 MB). */
    bytes += (double)m->cap_ivl * (double)sizeof(model_ivl);
    return bytes;
}

void
traj_set_budget(traj *t, const model *m, int64_t n, int from_rest, double bytes)
{
    t->hist_short = 0;
    t->hist_most = 0;
    if (!(bytes > 0.0))
        return;
    /* The ring's part of the estimate is its present or first size; what
     * the rest leaves is the most it may hold. */
    double keep = m->keep > 0 ? m->keep : 1;
    double ring = t->hist.buf == NULL || t->hist_keep != (int)keep || t->hist_nivl != m->nivl
                      ? fmin(keep * ((double)m->nivl + TRAJ_HIST_SLACK), (double)TRAJ_HIST_MAX)
                      : (double)t->hist.cap;
    double left = bytes - (traj_mem_estimate(t, m, n, from_rest)
                           - ring * (double)sizeof(integ_sample));
    double most = left / (double)sizeof(integ_sample);
    t->hist_most = most < ring ? (size_t)ring : most >= (double)TRAJ_HIST_MAX
                                                    ? TRAJ_HIST_MAX : (size_t)most;
}

static int
grow_points(traj *t, sd_err *err)
{
    size_t cap = t->cap_pts ? 2 * t->cap_pts : 1024;
    traj_point *p = realloc(t->pts, cap * sizeof *p);
    if (p == NULL)
        return sd_err_set(err, SD_ENOMEM, "out of memory for %zu Poincare points", cap);
    t->pts = p;
    t->cap_pts = cap;
    return SD_OK;
}

static void
save_take(const traj *t, traj_save *s)
{
    s->st = t->st;
    s->hist_head = t->hist.head;
    s->hist_count = t->hist.count;
    s->hist_total = t->hist.total;
    s->ev_head = t->ev_head;
    s->ev_count = t->ev_count;
    s->cap_ev = t->cap_ev;
    s->ev_total = t->ev_total;
    s->run_head = t->run_head;
    s->run_count = t->run_count;
    s->run_total = t->run_total;
    s->nfirst = t->nfirst;
    memcpy(s->run_n, t->run_n, sizeof s->run_n);
    memcpy(s->run_zone, t->run_zone, sizeof s->run_zone);
    memcpy(s->run_m0, t->run_m0, sizeof s->run_m0);
    memcpy(s->run_tau0, t->run_tau0, sizeof s->run_tau0);
    s->cnt = t->cnt;
    memcpy(s->last_impacts, t->last.impacts, sizeof s->last_impacts);
}

/* A ring rolled back to (head, count) after `written` more writes: the
 * entries overwritten meanwhile were its oldest ones. */
static size_t
ring_count_after(size_t count, size_t cap, uint64_t written)
{
    if (written >= cap)
        return 0;
    size_t room = cap - (size_t)written;
    return count < room ? count : room;
}

static void
save_restore(traj *t, const traj_save *s)
{
    t->st = s->st;
    t->hist.count = ring_count_after(s->hist_count, t->hist.cap, t->hist.total - s->hist_total);
    t->hist.head = s->hist_head;
    t->hist.total = s->hist_total;
    t->ev_count = ring_count_after(s->ev_count, t->cap_ev, t->ev_total - s->ev_total);
    /* A ring grown since the save had never wrapped, so its events were
     * in order from slot 0 and the write position is their number (the
     * saved head may have been 0, the wrapped position in the smaller
     * ring).  ring_count_after holds for it as well: what is overwritten
     * after the growth is again the oldest. */
    t->ev_head = t->cap_ev != s->cap_ev ? (size_t)s->ev_total : s->ev_head;
    t->ev_total = s->ev_total;
    t->run_count = ring_count_after(s->run_count, t->cap_runs, t->run_total - s->run_total);
    t->run_head = s->run_head;
    t->run_total = s->run_total;
    t->nfirst = s->nfirst;
    memcpy(t->run_n, s->run_n, sizeof s->run_n);
    memcpy(t->run_zone, s->run_zone, sizeof s->run_zone);
    memcpy(t->run_m0, s->run_m0, sizeof s->run_m0);
    memcpy(t->run_tau0, s->run_tau0, sizeof s->run_tau0);
    t->cnt = s->cnt;
    memcpy(t->last.impacts, s->last_impacts, sizeof s->last_impacts);
}

/* ===== Running ===== */

int
traj_run_begin(traj *t, const model *m, int64_t n, sd_err *err)
{
    int rc;
    if (n < 0)
        return sd_err_set(err, SD_EINVAL, "number of periods must be >= 0 (got %lld)",
                          (long long)n);
    if (!t->started && (rc = traj_reset(t, m, err)) != SD_OK)
        return rc;
    if ((rc = ensure_buffers(t, m, err)) != SD_OK)
        return rc;
    if ((rc = integ_ws_setup(&t->ws, m->method, m->tol, err)) != SD_OK)
        return rc;
    integ_ws_clear_counters(&t->ws);
    t->ws.sink = traj_sink;
    t->ws.sink_ctx = t;
    memset(&t->last, 0, sizeof t->last);
    t->ws.modes = 1u << t->st.mode;
    return SD_OK;
}

/* Before a period written to the ring: room for keep + 1 periods of the
 * most samples a period has written so far (each of the last keep is at
 * most that), so that the period does not overwrite any sample of the
 * keep - 1 before it.  The ring is copied in order into a larger one (at
 * least half again as large, at most four times its first size and
 * TRAJ_HIST_MAX; traj_mem_estimate counts the first size only, as its
 * comment says, and traj_set_budget may bound it lower); when memory is
 * short it stays, and the window held is then shorter (the figures say
 * which periods they draw). */
static void
hist_room(traj *t)
{
    integ_ring *r = &t->hist;
    if (t->hist_marked && r->total - t->hist_mark > t->hist_pp)
        t->hist_pp = (size_t)(r->total - t->hist_mark);
    t->hist_mark = r->total;
    t->hist_marked = 1;
    double want = ((double)t->hist_keep + 1.0) * (double)t->hist_pp;
    size_t first = (size_t)t->hist_keep * (size_t)(t->hist_nivl + TRAJ_HIST_SLACK);
    size_t most = first <= TRAJ_HIST_MAX / 4 ? 4 * first : TRAJ_HIST_MAX;
    if (t->hist_most > 0 && t->hist_most < most) {
        /* mem_limit's share (traj_set_budget). */
        most = t->hist_most > r->cap ? t->hist_most : r->cap;
        if (want > (double)most)
            t->hist_short = 1;
    }
    if (want <= (double)r->cap || r->cap >= most)
        return;
    size_t cap = r->cap + r->cap / 2;
    if ((double)cap < want)
        cap = want < (double)most ? (size_t)want : most;
    if (cap > most)
        cap = most;
    integ_sample *b = malloc(cap * sizeof *b);
    if (b == NULL)
        return;
    for (size_t i = 0; i < r->count; i++)
        b[i] = *integ_ring_at(r, i);
    free(r->buf);
    r->buf = b;
    r->cap = cap;
    r->head = r->count;   /* < cap: the ring grew */
}

int
traj_period_begin(traj *t, int64_t k, int64_t n, const sd_cancel *cancel, sd_err *err)
{
    int rc;
    if (SD_CANCELLED(cancel))
        return sd_err_set(err, SD_EINTR, "interrupted after %lld of %lld periods",
                          (long long)k, (long long)n);
    if (t->npts == t->cap_pts && (rc = grow_points(t, err)) != SD_OK)
        return rc;
    /* Only the last `keep` periods of a run can survive in the ring. */
    t->ws.ring = !t->no_hist && n - k <= (int64_t)t->hist_keep ? &t->hist : NULL;
    if (t->ws.ring != NULL)
        hist_room(t);
    else
        t->hist_marked = 0;
    save_take(t, &t->save);
    return SD_OK;
}

void
traj_period_end(traj *t, int rc)
{
    if (rc != SD_OK) {
        save_restore(t, &t->save);
        return;
    }
    if (t->st.mode == INTEG_MESH_K)
        t->cnt.mesh_k_last = t->st.m - 1;   /* in back-side mesh at the period's end */
    traj_point *p = &t->pts[t->npts++];
    p->m = t->st.m;
    p->x = t->st.x;
    p->v = t->st.v;
    p->mode = t->st.mode;
    sd_progress_add(t->progress, 1);
}

void
traj_run_end(traj *t, int64_t k)
{
    t->ws.ring = NULL;
    t->last.periods = k;
    t->last.modes = t->ws.modes;
    t->last.pmax = t->ws.pmax > -HUGE_VAL ? t->ws.pmax : 0.0;
    t->last.pmin = t->ws.pmin < HUGE_VAL ? t->ws.pmin : 0.0;
    t->last.steps = t->ws.n_step;
    t->last.substeps = t->ws.n_sub;
    t->last.located = t->ws.n_loc;
    t->cnt.modes |= t->ws.modes;
}

int
traj_run(traj *t, const model *m, int64_t n, const sd_cancel *cancel, sd_err *err)
{
    int rc = traj_run_begin(t, m, n, err);
    if (rc != SD_OK)
        return rc;
    int64_t k;
    for (k = 0; k < n; k++) {
        if ((rc = traj_period_begin(t, k, n, cancel, err)) != SD_OK)
            break;
        rc = integ_period(&t->ws, m, &t->st, err);
        traj_period_end(t, rc);
        if (rc != SD_OK)
            break;
    }
    traj_run_end(t, k);
    return rc;
}

/* ===== Access ===== */

double
traj_point_mem_bound(int keep, int64_t periods)
{
    double k = keep > 0 ? keep : 1;
    double bytes = fmax(k * 64, TRAJ_EVENTS_MIN) * (double)sizeof(integ_event);
    bytes += fmax(k * 8, TRAJ_RUNS_MIN) * (double)sizeof(traj_run_rec);
    double cap = 1024.0;
    while (cap < (double)periods + 1.0)
        cap *= 2;
    return bytes + cap * (double)sizeof(traj_point);
}

int64_t
traj_periods(const traj *t)
{
    return t->st.m;
}

size_t
traj_hist_count(const traj *t)
{
    return t->hist.count;
}

const integ_sample *
traj_hist_at(const traj *t, size_t i)
{
    return integ_ring_at(&t->hist, i);
}

size_t
traj_npoints(const traj *t)
{
    return t->npts;
}

const traj_point *
traj_points(const traj *t)
{
    return t->pts;
}

size_t
traj_nevents(const traj *t)
{
    return t->ev_count;
}

const integ_event *
traj_event_at(const traj *t, size_t i)
{
    size_t j = (t->ev_head + t->cap_ev - t->ev_count + i) % t->cap_ev;
    return &t->ev[j];
}

size_t
traj_nruns(const traj *t)
{
    return t->run_count;
}

const traj_run_rec *
traj_run_at(const traj *t, size_t i)
{
    size_t j = (t->run_head + t->cap_runs - t->run_count + i) % t->cap_runs;
    return &t->runs[j];
}

void
traj_impact_stats(const traj *t, int64_t m_from, traj_istats *o)
{
    memset(o, 0, sizeof *o);
    o->m_from = m_from;
    o->m_to = t->st.m;
    o->complete = t->ev_total == t->ev_count
                  || (t->ev_count > 0 && traj_event_at(t, 0)->m < m_from);
    for (size_t i = 0; i < t->ev_count; i++) {
        const integ_event *e = traj_event_at(t, i);
        if (e->m < m_from)
            continue;
        int j = e->side;
        switch (e->type) {
        case INTEG_EV_IMPACT:
            o->impact[j][e->zone]++;
            if (e->no_capture)
                o->nocap[j]++;
            if (e->v_in > o->vin_max[j])
                o->vin_max[j] = e->v_in;
            if (j == MODEL_BACK)
                o->back_contact++;
            break;
        case INTEG_EV_BOUNCE:
        case INTEG_EV_CAPTURE:
            if (e->type == INTEG_EV_BOUNCE)
                o->bounce[j]++;
            else
                o->capture[j]++;
            if (e->f_peak > o->fpeak_max[j])
                o->fpeak_max[j] = e->f_peak;
            break;
        case INTEG_EV_CONTACT:
            if (j == MODEL_BACK)
                o->back_contact++;
            break;
        case INTEG_EV_SWITCH:
            o->switches++;
            if (e->f_sw > o->switch_peak)
                o->switch_peak = e->f_sw;
            break;
        default:
            break;
        }
    }
    int64_t np = o->m_to - o->m_from;
    double sum[2] = {0.0, 0.0};
    for (int j = 0; j < 2; j++) {
        o->run_min[j] = 0;
        o->run_max[j] = 0;
    }
    for (size_t i = 0; i < t->run_count; i++) {
        const traj_run_rec *r = traj_run_at(t, i);
        if (r->m_end < m_from)
            continue;
        int j = r->side;
        if (o->runs[j] == 0 || r->n < o->run_min[j])
            o->run_min[j] = r->n;
        if (r->n > o->run_max[j])
            o->run_max[j] = r->n;
        o->runs[j]++;
        sum[j] += r->n;
    }
    for (int j = 0; j < 2; j++) {
        uint64_t imp = o->impact[j][0] + o->impact[j][1];
        o->run_mean[j] = o->runs[j] ? sum[j] / (double)o->runs[j] : 0.0;
        o->per_period[j] = np > 0 ? (double)imp / (double)np : 0.0;
        o->open_run[j] = t->run_n[j];
        o->no_capture[j] = imp > 0 && o->runs[j] == 0;
    }
}

static traj_count
count_of(int64_t n, int open)
{
    traj_count c;
    c.n = n;
    c.open = open;
    c.valid = 1;
    return c;
}

void
traj_named_counts(const traj *t, int64_t m_from, int settle, traj_ncounts *o)
{
    const traj_counts *c = &t->cnt;
    memset(o, 0, sizeof *o);
    o->m_from = m_from;
    o->m_to = t->st.m;
    o->complete = t->ev_total == t->ev_count
                  || (t->ev_count > 0 && traj_event_at(t, 0)->m < m_from);
    int64_t last = o->m_to - 1;        /* the last whole period */
    if (settle < 1)
        settle = 1;

    /* Streaks of periods with an entry inside the window, and the back
     * side's impacts and meshing entries, from the event log. */
    int64_t cur[2] = {0, 0}, prev[2] = {-1, -1}, best[2] = {0, 0};
    for (size_t i = 0; i < t->ev_count; i++) {
        const integ_event *e = traj_event_at(t, i);
        if (e->m < m_from)
            continue;
        int j = e->side;
        if (j == MODEL_BACK && e->type == INTEG_EV_IMPACT)
            o->back_impacts++;
        if (j == MODEL_BACK && (e->type == INTEG_EV_CAPTURE || e->type == INTEG_EV_CONTACT))
            o->back_mesh_entries++;
        if (e->type != INTEG_EV_IMPACT && e->type != INTEG_EV_CONTACT)
            continue;
        if (e->m == prev[j])
            continue;
        cur[j] = cur[j] > 0 && e->m == prev[j] + 1 ? cur[j] + 1 : 1;
        prev[j] = e->m;
        if (cur[j] > best[j])
            best[j] = cur[j];
    }
    /* The longest run of bounces ended in the window, from the run ring. */
    int64_t run_max[2] = {0, 0};
    for (size_t i = 0; i < t->run_count; i++) {
        const traj_run_rec *r = traj_run_at(t, i);
        if (r->m_end >= m_from && r->n > run_max[r->side])
            run_max[r->side] = r->n;
    }

    o->settled = t->st.mode != INTEG_GAP && last - c->in_contact_m >= settle;
    o->settled_side = o->settled ? integ_mode_side(t->st.mode) : -1;
    o->settled_m = c->in_contact_m;
    o->back_meshing = c->mesh_k_last >= m_from;

    for (int j = 0; j < 2; j++) {
        /* episode */
        if (c->runs[j] > 0)
            o->episode_startup[j] = count_of(c->first_run_n[j], 0);
        else
            o->episode_startup[j] = count_of(t->run_n[j], t->run_n[j] > 0);
        if (t->run_n[j] > run_max[j])
            o->episode_max[j] = count_of(t->run_n[j], 1);
        else
            o->episode_max[j] = count_of(run_max[j], 0);
        /* periods */
        if (c->p_streaks[j] == 0)
            o->periods_startup[j] = count_of(0, 0);
        else if (c->p_streaks[j] == 1)
            o->periods_startup[j] = count_of(c->p_len[j], c->p_last[j] == last);
        else
            o->periods_startup[j] = count_of(c->p_first[j], 0);
        o->periods_max[j] = count_of(best[j], prev[j] == last && cur[j] == best[j]
                                                  && best[j] > 0);
        /* entries */
        uint64_t n = c->impact[j][0] + c->impact[j][1] + c->contact[j];
        o->entries[j] = count_of((int64_t)n, !o->settled);
        o->entry_rate[j] = o->m_to > 0 ? (double)n / (double)o->m_to : 0.0;
    }
}

void
traj_xacc_init(traj_xacc *a)
{
    memset(a, 0, sizeof *a);
}

void
traj_xacc_add(traj_xacc *a, const integ_ring *r)
{
    for (size_t i = 0; i < r->count; i++) {
        const integ_sample *b = integ_ring_at(r, i);
        if (a->n == 0) {
            a->lo = a->hi = a->k = b->x;
            a->pk = b->P;
        } else {
            const double dt = b->tau - a->last.tau, ya = a->last.x - a->k, yb = b->x - a->k;
            a->s1 += 0.5 * dt * (ya + yb);
            a->s2 += 0.5 * dt * (ya * ya + yb * yb);
            a->w += dt;
            a->lo = fmin(a->lo, b->x);
            a->hi = fmax(a->hi, b->x);
            a->pk = fmax(a->pk, b->P);
        }
        a->last = *b;
        a->n++;
    }
}

int
traj_xacc_done(const traj_xacc *a, traj_hist_stats *out)
{
    if (a->n < 2 || !(a->w > 0.0))
        return -1;
    const double m = a->s1 / a->w;
    out->xmin = a->lo;
    out->xmax = a->hi;
    out->mean = a->k + m;
    out->rms = sqrt(fmax(0.0, a->s2 / a->w - m * m));
    out->pmax = a->pk;
    return 0;
}

int
traj_hist_stats_of(const traj *t, traj_hist_stats *out)
{
    size_t n = traj_hist_count(t);
    if (n < 2)
        return -1;
    const integ_sample *a = traj_hist_at(t, 0);
    double lo = a->x, hi = a->x, pk = a->P, w = 0.0, s1 = 0.0;
    for (size_t i = 1; i < n; i++) {
        const integ_sample *b = traj_hist_at(t, i);
        const double dt = b->tau - a->tau;
        s1 += 0.5 * dt * (a->x + b->x);
        w += dt;
        lo = fmin(lo, b->x);
        hi = fmax(hi, b->x);
        pk = fmax(pk, b->P);
        a = b;
    }
    if (!(w > 0.0))
        return -1;
    const double m = s1 / w;
    double s2 = 0.0;
    a = traj_hist_at(t, 0);
    for (size_t i = 1; i < n; i++) {
        const integ_sample *b = traj_hist_at(t, i);
        const double da = a->x - m, db = b->x - m;
        s2 += 0.5 * (b->tau - a->tau) * (da * da + db * db);
        a = b;
    }
    out->xmin = lo;
    out->xmax = hi;
    out->mean = m;
    out->rms = sqrt(s2 / w);
    out->pmax = pk;
    return 0;
}
