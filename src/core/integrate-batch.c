/* integrate-batch.c - many trajectories in lock-step (integ_lanes_period,
 * see integrate.h): the fast loops of integrate-fast.c over vectors of
 * lanes, each lane on its own model, state and workspace, and the general
 * path of integrate-general.c for every interval in which a lane has an
 * event.
 *
 * Why: one trajectory's RK4 is a chain of dependent operations, each
 * waiting for the one before (about 50 cycles a step in mesh, several times
 * that through the d^n of an impact); the same interval of independent
 * trajectories has no such dependence, so one vector instruction does it
 * for a block of lanes and the blocks keep the arithmetic units busy.
 *
 * Layout: every lane is at the same interval i of its period at the same
 * time (each advances one interval per tick, by the kernel or by the
 * general path), so the coefficients are kept as tab[i][field][lane] and a
 * block's coefficients are one load per field; each lane's state and
 * run-constants are vectors lv[field][lane].  A lane's column is rebuilt
 * from its model when the model changed (model.gen), once per point for
 * hundreds of periods.  Lanes whose grid has another number of intervals,
 * or an adaptive method, run integ_period itself.
 *
 * Exactness: each lane takes the steps integ_period takes, in the same
 * operations in the same order: the kernel (integrate-batch-kern.h) is the
 * loops of integrate-fast.c with scalars replaced by vectors, the events
 * are the same comparisons, the rare parts (grazing tests, extremes inside
 * a step, d^n) call the same scalar functions lane by lane, and the loops'
 * restarts (after an event, a time event, at the period start) are where
 * run_range (integrate.c) restarts its loop, so that an impact run carries
 * its deformation d between them as fast_impact does.  No fused
 * multiply-add anywhere (configure's -ffp-contract=off): every operation
 * rounds as its scalar twin.  tests/unit/test-batch and tests/lanes.sh
 * check lanes against the scalar path bit for bit.
 *
 * Instruction sets: the kernel is compiled for SSE2 (2 doubles a vector),
 * AVX2 (4) and AVX-512F (8) on x86-64 with GCC, picked at run time by the
 * CPU (integ_batch_isa), and as 2-double generic vectors elsewhere.
 * Measured (bench/bench-batch): see README, "Lanes". */
#include <config.h>
#include <stdlib.h>
#include "integrate-internal.h"

/* The helpers take and return vectors wider than the baseline ABI's
 * registers; they are static and always inlined, so no call crosses an ABI
 * boundary (GCC warns about the declarations all the same). */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

#define IB_ALIGN 8            /* lanes are allocated in multiples of this (a block) */

/* Table fields per interval: h, h/2, h/6, a time event at its end, then
 * the 9 coefficients of model_stage at each of the three stages. */
enum { IB_TH, IB_TH2, IB_TH6, IB_TEV, IB_TS, IB_NF = IB_TS + 27 };
/* Per-lane vectors. */
enum {
    LB_X, LB_V, LB_PMAX, LB_PMIN, LB_FPK, LB_DMX,   /* state and extremes */
    LB_DD, LB_DDV, LB_DN, LB_ND0,                   /* an impact run's d, d', d^n, n d^(n-1) */
    LB_LAM, LB_CLAMP, LB_NOCAP, LB_GRADED,          /* the episode's constants */
    LB_D, LB_XB, LB_C, LB_CVC, LB_LG, LB_N, LB_P109, /* the model's */
    LB_NOPK, LB_RING,                               /* the workspace's */
    LB_MODE, LB_FAST,                               /* mode; 1: takes the kernel's step */
    LB_EV,                                          /* out: 1, an event in the interval */
    IB_NL
};
/* Column states. */
enum { COL_FAST, COL_FRESH, COL_DONE };

#define VW 2
#define KNAME(s) ib_gen_##s
#include "integrate-batch-kern.h"
#undef VW
#undef KNAME

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define IB_X86 1
#include <immintrin.h>
#pragma GCC push_options
#pragma GCC target("avx2")
#define VW 4
#define KNAME(s) ib_avx2_##s
#include "integrate-batch-kern.h"
#undef VW
#undef KNAME
#pragma GCC pop_options
#pragma GCC push_options
#pragma GCC target("avx512f")
#define VW 8
#define KNAME(s) ib_avx512_##s
#include "integrate-batch-kern.h"
#undef VW
#undef KNAME
#pragma GCC pop_options
#endif

