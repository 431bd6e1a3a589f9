/* sweep-lanes.c - the points of a run in lock-step: each thread keeps
 * env->lanes points in hand (slots) and integrates one period of all of
 * them at once (integ_lanes_period), refilling a slot from the work list
 * when its point is done.
 *
 * A slot follows one point through the parts of sw_point_compute
 * (sw_pt_begin, the transient, the kept periods, sw_pt_end) with the parts
 * of traj_run between, so that every point is the same doubles as
 * sw_point_compute's; the work list is sw_run_rows's tasks, a task whole
 * when its points continue one from another (start continue), else one
 * entry per point (they are independent), so that the slots stay full to
 * the end of the run.  What depends on the order of the work (the first
 * failure, the counts) is kept per task as run_task keeps it. */
#include <config.h>
#include "sweep-internal.h"

#include <stdlib.h>
#include <string.h>

/* One entry of the work list: points k = 0..n-1 of task q at grid index
 * i0 + k step, each from its predecessor's end when chained. */
typedef struct lane_job {
    int q;                    /* the task (index in todo) */
    int i0, n, step;
    int chained;
} lane_job;

enum {
    SL_NEXT,                  /* take the next point of the job, or a job */
    SL_RUN,                   /* start a run of s->n periods */
    SL_PERIOD,                /* open period s->k of the run (or end it) */
    SL_READY,                 /* a period open: waiting for the lanes */
    SL_RUN_DONE,              /* the run ended with s->rc */
    SL_FINISH,                /* the point's runs ended with s->rc */
    SL_IDLE                   /* no work left */
};

typedef struct lane_slot {
    sweep_ws w;
    int state;
    int job, kpt;             /* the job in hand and its next point */
    const sweep *sw;          /* its sweep */
    int d;                    /* its direction slot */
    sweep_point *p;           /* the point in hand */
    int idx;                  /* its grid index */
    const integ_state *prev;  /* the chain's predecessor's end, or NULL */
    pt_run r;
    int keep_phase;           /* 0: the transient, 1: the kept periods */
    int ek;                   /* early transient: its periods done */
    int64_t k, n;             /* period k of a run of n */
    sweep_point mid;          /* a bisection's midpoint in hand */
    uint64_t s0;              /* w.steps at the point's start */
    int rc;
    sd_err e;
} lane_slot;

typedef struct lane_run {
    sw_bis *const *bis;       /* bisections (sw_run_lanes_bis): the jobs; else NULL */
    sweep *const *rows;
    const sweep_env *env;
    const sw_task_ref *todo;
    lane_job *jobs;
    int njobs;
    int next;                 /* the next job to take (shared, atomic) */
    unsigned char *fresh;
    const size_t *foff;
    long *tcomp, *tadd;
    uint64_t *tsteps;
    sw_first *first;
} lane_run;

/* The work list: per task, the whole task or its points one by one. */
static int
make_jobs(lane_run *c, sweep *const *rows, const sw_task_ref *todo, int ntodo)
{
    int n = 0;
    for (int q = 0; q < ntodo; q++) {
        const sweep *sw = rows[todo[q].row];
        int d, lo, hi;
        sw_task_range(sw, todo[q].j, &d, &lo, &hi);
        n += sw->spec.start == SWEEP_START_CONTINUE ? 1 : hi - lo + 1;
    }
    c->jobs = malloc((size_t)(n > 0 ? n : 1) * sizeof *c->jobs);
    if (c->jobs == NULL)
        return SD_ENOMEM;
    c->njobs = 0;
    for (int q = 0; q < ntodo; q++) {
        const sweep *sw = rows[todo[q].row];
        int d, lo, hi;
        sw_task_range(sw, todo[q].j, &d, &lo, &hi);
        int up = sw->dir[d] == SWEEP_UP, step = up ? 1 : -1, first = up ? lo : hi;
        if (sw->spec.start == SWEEP_START_CONTINUE) {
            c->jobs[c->njobs++] = (lane_job){q, first, hi - lo + 1, step, 1};
        } else {
            for (int k = 0; k <= hi - lo; k++)
                c->jobs[c->njobs++] = (lane_job){q, first + k * step, 1, step, 0};
        }
    }
    return SD_OK;
}

