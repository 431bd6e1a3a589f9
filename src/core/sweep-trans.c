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

/* What the bisection of one grid interval works with. */
typedef struct bis_ctx {
    sweep_ws *w;              /* the thread's workspace */
    const sweep *sw;
    const sweep_env *env;
    double tol;               /* bracket width sought (storage unit) */
    const sweep_transition *grid; /* the grid interval: dir, i, chunk_start */
    plist *fresh;             /* midpoints computed here (for the cache) */
    tlist *out;               /* transitions located, in order of value */
    int pending;              /* midpoints not yet counted in a transition */
} bis_ctx;

/* The transition between a (swept first) and b, as bracketed now. */
static int
emit(bis_ctx *c, const sweep_point *a, const sweep_point *b)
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
    return tlist_push(c->out, &t);
}

/* The midpoint vm of a bracket whose side swept first is a: from the cache,
 * or computed (continuing from a with start continue) and kept in
 * c->fresh.  *m is a summary (no Poincare points). */
static int
midpoint(bis_ctx *c, const sweep_point *a, double vm, sweep_point *m, sd_err *err)
{
    const sweep *sw = c->sw;
    int cont = sw->spec.start == SWEEP_START_CONTINUE && a->status == SWEEP_PT_OK;
    memset(m, 0, sizeof *m);
    m->key = sw_point_key(sw, vm, c->grid->dir, cont ? a->key : 0);
    const sweep_point *hit = sw_cache_get(c->env->cache, m->key, 0);
    c->pending++;
    if (hit != NULL && hit->value == vm) {
        sw_point_summary(m, hit);
        return SD_OK;
    }
    int rc = sw_point_compute(c->w, sw, c->env, vm, cont ? &a->end : NULL, sw->spec.lyap, m, err);
    if (rc != SD_OK) {
        c->pending--;
        return rc;
    }
    sweep_point keep = *m;
    if (plist_push(c->fresh, &keep) != SD_OK) {
        free(m->x);
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    }
    m->x = m->v = NULL;
    m->npc = 0;
    return SD_OK;
}

/*
 * Locate every change between a (the side swept first) and b that a
 * midpoint sees.  A midpoint like one end moves that end; a midpoint
 * unlike both ends holds a change on each side, and both halves are
 * followed, the one of lower values first, so that the list stays in
 * order of value.  A change that reverts inside a bracket (A -> B -> A
 * with both ends A) is not seen.  On an error the brackets reached are
 * still listed (unrefined).
 */
static int
locate(bis_ctx *c, sweep_point a, sweep_point b, int depth, sd_err *err)
{
    int integer = c->sw->pd->type == SD_PT_INT, rc;
    while (c->tol > 0.0 && fabs(b.value - a.value) > c->tol) {
        double vm = 0.5 * (a.value + b.value);
        if (integer)
            vm = floor(vm);
        if (vm == a.value || vm == b.value || !isfinite(vm))
            break;
        sweep_point m;
        if (SD_CANCELLED(c->env->cancel))
            rc = sd_err_set(err, SD_EINTR, "interrupted");
        else
            rc = midpoint(c, &a, vm, &m, err);
        if (rc != SD_OK) {
            emit(c, &a, &b);
            return rc;
        }
        if (sweep_compare_points(&m, &a) == 0) {
            a = m;
        } else if (sweep_compare_points(&m, &b) == 0 || depth >= SWEEP_SPLIT_MAX) {
            b = m;
        } else {
            /* A change on each side of m.  The lower half first. */
            int up = a.value < b.value;
            rc = up ? locate(c, a, m, depth + 1, err) : locate(c, m, b, depth + 1, err);
            if (rc != SD_OK) {
                if (up)
                    emit(c, &m, &b);
                else
                    emit(c, &a, &m);
                return rc;
            }
            return up ? locate(c, m, b, depth + 1, err) : locate(c, a, m, depth + 1, err);
        }
    }
    if (emit(c, &a, &b) != SD_OK)
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    return SD_OK;
}

