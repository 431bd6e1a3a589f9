/* basins.c - basins of attraction: a map of (x0, v0) with start fixed, run in two
 * passes with early exit, its cells grouped into attractors (see basins.h);
 * files and merge in basins-file.c. */
#include <config.h>
#include "basins.h"
#include "basins-internal.h"
#include "sweep-internal.h"
#include "period.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define EARLY_TAG 0x62617369ull   /* key material of second-pass cells ("basi") */

/* ===================== Set-up ===================== */

int
basins_init(basins *b, const basins_spec *spec, const sd_params *base, sd_err *err)
{
    memset(b, 0, sizeof *b);
    basins_spec s = *spec;
    if (s.stride <= 0)
        s.stride = BASINS_STRIDE;
    if (s.stride > 1000)
        return sd_err_set(err, SD_EINVAL, "the stride must be in [1, 1000], got %d",
                          s.stride);
    s.early = s.early != 0;
    s.tables = s.tables != 0;
    map_spec ms;
    memset(&ms, 0, sizeof ms);
    snprintf(ms.row.param, sizeof ms.row.param, "x0");
    ms.row.from = s.x_from;
    ms.row.to = s.x_to;
    ms.row.n = s.nx;
    ms.row.dirs = SWEEP_UP;
    ms.row.start = SWEEP_START_FIXED;
    ms.row.transient = s.transient;
    ms.row.keep = s.keep;
    ms.row.chunk = s.chunk;
    ms.row.tables = s.tables;
    snprintf(ms.param2, sizeof ms.param2, "v0");
    ms.from2 = s.v_from;
    ms.to2 = s.v_to;
    ms.n2 = s.nv;
    int rc = map_init(&b->mp, &ms, base, err);
    if (rc != SD_OK)
        return rc;
    s.chunk = b->mp.spec.row.chunk;
    b->spec = s;
    b->tol = base->period_tol * (base->D > 0.0 ? base->D : 1.0);
    size_t cells = (size_t)s.nx * (size_t)s.nv;
    b->label = malloc(cells * sizeof *b->label);
    if (b->label == NULL) {
        basins_free(b);
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    }
    for (size_t c = 0; c < cells; c++)
        b->label[c] = BASINS_MISSING;
    uint64_t h = sw_hash_i(b->mp.key, BASINS_FORMAT);
    h = sw_hash_i(h, s.stride);
    b->key = sw_hash_i(h, s.early);
    return SD_OK;
}

static void
refs_free(basins *b)
{
    free(b->ref_period);
    free(b->ref_off);
    free(b->ref_x);
    b->ref_period = b->ref_off = NULL;
    b->ref_x = b->ref_v = NULL;
    b->nref = 0;
    b->ref_hash = 0;
    memset(&b->early, 0, sizeof b->early);
}

void
basins_free(basins *b)
{
    if (b == NULL)
        return;
    map_free(&b->mp);
    refs_free(b);
    free(b->attr);
    free(b->label);
    b->attr = NULL;
    b->label = NULL;
    b->nattr = 0;
}

double
basins_x(const basins *b, int i)
{
    return map_value1(&b->mp, i);
}

double
basins_v(const basins *b, int j)
{
    return map_value2(&b->mp, j);
}

const sweep_point *
basins_cell(const basins *b, int i, int j)
{
    return map_cell(&b->mp, i, j);
}

sweep_point *
bs_cell_rw(basins *b, int i, int j)
{
    return &b->mp.rows[j].pts[0][i];
}

static int
multiple(int64_t k, int s)
{
    return ((k % s) + s) % s == 0;
}

int
basins_is_coarse(const basins *b, int i, int j)
{
    return multiple(b->mp.rows[0].grid.k0 + i, b->spec.stride)
           && multiple(b->mp.axis.grid.k0 + j, b->spec.stride);
}

int
basins_is_early(const basins *b, int i, int j)
{
    const sweep_point *p = basins_cell(b, i, j);
    return p->status == SWEEP_PT_OK && p->npc < b->spec.keep;
}

long
basins_count(const basins *b)
{
    return map_count(&b->mp, SWEEP_PT_OK) + map_count(&b->mp, SWEEP_PT_FAILED);
}

