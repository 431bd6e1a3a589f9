/* sweep-trans.c - sweeps: transitions between grid neighbours and their bisection. */
#include <config.h>
#include "sweep-internal.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A growable list of points computed during bisections. */
typedef struct plist {
    sweep_point *p;           /* n points, owned (with their arrays) */
    size_t n, cap;            /* points held, allocated */
} plist;

/* Room for one more element of size `size` in *buf (n held, *cap
 * allocated; the first allocation holds `first`). */
static int
grow_one(void **buf, size_t *cap, size_t n, size_t size, size_t first)
{
    if (n < *cap)
        return SD_OK;
    size_t c = *cap ? 2 * *cap : first;
    void *q = realloc(*buf, c * size);
    if (q == NULL)
        return SD_ENOMEM;
    *buf = q;
    *cap = c;
    return SD_OK;
}

static int
plist_push(plist *l, sweep_point *p)
{
    void *buf = l->p;
    int rc = grow_one(&buf, &l->cap, l->n, sizeof *l->p, 16);
    l->p = buf;
    if (rc != SD_OK)
        return rc;
    l->p[l->n++] = *p;       /* takes over the arrays */
    return SD_OK;
}

/* A growable list of located transitions (those of one grid interval). */
typedef struct tlist {
    sweep_transition *t;      /* n transitions, owned */
    size_t n, cap;            /* held, allocated */
} tlist;

static int
tlist_push(tlist *l, const sweep_transition *t)
{
    void *buf = l->t;
    int rc = grow_one(&buf, &l->cap, l->n, sizeof *l->t, 4);
    l->t = buf;
    if (rc != SD_OK)
        return rc;
    l->t[l->n++] = *t;
    return SD_OK;
}

/* Nested splits (a midpoint unlike both ends) followed at most; past that
 * the bracket narrows on the side swept first only.  Each split halves
 * the bracket, so 64 is reached only with a tolerance below 2^-64 of the
 * step: never with a sane --refine. */
#define SWEEP_SPLIT_MAX 64

/* A bracket being narrowed: a on the side swept first. */
typedef struct bis_frame {
    sweep_point a, b;         /* summaries */
    int depth;                /* nested splits above it */
} bis_frame;

/* The bisection of one grid interval, as a machine that asks for one
 * midpoint at a time (sw_bis_next) and takes it back (sw_bis_take), so
 * that one point at a time (sweep_transitions' threads) and the lanes
 * (sw_run_lanes_bis) run the same steps.  The brackets to narrow are a
 * stack: a midpoint unlike both ends splits its bracket in two, the half
 * of lower values on top, so that the transitions come out in order of
 * value; a failure lists the bracket in hand and every one still on the
 * stack unrefined, in that order (what the recursive search did). */
struct sw_bis {
    const sweep *sw;
    const sweep_env *env;
    double tol;               /* bracket width sought (storage unit) */
    const sweep_transition *grid; /* the grid interval: dir, i, chunk_start */
    plist fresh;              /* midpoints computed here (for the cache) */
    tlist out;                /* transitions located, in order of value */
    int pending;              /* midpoints not yet counted in a transition */
    bis_frame *st;            /* the stack, owned */
    size_t n, cap;
    int done, rc;             /* finished; its first failure (SD_OK: none) */
    sd_err err;
};

/* The transition between a (swept first) and b, as bracketed now. */
static int
emit(sw_bis *c, const sweep_point *a, const sweep_point *b)
{
    sweep_transition t = *c->grid;
    int integer = c->sw->pd->type == SD_PT_INT;
    sw_point_summary(&t.before, a);
    sw_point_summary(&t.after, b);
    t.lo = fmin(a->value, b->value);
    t.hi = fmax(a->value, b->value);
    t.value = 0.5 * (t.lo + t.hi);
    t.refined = c->tol > 0.0 && (t.hi - t.lo <= c->tol || (integer && t.hi - t.lo <= 1.0));
    t.what = sweep_compare_points(a, b);
    if (t.what == 0)
        t.what = SWEEP_CH_MOTION;   /* only a failure status differed */
    t.chunk_start = 0;        /* set on one of the interval's (sweep_transitions) */
    t.bisections = c->pending;
    c->pending = 0;
    return tlist_push(&c->out, &t);
}

