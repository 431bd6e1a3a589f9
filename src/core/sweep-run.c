/* sweep-run.c - sweeps: one point on a workspace and the chunk runner over threads. */
#include <config.h>
#include "sweep-internal.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include "period.h"
#include "operating.h"
#include "start.h"
#include "lyapunov.h"
#include "orbit.h"

/* ===================== Points ===================== */

/* Deep copy of src into dst (dst's own arrays are not freed). */
int
sw_point_copy(sweep_point *dst, const sweep_point *src)
{
    *dst = *src;
    dst->x = dst->v = NULL;
    if (src->npc > 0 && src->x != NULL) {
        dst->x = malloc(2 * (size_t)src->npc * sizeof *dst->x);
        if (dst->x == NULL) {
            dst->npc = 0;
            return SD_ENOMEM;
        }
        dst->v = dst->x + src->npc;
        memcpy(dst->x, src->x, (size_t)src->npc * sizeof *dst->x);
        memcpy(dst->v, src->v, (size_t)src->npc * sizeof *dst->v);
    } else {
        dst->npc = 0;
    }
    return SD_OK;
}

/* The same point without its Poincare points. */
void
sw_point_summary(sweep_point *dst, const sweep_point *src)
{
    *dst = *src;
    dst->x = dst->v = NULL;
    dst->npc = 0;
}

static int
point_fail(sweep_point *p, int code, const char *msg)
{
    sw_point_clear(p);
    p->status = SWEEP_PT_FAILED;
    p->err = code;
    /* The reason, cut to fit (sd_err messages are longer than this field). */
    size_t len = strlen(msg);
    if (len >= sizeof p->msg)
        len = sizeof p->msg - 1;
    memcpy(p->msg, msg, len);
    p->msg[len] = '\0';
    return SD_OK;
}

/* ===================== Workspaces ===================== */

void
sw_ws_init(sweep_ws *w)
{
    w->steps = 0;
    model_init(&w->m);
    traj_init(&w->t);
    w->t.no_hist = 1;   /* a point reads no samples (sw_pt_end) */
    pipe_init(&w->pipe);
}

void
sw_ws_free(sweep_ws *w)
{
    traj_free(&w->t);
    model_free(&w->m);
    pipe_free(&w->pipe);
}

/* Build the model of value x in w.  A refused value (bad gear pair, a
 * model that cannot be built) returns its code with the reason in err. */
/* The model of the point at x in w->m; with start noimpact also its start
 * state, the no-impact model's after `transient` periods from rest at the
 * same parameters (*x0, *v0; x0 NULL: not wanted). */
static int
point_model(sweep_ws *w, const sweep *sw, const sweep_env *env, double x, double *x0,
            double *v0, sd_err *err)
{
    sd_params p = sw->base;
    param_value v = params_number(sw->pd, x);
    params_store(&p, sw->pd, &v);
    p.transient = sw->spec.transient;
    p.keep = sw->spec.keep;
    const geom_pair *g = env->geom;
    const mesh_tables *tab = sw->spec.tables ? env->tables : NULL;
    if (sw->own_tables) {
        int need = sw->spec.tables || p.mesh_stiffness == SD_KW_TABLE;
        int rc = pipe_update_to(&w->pipe, &p, need ? PIPE_CONTACT : PIPE_GEOM, err);
        if (rc != SD_OK)
            return rc;
        g = &w->pipe.geom;
        tab = need ? &w->pipe.mesh : NULL;
    }
    /* Under mapping operating the point's speed, torque, backlash and
     * static TE give its omega, Fm and eps (MODEL.md 6.7). */
    int orc = op_resolve(&p, g, tab, err);
    if (orc != SD_OK)
        return orc;
    if (x0 != NULL) {
        sd_start st = {.kind = SD_START_NOIMPACT, .periods = sw->spec.transient};
        int rc = sd_start_state(&st, &p, g, tab, env->cancel, x0, v0, err);
        if (rc != SD_OK)
            return rc;
    }
    return model_build(&w->m, &p, g, tab, err);
}

int
sw_ws_model(sweep_ws *w, const sweep *sw, const sweep_env *env, double x, sd_err *err)
{
    return point_model(w, sw, env, x, NULL, NULL, err);
}

