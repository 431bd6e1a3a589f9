/*
 * integrate.h - the event-accurate integrator of the equation of motion with
 * the GAP / MESH / IMPACT mode machine (MODEL.md 6.2, 6.4, 7).
 *
 * State: x, x' (written v), the mode, the impact-episode data and the
 * switching-impact pulses (impacts full).  Modes and their contact force
 * P (the EOM is x'' + h_j P = F(tau), h_j = h_d or h_k of the side):
 *   GAP        |x| <= D, P = 0
 *   MESH_D     P = k_d (x - D) + c x'          (c = c_xi xi; not clamped)
 *   MESH_K     P = k_k (x + D) + c x'
 *   IMPACT_D   d = x - D:      P =  [k_d d^n + lam d^n d' + c_v c d'], clamped >= 0
 *   IMPACT_K   d = -(x + D):   P = -[k_k d^n + lam d^n d' + c_v c d'], clamped
 * Transitions (6.4): GAP -> IMPACT_j (impacts on) or MESH_j (off) when |x|
 * crosses D outward; IMPACT_j -> GAP when d returns to 0 (bounce);
 * IMPACT_j -> MESH_j when d' turns from negative to positive with d > 0
 * (capture; disabled for a back-side episode under `backside literal` when
 * F_ikmax < F_k, rule 5, and under `capture_rule load` when the closed-form
 * peak exceeds the load, rule 7; an overdamped entry under `restitution_law
 * viscous` is a capture at once, rule 6); MESH_j -> GAP when |x| returns below D; the clamp
 * of an impact switches when its bracket changes sign.
 *
 * Integration.  The period grid of the model (model.h) ends every step at
 * the time events.  `rk4` takes one classical RK4 step per interval;
 * `rkf45` and `rk8pd` (GSL odeiv2, tolerance m->tol absolute and relative)
 * take adaptive steps inside each interval, so `steps` also caps their step
 * length.  After each step the event functions of the mode are checked;
 * a sign change is located by re-integrating from the saved state (one
 * step of the same method), starting from the root of the cubic Hermite
 * interpolant for the boundary crossings, with an Illinois-safeguarded
 * regula falsi until the bracket is below INTEG_TLOC in tau (or 8 ulp of a
 * very long step), and the step restarts from the state just after the
 * event.  INTEG_TLOC is 1e-13, well inside the 1e-10 asked for: an event
 * placed dtau late integrates dtau with the old right-hand side, an error
 * of (jump of x'') dtau in x' per event; at 1e-10 that put a floor of about
 * 1e-10 under the Poincare points (measured), above the RK4 error at 2048
 * steps, and at 1e-13 it costs one or two more trials per event.
 *
 * Inside a step (integrate-step.c, "Inside a step"): a boundary event function
 * (|x| against D, d of an impact without capture) can change sign twice
 * between the step ends (grazing).  When x' changes sign in the step, the
 * minimum of the event function's cubic Hermite interpolant (x, x' at both
 * ends) is compared with the interpolant's error bound, estimated from x''
 * at the ends; below it, a trial step to that minimum decides, and a
 * negative value there is located on [step start, minimum] like any event.
 * Dips deeper than the bound are never missed, whatever the step count or
 * method.  The same interpolant of P (from P and dP/dtau at the ends) and
 * of d gives the extremes of P (pmax, pmin, f_peak) and d_max inside steps
 * where their rate changes sign, to O(s^4) instead of O(s^2) at step ends.
 * In an impact mode the extremum of P is then evaluated by a trial step to
 * the interpolant's extremum time, with the stiffness rate at the step ends
 * from its three stage values (imp_peak, integrate-step.c): O(s^4) for pmax
 * and f_peak where the end-to-end stiffness slope left O(s^2).
 *
 * Impact episodes (rk4, non-integer contact index): the steps within T/32
 * of an episode's entry and of its bounce are graded sub-steps (integrate-general.c,
 * "Graded sub-steps"), which keeps fourth order through the d^n law.
 *
 * Speed: rk4 in the GAP, MESH and (pulse-free) IMPACT modes runs a loop per
 * mode on the precomputed stage coefficients (integrate-fast.c): no table
 * lookup, no cos(), no function pointer, no allocation; an interval in which
 * an event function changes sign is redone by the general path, which
 * locates the event.  The loops are the general path's RK4 written out per
 * mode (to rounding: tests/unit/test-integrate compares them).
 * Nothing here allocates once the workspace is set up for a method.
 *
 * Times: a state sits at the start of a forcing period between calls; tau
 * values reported in samples and events are labels, tau_m + u with u the
 * local time in the period, so a long run never degrades phase or forcing.
 */