/* The job in hand failed with rc: its task's failure, the job dropped. */
static void
job_fail(lane_run *c, lane_slot *s, int rc)
{
    sw_first_note(c->first, c->jobs[s->job].q, rc, &s->e);
    s->job = -1;
    s->state = SL_NEXT;
}

/* Counts of task q, shared by the threads that run its points. */
static void
count_add(long *v, long k)
{
    __atomic_fetch_add(v, k, __ATOMIC_RELAXED);
}

/* A started point's runs: its transient in one run, or with the early
 * exit one period at a time (sw_early_transient). */
static void
slot_runs(lane_slot *s)
{
    const sweep *sw = s->sw;
    s->keep_phase = 0;
    s->ek = 0;
    if (!s->r.early) {
        s->n = sw->spec.transient;
        s->state = SL_RUN;
    } else {
        s->rc = SD_OK;
        s->n = 1;
        s->state = sw->spec.transient > 0 ? SL_RUN : SL_RUN_DONE;
    }
}

/* SL_NEXT of a bisection run: the next midpoint of the machine in hand,
 * started; or the next machine. */
static void
slot_next_bis(lane_run *c, lane_slot *s)
{
    const sweep_env *env = c->env;
    for (;;) {
        if (s->job < 0) {
            int j = __atomic_fetch_add(&c->next, 1, __ATOMIC_RELAXED);
            if (j >= c->njobs) {
                s->state = SL_IDLE;
                return;
            }
            s->job = j;
        }
        sw_bis *bj = c->bis[s->job];
        const sweep *sw = sw_bis_sweep(bj);
        double vm;
        const integ_state *start;
        uint64_t key;
        if (!sw_bis_next(bj, &vm, &start, &key)) {
            sw_bis_done(bj);
            s->job = -1;
            continue;
        }
        memset(&s->mid, 0, sizeof s->mid);
        s->mid.key = key;
        s->p = &s->mid;
        int go;
        int rc = sw_pt_begin(&s->w, sw, env, vm, start, s->p, &s->r, &go, &s->e);
        if (!go) {
            sw_bis_take(bj, s->p, rc, &s->e);
            continue;
        }
        s->sw = sw;
        slot_runs(s);
        return;
    }
}

/* SL_NEXT: the next point that needs work, started; or the next job. */
static void
slot_next(lane_run *c, lane_slot *s)
{
    const sweep_env *env = c->env;
    if (c->bis != NULL) {
        slot_next_bis(c, s);
        return;
    }
    for (;;) {
        if (s->job < 0 || s->kpt == c->jobs[s->job].n) {
            s->job = -1;
            do {
                int j = __atomic_fetch_add(&c->next, 1, __ATOMIC_RELAXED);
                if (j >= c->njobs) {
                    s->state = SL_IDLE;
                    return;
                }
                if (sw_dist_mine(env, &c->todo[c->jobs[j].q]))
                    s->job = j;
            } while (s->job < 0);
            const sw_task_ref *t = &c->todo[c->jobs[s->job].q];
            s->sw = c->rows[t->row];
            int lo, hi;
            sw_task_range(s->sw, t->j, &s->d, &lo, &hi);
            s->kpt = 0;
            s->prev = NULL;
        }
        const lane_job *jb = &c->jobs[s->job];
        sweep *sw = c->rows[c->todo[jb->q].row];
        s->idx = jb->i0 + s->kpt * jb->step;
        s->kpt++;
        s->p = &sw->pts[s->d][s->idx];
        unsigned char *fresh = c->fresh + c->foff[c->todo[jb->q].row]
                               + (size_t)s->d * (size_t)sw->spec.n;
        int need = sw_point_need(sw, s->p);
        if (need)
            sw_dist_poll(env);
        if (need && SD_CANCELLED(env->cancel)) {
            sd_err_set(&s->e, SD_EINTR, "interrupted");
            job_fail(c, s, SD_EINTR);
            continue;
        }
        if (need == 1) {
            int go;
            s->s0 = s->w.steps;
            int rc = sw_pt_begin(&s->w, sw, env, s->p->value, s->prev, s->p, &s->r, &go, &s->e);
            if (go) {
                slot_runs(s);
                return;
            }
            if (rc != SD_OK) {
                job_fail(c, s, rc);
                continue;
            }
            fresh[s->idx] = 1;
            count_add(&c->tcomp[jb->q], 1);
            __atomic_fetch_add(&c->tsteps[jb->q], s->w.steps - s->s0, __ATOMIC_RELAXED);
        } else if (need == 2) {
            /* A cached point without its exponent (run_task). */
            uint64_t s0 = s->w.steps;
            int got, rc = sw_point_add_lyap(&s->w, sw, env, s->p, &got, &s->e);
            if (got) {
                fresh[s->idx] = 1;
                count_add(&c->tadd[jb->q], 1);
            }
            __atomic_fetch_add(&c->tsteps[jb->q], s->w.steps - s0, __ATOMIC_RELAXED);
            if (rc != SD_OK) {
                job_fail(c, s, rc);
                continue;
            }
        }
        if (need)
            sw_progress_add(env, 1);
        s->prev = jb->chained && sw->spec.start == SWEEP_START_CONTINUE
                          && s->p->status == SWEEP_PT_OK
                      ? &s->p->end
                      : NULL;
    }
}