/* Integrate n periods from st with samples into the accumulator a; the
 * ring is emptied after each period and must hold a period's samples. */
static int
xstats_run(integ_ws *ws, const model *m, integ_state *st, int n, const sd_cancel *cancel,
           traj_xacc *a, sd_err *err)
{
    integ_ring *r = ws->ring;
    for (int k = 0; k < n; k++) {
        if (cancel != NULL && *cancel)
            return sd_err_set(err, SD_EINTR, "interrupted");
        r->head = r->count = 0;
        const uint64_t t0 = r->total;
        int rc = integ_period(ws, m, st, err);
        if (rc != SD_OK)
            return rc;
        if (r->total - t0 > r->cap)
            return sd_err_set(err, SD_ENOMEM, "more than %zu samples in one period", r->cap);
        traj_xacc_add(a, r);
    }
    return SD_OK;
}

int
sweep_point_xstats(const sweep *sw, const sweep_env *env, int d, int i, sweep_xstats *out,
                   sd_err *err)
{
    if (d < 0 || d >= sw->ndir || i < 0 || i >= sw->spec.n || sw->pts[d][i].status != SWEEP_PT_OK)
        return sd_err_set(err, SD_EINVAL, "point %d has no result", i + 1);
    const sweep_point *p = &sw->pts[d][i];
    sweep_ws w;
    sw_ws_init(&w);
    integ_ws ws;
    integ_ws_init(&ws);
    integ_ring ring;
    memset(&ring, 0, sizeof ring);
    int rc = sw_ws_model(&w, sw, env, p->value, err);
    if (rc == SD_OK)
        rc = integ_ws_setup(&ws, w.m.method, w.m.tol, err);
    if (rc == SD_OK) {
        /* Events and graded sub-steps add samples: room for many per step. */
        ring.cap = 16 * (size_t)w.m.nivl + 4096;
        ring.buf = malloc(ring.cap * sizeof *ring.buf);
        if (ring.buf == NULL)
            rc = sd_err_set(err, SD_ENOMEM, "out of memory for the point's samples");
    }
    traj_xacc a;
    traj_xacc_init(&a);
    const int n = p->cls == PERIOD_PERIODIC && p->period > 0 ? p->period : sw->spec.keep;
    if (rc == SD_OK) {
        /* The end state is the first sample: the window closes there. */
        integ_state st = p->end;
        ring.buf[0] = (integ_sample){.tau = integ_tau(&st, &w.m), .x = st.x, .v = st.v,
                                     .mode = st.mode};
        ring.head = ring.count = ring.total = 1;
        traj_xacc_add(&a, &ring);
        ws.ring = &ring;
        rc = xstats_run(&ws, &w.m, &st, n, env->cancel, &a, err);
    }
    traj_hist_stats hs;
    if (rc == SD_OK && traj_xacc_done(&a, &hs) != 0)
        rc = sd_err_set(err, SD_EINVAL, "point %d: no samples", i + 1);
    if (rc == SD_OK)
        *out = (sweep_xstats){hs.xmin, hs.xmax, hs.mean, hs.rms, n};
    free(ring.buf);
    integ_ws_free(&ws);
    sw_ws_free(&w);
    return rc;
}

int
sweep_points_xstats(const sweep *sw, const sweep_env *env, sweep_xstats *out)
{
    const int n = sw->ndir * sw->spec.n;
    int cancelled = 0;
    const int threads = sw_nthreads(env, n);
    (void)threads;            /* without OpenMP the pragma below is ignored */
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1) reduction(|| : cancelled)
    for (int q = 0; q < n; q++) {
        sd_err e;
        const int d = q / sw->spec.n, i = q % sw->spec.n;
        sweep_xstats *o = &out[q];
        *o = (sweep_xstats){NAN, NAN, NAN, NAN, 0};
        if (sw->pts[d][i].status != SWEEP_PT_OK)
            continue;
        int rc = sweep_point_xstats(sw, env, d, i, o, &e);
        if (rc != SD_OK)
            *o = (sweep_xstats){NAN, NAN, NAN, NAN, 0};
        cancelled = cancelled || rc == SD_EINTR;
    }
    return cancelled ? SD_EINTR : SD_OK;
}