#ifndef SD_INTEGRATE_H
#define SD_INTEGRATE_H

#include <stddef.h>
#include <stdint.h>
#include <gsl/gsl_odeiv2.h>
#include "sd.h"
#include "model.h"

enum {
    INTEG_GAP, INTEG_MESH_D, INTEG_MESH_K, INTEG_IMPACT_D, INTEG_IMPACT_K, INTEG_NMODES
};

#define INTEG_TLOC 1e-13     /* bracket of a located state event in tau (see below) */
#define INTEG_MAX_PULSE 8     /* S1 pulses alive at once (two per switch, a few switches) */
/* The tangent carried by integ_interval: w[0], w[1] the variations of x and
 * x'; w[2] that of the current impact episode's lambda-bar (its force depends
 * on the entry through lambda-bar(v-, k_j(tau0)), so the episode is a state
 * of (x, x', lambda-bar) and lambda-bar's variation is set at the entry by
 * the entry's saltation and read by the episode's Jacobian; 0 outside an
 * episode); w[3] accumulates ln |det| of the tangent flow (Liouville: the
 * integral of the Jacobian's trace plus ln |det S| of every saltation
 * matrix), which the caller starts at 0 and may ignore. */
#define INTEG_TAN 4
#define INTEG_DIM_MAX (2 + 2 * INTEG_MAX_PULSE + INTEG_TAN)   /* x, v, pulses, tangent */

/* A switching-impact pulse of S1 (impacts full, MODEL.md 6.4). */
typedef struct integ_pulse {
    double d, dv;             /* pulse deformation Delta and Delta' */
    double k;                 /* normalised pair stiffness kp_c/k_av */
    double lam;               /* lambda-bar of the pulse */
    double g;                 /* signed force factor s_j sgn(dL) a_S1 f_c */
    int side;                 /* MODEL_DRIVE or MODEL_BACK */
} integ_pulse;

/* The most periods a state may count (m, m_org, m_in): 2^53, so that a
 * count converts to a double exactly and m + 1 never overflows.  A state
 * read from a file is refused beyond it. */
#define INTEG_M_MAX ((int64_t)1 << 53)

typedef struct integ_state {
    int64_t m;                /* forcing periods completed; the state is at tau_m */
    double tau_org;           /* tau label of period m_org (labels survive an omega change) */
    int64_t m_org;            /* period index where tau_org holds */
    double T_org;             /* forcing period the labels were counted with */
    double x, v;              /* displacement and velocity (dimensionless) */
    int mode;                 /* INTEG_* */
    int clamped;              /* IMPACT: bracket < 0, force clamped to 0 */
    int no_capture;           /* IMPACT_K under backside literal: rule 3 off */
    /* The current impact episode (IMPACT modes). */
    double lam;               /* lambda-bar */
    double v_in;              /* approach velocity |x'| at the crossing */
    double tau_in;            /* start time */
    double u_in;              /* start time, local in period m_in (graded sub-steps: */
    int64_t m_in;             /* independent of the tau labels) */
    double phi_in;            /* mesh phase of the side at the start */
    int zone_in;              /* zone of the side at the start */
    double f_peak;            /* largest |P| met so far (inside steps and at events) */
    double d_max;             /* largest deformation met so far */
    int npulse;               /* S1 pulses alive */
    integ_pulse pulse[INTEG_MAX_PULSE];
    double h_ad;              /* rkf45/rk8pd: the step size the control suggests next */
} integ_state;

