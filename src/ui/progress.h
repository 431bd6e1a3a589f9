/*
 * progress.h - the progress line of a long command at the prompt.
 *
 * A thread prints "WHAT: DONE/TOTAL UNIT, RATE UNIT/s, N s left" on stderr
 * ("WHAT, STAGE: ..." in a later stage of the command)
 * twice a second once the command has run for a second, from counters the
 * core advances (sd_progress: sweeps count points, traj_run and the
 * exponents periods), and clears the line at the end.  Nothing is printed
 * unless the session is interactive and stderr is a terminal, so batch
 * output and logs never hold it.  A command of several stages (`run`: the
 * periods, then the exponent it needs) starts each with progress_stage.
 */
#ifndef SD_PROGRESS_H
#define SD_PROGRESS_H

#include <pthread.h>
#include "core/sd.h"

struct session;

struct progress {
    sd_progress pg;           /* counters the core updates */
    pthread_t th;             /* the printing thread */
    pthread_mutex_t mu;       /* guards what, unit and t0 (progress_stage) */
    volatile int stop;        /* set to end it */
    int running;              /* 1 when the thread was started */
    int printed;              /* the widest line printed (to clear), 0: none */
    const char *what;         /* the command: "sweep", "sweep transitions", "run" */
    const char *stage;        /* NULL, or the stage after the first: "exponent" */
    const char *unit;         /* what is counted: "points", "periods" */
    double t0;                /* start of the stage (for the rate) */
    int first;                /* ticks of 100 ms before the first line (SPURDYN_PROGRESS_DELAY) */
};

/* Monotonic seconds. */
double progress_now(void);
/* Start the line's thread (when interactive at a terminal); the counters
 * are zero, and the core (or progress_stage) sets the total. */
void progress_begin(struct session *s, struct progress *p, const char *what, const char *unit);
/* A new stage (NULL: the command's own), counting unit: the counters from
 * zero to total, the rate from now. */
void progress_stage(struct progress *p, const char *stage, const char *unit, long total);
/* Before a long command at the prompt (interactive, stderr a terminal):
 * "WHAT: DESC: about N s on T threads ...", from `periods` periods of the
 * current model's kind over `threads` threads, timed on a few periods
 * from rest here (a rough figure: the motion and the swept parameter
 * change the cost).  Nothing when the command looks short (under about
 * 4e8 steps) or the figure is under 5 s. */
void progress_estimate(struct session *s, const char *what, const char *desc, double periods,
                       int threads);
/* Stop the thread and clear the line it printed. */
void progress_end(struct progress *p);

#endif /* SD_PROGRESS_H */
