/*
 * trajectory.h - a trajectory that continues incrementally (MODEL.md 7).
 *
 * A traj holds the end state (with the mode, the impact episode and the
 * pulses), a ring of the time history of the last `keep` periods at full
 * resolution (every step end and every event), the Poincare points of all
 * periods since the last reset (sampled at tau_m = m 2 pi/omega), an event
 * log ring, the consecutive-impact runs and cumulative counters.
 * traj_run(t, m, N) integrates N more periods from the end state: 300 then
 * 200 periods give the same numbers, to the last bit, as 500.  The model
 * may change between runs (a new omega is natural continuation); the state
 * and the logs carry on.  A failed period (non-finite state, runaway) is
 * rolled back: the trajectory stays at the last period boundary before the
 * failure, with its history, points and logs.  A change of `keep` or of the
 * grid (steps) between runs clears the history ring (it is resized).
 *
 * Runs of consecutive boundary impacts (MODEL.md 7): a run on side j counts
 * the GAP -> IMPACT_j entries since the last capture on j, the last MESH_j
 * exit or the last impact on the other side, whichever is latest.  It ends,
 * and is stored, at a capture on j (end TRAJ_RUN_CAPTURE) or at an impact
 * on the other side (TRAJ_RUN_OTHER).
 *
 * Named counts (MODEL.md 7.1), per side, computed with impacts on or off
 * (an entry is GAP -> IMPACT_j with impacts on, GAP -> MESH_j with them
 * off): `episode` (the runs above: the first after the start and the
 * longest ended in the window), `periods` (streaks of consecutive forcing
 * periods with at least one entry on the side: the first after the start
 * and the longest in the window) and `entries` (entries from the start
 * until the pair stays in contact).  The sink keeps a few integers per
 * side for them; the window values are read from the event log and the
 * run ring, so the memory stays bounded.
 */
#ifndef SD_TRAJECTORY_H
#define SD_TRAJECTORY_H

#include <stddef.h>
#include <stdint.h>
#include "sd.h"
#include "model.h"
#include "integrate.h"

#define TRAJ_FIRST_RUNS 64    /* runs after a reset kept for the start-up report */
#define TRAJ_EVENTS_MIN 16384 /* smallest event-log ring */

enum { TRAJ_RUN_CAPTURE = 1, TRAJ_RUN_OTHER = 2 };

/* A Poincare point (state at the start of period m). */
typedef struct traj_point {
    int64_t m;                /* period index */
    double x, v;              /* state */
    int mode;                 /* INTEG_* */
} traj_point;

/* A finished run of consecutive boundary impacts. */
typedef struct traj_run_rec {
    int side;                 /* MODEL_DRIVE or MODEL_BACK */
    int n;                    /* impacts in the run */
    int n_zone[2];            /* of which started in the double / single zone */
    int end;                  /* TRAJ_RUN_CAPTURE or TRAJ_RUN_OTHER */
    int64_t m_start, m_end;   /* periods of the first impact and of the end */
    double tau_start, tau_end;/* times of the first impact and of the end */
} traj_run_rec;

/* Counts since the last reset. */
typedef struct traj_counts {
    uint64_t impact[2][2];    /* boundary impacts [side][zone at entry] */
    uint64_t bounce[2];       /* impacts ended by a separation */
    uint64_t capture[2];      /* impacts ended by a capture */
    uint64_t contact[2];      /* GAP -> MESH_j entries (impacts off) */
    uint64_t separate[2];     /* MESH_j -> GAP exits */
    uint64_t nocap[2];        /* episodes with the capture disabled by rule 5 */
    uint64_t switches;        /* S0 switching-impact diagnostics */
    double switch_peak;       /* largest S0 peak force f_sw */
    uint64_t runs[2];         /* runs stored */
    /* Named counts (MODEL.md 7.1), followed by the sink. */
    int64_t first_run_n[2];   /* length of the first run stored on each side (0: none) */
    int64_t first_run_m[2];   /* period in which it ended */
    int64_t p_last[2];        /* period of the latest entry on the side (-1: none) */
    int64_t p_len[2];         /* length of the streak of periods that ends at p_last */
    int64_t p_first[2];       /* length of the first streak once it ended (0: not yet) */
    uint64_t p_streaks[2];    /* streaks begun */
    int64_t in_contact_m;     /* period of the latest GAP -> contact entry (-1: the
                                 trajectory started in contact and never left it) */
    int64_t mesh_k_last;      /* latest period with back-side meshing (MESH_K; -1: none) */
    unsigned modes;           /* modes visited (bit INTEG_*) */
} traj_counts;