/* Events reported to the sink. */
enum {
    INTEG_EV_CONTACT,         /* GAP -> MESH_j (impacts off) */
    INTEG_EV_SEPARATE,        /* MESH_j -> GAP */
    INTEG_EV_IMPACT,          /* GAP -> IMPACT_j: a boundary impact begins */
    INTEG_EV_BOUNCE,          /* IMPACT_j -> GAP: the impact ends with a separation */
    INTEG_EV_CAPTURE,         /* IMPACT_j -> MESH_j: the impact ends with a capture */
    INTEG_EV_SWITCH,          /* S0 switching-impact diagnostic for one pair */
    INTEG_EV_NTYPES
};

typedef struct integ_event {
    int type;                 /* INTEG_EV_* */
    int side;                 /* MODEL_DRIVE or MODEL_BACK */
    int zone;                 /* zone of the side at the event (PC_DOUBLE, PC_SINGLE) */
    int pair;                 /* SWITCH: 1 (incoming) or 2 (older); else 0 */
    int at_switch;            /* SWITCH: 0 at phi_j = 0, 1 at phi_j = eps_m - 1 */
    int no_capture;           /* IMPACT/BOUNCE/CAPTURE: rule 5 disabled the capture */
    int64_t m;                /* forcing period in which it happened */
    double tau;               /* time */
    double phi;               /* mesh phase of the side */
    double x, v;              /* state at the event */
    /* Impact episodes (IMPACT, and the end events BOUNCE, CAPTURE). */
    double tau_in, phi_in;    /* start of the episode */
    int zone_in;              /* zone at the start */
    double v_in;              /* approach velocity |x'| at the crossing */
    double v_out;             /* BOUNCE: separation velocity |x'| */
    double lam;               /* lambda-bar of the episode */
    double f_peak;            /* largest |P| of the episode (located inside steps) */
    double d_max;             /* largest deformation of the episode */
    double dur;               /* duration tau - tau_in */
    double f_ikmax, f_k;      /* IMPACT: rule-5 peaks (closed form, linear law) */
    double delta, jump;       /* CAPTURE: deformation, relative force jump 1 - d^(n-1) */
    /* SWITCH: MODEL.md 5.7 with P for F, dimensionless. */
    double dL;                /* signed load-share change of the pair */
    double P;                 /* contact force just before the switch */
    double dF;                /* |dL| |P| */
    double f_pre;             /* preload max(L-, L+) |P| (0 at meshing-in/out, preload off) */
    double f_sw;              /* peak k (Delta + d-)^n */
    double f_inc;             /* f_sw - f_pre */
    double t_imp, t_el;       /* durations 1.5 D/v + 1.5 D/(e v) and 2 I D/v */
    double k_pair;            /* pair stiffness used */
} integ_event;

/* One sample of the time history. */
typedef struct integ_sample {
    double tau;               /* time */
    double x, v;              /* state */
    double P;                 /* contact force of the mode (signed; 0 in the gap) */
    double k;                 /* stiffness of the side in contact (k_d in the gap) */
    int mode;                 /* INTEG_* */
} integ_sample;

/* A ring of samples owned by the caller; the integrator appends. */
typedef struct integ_ring {
    integ_sample *buf;        /* cap samples */
    size_t cap;               /* capacity */
    size_t head;              /* next write position */
    size_t count;             /* valid samples, <= cap */
    uint64_t total;           /* samples ever written (for rollbacks) */
} integ_ring;

typedef void (*integ_sink_fn)(void *ctx, const integ_event *ev);

/* The last two d^n of the contact law a workspace evaluated, keyed on the
 * exact (d, n): a hit is the same double as the evaluation, so results do
 * not depend on it (integrate-internal.h, contact_pow). */
typedef struct integ_pow_memo {
    double d[2], n[2], r[2];
    int next;
} integ_pow_memo;