/* The boundary-contact region and the contact entries of the window from
 * the event log. */
static void
window_events(const traj *t, int64_t m_from, sweep_point *out)
{
    for (size_t i = 0; i < traj_nevents(t); i++) {
        const integ_event *e = traj_event_at(t, i);
        if (e->m < m_from)
            continue;
        if (e->type == INTEG_EV_IMPACT || e->type == INTEG_EV_CONTACT) {
            int bit = 2 * (e->side == MODEL_BACK) + (e->zone == PC_SINGLE);
            out->region |= 1u << bit;
        }
        if (e->type == INTEG_EV_CONTACT)
            out->contacts[e->side == MODEL_BACK]++;
    }
}

/* The top exponent of p from its end state with the model in w: for a
 * periodic point the Floquet exponent of its orbit (Newton from the end
 * state; accepted when the orbit lies within 1e-3 of it, so that it is the
 * point's own), else, and where that fails, the windowed estimate: Benettin
 * (MODEL.md 7), or what lyap_method_for puts in its place. */
int
sw_point_lyap(sweep_ws *w, const sweep *sw, sweep_point *p, const sd_cancel *cancel, sd_err *err)
{
    lyap_result lr;
    sd_err e;
    int rc, src = SWEEP_LAMBDA_WINDOW;
    if (p->period > 0 && p->period <= ORBIT_NMAX && w->m.impacts != SD_IMPACTS_FULL) {
        orbit_result *r = malloc(sizeof *r);
        if (r == NULL)
            return sd_err_set(err, SD_ENOMEM, "out of memory for the point's orbit");
        rc = orbit_shoot(&w->m, &p->end, p->period, NULL, cancel, r, &e);
        if (rc == SD_EINTR) {
            free(r);
            if (err != NULL)
                *err = e;
            return rc;
        }
        int own = rc == SD_OK && r->dz < 1e-3 * fmax(1.0, fabs(p->end.x)) && isfinite(r->lambda);
        double lam = r->lambda;
        free(r);
        /* Newton's maps and the monodromy's tangents: about four passes of
         * the period per iteration, counted as the steps of one. */
        w->steps += 4ULL * (uint64_t)p->period * (uint64_t)w->m.nivl;
        if (own) {
            p->have_lambda = SWEEP_LAMBDA_FLOQUET;
            p->lambda = lam;
            if (p->cls != PERIOD_CONVERGING)
                p->cls = period_classify(p->period, 1, p->lambda, w->m.lyap_tol);
            return SD_OK;
        }
        src = SWEEP_LAMBDA_WINDOW_NONEWTON;
    }
    int meth = lyap_method_for(LYAP_BENETTIN, w->m.method, w->m.impacts, NULL);
    if (meth == LYAP_VARIATIONAL)
        rc = lyap_variational(&w->m, &p->end, sw->spec.keep, cancel, NULL, &lr, &e);
    else
        rc = lyap_benettin(&w->m, &p->end, sw->spec.keep, 0.0, cancel, NULL, &lr, &e);
    if (rc == SD_EINTR || rc == SD_ENOMEM) {
        if (err != NULL)
            *err = e;
        return rc;
    }
    p->have_lambda = rc == SD_OK ? src : SWEEP_LAMBDA_NONE;
    p->lambda = rc == SD_OK ? lr.lambda : NAN;
    /* Benettin integrates two copies over every interval, the variational
     * method one (with its tangent). */
    int copies = meth == LYAP_VARIATIONAL ? 1 : 2;
    w->steps += (uint64_t)lr.periods * (uint64_t)w->m.nivl * (uint64_t)copies;
    /* Converging points keep their class: the exponent is stored with them,
     * the Poincare points say the motion has not settled. */
    if (p->cls != PERIOD_CONVERGING)
        p->cls = period_classify(p->period, p->have_lambda, p->lambda, w->m.lyap_tol);
    return SD_OK;
}