/* What the last traj_run did (for the one-line summary). */
typedef struct traj_last {
    int64_t periods;          /* periods integrated */
    unsigned modes;           /* modes visited */
    uint64_t impacts[2];      /* boundary impacts per side */
    double pmax, pmin;        /* extremes of the contact force P (inside steps; 0: no contact) */
    uint64_t steps;           /* integration intervals */
    uint64_t substeps;        /* extra steps (events, location) */
    uint64_t located;         /* state events located */
} traj_last;

/* What a period may change, saved to roll a failed period back (private
 * to trajectory.c; here so that a traj can hold one between the parts of
 * a run). */
typedef struct traj_save {
    integ_state st;
    size_t hist_head, hist_count;
    uint64_t hist_total;
    size_t ev_head, ev_count, cap_ev;
    uint64_t ev_total;
    size_t run_head, run_count, nfirst;
    uint64_t run_total;
    int run_n[2], run_zone[2][2];
    int64_t run_m0[2];
    double run_tau0[2];
    traj_counts cnt;
    uint64_t last_impacts[2];
} traj_save;

typedef struct traj {
    integ_state st;           /* end state (always at a period boundary) */
    integ_ws ws;              /* integrator workspace (GSL objects of adaptive methods) */
    int started;              /* 1 after a reset or set_state */
    /* Time history ring: the last `keep` periods at full resolution. */
    integ_ring hist;          /* samples, owned */
    int hist_keep;            /* periods the ring was sized for */
    int hist_nivl;            /* intervals per period it was sized for */
    uint64_t hist_mark;       /* hist.total at the start of the period in hand */
    size_t hist_pp;           /* most samples a period has written to it */
    int hist_marked;          /* hist_mark is of the period before */
    size_t hist_most;         /* the most samples mem_limit leaves the ring
                                 (traj_set_budget; 0: no bound but its own) */
    int hist_short;           /* 1: the ring stopped short of what a period
                                 wanted because of hist_most (since the
                                 last traj_set_budget) */
    int no_hist;              /* 1: no ring at all (a sweep's point reads no
                                 samples; 16 lanes of rings of 100 periods are
                                 21 MB the lanes would write through the cache) */
    /* Poincare points of every period since the reset. */
    traj_point *pts;          /* npts points, owned */
    size_t npts, cap_pts;
    /* Event log ring. */
    integ_event *ev;          /* cap_ev events, owned */
    size_t cap_ev, ev_head, ev_count;
    size_t max_ev;            /* the ring's size; cap_ev grows to it while it has not wrapped */
    uint64_t ev_total;        /* events logged since the reset (incl. overwritten) */
    /* Runs. */
    traj_run_rec first_runs[TRAJ_FIRST_RUNS];   /* the first runs after the reset */
    size_t nfirst;
    traj_run_rec *runs;       /* ring of the latest runs, owned */
    size_t cap_runs, run_head, run_count;
    uint64_t run_total;       /* runs stored since the reset */
    /* Open runs per side. */
    int run_n[2];             /* impacts in the open run */
    int run_zone[2][2];       /* of which per zone */
    int64_t run_m0[2];        /* period of its first impact */
    double run_tau0[2];       /* time of its first impact */
    traj_counts cnt;          /* since the reset */
    traj_last last;           /* of the last traj_run */
    sd_progress *progress;    /* NULL, or counters traj_run advances by one per
                                 period (borrowed; the caller sets and clears it) */
    traj_save save;           /* the period in hand's start (traj_period_begin) */
} traj;