typedef struct integ_ws {
    int method;               /* SD_METHOD_* the workspace is set up for, -1 none */
    double tol;               /* adaptive tolerance in use */
    /* Adaptive method: stepper and evolution for the 2 + 2 p components of
     * a state with p pulses, owned ([0] at setup, [p] when p pulses first
     * occur; the tangent is never carried by an adaptive step). */
    gsl_odeiv2_step *gs[INTEG_MAX_PULSE + 1];
    gsl_odeiv2_control *gc;   /* step control, owned */
    gsl_odeiv2_evolve *ge[INTEG_MAX_PULSE + 1];
    /* Outputs, set by the caller (NULL: off). */
    integ_sink_fn sink;       /* called once per event */
    void *sink_ctx;           /* its context */
    integ_ring *ring;         /* samples at every step end and event */
    /* Counters (cumulative; the caller may zero them). */
    uint64_t n_step;          /* intervals integrated (one RK4 step each for rk4) */
    uint64_t n_sub;           /* extra steps: after events and while locating */
    uint64_t n_loc;           /* state events located */
    uint64_t n_adapt;         /* accepted adaptive steps */
    unsigned modes;           /* bit mask of the modes visited */
    double pmax, pmin;        /* extremes of P at step ends */
    int timing;               /* 1: measure the time spent locating events */
    int no_peaks;             /* 1: the caller reads no extremes (a sweep's
                                 transient, exponent copies): no in-step search
                                 of the extremes of P and d, so pmax, pmin and an
                                 episode's f_peak, d_max keep step-end samples;
                                 the state and the events' times are the same */
    double t_loc;             /* seconds spent locating (timing on) */
    integ_pow_memo pw;        /* the contact law's d^n memo (no state of the run) */
} integ_ws;

/* Zero a workspace (method none, no allocation). */
void integ_ws_init(integ_ws *ws);
/* Set the workspace up for a method (allocates the GSL objects of an
 * adaptive method; nothing for rk4).  A no-op when already set up. */
int integ_ws_setup(integ_ws *ws, int method, double tol, sd_err *err);
void integ_ws_free(integ_ws *ws);
/* Reset the counters and extremes. */
void integ_ws_clear_counters(integ_ws *ws);

/* A state at the start of period 0 at (x, v), with the mode from the state
 * (x > D: MESH_D, x < -D: MESH_K, otherwise GAP; MODEL.md 7). */
void integ_state_init(integ_state *st, const model *m, double x, double v);

/* Integrate one forcing period.  On error (SD_ENOCONV non-finite state,
 * SD_ERUNAWAY |x| > m->xbound, SD_ENOMEM) st is left where the failure was
 * found: the caller keeps a copy from the period start to roll back. */
int integ_period(integ_ws *ws, const model *m, integ_state *st, sd_err *err);
/* Integrate interval i of the current period (st at its start); after the
 * last interval the period counter advances.  w (NULL allowed) is a tangent
 * of INTEG_TAN components carried along with the variational equation and
 * the saltation matrices at every event (MODEL.md 7.2): in every mode,
 * impact episodes included (the contact law's Jacobian), with no
 * switching-impact pulses (impacts full: the caller refuses); always RK4,
 * on the same steps and graded sub-steps as the state. */
int integ_interval(integ_ws *ws, const model *m, integ_state *st, int i, double *w,
                   sd_err *err);

/* Integrate intervals [i, iend) of the current period (st at the start of
 * interval i, 0 <= i < iend <= m->nivl): the same doubles as integ_interval
 * over each in turn (an impact episode restarts at each interval as it does
 * there; integ_period runs through, which rounds differently), without its
 * per-call cost.  The exponent's copies run this way between renormalisations. */
int integ_intervals(integ_ws *ws, const model *m, integ_state *st, int i, int iend,
                    sd_err *err);

/* ===== Many trajectories in lock-step (integrate-batch.c) =====
 *
 * A lane is one trajectory: its own model, state and workspace (sink,
 * ring, counters, no_peaks, as integ_period reads them).  integ_lanes_period
 * advances every lane by one period, all lanes through the same interval
 * index together: the lanes whose interval has no event take it as vector
 * code (GAP, MESH and IMPACT modes alike), and a lane whose interval has
 * one takes it by the general path.  Each lane's state, counters, samples
 * and events are the same doubles as integ_period's on that lane alone,
 * whatever the other lanes, their number or the vector width.  The batch
 * keeps each lane's coefficients transposed (lane-minor, so one vector
 * load reads a block of lanes), rebuilt when a lane's model changes
 * (model.gen); a lane keeps its column from call to call, so callers pass
 * the same lanes in the same order, with `skip` set on those that have no
 * period to run. */