/* SL_RUN_DONE: after a run of the point's transient or kept periods. */
static void
slot_run_done(lane_slot *s, const sweep_env *env)
{
    traj *t = &s->w.t;
    const sweep *sw = s->sw;
    if (s->keep_phase) {
        s->state = SL_FINISH;
        return;
    }
    if (s->r.early && s->rc == SD_OK && s->ek < sw->spec.transient) {
        /* sw_early_transient: a run of one period, then the match. */
        int k = s->ek++;
        if (!sw_early_after(env->early, t, k, s->r.ring, &s->r.early_p, &s->r.early_resid,
                            &s->r.early_modes)
            && s->ek < sw->spec.transient) {
            s->n = 1;
            s->state = SL_RUN;
            return;
        }
    }
    t->ws.no_peaks = 0;
    if (s->rc == SD_OK && s->r.early_p == 0) {
        s->keep_phase = 1;
        s->n = sw->spec.keep;
        s->state = SL_RUN;
        return;
    }
    s->state = SL_FINISH;
}

/* Drive slot s until it has a period open for the lanes (1) or no work (0). */
static int
slot_drive(lane_run *c, lane_slot *s)
{
    const sweep_env *env = c->env;
    traj *t = &s->w.t;
    for (;;) {
        switch (s->state) {
        case SL_NEXT: slot_next(c, s); break;
        case SL_IDLE: return 0;
        case SL_READY: return 1;
        case SL_RUN:
            s->k = 0;
            s->rc = traj_run_begin(t, &s->w.m, s->n, &s->e);
            s->state = s->rc == SD_OK ? SL_PERIOD : SL_RUN_DONE;
            break;
        case SL_PERIOD:
            if (s->k < s->n) {
                s->rc = traj_period_begin(t, s->k, s->n, env->cancel, &s->e);
                if (s->rc == SD_OK) {
                    s->state = SL_READY;
                    return 1;
                }
            }
            traj_run_end(t, s->k);
            s->w.steps += t->last.steps;
            s->state = SL_RUN_DONE;
            break;
        case SL_RUN_DONE: slot_run_done(s, env); break;
        case SL_FINISH: {
            if (c->bis != NULL) {
                sd_err err;
                int rc = sw_pt_end(&s->w, s->sw, env, &s->r, s->rc, s->sw->spec.lyap, s->p,
                                   &s->e, &err);
                sw_bis_take(c->bis[s->job], s->p, rc, &err);
                s->state = SL_NEXT;
                break;
            }
            const lane_job *jb = &c->jobs[s->job];
            sd_err err;
            int rc = sw_pt_end(&s->w, s->sw, env, &s->r, s->rc, s->sw->spec.lyap, s->p, &s->e,
                               &err);
            __atomic_fetch_add(&c->tsteps[jb->q], s->w.steps - s->s0, __ATOMIC_RELAXED);
            if (rc != SD_OK) {
                s->e = err;
                job_fail(c, s, rc);
                break;
            }
            c->fresh[c->foff[c->todo[jb->q].row] + (size_t)s->d * (size_t)s->sw->spec.n + s->idx] = 1;
            count_add(&c->tcomp[jb->q], 1);
            sw_progress_add(env, 1);
            s->prev = jb->chained && s->p->status == SWEEP_PT_OK ? &s->p->end : NULL;
            s->state = SL_NEXT;
            break;
        }
        default: return 0;
        }
    }
}