void
basins_describe(const basins *b, char *buf, size_t n)
{
    char m[600];
    map_describe(&b->mp, m, sizeof m);
    /* The map's words without its protocol of rows ("up, start fixed"). */
    char *up = strstr(m, ", up, start fixed");
    if (up != NULL)
        memmove(up, up + strlen(", up, start fixed"), strlen(up + strlen(", up, start fixed")) + 1);
    snprintf(buf, n, "%s, first pass every %d%s", m, b->spec.stride,
             b->spec.early ? ", early exit" : "");
}

char
basins_symbol(const basins *b, int k)
{
    static const char syms[] = "ABCDEFGHIJKLMNOPQRSTUVWYZabcdefghijklmnopqrstuvwxyz";
    if (k < 0 || k >= b->nattr)
        return ' ';
    if (b->attr[k].failed)
        return 'X';
    return k < (int)sizeof syms - 1 ? syms[k] : '&';
}

void
basins_attr_name(const basins *b, int k, char *buf, size_t n)
{
    if (k < 0 || k >= b->nattr) {
        snprintf(buf, n, "-");
        return;
    }
    const basins_attr *a = &b->attr[k];
    if (a->failed) {
        snprintf(buf, n, "failed");
        return;
    }
    sweep_point p;
    memset(&p, 0, sizeof p);
    p.status = SWEEP_PT_OK;
    p.cls = a->cls;
    p.period = a->period;
    sweep_motion_name(&p, buf, n);
}

/* ===================== Attractors ===================== */

static double
dist(double x, double v, double rx, double rv)
{
    return fmax(fabs(x - rx), fabs(v - rv));
}

/* The Poincare points of p taken as its attractor: the first period of a
 * periodic cell, all of an aperiodic one. */
static int
attr_npts(const sweep_point *p)
{
    return p->period > 0 && p->period <= p->npc ? p->period : p->npc;
}

static void
point_box(const sweep_point *p, double box[4])
{
    box[0] = box[2] = HUGE_VAL;
    box[1] = box[3] = -HUGE_VAL;
    for (int k = 0; k < attr_npts(p); k++) {
        box[0] = fmin(box[0], p->x[k]);
        box[1] = fmax(box[1], p->x[k]);
        box[2] = fmin(box[2], p->v[k]);
        box[3] = fmax(box[3], p->v[k]);
    }
}

/* At least BASINS_BOX_SHARE of the points of q inside p's box widened by
 * tolm and BASINS_BOX_MARGIN of its width on each axis (a share, not all:
 * keep points sample an aperiodic attractor, and one cell's sample may
 * reach a little past another's box). */
static int
inside_box(const sweep_point *p, const sweep_point *q, double tolm)
{
    double box[4];
    point_box(p, box);
    double mx = tolm + BASINS_BOX_MARGIN * (box[1] - box[0]);
    double mv = tolm + BASINS_BOX_MARGIN * (box[3] - box[2]);
    int in = 0, n = attr_npts(q);
    for (int k = 0; k < n; k++)
        in += q->x[k] >= box[0] - mx && q->x[k] <= box[1] + mx && q->v[k] >= box[2] - mv
              && q->v[k] <= box[3] + mv;
    return in >= BASINS_BOX_SHARE * n;
}

/* Do two OK cells reach the same attractor (basins.h "Attractors")? */
static int
same_attractor(const sweep_point *a, const sweep_point *b, double tolm)
{
    /* Unresolved cells (aperiodic, no exponent to type their motion) are
     * one class, not an attractor each: their points cannot tell one
     * unresolved motion from another. */
    if (a->period <= 0 && b->period <= 0 && a->cls == PERIOD_NONE && b->cls == PERIOD_NONE)
        return 1;
    if (a->npc <= 0 || b->npc <= 0 || a->x == NULL || b->x == NULL)
        return 0;
    if (a->period > 0 || b->period > 0) {
        int p = a->period;
        if (b->period != p || a->npc < p || b->npc < p)
            return 0;
        for (int s = 0; s < p; s++) {
            int k = 0;
            while (k < p && dist(a->x[k], a->v[k], b->x[(k + s) % p], b->v[(k + s) % p]) <= tolm)
                k++;
            if (k == p)
                return 1;
        }
        return 0;
    }
    return a->cls == b->cls && inside_box(a, b, tolm) && inside_box(b, a, tolm);
}