typedef struct integ_lane {
    integ_ws *ws;             /* in: the lane's workspace */
    const model *m;           /* in: its model */
    integ_state *st;          /* in/out: its state, at a period start */
    int skip;                 /* in: 1: no period for this lane this time */
    int rc;                   /* out: SD_OK, or integ_period's failure code */
    sd_err err;               /* out: its reason */
} integ_lane;

typedef struct integ_batch {  /* the lanes' tables and vectors (private) */
    int cap;                  /* lanes the arrays hold (a multiple of 16) */
    int nivl;                 /* intervals of the tables */
    double *tab;              /* [nivl][IB_NF][cap] coefficients, owned */
    double *lv;               /* [IB_NL][cap] per-lane vectors, owned */
    const model **mod;        /* [cap] the model each column was built from */
    uint64_t *gen;            /* [cap] its model.gen then */
    int *col;                 /* [cap] column state (integrate-batch.c) */
    int *post;                /* [cap] lanes the kernel hands back */
    double *tau0;             /* [cap] each lane's period start label */
    double *tabu;             /* [nivl][IB_NF] the fields alike in every lane */
    unsigned uni;             /* which fields those are (bits) */
    unsigned char *members;   /* [cap] 1: the lane took the kernel last time */
    int npost;
    int (*run)(struct integ_batch *, integ_lane *, int, int, int, int); /* this CPU's kernel */
    void (*pow109)(const double *, double *, int);   /* its d^(10/9) (integ_batch_pow109) */
    int vw;                   /* its doubles a vector: the lanes of a block */
    const char *isa;
} integ_batch;

void integ_batch_init(integ_batch *b);
void integ_batch_free(integ_batch *b);
/* Use the kernel of instruction set isa ("sse2" or "generic", "avx2",
 * "avx512f") instead of the widest the CPU has (the tests run each):
 * SD_OK, or SD_ENOTFOUND when this build or CPU has none such.  The lanes'
 * numbers are the same with every kernel. */
int integ_batch_use(integ_batch *b, const char *isa);
/* One period of each of the n lanes not skipped.  A failing lane is left
 * as integ_period leaves it (the caller rolls it back) with rc and err
 * set; the others go on.  SD_OK, or SD_ENOMEM (b could not grow to n
 * lanes: nothing was done, every rc says so). */
int integ_lanes_period(integ_batch *b, integ_lane *lanes, int n);
/* The instruction set of the lanes' vector code on this CPU ("avx512f",
 * "avx2", "sse2", "generic"), and in *width (NULL allowed) the doubles
 * of one vector (the lanes of one block). */
const char *integ_batch_isa(int *width);
/* out[k] = d^n of d[k] (n = 10/9 as a double, 0 for d <= 0 or NaN) for
 * k < n by the vector code of b's kernel, which the lanes use for their
 * impact steps: the same doubles as sd_pow109 (pow109.h) bit for bit
 * (test-batch compares them). */
void integ_batch_pow109(const integ_batch *b, const double *d, double *out, int n);

/* tau label of the start of the current period of st in model m. */
double integ_tau(const integ_state *st, const model *m);
/* Side of a mode: MODEL_DRIVE, MODEL_BACK, or -1 in the gap. */
int integ_mode_side(int mode);
/* 1 in an impact episode. */
int integ_mode_is_impact(int mode);
/* "gap", "mesh_d", "mesh_k", "impact_d", "impact_k". */
const char *integ_mode_name(int mode);
/* Contact force P of the state's mode with the coefficients s. */
double integ_force(const model *m, const integ_state *st, const model_stage *s);

/* The i-th oldest sample of a ring (0 <= i < count). */
static inline const integ_sample *
integ_ring_at(const integ_ring *r, size_t i)
{
    size_t j = r->head + r->cap - r->count + i;
    return &r->buf[j % r->cap];
}

#endif /* SD_INTEGRATE_H */