/* One thread's share: its slots until the work list is empty. */
static void
lanes_thread(lane_run *c, int nslot)
{
    lane_slot *slot = calloc((size_t)nslot, sizeof *slot);
    integ_lane *lane = calloc((size_t)nslot, sizeof *lane);
    integ_batch bt;
    integ_batch_init(&bt);
    if (slot == NULL || lane == NULL) {
        sd_err e;
        sd_err_set(&e, SD_ENOMEM, "out of memory for %d lanes", nslot);
        if (c->bis != NULL) {
            /* Every machine left fails, its brackets listed unrefined. */
            for (int j; (j = __atomic_fetch_add(&c->next, 1, __ATOMIC_RELAXED)) < c->njobs;) {
                double vm;
                const integ_state *start;
                uint64_t key;
                sweep_point m;
                memset(&m, 0, sizeof m);
                if (sw_bis_next(c->bis[j], &vm, &start, &key))
                    sw_bis_take(c->bis[j], &m, SD_ENOMEM, &e);
                sw_bis_done(c->bis[j]);
            }
        } else {
            sw_first_note(c->first, -1, SD_ENOMEM, &e);
        }
        free(slot);
        free(lane);
        return;
    }
    for (int j = 0; j < nslot; j++) {
        sw_ws_init(&slot[j].w);
        slot[j].job = -1;
        slot[j].state = SL_NEXT;
    }
    for (;;) {
        /* Every slot in its own lane, from call to call (its column). */
        int n = 0;
        for (int j = 0; j < nslot; j++) {
            lane_slot *s = &slot[j];
            lane[j].ws = &s->w.t.ws;
            lane[j].m = &s->w.m;
            lane[j].st = &s->w.t.st;
            lane[j].skip = !slot_drive(c, s);
            n += !lane[j].skip;
        }
        if (n == 0)
            break;
        integ_lanes_period(&bt, lane, nslot);
        for (int j = 0; j < nslot; j++) {
            if (lane[j].skip)
                continue;
            lane_slot *s = &slot[j];
            traj_period_end(&s->w.t, lane[j].rc);
            if (lane[j].rc != SD_OK) {
                s->rc = lane[j].rc;
                s->e = lane[j].err;
                traj_run_end(&s->w.t, s->k);
                s->w.steps += s->w.t.last.steps;
                s->state = SL_RUN_DONE;
            } else {
                s->k++;
                s->state = SL_PERIOD;
            }
        }
    }
    for (int j = 0; j < nslot; j++)
        sw_ws_free(&slot[j].w);
    free(slot);
    free(lane);
    integ_batch_free(&bt);
}

void
sw_run_lanes(sweep *const *rows, const sweep_env *env, const sw_task_ref *todo, int ntodo,
             int threads, unsigned char *fresh, const size_t *foff, long *tcomp, long *tadd,
             uint64_t *tsteps, sw_first *first)
{
    lane_run c;
    memset(&c, 0, sizeof c);
    c.rows = rows;
    c.env = env;
    c.todo = todo;
    c.fresh = fresh;
    c.foff = foff;
    c.tcomp = tcomp;
    c.tadd = tadd;
    c.tsteps = tsteps;
    c.first = first;
    if (make_jobs(&c, rows, todo, ntodo) != SD_OK) {
        sd_err e;
        sd_err_set(&e, SD_ENOMEM, "out of memory");
        sw_first_note(first, -1, SD_ENOMEM, &e);
        return;
    }
    int nslot = env->lanes > 0 ? env->lanes : 1;
    (void)threads;            /* read only by the pragma: unused without OpenMP */
#pragma omp parallel num_threads(threads)
    lanes_thread(&c, nslot);
    free(c.jobs);
}

void
sw_run_lanes_bis(sw_bis *const *bis, int n, const sweep_env *env, int threads)
{
    lane_run c;
    memset(&c, 0, sizeof c);
    c.bis = bis;
    c.njobs = n;
    c.env = env;
    int nslot = env->lanes > 0 ? env->lanes : 1;
    (void)threads;            /* read only by the pragma: unused without OpenMP */
#pragma omp parallel num_threads(threads)
    lanes_thread(&c, nslot);
}