const char *
integ_batch_isa(int *width)
{
    int w = 2;
    const char *name = "generic";
#ifdef IB_X86
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) {
        w = 8;
        name = "avx512f";
    } else if (__builtin_cpu_supports("avx2")) {
        w = 4;
        name = "avx2";
    } else {
        name = "sse2";
    }
#endif
    if (width != NULL)
        *width = w;
    return name;
}

void
integ_batch_init(integ_batch *b)
{
    memset(b, 0, sizeof *b);
    int w;
    b->isa = integ_batch_isa(&w);
    b->vw = w;
    b->run = ib_gen_run;
    b->pow109 = ib_gen_pow109_n;
#ifdef IB_X86
    if (w == 8) {
        b->run = ib_avx512_run;
        b->pow109 = ib_avx512_pow109_n;
    } else if (w == 4) {
        b->run = ib_avx2_run;
        b->pow109 = ib_avx2_pow109_n;
    }
#endif
}

void
integ_batch_pow109(const integ_batch *b, const double *d, double *out, int n)
{
    b->pow109(d, out, n);
}

int
integ_batch_use(integ_batch *b, const char *isa)
{
    int w;
    const char *best = integ_batch_isa(&w);
    if (strcmp(isa, "generic") == 0 || strcmp(isa, "sse2") == 0) {
        b->run = ib_gen_run;
        b->pow109 = ib_gen_pow109_n;
        b->vw = 2;
        b->isa = strcmp(best, "generic") == 0 ? "generic" : "sse2";
        return SD_OK;
    }
#ifdef IB_X86
    if (strcmp(isa, "avx2") == 0 && w >= 4) {
        b->run = ib_avx2_run;
        b->pow109 = ib_avx2_pow109_n;
        b->vw = 4;
        b->isa = "avx2";
        return SD_OK;
    }
    if (strcmp(isa, "avx512f") == 0 && w >= 8) {
        b->run = ib_avx512_run;
        b->pow109 = ib_avx512_pow109_n;
        b->vw = 8;
        b->isa = "avx512f";
        return SD_OK;
    }
#endif
    return SD_ENOTFOUND;
}

void
integ_batch_free(integ_batch *b)
{
    if (b == NULL)
        return;
    free(b->tab);
    free(b->lv);
    free(b->mod);
    free(b->gen);
    free(b->col);
    free(b->post);
    free(b->tau0);
    free(b->tabu);
    free(b->members);
    int (*run)(integ_batch *, integ_lane *, int, int, int, int) = b->run;
    void (*pw)(const double *, double *, int) = b->pow109;
    const char *isa = b->isa;
    const int vw = b->vw;
    memset(b, 0, sizeof *b);
    b->run = run;
    b->pow109 = pw;
    b->isa = isa;
    b->vw = vw;
}

/* Room for n lanes on grids of nivl intervals; the columns' models are
 * forgotten when the arrays move. */
static int
ib_reserve(integ_batch *b, int n, int nivl)
{
    int cap = (n + IB_ALIGN - 1) / IB_ALIGN * IB_ALIGN;
    if (cap <= b->cap && nivl == b->nivl)
        return SD_OK;
    if (cap < b->cap)
        cap = b->cap;
    /* A new batch of the same kernel, swapped in whole. */
    integ_batch nb;
    memset(&nb, 0, sizeof nb);
    nb.run = b->run;
    nb.pow109 = b->pow109;
    nb.isa = b->isa;
    nb.vw = b->vw;
    nb.cap = cap;
    nb.nivl = nivl;
    size_t nt = (size_t)nivl * IB_NF * (size_t)cap;
    nb.tab = calloc(nt > 0 ? nt : 1, sizeof *nb.tab);
    nb.lv = calloc((size_t)IB_NL * (size_t)cap, sizeof *nb.lv);
    nb.mod = calloc((size_t)cap, sizeof *nb.mod);
    nb.gen = calloc((size_t)cap, sizeof *nb.gen);
    nb.col = calloc((size_t)cap, sizeof *nb.col);
    nb.post = calloc((size_t)cap, sizeof *nb.post);
    nb.tau0 = calloc((size_t)cap, sizeof *nb.tau0);
    nb.tabu = calloc((size_t)nivl * IB_NF + 1, sizeof *nb.tabu);
    if (nb.tab == NULL || nb.lv == NULL || nb.mod == NULL || nb.gen == NULL || nb.col == NULL
        || nb.post == NULL || nb.tau0 == NULL || nb.tabu == NULL) {
        integ_batch_free(&nb);
        return SD_ENOMEM;
    }
    integ_batch_free(b);
    *b = nb;
    return SD_OK;
}

