/* progress.c - the progress line of long commands (see progress.h). */
#include <config.h>
#include "progress.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "session.h"
#include "core/trajectory.h"

double
progress_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Ticks of 100 ms: the first line after p->first (10: one second), then
 * every 5. */
static void *
progress_main(void *arg)
{
    struct progress *p = arg;
    struct timespec tick = {0, 100 * 1000 * 1000};
    int n = 0;
    while (!p->stop) {
        nanosleep(&tick, NULL);
        ++n;
        if (p->stop || n < p->first || (n - p->first) % 5 != 0)
            continue;
        pthread_mutex_lock(&p->mu);
        long done = __atomic_load_n(&p->pg.done, __ATOMIC_RELAXED);
        long total = __atomic_load_n(&p->pg.total, __ATOMIC_RELAXED);
        if (total <= 0) {
            pthread_mutex_unlock(&p->mu);
            continue;
        }
        double dt = progress_now() - p->t0, rate = dt > 0.0 ? done / dt : 0.0;
        char left[40] = "";
        if (done > 0 && rate > 0.0)
            snprintf(left, sizeof left, ", %.0f s left", (double)(total - done) / rate);
        int len = fprintf(stderr, "\r%s%s%s: %ld/%ld %s, %.1f %s/s%s   ", p->what,
                          p->stage != NULL ? ", " : "", p->stage != NULL ? p->stage : "",
                          done, total, p->unit, rate, p->unit, left);
        fflush(stderr);
        if (len > p->printed)
            p->printed = len;
        pthread_mutex_unlock(&p->mu);
    }
    return NULL;
}

void
progress_begin(struct session *s, struct progress *p, const char *what, const char *unit)
{
    memset(p, 0, sizeof *p);
    pthread_mutex_init(&p->mu, NULL);
    p->what = what;
    p->unit = unit;
    p->t0 = progress_now();
    /* The delay before the first line, in seconds (as git's
     * GIT_PROGRESS_DELAY): 1 by default, so that short commands show none;
     * a test of the line itself sets 0 rather than depend on how fast the
     * machine finishes the command. */
    p->first = 10;
    const char *d = getenv("SPURDYN_PROGRESS_DELAY");
    if (d != NULL && *d != '\0') {
        char *end;
        double sec = strtod(d, &end);
        if (*end == '\0' && sec >= 0.0 && sec <= 60.0)
            p->first = (int)(sec * 10.0 + 0.5) > 0 ? (int)(sec * 10.0 + 0.5) : 1;
    }
    if (s->interactive && isatty(STDERR_FILENO))
        p->running = pthread_create(&p->th, NULL, progress_main, p) == 0;
}

void
progress_stage(struct progress *p, const char *stage, const char *unit, long total)
{
    pthread_mutex_lock(&p->mu);
    p->stage = stage;
    p->unit = unit;
    p->t0 = progress_now();
    __atomic_store_n(&p->pg.done, 0, __ATOMIC_RELAXED);
    __atomic_store_n(&p->pg.total, total, __ATOMIC_RELAXED);
    pthread_mutex_unlock(&p->mu);
}

void
progress_end(struct progress *p)
{
    if (p->running) {
        p->stop = 1;
        pthread_join(p->th, NULL);
        p->running = 0;
        if (p->printed) {
            fprintf(stderr, "\r%*s\r", p->printed, "");
            fflush(stderr);
        }
    }
    pthread_mutex_destroy(&p->mu);
}

/* The probe: PROBE_PERIODS periods from rest of the session's model on one
 * thread, about a millisecond, timed twice (the faster counts: the first
 * may pay for the caches and page faults). */
#define PROBE_PERIODS 32
void
progress_estimate(struct session *s, const char *what, const char *desc, double periods,
                  int threads)
{
    if (!s->interactive || !isatty(STDERR_FILENO) || !(periods > 0))
        return;
    if (periods * (double)s->params.steps < 4e8)
        return;
    /* A model of its own: a failing build is the command's to report
     * (sess_model would print it here, and the command again). */
    model m;
    sd_err err;
    model_init(&m);
    if (model_build(&m, &s->params, sess_geom(s), &s->pipe.mesh, &err) != SD_OK) {
        model_free(&m);
        return;
    }
    double best = HUGE_VAL;
    for (int k = 0; k < 2; k++) {
        traj t;
        traj_init(&t);
        t.no_hist = 1;
        double t0 = progress_now();
        int rc = traj_reset(&t, &m, &err);
        if (rc == SD_OK)
            rc = traj_run(&t, &m, PROBE_PERIODS, NULL, &err);
        double dt = progress_now() - t0;
        traj_free(&t);
        if (rc != SD_OK) {
            model_free(&m);
            return;   /* the command itself will say what is wrong */
        }
        if (dt < best)
            best = dt;
    }
    model_free(&m);
    threads = threads > 0 ? threads : 1;
    double sec = periods * best / PROBE_PERIODS / threads;
    if (!(sec >= 5.0))
        return;
    char when[40];
    if (sec < 120)
        snprintf(when, sizeof when, "%.0f s", sec);
    else if (sec < 7200)
        snprintf(when, sizeof when, "%.0f min", sec / 60.0);
    else
        snprintf(when, sizeof when, "%.1f h", sec / 3600.0);
    fprintf(stderr, "%s: %s: about %s on %d thread%s (timed on %d periods from rest; "
            "Ctrl-C stops it)\n", what, desc, when, threads, threads == 1 ? "" : "s",
            PROBE_PERIODS);
    fflush(stderr);
}