/* The index of the cycle point of p with the least x (then x'). */
static int
least_point(const sweep_point *p)
{
    int best = 0;
    for (int k = 1; k < attr_npts(p); k++)
        if (p->x[k] < p->x[best] || (p->x[k] == p->x[best] && p->v[k] < p->v[best]))
            best = k;
    return best;
}

/* Sort order of the kinds: periodic, quasi-periodic, chaos, converging,
 * unresolved; failed last. */
static int
kind_rank(const basins_attr *a)
{
    if (a->failed)
        return 9;
    if (a->period > 0)
        return 0;
    switch (a->cls) {
    case PERIOD_QUASI: return 1;
    case PERIOD_CHAOS: return 2;
    case PERIOD_CONVERGING: return 3;
    default: return 4;
    }
}

static int
attr_cmp(const void *x, const void *y)
{
    const basins_attr *a = x, *b = y;
    int ra = kind_rank(a), rb = kind_rank(b);
    if (ra != rb)
        return ra < rb ? -1 : 1;
    if (a->period != b->period)
        return a->period < b->period ? -1 : 1;
    if (a->px != b->px)
        return a->px < b->px ? -1 : 1;
    if (a->pv != b->pv)
        return a->pv < b->pv ? -1 : 1;
    /* The same canonical point (never for distinct attractors): grid order. */
    if (a->rep_j != b->rep_j)
        return a->rep_j < b->rep_j ? -1 : 1;
    return (a->rep_i > b->rep_i) - (a->rep_i < b->rep_i);
}

static void
attr_from(basins_attr *a, const sweep_point *p, int i, int j)
{
    memset(a, 0, sizeof *a);
    a->cls = p->cls;
    a->period = p->period;
    a->have_lambda = p->have_lambda;
    a->lambda = p->lambda;
    a->rep_i = i;
    a->rep_j = j;
    point_box(p, a->box);
    if (p->period > 0) {
        int k = least_point(p);
        a->px = p->x[k];
        a->pv = p->v[k];
    } else {
        a->px = 0.5 * (a->box[0] + a->box[1]);
        a->pv = 0.5 * (a->box[2] + a->box[3]);
    }
}

/* Group the cells that pass keep (1: full ones, 2: early ones, 3: both)
 * into attractors of *list (grown), in grid order; lab[c] the group. */
static int
group_cells(const basins *b, int which, basins_attr **list, int *n, int *cap, int *lab,
            double tolm)
{
    int nx = b->spec.nx;
    for (int j = 0; j < b->spec.nv; j++)
        for (int i = 0; i < nx; i++) {
            const sweep_point *p = basins_cell(b, i, j);
            if (p->status != SWEEP_PT_OK || lab[j * nx + i] != BASINS_MISSING)
                continue;
            int early = p->npc < b->spec.keep;
            if (!((which & 1) && !early) && !((which & 2) && early))
                continue;
            int k = 0;
            while (k < *n && ((*list)[k].failed
                   || !same_attractor(basins_cell(b, (*list)[k].rep_i, (*list)[k].rep_j), p,
                                      tolm)))
                k++;
            if (k == *n) {
                if (*n == *cap) {
                    int more = *cap ? 2 * *cap : 8;
                    basins_attr *g = realloc(*list, (size_t)more * sizeof *g);
                    if (g == NULL)
                        return SD_ENOMEM;
                    *list = g;
                    *cap = more;
                }
                attr_from(&(*list)[(*n)++], p, i, j);
            }
            lab[j * nx + i] = k;
        }
    return SD_OK;
}

/* The attractors of the cells (all present ones, or the coarse ones only)
 * sorted, with each cell's label in lab. */