int
sw_pt_begin(sweep_ws *w, const sweep *sw, const sweep_env *env, double x, const integ_state *start,
         sweep_point *out, pt_run *r, int *go, sd_err *e)
{
    int rc;
    *go = 0;
    memset(r, 0, sizeof *r);
    r->key = out->key;
    out->value = x;
    sw_point_clear(out);
    /* A point started from the no-impact attractor (never a continued one). */
    int noimp = start == NULL && sw->spec.start == SWEEP_START_NOIMPACT;
    double x0 = 0.0, v0 = 0.0;
    if ((rc = point_model(w, sw, env, x, noimp ? &x0 : NULL, &v0, e)) != SD_OK) {
        if (rc == SD_ENOMEM || rc == SD_EINTR) {   /* missing, not failed */
            sw_point_clear(out);
            out->key = r->key;
            return rc;
        }
        return point_fail(out, rc, e->msg);
    }
    traj *t = &w->t;
    if ((rc = noimp ? traj_set_state(t, &w->m, x0, v0, e) : traj_reset(t, &w->m, e)) != SD_OK)
        return point_fail(out, rc, e->msg);
    /* integrate-general.c resets GSL's evolve at every interval start, so a point
     * never inherits the last derivative of the thread's previous point. */
    if (start != NULL) {
        /* Natural continuation: the whole state of the predecessor (mode,
         * impact episode, pulses), with this point's logs. */
        t->st = *start;
        t->cnt.modes = 1u << t->st.mode;
    }
    r->m0 = t->st.m;
    /* The point keeps the extremes of the kept periods only (t->last after
     * the second run): the transient needs no in-step peaks. */
    t->ws.no_peaks = 1;
    /* Basins: the transient period by period, stopping early against the
     * reference orbits; a match ends the point there (early_p > 0). */
    r->early = env->early != NULL && start == NULL;
    *go = 1;
    return SD_OK;
}

int
sw_pt_end(sweep_ws *w, const sweep *sw, const sweep_env *env, pt_run *r, int rc, int want_lambda,
       sweep_point *out, sd_err *e, sd_err *err)
{
    traj *t = &w->t;
    if (rc == SD_EINTR || rc == SD_ENOMEM)
        goto hard;
    if (rc != SD_OK)
        return point_fail(out, rc, e->msg);

    /* The window: the kept periods, or the last p of an early exit. */
    int early_p = r->early_p;
    size_t n = traj_npoints(t), keep = early_p > 0 ? (size_t)early_p : (size_t)sw->spec.keep;
    const traj_point *pts = traj_points(t), *win = pts + (n - keep);
    double tol = period_tol_abs(&w->m);
    period_fit fit;
    if (early_p > 0) {
        memset(&fit, 0, sizeof fit);
        fit.p = early_p;
        fit.resid = r->early_resid;
    } else {
        period_fit_points(win, keep, PERIOD_PMAX, tol, &fit);
    }
    out->period = fit.p;
    out->resid = fit.resid;
    if (early_p > 0) {
        out->settle = t->st.m - r->m0;
    } else if (out->period > 0) {
        int64_t i = period_transient(pts, n, out->period, tol, PERIOD_WINDOW);
        out->settle = i >= 0 ? pts[i].m - r->m0 : -1;
    }
    out->modes = early_p > 0 ? r->early_modes : t->last.modes;
    out->pmax = t->last.pmax;
    int64_t m_from = t->st.m - (int64_t)keep;
    traj_istats st;
    traj_impact_stats(t, m_from, &st);
    for (int j = 0; j < 2; j++) {
        for (int z = 0; z < 2; z++)
            out->impacts[j][z] = st.impact[j][z];
        out->run_max[j] = st.run_max[j];
        out->run_mean[j] = st.run_mean[j];
        out->no_capture[j] = st.no_capture[j];
        out->per_period[j] = st.per_period[j];
    }
    window_events(t, m_from, out);
    out->end = t->st;
    out->x = malloc(2 * keep * sizeof *out->x);
    if (out->x == NULL) {
        rc = sd_err_set(e, SD_ENOMEM, "out of memory for the Poincare points");
        goto hard;
    }
    out->v = out->x + keep;
    for (size_t i = 0; i < keep; i++) {
        out->x[i] = win[i].x;
        out->v[i] = win[i].v;
    }
    out->npc = (int)keep;
    out->status = SWEEP_PT_OK;
    out->cls = fit.converging ? PERIOD_CONVERGING
                              : period_classify(out->period, 0, NAN, w->m.lyap_tol);
    if (want_lambda || out->period == 0) {
        rc = sw_point_lyap(w, sw, out, env->cancel, e);
        if (rc != SD_OK)
            goto hard;
    }
    out->key = r->key;
    return SD_OK;

hard:
    sw_point_clear(out);
    out->key = r->key;
    if (err != NULL)
        *err = *e;
    return rc;
}

