/* test-dist.c - runs shared by several processes (sweep.h, sweep_dist), with
 * threads standing in for MPI ranks and an in-memory gather standing in for
 * MPI's: every "process" computes only its share of the tasks (the shares
 * add up to the whole and differ by at most one chunk of points), and all
 * of them end with the cells of a lone run, bit for bit, and the same
 * counts; the cache makes a second run compute nothing anywhere; exponents
 * added to cached points travel too; an interruption of one process stops
 * every one, with the same cells kept everywhere, and the run again
 * computes only the rest.  The MPI transport itself (src/ui/mpiui.c) is
 * tested by tests/mpi.sh in a --with-mpi build. */
#include <config.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/map.h"
#include "fixtures.h"
#include "tap.h"

#define NPROC_MAX 3

static geom_pair G;
static sd_params P;

/* The in-memory "network" of size processes. */
struct net {
    int size;
    pthread_barrier_t bar;
    const void *mine[NPROC_MAX];
    size_t len[NPROC_MAX];
    sd_cancel flag[NPROC_MAX];   /* each process's cancel flag (its env->cancel) */
    int stop_after;              /* > 0: process 1 is interrupted at this poll */
    int told;                    /* an interrupted process told the others */
    long polls[NPROC_MAX];
    int gathers[NPROC_MAX];
};

struct proc {
    struct net *net;
    int rank;
    sweep_dist dist;
    sweep_env env;
    sweep_progress pg;
    map mp;
    sweep sw;
    int use_sweep;               /* run sw (sweep_spec ss) instead of mp (map_spec ms) */
    map_spec ms;
    sweep_spec ss;
    int rc;
    char msg[256];
};

static void
net_poll(void *ctx)
{
    struct proc *p = ctx;
    struct net *n = p->net;
    n->polls[p->rank]++;
    if (p->rank == 1 && n->stop_after > 0 && n->polls[1] == n->stop_after)
        n->flag[1] = 1;          /* a signal reaches process 1 */
    if (n->flag[p->rank])
        __atomic_store_n(&n->told, 1, __ATOMIC_SEQ_CST);
    if (__atomic_load_n(&n->told, __ATOMIC_SEQ_CST))
        n->flag[p->rank] = 1;    /* the notice reaches this one */
}

static int
net_gather(void *ctx, const void *mine, size_t len, unsigned char **all, size_t *lens,
           sd_err *err)
{
    struct proc *p = ctx;
    struct net *n = p->net;
    n->mine[p->rank] = mine;
    n->len[p->rank] = len;
    pthread_barrier_wait(&n->bar);
    size_t total = 0;
    int any = 0;
    for (int r = 0; r < n->size; r++) {
        total += n->len[r];
        any |= n->flag[r] != 0;
    }
    *all = malloc(total > 0 ? total : 1);
    size_t at = 0;
    for (int r = 0; r < n->size; r++) {
        if (*all != NULL)
            memcpy(*all + at, n->mine[r], n->len[r]);
        lens[r] = n->len[r];
        at += n->len[r];
    }
    n->gathers[p->rank]++;
    /* Everyone has copied before anyone's part is freed, and the flags were
     * read before anyone sets its own. */
    pthread_barrier_wait(&n->bar);
    if (any)
        n->flag[p->rank] = 1;
    return *all != NULL ? SD_OK : sd_err_set(err, SD_ENOMEM, "out of memory");
}

static void *
proc_main(void *arg)
{
    struct proc *p = arg;
    sd_err err;
    p->pg.done = 0;
    p->rc = p->use_sweep ? sweep_run(&p->sw, &p->env, &err) : map_run(&p->mp, &p->env, &err);
    snprintf(p->msg, sizeof p->msg, "%s", p->rc != SD_OK ? err.msg : "");
    return NULL;
}

/* Set up size processes, each with its own cache (as MPI ranks have). */
static void
procs_init(struct net *n, struct proc *pr, int size)
{
    memset(n, 0, sizeof *n);
    n->size = size;
    pthread_barrier_init(&n->bar, NULL, (unsigned)size);
    for (int r = 0; r < size; r++) {
        struct proc *p = &pr[r];
        memset(p, 0, sizeof *p);
        p->net = n;
        p->rank = r;
        p->dist.rank = r;
        p->dist.size = size;
        p->dist.ctx = p;
        p->dist.poll = net_poll;
        p->dist.gather = net_gather;
        p->env.geom = &G;
        p->env.threads = 1;
        p->env.cache = sweep_cache_alloc(0);
        p->env.cancel = &n->flag[r];
        p->env.progress = &p->pg;
        p->env.dist = &p->dist;
    }
}