static int
identify(const basins *b, int coarse_only, basins_attr **out, int *nout, int *lab, sd_err *err)
{
    int nx = b->spec.nx, nv = b->spec.nv, n = 0, cap = 0;
    basins_attr *list = NULL;
    double tolm = BASINS_APART * b->tol;
    long nfail = 0;
    for (int c = 0; c < nx * nv; c++) {
        const sweep_point *p = basins_cell(b, c % nx, c / nx);
        int skip = coarse_only && !basins_is_coarse(b, c % nx, c / nx);
        lab[c] = skip ? -3 : BASINS_MISSING;
        if (!skip && p->status == SWEEP_PT_FAILED) {
            lab[c] = BASINS_FAILED;
            nfail++;
        }
    }
    int rc = group_cells(b, 1, &list, &n, &cap, lab, tolm);
    if (rc == SD_OK)
        rc = group_cells(b, 2, &list, &n, &cap, lab, tolm);
    if (rc == SD_OK && nfail > 0) {
        basins_attr *g = realloc(list, (size_t)(n + 1) * sizeof *g);
        if (g == NULL) {
            rc = SD_ENOMEM;
        } else {
            list = g;
            memset(&list[n], 0, sizeof list[n]);
            list[n].failed = 1;
            list[n].rep_i = list[n].rep_j = -1;
            n++;
        }
    }
    if (rc != SD_OK) {
        free(list);
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    }
    /* The canonical order; the labels follow it. */
    int *old = malloc((size_t)(n > 0 ? n : 1) * sizeof *old);
    basins_attr *sorted = malloc((size_t)(n > 0 ? n : 1) * sizeof *sorted);
    if (old == NULL || sorted == NULL) {
        free(old);
        free(sorted);
        free(list);
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    }
    /* n is 0 (and list NULL) when no cell finished, as after a Ctrl-C
     * in the first pass; memcpy must not see the NULL. */
    if (n > 0) {
        memcpy(sorted, list, (size_t)n * sizeof *list);
        qsort(sorted, (size_t)n, sizeof *sorted, attr_cmp);
    }
    for (int k = 0; k < n; k++)
        for (int q = 0; q < n; q++)
            if (list[k].rep_i == sorted[q].rep_i && list[k].rep_j == sorted[q].rep_j
                && list[k].failed == sorted[q].failed)
                old[k] = q;
    int failed_at = n > 0 && sorted[n - 1].failed ? n - 1 : -1;
    for (int c = 0; c < nx * nv; c++) {
        if (lab[c] >= 0)
            lab[c] = old[lab[c]];
        else if (lab[c] == BASINS_FAILED)
            lab[c] = failed_at;
        else
            lab[c] = BASINS_MISSING;
        if (lab[c] >= 0) {
            sorted[lab[c]].cells++;
            sorted[lab[c]].early += basins_is_early(b, c % nx, c / nx);
        }
    }
    free(old);
    free(list);
    *out = sorted;
    *nout = n;
    return SD_OK;
}

int
basins_identify(basins *b, sd_err *err)
{
    basins_attr *a;
    int n;
    int rc = identify(b, 0, &a, &n, b->label, err);
    if (rc != SD_OK)
        return rc;
    free(b->attr);
    b->attr = a;
    b->nattr = n;
    return SD_OK;
}

/* ===================== The early-exit references ===================== */

/* x rounded to a multiple of q (q > 0). */
static double
round_to(double x, double q)
{
    return q * nearbyint(x / q);
}

/* The references from the coarse cells (all present: a complete first
 * pass), their hash and the sweep_early over them. */
