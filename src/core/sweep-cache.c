/* sweep-cache.c - sweeps: the point cache, by key with a byte budget (see sweep.h). */
#include <config.h>
#include "sweep-internal.h"

#include <stdlib.h>
#include <string.h>

#define SWEEP_CACHE_DEFAULT ((size_t)256 << 20)  /* budget when none is given */

typedef struct cache_ent {
    struct cache_ent *next;   /* bucket chain */
    uint64_t stamp;           /* last use (eviction order) */
    size_t bytes;             /* size of this block */
    sweep_point pt;           /* the point; pt.x points into this block */
} cache_ent;

struct sweep_cache {
    cache_ent **bucket;       /* nbucket chains, owned */
    size_t nbucket;           /* a power of two */
    size_t count;             /* points held */
    size_t bytes, max_bytes;  /* held, budget */
    uint64_t clock;           /* use counter */
    unsigned long hits;       /* lookups that found their point (serial lookups only) */
    unsigned long misses;     /* lookups that did not */
};

sweep_cache *
sweep_cache_alloc(size_t max_bytes)
{
    sweep_cache *c = calloc(1, sizeof *c);
    if (c == NULL)
        return NULL;
    c->nbucket = 1024;
    c->bucket = calloc(c->nbucket, sizeof *c->bucket);
    if (c->bucket == NULL) {
        free(c);
        return NULL;
    }
    c->max_bytes = max_bytes > 0 ? max_bytes : SWEEP_CACHE_DEFAULT;
    return c;
}

void
sweep_cache_clear(sweep_cache *c)
{
    if (c == NULL)
        return;
    for (size_t b = 0; b < c->nbucket; b++) {
        cache_ent *e = c->bucket[b];
        while (e != NULL) {
            cache_ent *nx = e->next;
            free(e);
            e = nx;
        }
        c->bucket[b] = NULL;
    }
    c->count = c->bytes = 0;
}

void
sweep_cache_free(sweep_cache *c)
{
    if (c == NULL)
        return;
    sweep_cache_clear(c);
    free(c->bucket);
    free(c);
}

void
sweep_cache_stats(const sweep_cache *c, size_t *points, size_t *bytes, unsigned long *hits,
                  unsigned long *misses)
{
    *points = c != NULL ? c->count : 0;
    *bytes = c != NULL ? c->bytes : 0;
    *hits = c != NULL ? c->hits : 0;
    *misses = c != NULL ? c->misses : 0;
}

/* The entry of key, or NULL; touch (stamp and count) only when asked:
 * lookups from inside a parallel region must not write. */
const sweep_point *
sw_cache_get(sweep_cache *c, uint64_t key, int touch)
{
    if (c == NULL)
        return NULL;
    for (cache_ent *e = c->bucket[key & (c->nbucket - 1)]; e != NULL; e = e->next)
        if (e->pt.key == key) {
            if (touch) {
                e->stamp = ++c->clock;
                c->hits++;
            }
            return &e->pt;
        }
    if (touch)
        c->misses++;
    return NULL;
}

static int
cmp_stamp(const void *a, const void *b)
{
    uint64_t x = (*(cache_ent *const *)a)->stamp, y = (*(cache_ent *const *)b)->stamp;
    return x < y ? -1 : x > y;
}

/* Drop the least recently used points until a quarter of the budget is free. */
static void
cache_evict(sweep_cache *c)
{
    cache_ent **all = malloc(c->count * sizeof *all);
    size_t n = 0;
    if (all == NULL) {
        sweep_cache_clear(c);
        return;
    }
    for (size_t b = 0; b < c->nbucket; b++)
        for (cache_ent *e = c->bucket[b]; e != NULL; e = e->next)
            all[n++] = e;
    qsort(all, n, sizeof *all, cmp_stamp);
    size_t target = c->max_bytes / 4 * 3;
    for (size_t i = 0; i < n && c->bytes > target; i++) {
        cache_ent *e = all[i];
        cache_ent **pp = &c->bucket[e->pt.key & (c->nbucket - 1)];
        while (*pp != e)
            pp = &(*pp)->next;
        *pp = e->next;
        c->bytes -= e->bytes;
        c->count--;
        free(e);
    }
    free(all);
}

static void
cache_grow(sweep_cache *c)
{
    size_t nb = 2 * c->nbucket;
    cache_ent **b = calloc(nb, sizeof *b);
    if (b == NULL)
        return;               /* longer chains, still correct */
    for (size_t i = 0; i < c->nbucket; i++) {
        cache_ent *e = c->bucket[i];
        while (e != NULL) {
            cache_ent *nx = e->next;
            size_t k = e->pt.key & (nb - 1);
            e->next = b[k];
            b[k] = e;
            e = nx;
        }
    }
    free(c->bucket);
    c->bucket = b;
    c->nbucket = nb;
}

/* Put a copy of p (a result: OK or failed) in the cache, replacing an older
 * entry of the same key. */
int
sw_cache_put(sweep_cache *c, const sweep_point *p)
{
    if (c == NULL || (p->status != SWEEP_PT_OK && p->status != SWEEP_PT_FAILED))
        return SD_OK;
    size_t npc = p->x != NULL ? (size_t)p->npc : 0;
    size_t bytes = sizeof(cache_ent) + 2 * npc * sizeof(double);
    cache_ent *e = malloc(bytes);
    if (e == NULL)
        return SD_ENOMEM;
    e->bytes = bytes;
    e->stamp = ++c->clock;
    e->pt = *p;
    e->pt.npc = (int)npc;
    e->pt.x = npc ? (double *)(e + 1) : NULL;
    e->pt.v = npc ? e->pt.x + npc : NULL;
    if (npc) {
        memcpy(e->pt.x, p->x, npc * sizeof(double));
        memcpy(e->pt.v, p->v, npc * sizeof(double));
    }
    cache_ent **pp = &c->bucket[p->key & (c->nbucket - 1)];
    for (; *pp != NULL; pp = &(*pp)->next)
        if ((*pp)->pt.key == p->key) {
            cache_ent *old = *pp;
            e->next = old->next;
            *pp = e;
            c->bytes += bytes - old->bytes;
            free(old);
            goto done;
        }
    e->next = c->bucket[p->key & (c->nbucket - 1)];
    c->bucket[p->key & (c->nbucket - 1)] = e;
    c->count++;
    c->bytes += bytes;
    if (c->count > 2 * c->nbucket)
        cache_grow(c);
done:
    if (c->bytes > c->max_bytes)
        cache_evict(c);
    return SD_OK;
}

int
sweep_cache_put_all(sweep_cache *c, const sweep *sw, sd_err *err)
{
    for (int d = 0; d < sw->ndir; d++)
        for (int i = 0; i < sw->spec.n; i++)
            if (sw_cache_put(c, &sw->pts[d][i]) != SD_OK)
                return sd_err_set(err, SD_ENOMEM, "sweep cache: out of memory");
    return SD_OK;
}