/*
 * Compute the point at value x into out (out->key already set) from start
 * (NULL: the fixed initial state).  A point that fails is stored as failed
 * and SD_OK returned; SD_EINTR and SD_ENOMEM leave out missing.  The lanes
 * runner below takes the same parts with the periods in lock-step.
 */
int
sw_point_compute(sweep_ws *w, const sweep *sw, const sweep_env *env, double x,
              const integ_state *start, int want_lambda, sweep_point *out, sd_err *err)
{
    sd_err e;
    pt_run r;
    int go, rc = sw_pt_begin(w, sw, env, x, start, out, &r, &go, &e);
    if (!go) {
        if (rc != SD_OK && err != NULL)
            *err = e;
        return rc;
    }
    traj *t = &w->t;
    if (r.early) {
        rc = sw_early_transient(w, sw, env, &r.early_p, &r.early_resid, &r.early_modes, &e);
    } else {
        rc = traj_run(t, &w->m, sw->spec.transient, env->cancel, &e);
        w->steps += t->last.steps;
    }
    t->ws.no_peaks = 0;
    if (rc == SD_OK && r.early_p == 0) {
        rc = traj_run(t, &w->m, sw->spec.keep, env->cancel, &e);
        w->steps += t->last.steps;
    }
    return sw_pt_end(w, sw, env, &r, rc, want_lambda, out, &e, err);
}

/* ===================== Running ===================== */

int
sweep_threads(int requested, long ntasks)
{
    int nt = requested;
#ifdef _OPENMP
    if (nt <= 0)
        nt = omp_get_max_threads();
#else
    nt = 1;
#endif
    if (ntasks > 0 && nt > ntasks)
        nt = (int)ntasks;
    return nt > 0 ? nt : 1;
}

int
sw_nthreads(const sweep_env *env, int ntasks)
{
    return sweep_threads(env->threads, ntasks > 0 ? ntasks : 1);
}

void
sw_first_init(sw_first *f)
{
    f->q = INT_MAX;
    sd_err_clear(&f->err);
}

void
sw_first_note(sw_first *f, int q, int rc, const sd_err *e)
{
#pragma omp critical(sweep_first_error)
    {
        if (q < f->q) {
            f->q = q;
            f->err = *e;
            f->err.code = rc;
        }
    }
}

int
sw_first_result(const sw_first *f, sd_err *err)
{
    if (f->q == INT_MAX)
        return SD_OK;
    if (err != NULL)
        *err = f->err;
    return f->err.code;
}

void
sw_progress_add(const sweep_env *env, long k)
{
    sd_progress_add(env->progress, k);
}

/* The environment gives what the sweep reads. */
int
sw_env_check(const sweep *sw, const sweep_env *env, sd_err *err)
{
    if (!sw->own_tables && (env->geom == NULL || (sw->spec.tables && env->tables == NULL)))
        return sd_err_set(err, SD_EINVAL, "the geometry%s of the base parameters "
                          "must be given", sw->spec.tables ? " and the tables" : "");
    return SD_OK;
}

/* A cached point without its exponent: the model again (it was built once
 * for this value, so it builds), then the exponent from the stored end
 * state.  *got 1 when the point has it now; a hard failure's code (a model
 * that is refused leaves the point as it was, SD_OK). */
int
sw_point_add_lyap(sweep_ws *w, const sweep *sw, const sweep_env *env, sweep_point *p, int *got,
                  sd_err *err)
{
    sd_err e;
    *got = 0;
    int mrc = sw_ws_model(w, sw, env, p->value, &e);
    if (mrc == SD_ENOMEM) {
        if (err != NULL)
            *err = e;
        return mrc;
    }
    if (mrc != SD_OK)
        return SD_OK;
    int rc = sw_point_lyap(w, sw, p, env->cancel, err);
    *got = rc == SD_OK;
    return rc;
}

