/* sweep-dist.c - runs shared by several processes: what each computed,
 * packed, swapped through the caller's gather and unpacked (sweep.h,
 * sweep_dist).  No transport here: the core stays free of MPI. */
#include <config.h>
#include "sweep-internal.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

void
sw_dist_poll(const sweep_env *env)
{
    if (env->dist == NULL || env->dist->poll == NULL)
        return;
#ifdef _OPENMP
    /* The master of the team is the thread that called the run. */
    if (omp_get_thread_num() != 0)
        return;
#endif
    env->dist->poll(env->dist->ctx);
}

/* The loads of the processes as a binary min-heap of (points, rank). */
struct load {
    long pts;
    int rank;
};

static int
load_less(const struct load *a, const struct load *b)
{
    return a->pts < b->pts || (a->pts == b->pts && a->rank < b->rank);
}

static void
load_down(struct load *h, int n, int i)
{
    for (;;) {
        int l = 2 * i + 1, r = l + 1, m = i;
        if (l < n && load_less(&h[l], &h[m]))
            m = l;
        if (r < n && load_less(&h[r], &h[m]))
            m = r;
        if (m == i)
            return;
        struct load t = h[i];
        h[i] = h[m];
        h[m] = t;
        i = m;
    }
}

int
sw_dist_assign(const sweep_env *env, sw_task_ref *todo, int ntodo)
{
    if (env->dist == NULL || env->dist->size <= 1)
        return SD_OK;
    int size = env->dist->size;
    struct load *h = malloc((size_t)size * sizeof *h);
    if (h == NULL) {
        /* No task is this process's; the failure reaches the others
         * through the exchange. */
        for (int q = 0; q < ntodo; q++)
            todo[q].owner = -1;
        return SD_ENOMEM;
    }
    for (int r = 0; r < size; r++) {
        h[r].pts = 0;
        h[r].rank = r;    /* ranks in order: already a heap */
    }
    for (int q = 0; q < ntodo; q++) {
        todo[q].owner = h[0].rank;
        h[0].pts += todo[q].work;
        load_down(h, size, 0);
    }
    free(h);
    return SD_OK;
}

/*
 * What a process sends: in its own memory layout (the processes run one
 * program on one kind of machine), a header, then a record per task of
 * its own, then one per point it computed (the point, its Poincare
 * points after it).
 */
#define DIST_MAGIC 0x53444431 /* "SDD1" */

struct dist_head {
    int32_t magic;
    int32_t cancelled;        /* the process was interrupted */
    int32_t first;            /* its first failing task, INT_MAX none */
    int32_t ntask, npts;      /* records that follow */
    sd_err first_err;         /* the failure's code and reason */
};

struct dist_task {
    int32_t q;                /* place in the list of tasks with work left */
    int64_t computed, added;
    uint64_t steps;
};

struct dist_pt {
    int32_t row, d, i;        /* where the point goes */
    int32_t npc;              /* Poincare points that follow (x then v) */
    sweep_point p;            /* the point (its x and v pointers are meaningless) */
};

/* A growing byte buffer: bad after a failed allocation. */
struct dbuf {
    unsigned char *b;
    size_t n, cap;
    int bad;
};

static void
dbuf_put(struct dbuf *d, const void *src, size_t len)
{
    if (d->bad)
        return;
    if (d->n + len > d->cap) {
        size_t cap = d->cap > 0 ? d->cap : 4096;
        while (cap < d->n + len)
            cap *= 2;
        unsigned char *b = realloc(d->b, cap);
        if (b == NULL) {
            d->bad = 1;
            return;
        }
        d->b = b;
        d->cap = cap;
    }
    memcpy(d->b + d->n, src, len);
    d->n += len;
}

/* Reading a process's bytes: 0, or -1 past the end. */
static int
take(const unsigned char **at, const unsigned char *end, void *dst, size_t len)
{
    if ((size_t)(end - *at) < len)
        return -1;
    memcpy(dst, *at, len);
    *at += len;
    return 0;
}

static unsigned char *
fresh_of(sweep *const *rows, unsigned char *fresh, const size_t *foff, int r, int d)
{
    return fresh + foff[r] + (size_t)d * (size_t)rows[r]->spec.n;
}

/* This process's bytes: its tasks' counts and computed points. */
static int
pack(struct dbuf *out, sweep *const *rows, const sweep_env *env, const sw_task_ref *todo,
     int ntodo, unsigned char *fresh, const size_t *foff, const long *tcomp, const long *tadd,
     const uint64_t *tsteps, int first, const sd_err *first_err, int cancelled)
{
    struct dist_head h;
    memset(&h, 0, sizeof h);
    h.magic = DIST_MAGIC;
    h.cancelled = cancelled;
    h.first = first;
    h.first_err = *first_err;
    for (int q = 0; q < ntodo; q++) {
        if (!sw_dist_mine(env, &todo[q]))
            continue;
        h.ntask++;
        int d, lo, hi;
        const sweep *sw = rows[todo[q].row];
        sw_task_range(sw, todo[q].j, &d, &lo, &hi);
        const unsigned char *fr = fresh_of(rows, fresh, foff, todo[q].row, d);
        for (int i = lo; i <= hi; i++)
            h.npts += fr[i] != 0;
    }
    dbuf_put(out, &h, sizeof h);
    for (int q = 0; q < ntodo; q++) {
        if (!sw_dist_mine(env, &todo[q]))
            continue;
        struct dist_task t;
        memset(&t, 0, sizeof t);
        t.q = q;
        t.computed = tcomp[q];
        t.added = tadd[q];
        t.steps = tsteps[q];
        dbuf_put(out, &t, sizeof t);
    }
    for (int q = 0; q < ntodo; q++) {
        if (!sw_dist_mine(env, &todo[q]))
            continue;
        int r = todo[q].row, d, lo, hi;
        const sweep *sw = rows[r];
        sw_task_range(sw, todo[q].j, &d, &lo, &hi);
        const unsigned char *fr = fresh_of(rows, fresh, foff, r, d);
        for (int i = lo; i <= hi; i++) {
            if (!fr[i])
                continue;
            const sweep_point *p = &sw->pts[d][i];
            struct dist_pt rec;
            memset(&rec, 0, sizeof rec);
            rec.row = r;
            rec.d = d;
            rec.i = i;
            rec.npc = p->x != NULL ? p->npc : 0;
            rec.p = *p;
            dbuf_put(out, &rec, sizeof rec);
            if (rec.npc > 0) {
                dbuf_put(out, p->x, (size_t)rec.npc * sizeof *p->x);
                dbuf_put(out, p->v, (size_t)rec.npc * sizeof *p->v);
            }
        }
    }
    return out->bad ? SD_ENOMEM : SD_OK;
}