int
bs_make_refs(basins *b, sd_err *err)
{
    refs_free(b);
    basins_attr *a;
    int n, total = 0;
    int *lab = malloc((size_t)b->spec.nx * (size_t)b->spec.nv * sizeof *lab);
    if (lab == NULL)
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    int rc = identify(b, 1, &a, &n, lab, err);
    free(lab);
    if (rc != SD_OK)
        return rc;
    for (int k = 0; k < n; k++)
        if (!a[k].failed && a[k].period > 0)
            total += a[k].period;
    int nref = 0;
    for (int k = 0; k < n; k++)
        nref += !a[k].failed && a[k].period > 0;
    b->ref_period = malloc((size_t)(nref > 0 ? nref : 1) * sizeof *b->ref_period);
    b->ref_off = malloc((size_t)(nref > 0 ? nref : 1) * sizeof *b->ref_off);
    b->ref_x = malloc(2 * (size_t)(total > 0 ? total : 1) * sizeof *b->ref_x);
    if (b->ref_period == NULL || b->ref_off == NULL || b->ref_x == NULL) {
        free(a);
        refs_free(b);
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    }
    b->ref_v = b->ref_x + total;
    /* Already in canonical order (identify sorts by period, then the
     * least point); each cycle from its least point, rounded to multiples
     * of tol so that any converged cell of the attractor gives the same
     * numbers. */
    uint64_t h = sw_hash_i(SD_HASH_INIT, BASINS_FORMAT);
    h = sw_hash_d(h, BASINS_EXIT_TOL * b->tol);
    int r = 0, off = 0;
    for (int k = 0; k < n; k++) {
        if (a[k].failed || a[k].period <= 0)
            continue;
        const sweep_point *p = basins_cell(b, a[k].rep_i, a[k].rep_j);
        int per = a[k].period, s0 = least_point(p);
        b->ref_period[r] = per;
        b->ref_off[r] = off;
        h = sw_hash_i(h, per);
        for (int u = 0; u < per; u++) {
            b->ref_x[off + u] = round_to(p->x[(s0 + u) % per], b->tol);
            b->ref_v[off + u] = round_to(p->v[(s0 + u) % per], b->tol);
            h = sw_hash_d(h, b->ref_x[off + u]);
            h = sw_hash_d(h, b->ref_v[off + u]);
        }
        off += per;
        r++;
    }
    free(a);
    b->nref = nref;
    b->ref_hash = nref > 0 ? (h != 0 ? h : 1) : 0;
    b->early.n = nref;
    b->early.period = b->ref_period;
    b->early.off = b->ref_off;
    b->early.x = b->ref_x;
    b->early.v = b->ref_v;
    b->early.tol = BASINS_EXIT_TOL * b->tol;
    return SD_OK;
}

/* Key cells of the second pass apart (with references and early exit on);
 * plain keys otherwise. */
void
bs_set_keys(basins *b)
{
    int keyed = b->spec.early && b->ref_hash != 0;
    for (int j = 0; j < b->spec.nv; j++) {
        sweep *row = &b->mp.rows[j];
        for (int i = 0; i < b->spec.nx; i++) {
            sweep_point *p = bs_cell_rw(b, i, j);
            uint64_t k = sw_point_key(row, p->value, SWEEP_UP, 0);
            if (keyed && !basins_is_coarse(b, i, j)) {
                k = sw_hash_i(k, (int64_t)EARLY_TAG);
                k = sd_hash_bytes(k, &b->ref_hash, sizeof b->ref_hash);
                k = k != 0 ? k : 1;
            }
            p->key = k;
        }
    }
}

int
bs_all_coarse(const basins *b)
{
    for (int j = 0; j < b->spec.nv; j++)
        for (int i = 0; i < b->spec.nx; i++)
            if (basins_is_coarse(b, i, j) && basins_cell(b, i, j)->status == SWEEP_PT_MISSING)
                return 0;
    return 1;
}

/* ===================== Running ===================== */

static void
add_counts(basins *b)
{
    b->computed += b->mp.computed;
    b->reused += b->mp.reused;
    b->steps += b->mp.steps;
    if (b->mp.threads > b->threads)
        b->threads = b->mp.threads;
}