/* Column q from model m. */
static void
ib_column(integ_batch *b, int q, const model *m)
{
    const size_t cap = (size_t)b->cap;
    for (int i = 0; i < m->nivl; i++) {
        const model_ivl *iv = &m->ivl[i];
        double *t = b->tab + (size_t)i * IB_NF * cap + q;
        t[IB_TH * cap] = iv->h;
        t[IB_TH2 * cap] = iv->h2;
        t[IB_TH6 * cap] = iv->h6;
        t[IB_TEV * cap] = iv->ev ? 1.0 : 0.0;
        for (int s = 0; s < 3; s++) {
            const model_stage *c = &iv->s[s];
            const double f[9] = {c->F, c->Ad, c->Bd, c->Ak, c->Bk, c->kd, c->kk, c->hd, c->hk};
            for (int k = 0; k < 9; k++)
                t[(size_t)(IB_TS + 9 * s + k) * cap] = f[k];
        }
    }
    double *lv = b->lv;
    lv[LB_D * cap + q] = m->D;
    lv[LB_XB * cap + q] = m->xbound;
    lv[LB_C * cap + q] = m->c;
    lv[LB_CVC * cap + q] = m->cv * m->c;
    lv[LB_LG * cap + q] = 1.25 * ep_span(m);
    lv[LB_N * cap + q] = m->n;
    lv[LB_P109 * cap + q] = SD_USE_POW109 && m->n == SD_N109 ? 1.0 : 0.0;
    b->mod[q] = m;
    b->gen[q] = m->gen;
}

/* Which fields hold the same double in every lane taking part (their
 * flags in b->uni, their values in b->tabu): the kernel broadcasts those
 * instead of loading a vector of equal doubles, so that only the fields
 * that differ from lane to lane (in a sweep over omega: F and h) travel
 * from memory.  Measured (bench-batch): the whole table of 16 lanes at 256
 * steps is 1 MB, the size of this machine's L2, and the kernel then
 * waited for it; the broadcast fields cut it to a few hundred KB. */
static void
ib_uniform(integ_batch *b, const unsigned char *in, int n)
{
    const size_t cap = (size_t)b->cap;
    int q0 = -1;
    for (int q = 0; q < n && q0 < 0; q++)
        if (in[q])
            q0 = q;
    unsigned uni = 0;
    if (q0 >= 0) {
        uni = (1u << IB_NF) - 1u;
        for (int i = 0; i < b->nivl; i++) {
            const double *t = b->tab + (size_t)i * IB_NF * cap;
            double *u = b->tabu + (size_t)i * IB_NF;
            for (int f = 0; f < IB_NF; f++) {
                const double *r = t + (size_t)f * cap;
                u[f] = r[q0];
                if (!(uni >> f & 1u))
                    continue;
                for (int q = q0 + 1; q < n; q++)
                    if (in[q] && memcmp(&r[q], &r[q0], sizeof r[q]) != 0) {
                        uni &= ~(1u << f);
                        break;
                    }
            }
        }
    }
    b->uni = uni;
}

#define LVQ(f) (b->lv[(size_t)(f) * (size_t)b->cap + (size_t)q])

/* The lane's state from its vectors (before the general path reads it). */
static void
ib_to_state(integ_batch *b, int q, integ_lane *l)
{
    l->st->x = LVQ(LB_X);
    l->st->v = LVQ(LB_V);
    l->st->f_peak = LVQ(LB_FPK);
    l->st->d_max = LVQ(LB_DMX);
    l->ws->pmax = LVQ(LB_PMAX);
    l->ws->pmin = LVQ(LB_PMIN);
}