/* Take another process's bytes: its counts, its points (marked fresh, so
 * that they join this process's cache as they join the sender's). */
static int
unpack(const unsigned char *at, const unsigned char *end, int from, sweep *const *rows,
       int nrows, int ntodo, unsigned char *fresh, const size_t *foff,
       long *tcomp, long *tadd, uint64_t *tsteps, int *first, sd_err *first_err,
       int *cancelled, sd_err *err)
{
    struct dist_head h;
    if (take(&at, end, &h, sizeof h) != 0 || h.magic != DIST_MAGIC || h.ntask < 0
        || h.npts < 0)
        return sd_err_set(err, SD_EIO, "process %d sent no results", from);
    *cancelled |= h.cancelled != 0;
    if (h.first != INT_MAX && (h.first < -1 || h.first >= ntodo))
        return sd_err_set(err, SD_EIO, "process %d sent a failure outside the run", from);
    if (h.first < *first) {
        *first = h.first;
        *first_err = h.first_err;
    }
    for (int k = 0; k < h.ntask; k++) {
        struct dist_task t;
        if (take(&at, end, &t, sizeof t) != 0 || t.q < 0 || t.q >= ntodo)
            return sd_err_set(err, SD_EIO, "process %d sent a task outside the run",
                              from);
        tcomp[t.q] = (long)t.computed;
        tadd[t.q] = (long)t.added;
        tsteps[t.q] = t.steps;
    }
    for (int k = 0; k < h.npts; k++) {
        struct dist_pt rec;
        if (take(&at, end, &rec, sizeof rec) != 0 || rec.row < 0 || rec.row >= nrows
            || rec.d < 0 || rec.d >= rows[rec.row]->ndir || rec.i < 0
            || rec.i >= rows[rec.row]->spec.n || rec.npc < 0
            || (size_t)(end - at) / (2 * sizeof(double)) < (size_t)rec.npc)
            return sd_err_set(err, SD_EIO, "process %d sent a point outside the run",
                              from);
        sweep_point *p = &rows[rec.row]->pts[rec.d][rec.i];
        if (rec.p.key != p->key || rec.p.value != p->value)
            return sd_err_set(err, SD_EIO, "process %d sent a point of another run",
                              from);
        sw_point_clear(p);
        *p = rec.p;
        p->x = p->v = NULL;
        p->npc = 0;
        if (rec.npc > 0) {
            p->x = malloc(2 * (size_t)rec.npc * sizeof *p->x);
            if (p->x == NULL) {
                p->status = SWEEP_PT_MISSING;
                return sd_err_set(err, SD_ENOMEM, "out of memory");
            }
            p->v = p->x + rec.npc;
            take(&at, end, p->x, (size_t)rec.npc * sizeof *p->x);
            take(&at, end, p->v, (size_t)rec.npc * sizeof *p->v);
            p->npc = rec.npc;
        }
        fresh_of(rows, fresh, foff, rec.row, rec.d)[rec.i] = 1;
    }
    return SD_OK;
}

int
sw_dist_exchange(sweep *const *rows, int nrows, const sweep_env *env,
                 const sw_task_ref *todo, int ntodo, unsigned char *fresh, const size_t *foff,
                 long *tcomp, long *tadd, uint64_t *tsteps, int *first, sd_err *first_err,
                 int *cancelled, sd_err *err)
{
    const sweep_dist *dist = env->dist;
    struct dbuf mine = {NULL, 0, 0, 0};
    size_t *lens = calloc((size_t)dist->size, sizeof *lens);
    unsigned char *all = NULL;
    int rc = SD_OK;
    if (lens == NULL)
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    /* A process short of memory still takes part, with nothing to give,
     * so that the others are not left waiting: an empty part is a failure
     * for every process alike. */
    if (pack(&mine, rows, env, todo, ntodo, fresh, foff, tcomp, tadd, tsteps, *first,
                first_err, *cancelled) != SD_OK) {
        free(mine.b);
        mine.b = NULL;
        mine.n = 0;
    }
    rc = dist->gather(dist->ctx, mine.b, mine.n, &all, lens, err);
    free(mine.b);
    for (int r = 0; rc == SD_OK && r < dist->size; r++)
        if (lens[r] == 0)
            rc = sd_err_set(err, SD_ENOMEM, "process %d ran out of memory", r);
    size_t off = 0;
    for (int r = 0; rc == SD_OK && r < dist->size; r++) {
        if (r != dist->rank)
            rc = unpack(all + off, all + off + lens[r], r, rows, nrows, ntodo, fresh, foff,
                        tcomp, tadd, tsteps, first, first_err, cancelled, err);
        off += lens[r];
    }
    free(all);
    free(lens);
    return rc;
}