int
basins_run(basins *b, const sweep_env *env, sd_err *err)
{
    int nx = b->spec.nx, nv = b->spec.nv;
    b->computed = b->reused = b->missing = b->coarse = b->exited = 0;
    b->steps = 0;
    b->threads = 0;
    if (env->shard_n > 0 && (env->shard_i < 1 || env->shard_i > env->shard_n))
        return sd_err_set(err, SD_EINVAL, "shard %d/%d does not exist", env->shard_i,
                          env->shard_n);
    /* Pass 1: the coarse cells, all of them in every shard.  The others are
     * held out of the runner as if done (failed), then put back. */
    unsigned char *held = calloc((size_t)nx * (size_t)nv, 1);
    if (held == NULL)
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    refs_free(b);
    bs_set_keys(b);
    for (int j = 0; j < nv; j++)
        for (int i = 0; i < nx; i++) {
            sweep_point *p = bs_cell_rw(b, i, j);
            b->coarse += basins_is_coarse(b, i, j);
            if (!basins_is_coarse(b, i, j) && p->status == SWEEP_PT_MISSING) {
                p->status = SWEEP_PT_FAILED;
                held[j * nx + i] = 1;
            }
        }
    sweep_env e1 = *env;
    e1.shard_i = e1.shard_n = 0;
    e1.early = NULL;
    int rc = map_run(&b->mp, &e1, err);
    for (int j = 0; j < nv; j++)
        for (int i = 0; i < nx; i++)
            if (held[j * nx + i])
                bs_cell_rw(b, i, j)->status = SWEEP_PT_MISSING;
    free(held);
    add_counts(b);
    /* Pass 2: the rest of the shard, early exit against the references. */
    if (rc == SD_OK && bs_all_coarse(b)) {
        if ((rc = bs_make_refs(b, err)) == SD_OK) {
            bs_set_keys(b);
            sweep_env e2 = *env;
            e2.early = b->spec.early && b->nref > 0 ? &b->early : NULL;
            rc = map_run(&b->mp, &e2, err);
            add_counts(b);
        }
    } else if (rc == SD_OK) {
        rc = sd_err_set(err, SD_EINVAL, "the first pass left cells missing");
    }
    /* A shard keeps its own cells only (the first pass of the others was
     * for the references). */
    int si = env->shard_n > 0 ? env->shard_i : 0, sn = env->shard_n > 0 ? env->shard_n : 0;
    b->mp.shard_i = si;
    b->mp.shard_n = sn;
    for (int j = 0; j < nv; j++) {
        b->mp.rows[j].shard_i = si;
        b->mp.rows[j].shard_n = sn;
        for (int i = 0; i < nx; i++) {
            sweep_point *p = bs_cell_rw(b, i, j);
            if (sn > 0 && !sweep_task_in_shard(map_task_of(&b->mp, i, j), si, sn))
                sw_point_clear(p);
            else if (p->status == SWEEP_PT_MISSING)
                b->missing++;
            b->exited += basins_is_early(b, i, j);
        }
    }
    int irc = basins_identify(b, rc == SD_OK ? err : NULL);
    return rc != SD_OK ? rc : irc;
}

/* The label of a state's point p against b's attractors. */
static int
classify_point(const basins *b, const sweep_point *p)
{
    int label = p->status == SWEEP_PT_FAILED ? BASINS_FAILED : BASINS_MISSING;
    double tolm = BASINS_APART * b->tol;
    for (int k = 0; k < b->nattr; k++) {
        const basins_attr *a = &b->attr[k];
        if (a->failed ? p->status == SWEEP_PT_FAILED
            : p->status == SWEEP_PT_OK
              && same_attractor(basins_cell(b, a->rep_i, a->rep_j), p, tolm)) {
            label = k;
            break;
        }
    }
    return label;
}

/* Each state is a row of its own: the grid's row protocol at x0 (its
 * first point) with v0 in the base; the row's second point is held out
 * of the run as if done.  The rows run through sw_run_rows, so their
 * points take the lanes and the threads as cells do; no shards, no
 * processes, no cache (every state in full, here). */
int
basins_classify(const basins *b, const sweep_env *env, int n, const double *x0,
                const double *v0, int *label, sd_err *err)
{
    sweep_env e = *env;
    e.early = NULL;
    e.cache = NULL;
    e.shard_i = e.shard_n = 0;
    e.dist = NULL;
    if (n <= 0)
        return SD_OK;
    sweep *rows = calloc((size_t)n, sizeof *rows);
    sweep **pr = calloc((size_t)n, sizeof *pr);
    if (rows == NULL || pr == NULL) {
        free(rows);
        free(pr);
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    }
    int rc = SD_OK, made = 0;
    for (; made < n && rc == SD_OK; made++) {
        sd_params base = b->mp.base;
        base.v0 = v0[made];
        sweep_spec s = b->mp.spec.row;
        s.from = x0[made];
        s.to = x0[made] + 1.0;
        s.n = 2;
        s.lyap = 0;   /* a label reads the Poincare points only */
        rc = sweep_init(&rows[made], &s, &base, err);
        if (rc != SD_OK)
            break;
        /* The state itself, not the grid's rounding of it. */
        rows[made].pts[0][0].value = x0[made];
        rows[made].pts[0][1].status = SWEEP_PT_FAILED;   /* held out */
        pr[made] = &rows[made];
    }
    if (rc == SD_OK)
        rc = sw_run_rows(pr, n, &e, err);
    for (int q = 0; q < made; q++) {
        if (rc == SD_OK)
            label[q] = classify_point(b, &rows[q].pts[0][0]);
        sweep_free(&rows[q]);
    }
    free(rows);
    free(pr);
    return rc;
}