int
sweep_transitions(const sweep *sw, const sweep_env *env, double tol, sweep_transition **list,
                  size_t *nlist, sd_err *err)
{
    size_t cap = 16, n = 0;
    *list = NULL;
    *nlist = 0;
    if (sw_env_check(sw, env, err) != SD_OK)
        return SD_EINVAL;
    /* The grid intervals whose ends differ. */
    sweep_transition *tr = malloc(cap * sizeof *tr);
    if (tr == NULL)
        return sd_err_set(err, SD_ENOMEM, "out of memory");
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
                    return sd_err_set(err, SD_ENOMEM, "out of memory");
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
    /* One task per grid interval; each lists its changes, which are joined
     * in interval order afterwards, so the list does not depend on the
     * threads.  Lookups in the cache do not write; the new midpoints go in
     * after the parallel region. */
    plist *fresh = calloc(n > 0 ? n : 1, sizeof *fresh);
    tlist *found = calloc(n > 0 ? n : 1, sizeof *found);
    if (fresh == NULL || found == NULL) {
        free(fresh);
        free(found);
        free(tr);
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    }
    int rc;
    sw_first first;
    sw_first_init(&first);
    if (env->progress != NULL) {
        __atomic_store_n(&env->progress->done, 0, __ATOMIC_RELAXED);
        __atomic_store_n(&env->progress->total, (long)n, __ATOMIC_RELAXED);
        __atomic_store_n(&env->progress->active, 1, __ATOMIC_RELAXED);
    }
    int nn = (int)n;
#pragma omp parallel num_threads(sw_nthreads(env, nn))
    {
        sweep_ws w;
        sw_ws_init(&w);
#pragma omp for schedule(dynamic, 1)
        for (int q = 0; q < nn; q++) {
            sd_err e;
            bis_ctx c = {&w, sw, env, tol, &tr[q], &fresh[q], &found[q], 0};
            int trc = locate(&c, tr[q].before, tr[q].after, 0, &e);
            /* The midpoints continue from the side swept first, so where the
             * later grid point starts a chunk from rest, the last change in
             * sweep order is the one that may be a jump to another
             * attractor (up: the highest; down: the lowest). */
            if (tr[q].chunk_start && found[q].n > 0)
                found[q].t[tr[q].dir == SWEEP_UP ? found[q].n - 1 : 0].chunk_start = 1;
            sw_progress_add(env, 1);
            if (trc != SD_OK)
                sw_first_note(&first, q, trc, &e);
        }
        sw_ws_free(&w);
    }
    rc = sw_first_result(&first, err);
    for (size_t q = 0; q < n; q++) {
        for (size_t k = 0; k < fresh[q].n; k++) {
            if (sw_cache_put(env->cache, &fresh[q].p[k]) != SD_OK && rc == SD_OK)
                rc = sd_err_set(err, SD_ENOMEM, "sweep cache: out of memory");
            free(fresh[q].p[k].x);
        }
        free(fresh[q].p);
    }
    free(fresh);
    /* Join the lists; an interval whose list could not be made (out of
     * memory before its first entry) keeps its grid bracket. */
    size_t total = 0;
    for (size_t q = 0; q < n; q++)
        total += found[q].n > 0 ? found[q].n : 1;
    sweep_transition *all = malloc((total > 0 ? total : 1) * sizeof *all);
    if (all == NULL) {
        if (rc == SD_OK)
            rc = sd_err_set(err, SD_ENOMEM, "out of memory");
        all = tr;             /* the grid brackets */
        total = n;
        tr = NULL;
    } else {
        size_t k = 0;
        for (size_t q = 0; q < n; q++) {
            if (found[q].n == 0)
                all[k++] = tr[q];
            for (size_t j = 0; j < found[q].n; j++)
                all[k++] = found[q].t[j];
        }
    }
    for (size_t q = 0; q < n; q++)
        free(found[q].t);
    free(found);
    free(tr);
    if (env->progress != NULL)
        __atomic_store_n(&env->progress->active, 0, __ATOMIC_RELAXED);
    *list = all;
    *nlist = total;
    return rc;
}