/* Does the point need work?  1: compute it; 2: only its exponent. */
int
sw_point_need(const sweep *sw, const sweep_point *p)
{
    if (p->status == SWEEP_PT_MISSING)
        return 1;
    if (p->status == SWEEP_PT_OK && sw->spec.lyap && !p->have_lambda)
        return 2;
    return 0;
}

/* One task: the points of a chunk in sweep order, the first from the
 * fixed state, each further one from its predecessor's end state
 * (start continue).  fresh[i] is set for the points computed here. */
static int
run_task(sweep_ws *w, sweep *sw, const sweep_env *env, int j, unsigned char *fresh,
         long *computed, long *added, sd_err *err)
{
    int d, lo, hi;
    sw_task_range(sw, j, &d, &lo, &hi);
    int up = sw->dir[d] == SWEEP_UP, step = up ? 1 : -1;
    const integ_state *prev = NULL;
    for (int i = up ? lo : hi; i >= lo && i <= hi; i += step) {
        sweep_point *p = &sw->pts[d][i];
        int need = sw_point_need(sw, p);
        int rc = SD_OK;
        if (need)
            sw_dist_poll(env);
        if (need && SD_CANCELLED(env->cancel))
            return sd_err_set(err, SD_EINTR, "interrupted");
        if (need == 1) {
            rc = sw_point_compute(w, sw, env, p->value, prev, sw->spec.lyap, p, err);
            if (rc == SD_OK) {
                fresh[i] = 1;
                (*computed)++;
            }
        } else if (need == 2) {
            int got;
            rc = sw_point_add_lyap(w, sw, env, p, &got, err);
            if (got) {
                fresh[i] = 1;
                (*added)++;
            }
        }
        if (rc != SD_OK)
            return rc;
        if (need)
            sw_progress_add(env, 1);
        prev = sw->spec.start == SWEEP_START_CONTINUE && p->status == SWEEP_PT_OK ? &p->end
                                                                                  : NULL;
    }
    return SD_OK;
}

/* ===== sw_run_rows in its phases: begin, plan, run, gather, keep ===== */

/* The run's tasks and their per-task outputs (counts summed per row at
 * the end, so nothing a thread does depends on the others). */
typedef struct sw_plan {
    size_t *foff;             /* row r's fresh flags start at foff[r] (2 n a row) */
    unsigned char *fresh;     /* 1: the point was computed now (for the cache) */
    sw_task_ref *todo;        /* the tasks with work left, in task order */
    long *tcomp, *tadd;       /* per task: points computed, exponents added */
    uint64_t *tsteps;         /* per task: RK4 steps */
    int ntodo;
    long total;               /* points to compute (the progress line's total) */
} sw_plan;

static void
sw_plan_free(sw_plan *pl)
{
    free(pl->fresh);
    free(pl->foff);
    free(pl->todo);
    free(pl->tcomp);
    free(pl->tadd);
    free(pl->tsteps);
}

/* Reset the rows' counts, check them against env, and allocate the plan
 * for their ntot tasks. */