/* Zero a trajectory (no allocation). */
void traj_init(traj *t);
void traj_free(traj *t);
/* Start from rest: (m->x0, m->v0) at tau = 0, every log cleared. */
int traj_reset(traj *t, const model *m, sd_err *err);
/* Start from (x, v) at tau = 0 (`ic X V`), every log cleared. */
int traj_set_state(traj *t, const model *m, double x, double v, sd_err *err);
/* Integrate n more forcing periods.  SD_EINTR when *cancel was set (polled
 * between periods; what was done is kept), SD_ENOCONV / SD_ERUNAWAY with a
 * message (rolled back to the last good period boundary).  Starts from
 * rest when the trajectory was never started.  Each finished period is
 * counted in t->progress when set. */
int traj_run(traj *t, const model *m, int64_t n, const sd_cancel *cancel, sd_err *err);
/* traj_run in its parts, for a caller that integrates the periods itself
 * (the lanes of a sweep, integ_lanes_period): traj_run_begin, then for
 * k = 0, 1, ... < n: traj_period_begin (SD_OK, or the code that ends the
 * run there), integ_period on t->ws and t->st (or a lane of them), and
 * traj_period_end with its code (a failed period is rolled back and ends
 * the run); last traj_run_end with the periods done.  The same doubles and
 * logs as traj_run, which is these parts with integ_period. */
int traj_run_begin(traj *t, const model *m, int64_t n, sd_err *err);
int traj_period_begin(traj *t, int64_t k, int64_t n, const sd_cancel *cancel, sd_err *err);
void traj_period_end(traj *t, int rc);
void traj_run_end(traj *t, int64_t k);

/* Bytes that t and m will hold after traj_run(t, m, n) (after a reset first
 * when from_rest): the history ring, the event and run rings as
 * ensure_buffers sizes them for m, the Poincare points at their doubled
 * capacity, and the model's interval grid (the ring at its first size: a
 * run whose periods write more samples grows it, to at most 4 times).  An
 * estimate for refusing a run before it starts (a double: it may exceed
 * size_t's range in the arithmetic, never in a real allocation). */
double traj_mem_estimate(const traj *t, const model *m, int64_t n, int from_rest);
/* The bound the estimate cannot give up front: the history ring grows
 * while periods write more samples than its first size holds (impact
 * episodes' sub-steps, to at most 4 times).  After traj_set_budget(t, m, n,
 * from_rest, bytes) it grows only as far as leaves the rest of what
 * traj_mem_estimate counts within `bytes` (the window held is then
 * shorter, as when memory is short, and t->hist_short says so); bytes <= 0
 * removes the bound. */
void traj_set_budget(traj *t, const model *m, int64_t n, int from_rest, double bytes);
/* The most a study's point (a fresh trajectory without a history ring,
 * as the sweep runner keeps one) of `periods` periods keeping `keep` may
 * come to hold: the event ring at its largest (64 events a kept period,
 * at least TRAJ_EVENTS_MIN: the ring doubles while it has not wrapped, so
 * a run with that many events, transient included, reaches it), the
 * impact runs and the Poincare points at their doubled capacity, the
 * sizes ensure_buffers and grow_points allocate. */
double traj_point_mem_bound(int keep, int64_t periods);

/* Periods integrated since the reset (index of the next Poincare point). */
int64_t traj_periods(const traj *t);
/* The displacement and contact force over the history ring's samples (the
 * kept window): the least and largest sampled x, its time-weighted mean
 * and RMS about that mean (trapezoids between consecutive samples; two
 * samples at one instant weigh nothing), and the largest sampled contact
 * force.  Extremes between samples are missed: at h = T/steps a sine's
 * peak is undersampled by at most 1 - cos(pi/steps) of its amplitude
 * (2e-5 at 512 steps).  -1 with fewer than 2 samples. */
typedef struct traj_hist_stats {
    double xmin, xmax, mean, rms, pmax;
} traj_hist_stats;
int traj_hist_stats_of(const traj *t, traj_hist_stats *out);
/* The same statistics gathered over samples that arrive in pieces (a
 * ring emptied after each period): traj_xacc_add for each piece in time
 * order, traj_xacc_done for the result (-1 with fewer than two samples or
 * no time between them).  The RMS about the mean is the trapezoid rule's
 * int y^2 - (int y)^2/w for y = x - x_first, which is int (x - m)^2 in exact
 * arithmetic; the shift keeps the cancellation at the scale of the
 * fluctuation, not of the mean. */