/* Every process runs its own copy of the map (or sweep), all at once. */
static int
procs_run(struct net *n, struct proc *pr)
{
    pthread_t th[NPROC_MAX];
    sd_err err;
    for (int r = 0; r < n->size; r++) {
        struct proc *p = &pr[r];
        int rc = p->use_sweep ? sweep_init(&p->sw, &p->ss, &P, &err)
                              : map_init(&p->mp, &p->ms, &P, &err);
        if (rc != SD_OK) {
            printf("# init: %s\n", err.msg);
            return -1;
        }
    }
    for (int r = 0; r < n->size; r++)
        pthread_create(&th[r], NULL, proc_main, &pr[r]);
    for (int r = 0; r < n->size; r++)
        pthread_join(th[r], NULL);
    return 0;
}

static void
procs_free_runs(struct net *n, struct proc *pr)
{
    for (int r = 0; r < n->size; r++) {
        if (pr[r].use_sweep)
            sweep_free(&pr[r].sw);
        else
            map_free(&pr[r].mp);
    }
}

static void
procs_free(struct net *n, struct proc *pr)
{
    for (int r = 0; r < n->size; r++)
        sweep_cache_free(pr[r].env.cache);
    pthread_barrier_destroy(&n->bar);
}

/* The same map alone. */
static int
lone_map(map *mp, const map_spec *s, sweep_cache *c)
{
    sweep_env e;
    memset(&e, 0, sizeof e);
    e.geom = &G;
    e.threads = 1;
    e.cache = c;
    sd_err err;
    if (map_init(mp, s, &P, &err) != SD_OK)
        return -1;
    return map_run(mp, &e, &err);
}

static void
test_shares(int size)
{
    map_spec s;
    /* omega 0.5..2.5 in 9 (chunks of 4: 3 tasks a row) times Fm 0.05..0.15 in 4. */
    fixture_map(&s, 2.5, 9, 0.15, 4);
    map ref;
    int rr = lone_map(&ref, &s, NULL);
    struct net n;
    struct proc pr[NPROC_MAX];
    procs_init(&n, pr, size);
    for (int r = 0; r < size; r++)
        pr[r].ms = s;
    procs_run(&n, pr);
    int all_ok = rr == SD_OK, same = 1, counts = 1, gathered = 1;
    long sum = 0, lo = 1L << 40, hi = 0;
    for (int r = 0; r < size; r++) {
        int nd = -1;
        all_ok &= pr[r].rc == SD_OK;
        same &= map_equal(&pr[r].mp, &ref, &nd);
        counts &= pr[r].mp.computed == 36 && pr[r].mp.missing == 0
                  && pr[r].mp.steps == ref.steps;
        gathered &= n.gathers[r] == 1;
        long d = pr[r].pg.done;
        printf("# process %d of %d computed %ld of the 36 cells\n", r, size, d);
        sum += d;
        lo = d < lo ? d : lo;
        hi = d > hi ? d : hi;
    }
    ok(all_ok && gathered, "%d processes: every run succeeds after one exchange", size);
    ok(sum == 36 && lo > 0, "%d processes: each computes a share, the shares make the 36 cells "
       "(%ld)", size, sum);
    /* Whole tasks of 4 points are dealt to the least loaded: shares differ
     * by at most one task. */
    ok(hi - lo <= 4, "%d processes: the shares differ by at most a chunk (%ld..%ld)", size, lo,
       hi);
    ok(same, "%d processes: every process holds the lone run's cells bit for bit", size);
    ok(counts, "%d processes: every process counts 36 computed and the lone run's steps", size);

    /* Again on each process's cache: nothing to compute anywhere. */
    procs_free_runs(&n, pr);
    procs_run(&n, pr);
    int again = 1;
    for (int r = 0; r < size; r++)
        again &= pr[r].rc == SD_OK && pr[r].mp.computed == 0 && pr[r].mp.reused == 36
                 && pr[r].pg.done == 0 && map_equal(&pr[r].mp, &ref, NULL);
    ok(again, "%d processes: the map again computes nothing, every cache holds every cell",
       size);

    /* The exponents of the cached periodic cells: computed in shares and
     * carried over (the point replaced, Poincare points and all). */
    map lref;
    map_spec sl = s;
    sl.row.lyap = 1;
    sweep_cache *c = sweep_cache_alloc(0);
    map warm;
    lone_map(&warm, &s, c);
    int rl = lone_map(&lref, &sl, c);
    procs_free_runs(&n, pr);
    for (int r = 0; r < size; r++)
        pr[r].ms = sl;
    procs_run(&n, pr);
    int lyap = rl == SD_OK;
    for (int r = 0; r < size; r++)
        lyap &= pr[r].rc == SD_OK && pr[r].mp.lyap_added == lref.lyap_added
                && map_equal(&pr[r].mp, &lref, NULL);
    ok(lyap && lref.lyap_added > 0, "%d processes: exponents added to %ld cached cells, as "
       "alone", size, lref.lyap_added);
    map_free(&warm);
    map_free(&lref);
    sweep_cache_free(c);
    procs_free_runs(&n, pr);
    procs_free(&n, pr);
    map_free(&ref);
}