static int
sw_rows_begin(sweep *const *rows, int nrows, const sweep_env *env, sw_plan *pl, sd_err *err)
{
    memset(pl, 0, sizeof *pl);
    if (env->shard_n > 0 && (env->shard_i < 1 || env->shard_i > env->shard_n))
        return sd_err_set(err, SD_EINVAL, "shard %d/%d does not exist", env->shard_i,
                          env->shard_n);
    long ntot = 0;
    for (int r = 0; r < nrows; r++) {
        sweep *sw = rows[r];
        sw->computed = sw->reused = sw->lyap_added = sw->missing = 0;
        sw->steps = 0;
        sw->shard_i = env->shard_n > 0 ? env->shard_i : 0;
        sw->shard_n = env->shard_n > 0 ? env->shard_n : 0;
        if (sw_env_check(sw, env, err) != SD_OK)
            return SD_EINVAL;
        ntot += sweep_ntasks(sw);
    }
    if (ntot > INT_MAX)
        return sd_err_set(err, SD_EINVAL, "%ld tasks are too many for one run", ntot);
    size_t nt = (size_t)(ntot > 0 ? ntot : 1);
    pl->foff = malloc((size_t)(nrows + 1) * sizeof *pl->foff);
    pl->todo = malloc(nt * sizeof *pl->todo);
    pl->tcomp = calloc(nt, sizeof *pl->tcomp);
    pl->tadd = calloc(nt, sizeof *pl->tadd);
    pl->tsteps = calloc(nt, sizeof *pl->tsteps);
    if (pl->foff != NULL) {
        pl->foff[0] = 0;
        for (int r = 0; r < nrows; r++)
            pl->foff[r + 1] = pl->foff[r] + 2 * (size_t)rows[r]->spec.n;
        pl->fresh = calloc(pl->foff[nrows] > 0 ? pl->foff[nrows] : 1, 1);
    }
    if (pl->fresh == NULL || pl->todo == NULL || pl->tcomp == NULL || pl->tadd == NULL
        || pl->tsteps == NULL)
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    return SD_OK;
}

/* Take what the cache holds; list the tasks with work left.  Tasks are
 * numbered across the rows in order (row 0's first), and the shards split
 * that numbering. */
static int
sw_rows_plan(sweep *const *rows, int nrows, const sweep_env *env, sw_plan *pl, sd_err *err)
{
    int base = 0;
    for (int r = 0; r < nrows; r++) {
        sweep *sw = rows[r];
        int nt = sweep_ntasks(sw);
        for (int j = 0; j < nt; j++) {
            if (!sweep_task_in_shard(base + j, env->shard_i, env->shard_n))
                continue;
            int d, lo, hi, work = 0;
            sw_task_range(sw, j, &d, &lo, &hi);
            for (int i = lo; i <= hi; i++) {
                sweep_point *p = &sw->pts[d][i];
                if (p->status == SWEEP_PT_MISSING) {
                    const sweep_point *c = sw_cache_get(env->cache, p->key, 1);
                    if (c != NULL && c->value == p->value) {
                        if (sw_point_copy(p, c) != SD_OK)
                            return sd_err_set(err, SD_ENOMEM, "out of memory");
                        sw->reused++;
                    }
                }
                if (sw_point_need(sw, p)) {
                    work++;
                    pl->total++;
                }
            }
            if (work) {
                pl->todo[pl->ntodo].row = r;
                pl->todo[pl->ntodo].j = j;
                pl->todo[pl->ntodo].work = work;
                pl->todo[pl->ntodo++].owner = 0;
            }
        }
        base += nt;
    }
    return SD_OK;
}

/* The tasks, dynamically scheduled over the threads (through the lanes,
 * or one point at a time); the first failure in task order wins, so the
 * error reported does not depend on the threads either.  With several
 * processes, this one's share of them. */
static void
sw_rows_compute(sweep *const *rows, int nrows, const sweep_env *env, sw_plan *pl,
                sw_first *first)
{
    if (sw_dist_assign(env, pl->todo, pl->ntodo) != SD_OK) {
        first->q = -1;
        sd_err_set(&first->err, SD_ENOMEM, "out of memory");
    }
    int nmine = 0;
    for (int q = 0; q < pl->ntodo; q++)
        nmine += sw_dist_mine(env, &pl->todo[q]);
    int threads = sw_nthreads(env, nmine);
    for (int r = 0; r < nrows; r++)
        rows[r]->threads = threads;
    if (env->lanes > 0) {
        sw_run_lanes(rows, env, pl->todo, pl->ntodo, threads, pl->fresh, pl->foff, pl->tcomp,
                     pl->tadd, pl->tsteps, first);
        return;
    }
#pragma omp parallel num_threads(threads)
    {
        sweep_ws w;
        sw_ws_init(&w);
#pragma omp for schedule(dynamic, 1)
        for (int q = 0; q < pl->ntodo; q++) {
            if (!sw_dist_mine(env, &pl->todo[q]))
                continue;     /* another process's task */
            sd_err e;
            int d, lo, hi;
            sweep *sw = rows[pl->todo[q].row];
            sw_task_range(sw, pl->todo[q].j, &d, &lo, &hi);
            uint64_t s0 = w.steps;
            int trc = run_task(&w, sw, env, pl->todo[q].j,
                               pl->fresh + pl->foff[pl->todo[q].row]
                               + (size_t)d * (size_t)sw->spec.n,
                               &pl->tcomp[q], &pl->tadd[q], &e);
            pl->tsteps[q] = w.steps - s0;
            if (trc != SD_OK)
                sw_first_note(first, q, trc, &e);
        }
        sw_ws_free(&w);
    }
}

