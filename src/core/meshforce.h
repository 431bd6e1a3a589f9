/*
 * meshforce.h - the dimensional meshing cycle (MODEL.md 1.5, 5.7, 6.5 item 5).
 *
 * At a power W and a pinion speed n_p, one tooth pair's complete meshing
 * cycle has seven phases: the meshing-in impact, the first double zone, the
 * double-to-single impact, the single zone, the single-to-double impact,
 * the second double zone and the meshing-out impact.  The zones last
 * (eps_m - 1)T, (2 - eps_m)T and (eps_m - 1)T with T = 60/(n_p z_p); each
 * switching impact lasts its T_imp (5.4), computed from the force mutation
 * dF = |L+ - L-| F by the strain-energy rule of 5.7, F = W/(Omega_p rb_p).
 * The durations add up to eps_m T + sum T_imp, and each share is 100
 * duration/total (%).
 */
#ifndef SD_MESHFORCE_H
#define SD_MESHFORCE_H

#include "sd.h"
#include "params.h"
#include "geometry.h"
#include "stiffness.h"

/* The four switching events of one pair, in cycle order. */
enum { MF_EV_IN, MF_EV_DS, MF_EV_SD, MF_EV_OUT, MF_NEVENTS };
/* The seven phases, in cycle order. */
enum {
    MF_PH_IN, MF_PH_DOUBLE1, MF_PH_DS, MF_PH_SINGLE, MF_PH_SD, MF_PH_DOUBLE2, MF_PH_OUT,
    MF_NPHASES
};

extern const char *const mforce_event_names[MF_NEVENTS];   /* "meshing-in" ... */
extern const char *const mforce_phase_names[MF_NPHASES];   /* "meshing-in impact" ... */
/* Geometry position (GEOM_MI, GEOM_A, GEOM_C, GEOM_MO) of each event. */
extern const int mforce_event_pos[MF_NEVENTS];

/* One switching impact. */
typedef struct mforce_event {
    int pos;                  /* GEOM_* position of the event */
    double s;                 /* contact position, m */
    double L_minus, L_plus;   /* load share of the pair before and after */
    double k;                 /* stiffness of the contact law, N/m */
    double dF;                /* force mutation |L+ - L-| F, N */
    double F_pre;             /* preload max(L-, L+) F when loaded on both sides, else 0, N */
    double v_minus;           /* equivalent approach velocity, m/s */
    double delta0;            /* Delta = (dF/k)^(1/n), m */
    double delta_minus;       /* preload deformation (F_pre/k)^(1/n), m */
    double delta_max;         /* Delta + delta_minus, m */
    double F_peak;            /* k delta_max^n = (dF^(1/n) + F_pre^(1/n))^n, N */
    double F_inc;             /* F_peak - F_pre, N */
    double T_imp;             /* 1.5 Delta/v- + 1.5 Delta/(e v-), s */
    double T_el;              /* 2 I(n) Delta/v-, s */
} mforce_event;

/* One meshing cycle at one speed. */
typedef struct mforce_cycle {
    double speed;             /* pinion speed, r/min */
    double power;             /* W */
    double Omega_p;           /* rad/s */
    double T;                 /* mesh period, s */
    double F;                 /* total normal load W/(Omega_p rb_p), N */
    mforce_event ev[MF_NEVENTS];
    double dur[MF_NPHASES];   /* phase durations, s */
    double share[MF_NPHASES]; /* shares of the total, % */
    double total;             /* eps_m T + sum T_imp, s */
} mforce_cycle;

/* The speed-independent part: event positions, load shares, stiffnesses. */
typedef struct mforce_setup {
    geom_pair g;              /* copy of the geometry */
    double m_e;               /* equivalent mass, kg */
    double n;                 /* contact index */
    double e;                 /* restitution */
    int preload;              /* SD_ON / SD_OFF */
    double s[MF_NEVENTS];     /* event positions, m */
    double L_minus[MF_NEVENTS], L_plus[MF_NEVENTS];
    double k[MF_NEVENTS];     /* N/m */
} mforce_setup;

/* The stiffness of the impact studies at event position pos (GEOM_*),
 * after impact_k: event -> k_pair(s_pos), mi -> k_pair(s_Mi), VALUE -> the
 * value.  The `impact` command passes GEOM_MI. */
int mforce_study_k(const sd_params *p, const stiff_model *m, int pos, double *k,
                   sd_err *err);

/* Fill the setup from p (lsr, impact_k, preload, restitution,
 * contact_index, inertias) and the stiffness model. */
int mforce_prepare(mforce_setup *su, const sd_params *p, const stiff_model *m, sd_err *err);

/* One event by the rule of 5.7: the force mutation dF = |L+ - L-| F with
 * stiffness k; preload on applies F_pre where both shares are positive. */
int mforce_event_eval(double F, double L_minus, double L_plus, double k, double m_e,
                      double n, double e, int preload, mforce_event *out, sd_err *err);

/* The cycle at one speed and power.  SD_EINVAL when speed or power <= 0. */
int mforce_cycle_at(const mforce_setup *su, double speed, double power, mforce_cycle *out,
                    sd_err *err);

#endif /* SD_MESHFORCE_H */