static int
bis_push(sw_bis *c, const sweep_point *a, const sweep_point *b, int depth)
{
    void *buf = c->st;
    int rc = grow_one(&buf, &c->cap, c->n, sizeof *c->st, 8);
    c->st = buf;
    if (rc != SD_OK)
        return rc;
    c->st[c->n].a = *a;
    c->st[c->n].b = *b;
    c->st[c->n].depth = depth;
    c->n++;
    return SD_OK;
}

/* A failure: the bracket in hand and every one on the stack listed
 * unrefined, the machine finished with rc. */
static void
bis_fail(sw_bis *c, int rc, const sd_err *e)
{
    while (c->n > 0) {
        bis_frame *f = &c->st[--c->n];
        emit(c, &f->a, &f->b);
    }
    c->done = 1;
    if (c->rc == SD_OK) {
        c->rc = rc;
        c->err = *e;
        c->err.code = rc;
    }
}

/* The midpoint m (a summary) of the bracket on top: it moves an end, or
 * splits the bracket. */
static void
bis_apply(sw_bis *c, const sweep_point *m)
{
    bis_frame *f = &c->st[c->n - 1];
    if (sweep_compare_points(m, &f->a) == 0) {
        f->a = *m;
    } else if (sweep_compare_points(m, &f->b) == 0 || f->depth >= SWEEP_SPLIT_MAX) {
        f->b = *m;
    } else {
        /* A change on each side of m: both halves, the lower first (on top). */
        const bis_frame g = *f;
        const int up = g.a.value < g.b.value;
        c->n--;
        int rc = up ? bis_push(c, m, &g.b, g.depth + 1) : bis_push(c, &g.a, m, g.depth + 1);
        if (rc == SD_OK)
            rc = up ? bis_push(c, &g.a, m, g.depth + 1) : bis_push(c, m, &g.b, g.depth + 1);
        if (rc != SD_OK) {
            sd_err e;
            sd_err_set(&e, SD_ENOMEM, "out of memory");
            c->n = 0;
            emit(c, &g.a, &g.b);
            bis_fail(c, SD_ENOMEM, &e);
        }
    }
}

int
sw_bis_next(sw_bis *c, double *x, const integ_state **start, uint64_t *key)
{
    const sweep *sw = c->sw;
    const int integer = sw->pd->type == SD_PT_INT;
    while (!c->done) {
        if (c->n == 0) {
            c->done = 1;
            break;
        }
        bis_frame *f = &c->st[c->n - 1];
        double vm = 0.5 * (f->a.value + f->b.value);
        if (integer)
            vm = floor(vm);
        if (!(c->tol > 0.0 && fabs(f->b.value - f->a.value) > c->tol) || vm == f->a.value
            || vm == f->b.value || !isfinite(vm)) {
            /* As narrow as it gets: listed. */
            const bis_frame g = *f;
            c->n--;
            if (emit(c, &g.a, &g.b) != SD_OK) {
                sd_err e;
                sd_err_set(&e, SD_ENOMEM, "out of memory");
                bis_fail(c, SD_ENOMEM, &e);
            }
            continue;
        }
        if (SD_CANCELLED(c->env->cancel)) {
            sd_err e;
            sd_err_set(&e, SD_EINTR, "interrupted");
            bis_fail(c, SD_EINTR, &e);
            break;
        }
        /* The midpoint: from the cache, or asked for (continuing from a
         * with start continue). */
        const int cont = sw->spec.start == SWEEP_START_CONTINUE && f->a.status == SWEEP_PT_OK;
        const uint64_t k = sw_point_key(sw, vm, c->grid->dir, cont ? f->a.key : 0);
        const sweep_point *hit = sw_cache_get(c->env->cache, k, 0);
        c->pending++;
        if (hit != NULL && hit->value == vm) {
            sweep_point m;
            sw_point_summary(&m, hit);
            bis_apply(c, &m);
            continue;
        }
        *x = vm;
        *start = cont ? &f->a.end : NULL;
        *key = k;
        return 1;
    }
    return 0;
}