/* Put the new results in the cache (serially: the cache has no lock), and
 * count the points of this shard still missing. */
static int
sw_rows_keep(sweep *const *rows, int nrows, const sweep_env *env, const sw_plan *pl, int rc,
             sd_err *err)
{
    int base = 0;
    for (int r = 0; r < nrows; r++) {
        sweep *sw = rows[r];
        int n = sw->spec.n, nt = sweep_ntasks(sw);
        for (int d = 0; d < sw->ndir; d++)
            for (int i = 0; i < n; i++)
                if (pl->fresh[pl->foff[r] + (size_t)d * (size_t)n + (size_t)i]
                    && sw_cache_put(env->cache, &sw->pts[d][i]) != SD_OK && rc == SD_OK)
                    rc = sd_err_set(err, SD_ENOMEM, "sweep cache: out of memory");
        for (int j = 0; j < nt; j++) {
            if (!sweep_task_in_shard(base + j, env->shard_i, env->shard_n))
                continue;
            int d, lo, hi;
            sw_task_range(sw, j, &d, &lo, &hi);
            for (int i = lo; i <= hi; i++)
                sw->missing += sw->pts[d][i].status == SWEEP_PT_MISSING;
        }
        base += nt;
    }
    return rc;
}

int
sw_run_rows(sweep *const *rows, int nrows, const sweep_env *env, sd_err *err)
{
    sw_plan pl;
    int rc = sw_rows_begin(rows, nrows, env, &pl, err);
    if (rc == SD_OK)
        rc = sw_rows_plan(rows, nrows, env, &pl, err);
    if (rc != SD_OK) {
        sw_plan_free(&pl);
        return rc;
    }
    if (env->progress != NULL) {
        __atomic_store_n(&env->progress->done, 0, __ATOMIC_RELAXED);
        __atomic_store_n(&env->progress->total, pl.total, __ATOMIC_RELAXED);
        __atomic_store_n(&env->progress->active, 1, __ATOMIC_RELAXED);
    }
    sw_first first;
    sw_first_init(&first);
    sw_rows_compute(rows, nrows, env, &pl, &first);
    /* Several processes: every one gets the others' points and counts. */
    int cancelled = SD_CANCELLED(env->cancel);
    if (env->dist != NULL && env->dist->size > 1)
        rc = sw_dist_exchange(rows, nrows, env, pl.todo, pl.ntodo, pl.fresh, pl.foff, pl.tcomp,
                              pl.tadd, pl.tsteps, &first.q, &first.err, &cancelled, err);
    if (rc == SD_OK) {
        for (int q = 0; q < pl.ntodo; q++) {
            sweep *sw = rows[pl.todo[q].row];
            sw->computed += pl.tcomp[q];
            sw->lyap_added += pl.tadd[q];
            sw->steps += pl.tsteps[q];
        }
        /* An interruption takes precedence in the message. */
        if ((rc = sw_first_result(&first, err)) != SD_OK && cancelled && rc != SD_ENOMEM)
            rc = sd_err_set(err, SD_EINTR, "interrupted");
        rc = sw_rows_keep(rows, nrows, env, &pl, rc, err);
    }
    if (env->progress != NULL)
        __atomic_store_n(&env->progress->active, 0, __ATOMIC_RELAXED);
    sw_plan_free(&pl);
    return rc;
}

int
sweep_run(sweep *sw, const sweep_env *env, sd_err *err)
{
    return sw_run_rows(&sw, 1, env, err);
}