/* ... and back. */
static void
ib_from_state(integ_batch *b, int q, const integ_lane *l)
{
    LVQ(LB_X) = l->st->x;
    LVQ(LB_V) = l->st->v;
    LVQ(LB_FPK) = l->st->f_peak;
    LVQ(LB_DMX) = l->st->d_max;
    LVQ(LB_PMAX) = l->ws->pmax;
    LVQ(LB_PMIN) = l->ws->pmin;
    LVQ(LB_MODE) = (double)l->st->mode;
}

/* Lane q's interval i by the general path (run_range's slow branch); the
 * lane restarts its fast loop after it. */
static void
ib_slow(integ_batch *b, int q, integ_lane *l, int i, double tau0)
{
    const model *m = l->m;
    ib_to_state(b, q, l);
    int rc = ig_slow_interval(l->ws, m, l->st, i, NULL, tau0, &l->err);
    if (rc != SD_OK) {
        l->rc = rc;
        l->ws->n_step += (uint64_t)i;
        b->col[q] = COL_DONE;
        LVQ(LB_FAST) = 0.0;
        return;
    }
    if (m->ivl[i].ev)
        ig_time_event(l->ws, m, l->st, &m->ivl[i], tau0);
    ib_from_state(b, q, l);
    b->col[q] = COL_FRESH;
    LVQ(LB_FAST) = 0.0;
}

/* A fresh lane at interval i: run_range's test before a fast loop, then the
 * loop's start (for an impact, d from x and its d^n, as fast_impact). */
static void
ib_fresh(integ_batch *b, int q, integ_lane *l, int i, double tau0)
{
    const model *m = l->m;
    integ_state *st = l->st;
    /* st is current here: every path to COL_FRESH wrote it. */
    if (!(st->npulse == 0
          && (st->mode <= INTEG_MESH_K
              || (ig_impact_consistent(m, st, i)
                  && !(ep_graded(m) && ep_near_entry(m, st, m->ivl[i].u0)))))) {
        ib_slow(b, q, l, i, tau0);
        return;
    }
    l->ws->modes |= 1u << st->mode;
    if (ig_is_impact(st->mode)) {
        const int drive = st->mode == INTEG_IMPACT_D;
        const double d = drive ? st->x - m->D : -(st->x + m->D);
        const double dn = d > 0.0 ? (LVQ(LB_P109) != 0.0 ? sd_pow109(d) : pow(d, m->n)) : 0.0;
        LVQ(LB_DD) = d;
        LVQ(LB_DDV) = drive ? st->v : -st->v;
        LVQ(LB_DN) = dn;
        LVQ(LB_ND0) = d > 0.0 ? m->n * dn / d : 0.0;
        LVQ(LB_LAM) = st->lam;
        LVQ(LB_CLAMP) = st->clamped ? 1.0 : 0.0;
        LVQ(LB_NOCAP) = st->no_capture ? 1.0 : 0.0;
        LVQ(LB_GRADED) = ep_graded(m) && !st->clamped ? 1.0 : 0.0;
    }
    b->col[q] = COL_FAST;
    LVQ(LB_FAST) = 1.0;
}

/* Blocks of lanes [l0, lend) (one or two blocks) through the period: the kernel from
 * interval to interval, the lanes that need it by the scalar code between. */
static void
ib_block(integ_batch *b, integ_lane *L, int l0, int lend)
{
    const int nivl = b->nivl;
    int i = 0;
    while (i < nivl) {
        /* A lane that takes interval i by the general path (its fast loop
         * may not start there) is fresh again at i + 1: the others take
         * interval i alone, so that the block stays at one interval. */
        int iend = nivl;
        for (int q = l0; q < lend; q++)
            if (b->col[q] == COL_FRESH) {
                ib_fresh(b, q, &L[q], i, b->tau0[q]);
                if (b->col[q] == COL_FRESH)
                    iend = i + 1;
            }
        b->npost = 0;
        const int at = b->run(b, L, l0, lend - l0 > b->vw, i, iend);
        if (at == iend) {
            i = iend;
            continue;
        }
        /* At interval `at`: the lanes with an event take it by the general
         * path; the lanes with a time event at its end have taken it. */
        for (int q = l0; q < lend; q++)
            if (LVQ(LB_EV) != 0.0) {
                LVQ(LB_EV) = 0.0;
                ib_slow(b, q, &L[q], at, b->tau0[q]);
            }
        for (int k = 0; k < b->npost; k++) {
            const int q = b->post[k];
            integ_lane *l = &L[q];
            /* run_range restarts its loop after a time event. */
            ib_to_state(b, q, l);
            ig_time_event(l->ws, l->m, l->st, &l->m->ivl[at], b->tau0[q]);
            ib_from_state(b, q, l);
            b->col[q] = COL_FRESH;
            LVQ(LB_FAST) = 0.0;
        }
        /* The lanes that took the general path at `at` are FRESH at at + 1,
         * like every lane whose time event restarted it. */
        i = at + 1;
    }
}

