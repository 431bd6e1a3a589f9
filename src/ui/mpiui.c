/* mpiui.c - one batch session over several MPI ranks (see mpiui.h).  Built
 * with ./configure --with-mpi only. */
#include <config.h>
#include "mpiui.h"

#include <mpi.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "session.h"

/* The exchange moves whole blocks, so that MPI's int counts and
 * displacements reach 2^31 blocks rather than 2^31 bytes. */
#define XBLOCK 4096
#define TAG_CANCEL 1

static struct {
    int on;                   /* MPI was started */
    int rank, size;
    MPI_Comm comm;            /* collectives (a duplicate of MPI_COMM_WORLD) */
    MPI_Comm ccomm;           /* interruption notices, apart from everything else */
    MPI_Datatype block;       /* XBLOCK bytes */
    int errfd;                /* the rank's own stderr (the others' goes to /dev/null) */
    /* Signals (the signal thread and the main thread, under mu). */
    pthread_mutex_t mu;
    int frozen;               /* no command runs: a signal waits in pending */
    int pending;
    /* Interruption notices of the run in progress (main thread only). */
    int announced;            /* this rank sent its notices */
    int heard;                /* notices received */
    MPI_Request *sreq;        /* the notices sent (size - 1) */
    sweep_dist dist;
} G = {.rank = 0, .size = 1, .errfd = 2, .mu = PTHREAD_MUTEX_INITIALIZER, .frozen = 1};

/* ===================== Start and end ===================== */

/* Was the program started by an MPI launcher? */
static int
launched(void)
{
    static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", NULL};
    for (int i = 0; vars[i] != NULL; i++) {
        const char *v = getenv(vars[i]);
        if (v != NULL && v[0] != '\0')
            return 1;
    }
    return 0;
}

/* The signal thread: SIGINT and SIGTERM, as they come. */
static void *
signal_thread(void *arg)
{
    const sigset_t *set = arg;
    for (;;) {
        int sig;
        if (sigwait(set, &sig) != 0)
            continue;
        pthread_mutex_lock(&G.mu);
        if (G.frozen)
            G.pending = 1;
        else
            sd_interrupted = 1;
        pthread_mutex_unlock(&G.mu);
    }
    return NULL;
}

static void dist_poll(void *ctx);
static int dist_gather(void *ctx, const void *mine, size_t len, unsigned char **all,
                       size_t *lens, sd_err *err);

int
sdmpi_start(void)
{
    if (!launched())
        return 0;
    /* The signals are blocked before any thread exists (MPI's own, OpenMP's,
     * the progress line's), so that only the signal thread takes them. */
    static sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, NULL);
    int provided = MPI_THREAD_SINGLE;
    /* Only the main thread calls MPI (the poll runs on the master of the
     * sweep's team, which is the main thread). */
    if (MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
        fprintf(stderr, "spurdyn: MPI_Init_thread failed\n");
        return -1;
    }
    G.on = 1;
    MPI_Comm_dup(MPI_COMM_WORLD, &G.comm);
    MPI_Comm_dup(MPI_COMM_WORLD, &G.ccomm);
    MPI_Comm_rank(G.comm, &G.rank);
    MPI_Comm_size(G.comm, &G.size);
    MPI_Type_contiguous(XBLOCK, MPI_BYTE, &G.block);
    MPI_Type_commit(&G.block);
    if (provided < MPI_THREAD_FUNNELED) {
        if (G.rank == 0)
            fprintf(stderr, "spurdyn: this MPI gives no MPI_THREAD_FUNNELED (OpenMP threads "
                            "beside MPI)\n");
        MPI_Abort(MPI_COMM_WORLD, 2);
    }
    G.sreq = calloc((size_t)G.size, sizeof *G.sreq);
    pthread_t th;
    if (G.sreq == NULL || pthread_create(&th, NULL, signal_thread, &set) != 0) {
        fprintf(stderr, "spurdyn: rank %d: cannot start: %s\n", G.rank, strerror(errno));
        MPI_Abort(MPI_COMM_WORLD, 2);
    } else {
        pthread_detach(th);
    }
    if (G.rank > 0) {
        /* Rank 0 alone prints: the others' output goes nowhere, and their
         * stderr is kept for what only this file says. */
        G.errfd = dup(2);
        int fd = open("/dev/null", O_RDWR);
        if (fd < 0 || G.errfd < 0 || dup2(fd, 1) < 0 || dup2(fd, 2) < 0) {
            fprintf(stderr, "spurdyn: rank %d: /dev/null: %s\n", G.rank, strerror(errno));
            MPI_Abort(MPI_COMM_WORLD, 2);
        }
        close(fd);
        fcntl(G.errfd, F_SETFD, FD_CLOEXEC);
    }
    G.dist.rank = G.rank;
    G.dist.size = G.size;
    G.dist.ctx = &G;
    G.dist.poll = dist_poll;
    G.dist.gather = dist_gather;
    return 0;
}