typedef struct traj_xacc {
    integ_sample last;        /* the last sample added */
    size_t n;                 /* samples added */
    double k;                 /* the shift: the first sample's x */
    double lo, hi, pk, w, s1, s2;
} traj_xacc;
void traj_xacc_init(traj_xacc *a);
void traj_xacc_add(traj_xacc *a, const integ_ring *r);
int traj_xacc_done(const traj_xacc *a, traj_hist_stats *out);
/* Time-history samples, oldest first (i < traj_hist_count). */
size_t traj_hist_count(const traj *t);
const integ_sample *traj_hist_at(const traj *t, size_t i);
/* Poincare points, oldest first: all periods since the reset. */
size_t traj_npoints(const traj *t);
const traj_point *traj_points(const traj *t);
/* Event log, oldest first. */
size_t traj_nevents(const traj *t);
const integ_event *traj_event_at(const traj *t, size_t i);
/* Runs kept in the ring, oldest first. */
size_t traj_nruns(const traj *t);
const traj_run_rec *traj_run_at(const traj *t, size_t i);

/* Impact statistics over the periods [m_from, traj_periods). */
typedef struct traj_istats {
    int64_t m_from, m_to;     /* window */
    int complete;             /* 1 when the event log covers the whole window */
    uint64_t impact[2][2];    /* boundary impacts [side][zone] */
    uint64_t capture[2], bounce[2], nocap[2];
    uint64_t back_contact;    /* events with back-side contact (impact, contact, capture) */
    double per_period[2];     /* impacts per forcing period per side */
    double vin_max[2];        /* largest approach velocity */
    double fpeak_max[2];      /* largest impact peak force */
    uint64_t runs[2];         /* runs ended in the window */
    int run_min[2], run_max[2];
    double run_mean[2];
    int open_run[2];          /* impacts in the run still open at the end */
    int no_capture[2];        /* impacts in the window but no run ended on the side */
    uint64_t switches;        /* S0 diagnostics in the window */
    double switch_peak;       /* largest S0 peak */
} traj_istats;

void traj_impact_stats(const traj *t, int64_t m_from, traj_istats *out);

/* One named count: n, or nothing to count (valid 0); open 1 when what it
 * counts was still going on at the end (n is then a lower bound). */
typedef struct traj_count {
    int64_t n;
    int open;
    int valid;
} traj_count;

/* The named counts of MODEL.md 7.1 over the window [m_from, traj_periods),
 * per side (MODEL_DRIVE, MODEL_BACK). */
typedef struct traj_ncounts {
    int64_t m_from, m_to;     /* window */
    int complete;             /* 1 when the event log covers the whole window */
    traj_count episode_startup[2];  /* the first run of bounces after the start */
    traj_count episode_max[2];      /* the longest run ended in the window (open:
                                       the run still going at the end is longer) */
    traj_count periods_startup[2];  /* the first streak of periods with an entry */
    traj_count periods_max[2];      /* the longest streak inside the window */
    traj_count entries[2];    /* entries from the start until the pair stays in
                                 contact (open: it never did, the count so far) */
    double entry_rate[2];     /* entries per forcing period since the start */
    int settled;              /* 1: in contact at the end, and without interruption
                                 for at least `settle` whole forcing periods */
    int settled_side;         /* the side it stays on (settled only) */
    int64_t settled_m;        /* period of the entry it stays from (-1: the start) */
    /* Back side: impacts (events) and meshing (the MESH_K mode) apart. */
    uint64_t back_impacts;    /* GAP -> IMPACT_K entries in the window */
    uint64_t back_mesh_entries;     /* entries into MESH_K in the window (capture
                                       with impacts on, contact with impacts off) */
    int back_meshing;         /* 1: in MESH_K at some time in the window */
} traj_ncounts;

/* settle: the whole forcing periods of uninterrupted contact at the end
 * after which the pair counts as staying in mesh (>= 1; `impacts` uses
 * `keep`). */
void traj_named_counts(const traj *t, int64_t m_from, int settle, traj_ncounts *out);

#endif /* SD_TRAJECTORY_H */