void
sw_bis_take(sw_bis *c, sweep_point *m, int rc, const sd_err *e)
{
    if (rc != SD_OK) {
        c->pending--;
        bis_fail(c, rc, e);
        return;
    }
    sweep_point keep = *m;
    if (plist_push(&c->fresh, &keep) != SD_OK) {
        free(m->x);
        sd_err oom;
        sd_err_set(&oom, SD_ENOMEM, "out of memory");
        bis_fail(c, SD_ENOMEM, &oom);
        return;
    }
    m->x = m->v = NULL;
    m->npc = 0;
    bis_apply(c, m);
}

const sweep *
sw_bis_sweep(const sw_bis *c)
{
    return c->sw;
}

void
sw_bis_done(sw_bis *c)
{
    /* The midpoints continue from the side swept first, so where the
     * later grid point starts a chunk from rest, the last change in sweep
     * order is the one that may be a jump to another attractor (up: the
     * highest; down: the lowest). */
    if (c->grid->chunk_start && c->out.n > 0)
        c->out.t[c->grid->dir == SWEEP_UP ? c->out.n - 1 : 0].chunk_start = 1;
    sw_progress_add(c->env, 1);
}

/* One point at a time on w: the machine's midpoints computed in turn. */
static void
bis_run(sw_bis *c, sweep_ws *w)
{
    double vm;
    const integ_state *start;
    uint64_t key;
    while (sw_bis_next(c, &vm, &start, &key)) {
        sweep_point m;
        sd_err e;
        memset(&m, 0, sizeof m);
        m.key = key;
        int rc = sw_point_compute(w, c->sw, c->env, vm, start, c->sw->spec.lyap, &m, &e);
        sw_bis_take(c, &m, rc, &e);
    }
}

/* The grid intervals whose ends differ, each a transition bracketed by
 * its ends, into *out (n of them); -1 when out of memory. */
static int
trans_grid(const sweep *sw, sweep_transition **out, size_t *nout)
{
    size_t cap = 16, n = 0;
    sweep_transition *tr = malloc(cap * sizeof *tr);
    if (tr == NULL)
        return -1;
    for (int d = 0; d < sw->ndir; d++) {
        int up = sw->dir[d] == SWEEP_UP;
        for (int i = 0; i + 1 < sw->spec.n; i++) {
            const sweep_point *lo = &sw->pts[d][i], *hi = &sw->pts[d][i + 1];
            if (lo->status == SWEEP_PT_MISSING || hi->status == SWEEP_PT_MISSING)
                continue;
            if (sweep_compare_points(lo, hi) == 0 && lo->status == hi->status)
                continue;
            if (n == cap) {
                sweep_transition *t2 = realloc(tr, 2 * cap * sizeof *tr);
                if (t2 == NULL) {
                    free(tr);
                    return -1;
                }
                tr = t2;
                cap *= 2;
            }
            sweep_transition *t = &tr[n++];
            memset(t, 0, sizeof *t);
            t->dir = sw->dir[d];
            t->i = i;
            sw_point_summary(&t->before, up ? lo : hi);
            sw_point_summary(&t->after, up ? hi : lo);
            t->lo = lo->value;
            t->hi = hi->value;
            t->value = 0.5 * (t->lo + t->hi);
            t->what = sweep_compare_points(lo, hi);
            t->chunk_start = sw->spec.start == SWEEP_START_CONTINUE
                             && sw_chunk_of(sw, i) != sw_chunk_of(sw, i + 1);
        }
    }
    *out = tr;
    *nout = n;
    return 0;
}

/* The nn machines, through the lanes or one midpoint at a time over the
 * threads; the number run (0 when out of memory, *rc then set). */
static int
trans_run(sw_bis *bis, int nn, const sweep_env *env, int *rc, sd_err *err)
{
    if (env->lanes > 0) {
        sw_bis **pb = malloc((size_t)(nn > 0 ? nn : 1) * sizeof *pb);
        if (pb == NULL) {
            *rc = sd_err_set(err, SD_ENOMEM, "out of memory");
            return 0;
        }
        for (int q = 0; q < nn; q++)
            pb[q] = &bis[q];
        sw_run_lanes_bis(pb, nn, env, sw_nthreads(env, nn));
        free(pb);
        return nn;
    }
#pragma omp parallel num_threads(sw_nthreads(env, nn))
    {
        sweep_ws w;
        sw_ws_init(&w);
#pragma omp for schedule(dynamic, 1)
        for (int q = 0; q < nn; q++) {
            bis_run(&bis[q], &w);
            sw_bis_done(&bis[q]);
        }
        sw_ws_free(&w);
    }
    return nn;
}