void
sdmpi_finish(void)
{
    if (!G.on)
        return;
    fflush(NULL);
    MPI_Type_free(&G.block);
    MPI_Comm_free(&G.ccomm);
    MPI_Comm_free(&G.comm);
    MPI_Finalize();
    free(G.sreq);
    G.sreq = NULL;
    G.on = 0;
}

int
sdmpi_rank(void)
{
    return G.rank;
}

int
sdmpi_size(void)
{
    return G.size;
}

int
sdmpi_quiet(void)
{
    return G.rank > 0;
}

FILE *
sdmpi_devnull(void)
{
    FILE *f = fopen("/dev/null", "w");
    if (f == NULL) {
        dprintf(G.errfd, "spurdyn: rank %d: /dev/null: %s\n", G.rank, strerror(errno));
        MPI_Abort(MPI_COMM_WORLD, 2);
    }
    return f;
}

/* ===================== Agreement ===================== */

/* Complete r, asleep once it takes more than a moment: a rank waiting for
 * another (rank 0 writing a file, a rank still computing its share) leaves
 * the cores to those that work, also when there are more ranks than
 * cores.  MPI's own blocking calls would spin. */
static void
wait_asleep(MPI_Request *r)
{
    for (int k = 0;; k++) {
        int done = 0;
        MPI_Test(r, &done, MPI_STATUS_IGNORE);
        if (done)
            return;
        if (k >= 100) {
            struct timespec ts = {0, 1000000};
            nanosleep(&ts, NULL);
        }
    }
}

int
sdmpi_agree(int rc, char *msg, size_t n)
{
    if (!G.on || G.size == 1)
        return rc;
    /* msg is a NUL-terminated message in n bytes: what rank 0 has. */
    long long h[2] = {rc, G.rank == 0 && n > 0 ? (long long)strnlen(msg, n - 1) + 1 : 0};
    MPI_Request r;
    MPI_Ibcast(h, 2, MPI_LONG_LONG, 0, G.comm, &r);
    wait_asleep(&r);
    rc = (int)h[0];
    if (h[1] > 0 && (size_t)h[1] <= n && h[1] <= INT_MAX) {
        MPI_Ibcast(msg, (int)h[1], MPI_CHAR, 0, G.comm, &r);
        wait_asleep(&r);
    }
    return rc;
}

void
sdmpi_exec_begin(void)
{
    if (!G.on)
        return;
    pthread_mutex_lock(&G.mu);
    G.frozen = 0;
    if (G.pending) {
        G.pending = 0;
        sd_interrupted = 1;
    }
    pthread_mutex_unlock(&G.mu);
}

void
sdmpi_exec_end(void)
{
    if (!G.on)
        return;
    pthread_mutex_lock(&G.mu);
    G.frozen = 1;
    int mine = sd_interrupted != 0, any = mine;
    pthread_mutex_unlock(&G.mu);
    if (G.size > 1) {
        MPI_Request r;
        MPI_Iallreduce(&mine, &any, 1, MPI_INT, MPI_MAX, G.comm, &r);
        wait_asleep(&r);
    }
    /* Frozen: only this thread writes the flag until the next command. */
    sd_interrupted = any;
}

const sweep_dist *
sdmpi_sweep_dist(void)
{
    return G.on && G.size > 1 ? &G.dist : NULL;
}

/* ===================== The sweep runner's transport ===================== */

/* Tell every other rank that this one was interrupted (once per run). */
static void
announce(void)
{
    static int one = 1;
    int k = 0;
    for (int r = 0; r < G.size; r++)
        if (r != G.rank)
            MPI_Isend(&one, 1, MPI_INT, r, TAG_CANCEL, G.ccomm, &G.sreq[k++]);
    G.announced = 1;
}

/* Take the notices that arrived. */
static void
receive_notices(void)
{
    for (;;) {
        int flag = 0, v;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, TAG_CANCEL, G.ccomm, &flag, &st);
        if (!flag)
            return;
        MPI_Recv(&v, 1, MPI_INT, st.MPI_SOURCE, TAG_CANCEL, G.ccomm, MPI_STATUS_IGNORE);
        G.heard++;
        sd_interrupted = 1;
    }
}

static void
dist_poll(void *ctx)
{
    (void)ctx;
    receive_notices();
    /* A rank that heard of the interruption has nothing to add: the one
     * interrupted tells everybody. */
    if (sd_interrupted && !G.announced && G.heard == 0)
        announce();
}