/* A sweep in both directions: two slots of points travel. */
static void
test_sweep_both(void)
{
    sweep_spec ss;
    memset(&ss, 0, sizeof ss);
    snprintf(ss.param, sizeof ss.param, "omega");
    ss.from = 0.5;
    ss.to = 2.5;
    ss.n = 21;
    ss.dirs = SWEEP_BOTH;
    ss.start = SWEEP_START_CONTINUE;
    ss.transient = 60;
    ss.keep = 30;
    ss.chunk = 4;
    sweep ref;
    sweep_env e;
    memset(&e, 0, sizeof e);
    e.geom = &G;
    e.threads = 1;
    sd_err err;
    int rr = sweep_init(&ref, &ss, &P, &err) == SD_OK ? sweep_run(&ref, &e, &err) : -1;
    struct net n;
    struct proc pr[NPROC_MAX];
    procs_init(&n, pr, 2);
    for (int r = 0; r < 2; r++) {
        pr[r].use_sweep = 1;
        pr[r].ss = ss;
    }
    procs_run(&n, pr);
    int same = rr == SD_OK;
    for (int r = 0; r < 2; r++) {
        int nd = -1;
        same &= pr[r].rc == SD_OK && sweep_equal(&pr[r].sw, &ref, &nd, NULL)
                && pr[r].sw.computed == ref.computed;
    }
    ok(same && pr[0].pg.done > 0 && pr[1].pg.done > 0
       && pr[0].pg.done + pr[1].pg.done == 42,
       "both directions, 2 processes: the lone sweep bit for bit (shares %ld + %ld)",
       pr[0].pg.done, pr[1].pg.done);
    procs_free_runs(&n, pr);
    procs_free(&n, pr);
    sweep_free(&ref);
}

/* Process 1 is interrupted: every process stops, keeps the same cells
 * (those of the lone run), and the run again computes only the rest. */
static void
test_interrupt(void)
{
    map_spec s;
    /* omega 0.5..2.5 in 9 (chunks of 4: 3 tasks a row) times Fm 0.05..0.15 in 4. */
    fixture_map(&s, 2.5, 9, 0.15, 4);
    map ref;
    lone_map(&ref, &s, NULL);
    struct net n;
    struct proc pr[NPROC_MAX];
    procs_init(&n, pr, 2);
    n.stop_after = 5;
    for (int r = 0; r < 2; r++)
        pr[r].ms = s;
    procs_run(&n, pr);
    int eintr = pr[0].rc == SD_EINTR && pr[1].rc == SD_EINTR;
    ok(eintr, "process 1 interrupted: both return SD_EINTR (%s / %s)", pr[0].msg, pr[1].msg);
    int nd = -1;
    ok(map_equal(&pr[0].mp, &pr[1].mp, &nd) && pr[0].mp.missing == pr[1].mp.missing
       && pr[0].mp.computed == pr[1].mp.computed,
       "both keep the same cells and counts (%ld kept, %ld missing)", pr[0].mp.computed,
       pr[0].mp.missing);
    int kept = 1;
    long have = 0;
    for (int j = 0; j < 4; j++)
        for (int i = 0; i < 9; i++) {
            const sweep_point *a = map_cell(&pr[0].mp, i, j), *b = map_cell(&ref, i, j);
            if (a->status == SWEEP_PT_MISSING)
                continue;
            have++;
            kept &= a->key == b->key && a->status == b->status && a->period == b->period
                    && a->end.x == b->end.x && a->end.v == b->end.v;
        }
    ok(kept && have > 0 && pr[0].mp.missing > 0,
       "the kept cells are the lone run's (%ld kept, %ld missing)", have, pr[0].mp.missing);
    long missing = pr[0].mp.missing;
    procs_free_runs(&n, pr);
    n.stop_after = 0;
    n.told = 0;
    n.flag[0] = n.flag[1] = 0;
    n.polls[0] = n.polls[1] = 0;
    procs_run(&n, pr);
    int rest = 1;
    for (int r = 0; r < 2; r++)
        rest &= pr[r].rc == SD_OK && pr[r].mp.computed == missing
                && map_equal(&pr[r].mp, &ref, NULL);
    ok(rest, "the run again computes the %ld missing cells only, and ends as the lone run",
       missing);
    procs_free_runs(&n, pr);
    procs_free(&n, pr);
    map_free(&ref);
}

int
main(void)
{
    sd_err err;
    gsl_set_error_handler_off();
    fixture_params(&P);
    if (geom_compute(&P, &G, &err) != SD_OK) {
        printf("Bail out! %s\n", err.msg);
        return 1;
    }
    test_shares(2);
    test_shares(3);
    test_sweep_both();
    test_interrupt();
    return tap_done();
}