/* The machines' new midpoints into the cache (serially: the cache has no
 * lock), their work freed. */
static int
trans_keep(sw_bis *bis, size_t n, const sweep_env *env, int rc, sd_err *err)
{
    for (size_t q = 0; q < n; q++) {
        for (size_t k = 0; k < bis[q].fresh.n; k++) {
            if (sw_cache_put(env->cache, &bis[q].fresh.p[k]) != SD_OK && rc == SD_OK)
                rc = sd_err_set(err, SD_ENOMEM, "sweep cache: out of memory");
            free(bis[q].fresh.p[k].x);
        }
        free(bis[q].fresh.p);
        free(bis[q].st);
    }
    return rc;
}

/* The machines' lists joined in interval order; an interval whose list
 * could not be made (out of memory before its first entry) keeps its grid
 * bracket.  *tr is taken over when the joined list cannot be allocated. */
static sweep_transition *
trans_join(sw_bis *bis, size_t n, sweep_transition **tr, size_t *total, int *rc, sd_err *err)
{
    *total = 0;
    for (size_t q = 0; q < n; q++)
        *total += bis[q].out.n > 0 ? bis[q].out.n : 1;
    sweep_transition *all = malloc((*total > 0 ? *total : 1) * sizeof *all);
    if (all == NULL) {
        if (*rc == SD_OK)
            *rc = sd_err_set(err, SD_ENOMEM, "out of memory");
        all = *tr;            /* the grid brackets */
        *total = n;
        *tr = NULL;
        return all;
    }
    size_t k = 0;
    for (size_t q = 0; q < n; q++) {
        if (bis[q].out.n == 0)
            all[k++] = (*tr)[q];
        for (size_t j = 0; j < bis[q].out.n; j++)
            all[k++] = bis[q].out.t[j];
    }
    return all;
}

int
sweep_transitions(const sweep *sw, const sweep_env *env, double tol, sweep_transition **list,
                  size_t *nlist, sd_err *err)
{
    size_t n = 0;
    *list = NULL;
    *nlist = 0;
    if (sw_env_check(sw, env, err) != SD_OK)
        return SD_EINVAL;
    sweep_transition *tr;
    if (trans_grid(sw, &tr, &n) != 0)
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    /* One machine per grid interval; each lists its changes, which are
     * joined in interval order afterwards, so the list does not depend on
     * the threads or the lanes.  Lookups in the cache do not write; the new
     * midpoints go in after the runs. */
    sw_bis *bis = calloc(n > 0 ? n : 1, sizeof *bis);
    if (bis == NULL) {
        free(tr);
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    }
    int rc = SD_OK;
    for (size_t q = 0; q < n; q++) {
        bis[q].sw = sw;
        bis[q].env = env;
        bis[q].tol = tol;
        bis[q].grid = &tr[q];
        if (rc == SD_OK && bis_push(&bis[q], &tr[q].before, &tr[q].after, 0) != SD_OK)
            rc = sd_err_set(err, SD_ENOMEM, "out of memory");
    }
    if (env->progress != NULL) {
        __atomic_store_n(&env->progress->done, 0, __ATOMIC_RELAXED);
        __atomic_store_n(&env->progress->total, (long)n, __ATOMIC_RELAXED);
        __atomic_store_n(&env->progress->active, 1, __ATOMIC_RELAXED);
    }
    int nn = rc == SD_OK ? trans_run(bis, (int)n, env, &rc, err) : 0;
    /* The first failure by interval, not by time. */
    sw_first first;
    sw_first_init(&first);
    for (int q = 0; q < nn; q++)
        if (bis[q].rc != SD_OK)
            sw_first_note(&first, q, bis[q].rc, &bis[q].err);
    if (rc == SD_OK)
        rc = sw_first_result(&first, err);
    rc = trans_keep(bis, n, env, rc, err);
    size_t total;
    sweep_transition *all = trans_join(bis, n, &tr, &total, &rc, err);
    for (size_t q = 0; q < n; q++)
        free(bis[q].out.t);
    free(bis);
    free(tr);
    if (env->progress != NULL)
        __atomic_store_n(&env->progress->active, 0, __ATOMIC_RELAXED);
    *list = all;
    *nlist = total;
    return rc;
}