/*
 * The gather: first the notices are settled (every rank learns how many
 * were sent to it, takes the rest, and whether any rank was interrupted),
 * so that none is left over for the next run; then the lengths, then the
 * bytes, in blocks.
 */
static int
dist_gather(void *ctx, const void *mine, size_t len, unsigned char **all, size_t *lens,
            sd_err *err)
{
    (void)ctx;
    *all = NULL;
    receive_notices();
    if (sd_interrupted && !G.announced && G.heard == 0)
        announce();
    /* Wait for the slowest rank asleep, not in MPI's busy loop: the cores
     * go to the ranks still computing, and a rank's CPU time is its work. */
    MPI_Request br;
    MPI_Ibarrier(G.comm, &br);
    wait_asleep(&br);
    /* sent[r]: notices sent to rank r; the last entry: interrupted ranks. */
    int n = G.size + 1;
    int *sent = calloc((size_t)n, sizeof *sent), *sum = calloc((size_t)n, sizeof *sum);
    unsigned long long *l = calloc((size_t)G.size, sizeof *l);
    int bad = sent == NULL || sum == NULL || l == NULL;
    if (bad) {
        /* Without memory for the counts this rank cannot take part. */
        dprintf(G.errfd, "spurdyn: rank %d: out of memory for the exchange\n", G.rank);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    for (int r = 0; r < G.size; r++)
        sent[r] = G.announced && r != G.rank;
    sent[G.size] = sd_interrupted != 0;
    MPI_Allreduce(sent, sum, n, MPI_INT, MPI_SUM, G.comm);
    while (G.heard < sum[G.rank]) {
        int v;
        MPI_Recv(&v, 1, MPI_INT, MPI_ANY_SOURCE, TAG_CANCEL, G.ccomm, MPI_STATUS_IGNORE);
        G.heard++;
    }
    if (G.announced)
        MPI_Waitall(G.size - 1, G.sreq, MPI_STATUSES_IGNORE);
    if (sum[G.size] > 0 || G.heard > 0)
        sd_interrupted = 1;
    G.announced = G.heard = 0;
    free(sent);
    free(sum);

    /* The lengths, then the bytes. */
    unsigned long long me = len;
    MPI_Allgather(&me, 1, MPI_UNSIGNED_LONG_LONG, l, 1, MPI_UNSIGNED_LONG_LONG, G.comm);
    int *cnt = calloc((size_t)G.size, sizeof *cnt), *disp = calloc((size_t)G.size, sizeof *disp);
    unsigned long long blocks = 0;
    int fits = 1;
    for (int r = 0; r < G.size; r++) {
        unsigned long long b = (l[r] + XBLOCK - 1) / XBLOCK;
        if (b > INT_MAX || blocks > INT_MAX)
            fits = 0;
        if (cnt != NULL && disp != NULL && fits) {
            cnt[r] = (int)b;
            disp[r] = (int)blocks;
        }
        blocks += b;
    }
    if (blocks > INT_MAX)
        fits = 0;
    unsigned char *buf = NULL, *out = NULL;
    if (fits) {
        buf = malloc(blocks > 0 ? (size_t)blocks * XBLOCK : 1);
        out = malloc(cnt != NULL ? (size_t)cnt[G.rank] * XBLOCK + 1 : 1);
    }
    int fail = cnt == NULL || disp == NULL || buf == NULL || out == NULL, anyfail = fail;
    MPI_Allreduce(&fail, &anyfail, 1, MPI_INT, MPI_MAX, G.comm);
    int rc = SD_OK;
    if (!fits) {
        rc = sd_err_set(err, SD_ENOMEM, "sweep: the results are too large for one exchange");
    } else if (anyfail) {
        rc = sd_err_set(err, SD_ENOMEM, "sweep: out of memory for the exchange (on %s)",
                        fail ? "this rank" : "another rank");
    } else {
        if (len > 0)
            memcpy(out, mine, len);
        memset(out + len, 0, (size_t)cnt[G.rank] * XBLOCK - len);
        MPI_Allgatherv(out, cnt[G.rank], G.block, buf, cnt, disp, G.block, G.comm);
        /* Close the gaps between the ranks' parts. */
        size_t at = 0;
        for (int r = 0; r < G.size; r++) {
            memmove(buf + at, buf + (size_t)disp[r] * XBLOCK, (size_t)l[r]);
            lens[r] = (size_t)l[r];
            at += (size_t)l[r];
        }
        *all = buf;
        buf = NULL;
    }
    free(buf);
    free(out);
    free(cnt);
    free(disp);
    free(l);
    return rc;
}