int
integ_lanes_period(integ_batch *b, integ_lane *L, int n)
{
    /* The grid of the lanes: the first lane's that can take the kernel. */
    int nivl = -1;
    for (int q = 0; q < n && nivl < 0; q++)
        if (!L[q].skip && L[q].m->method == SD_METHOD_RK4 && L[q].m->nivl > 0)
            nivl = L[q].m->nivl;
    if (nivl > 0 && ib_reserve(b, n, nivl) != SD_OK) {
        for (int q = 0; q < n; q++)
            if (!L[q].skip)
                L[q].rc = sd_err_set(&L[q].err, SD_ENOMEM, "out of memory for %d lanes", n);
        return SD_ENOMEM;
    }
    /* run_range's prologue, lane by lane; the lanes that cannot take the
     * kernel run integ_period itself. */
    for (int q = 0; q < (nivl > 0 ? b->cap : 0); q++) {
        b->col[q] = COL_DONE;
        LVQ(LB_FAST) = 0.0;
        LVQ(LB_EV) = 0.0;
    }
    int dirty = 0;
    if (nivl > 0 && b->members == NULL) {
        if ((b->members = calloc((size_t)b->cap, 1)) == NULL) {
            for (int q = 0; q < n; q++)
                if (!L[q].skip)
                    L[q].rc = sd_err_set(&L[q].err, SD_ENOMEM, "out of memory for %d lanes", n);
            return SD_ENOMEM;
        }
        dirty = 1;
    }
    for (int q = 0; q < n; q++) {
        integ_lane *l = &L[q];
        if (l->skip) {
            if (nivl > 0 && b->members[q]) {
                b->members[q] = 0;
                dirty = 1;
            }
            continue;
        }
        const model *m = l->m;
        integ_state *st = l->st;
        l->rc = SD_OK;
        const int member = nivl > 0 && m->method == SD_METHOD_RK4 && m->nivl == nivl;
        if (nivl > 0 && b->members[q] != member) {
            b->members[q] = (unsigned char)member;
            dirty = 1;
        }
        if (!member) {
            l->rc = integ_period(l->ws, m, st, &l->err);
            continue;
        }
        if ((l->rc = integ_ws_setup(l->ws, m->method, m->tol, &l->err)) != SD_OK)
            continue;
        if (st->T_org != m->T) {
            /* omega changed: keep the tau labels continuous. */
            st->tau_org += (double)(st->m - st->m_org) * st->T_org;
            st->m_org = st->m;
            st->T_org = m->T;
        }
        b->tau0[q] = integ_tau(st, m);
        if (b->mod[q] != m || b->gen[q] != m->gen) {
            ib_column(b, q, m);
            dirty = 1;
        }
        LVQ(LB_NOPK) = l->ws->no_peaks ? 1.0 : 0.0;
        LVQ(LB_RING) = l->ws->ring != NULL ? 1.0 : 0.0;
        ib_from_state(b, q, l);
        b->col[q] = COL_FRESH;
    }
    if (dirty)
        ib_uniform(b, b->members, n);
    /* Two blocks at a time (the kernel interleaves them). */
    const int vw2 = 2 * b->vw;
    for (int l0 = 0; l0 < n && nivl > 0; l0 += vw2)
        ib_block(b, L, l0, l0 + vw2 < n ? l0 + vw2 : n);
    /* The period's end: the state back, the intervals counted. */
    for (int q = 0; q < n && nivl > 0; q++) {
        integ_lane *l = &L[q];
        if (l->skip || b->col[q] == COL_DONE)
            continue;
        ib_to_state(b, q, l);
        l->ws->n_step += (uint64_t)nivl;
        l->st->m++;
    }
    return SD_OK;
}
