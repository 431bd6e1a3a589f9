/*
 * model.h - the dimensionless model of MODEL.md 6: everything the
 * integrator reads, built from the parameters, the geometry and (optionally)
 * the mesh tables.
 *
 * The equation of motion (6.2, 6.4) is
 *     x'' + h_j(tau) P_j = Fm + eps omega^2 cos(omega tau)
 * with the contact force P_j of the current mode (integrate.h).  The model
 * holds the normalised stiffness k_j (mean 1 on the drive side), h_j, the
 * per-pair load sharing, pair stiffness and friction factors (for the
 * switching impacts), the forcing and the impact-law constants.
 *
 * Stiffness waveform (6.5): `table` reads k/k_av from the mesh tables;
 * `constant` k = 1; `sine` k = 1 + kamp cos(2 pi phi); `square` k = kratio
 * k_lo on the double zone [0, eps_m - 1) and k_lo on the single zone, with
 * k_lo = 1/(1 + (kratio - 1)(eps_m - 1)).  The back side uses the same
 * waveform at its own phase phi_k = frac(phi_d + dphi_k).  L, h and the
 * friction factors come from the contact tables when they exist; without
 * them h = 1 on both sides and L follows the linear law of MODEL.md 3 in
 * phase, the same on both sides:
 *     double zone: L1 = (1 + phi/phi_s)/3,  L2 = (2 - phi/phi_s)/3
 *     single zone: L1 = 1,                  L2 = 0
 * and the pair stiffness of a validation waveform is kp_c = L_c k (the load
 * sharing it implies is then the stiffness-based one).
 *
 * Time grid.  One forcing period T = 2 pi/omega is split into intervals: the
 * `steps` uniform RK4 steps, cut at every time event of the period (drive
 * switches phi_d in {0, eps_m - 1}, back switches phi_k in {0, eps_m - 1}
 * and the period end).  Each interval lies inside one zone of each side, and
 * the coefficients at its three RK4 stage times are precomputed (forcing,
 * k, h), so the fixed-step integrator does no table lookup and no cos() in
 * its inner loop.  All times inside a period are local, u in [0, T]: phase
 * and forcing never suffer from a growing tau.  The mesh tables are only
 * borrowed: a model is cheap to rebuild when omega or any other dynamic
 * parameter changes, and the tables are never touched.
 */
#ifndef SD_MODEL_H
#define SD_MODEL_H

#include <stdint.h>
#include "sd.h"
#include "params.h"
#include "geometry.h"
#include "mesh.h"
#include "pcurve.h"

enum { MODEL_DRIVE = 0, MODEL_BACK = 1 };   /* side index j = d, k */

/* Time events at the end of an interval (bit mask). */
enum {
    MODEL_EV_D0 = 1u << 0,    /* phi_d = 0: meshing-in of drive pair i */
    MODEL_EV_DS = 1u << 1,    /* phi_d = eps_m - 1: drive double-to-single */
    MODEL_EV_K0 = 1u << 2,    /* phi_k = 0: back-side meshing-in */
    MODEL_EV_KS = 1u << 3,    /* phi_k = eps_m - 1: back double-to-single */
    MODEL_EV_PERIOD = 1u << 4 /* end of the forcing period */
};

/* Coefficients of the equation of motion at one time. */
typedef struct model_stage {
    double F;                 /* forcing Fm + eps omega^2 cos(omega u) */
    double Ad, Bd;            /* h_d k_d and h_d c_xi xi (drive stiffness and damping terms) */
    double Ak, Bk;            /* h_k k_k and h_k c_xi xi (back side) */
    double kd, kk;            /* normalised stiffness k_d, k_k */
    double hd, hk;            /* h_d, h_k */
} model_stage;

/* One interval of the period grid; zones and phase offsets are constant on it. */
typedef struct model_ivl {
    double u0;                /* start, local time in the period */
    double h, h2, h6;         /* length, h/2, h/6 */
    int zd, zk;               /* drive and back zone (PC_DOUBLE or PC_SINGLE) */
    double bd, bk;            /* unwrap offsets: phi_d = u/T + phase0 - bd, */
                              /* phi_k = u/T + phase0 + dphi_k - bk */
    unsigned ev;              /* MODEL_EV_* events at the end of the interval */
    model_stage s[3];         /* at u0, u0 + h/2, u0 + h (left limits at the end) */
} model_ivl;

/* Per-pair data of one side at one phase (switching impacts, MODEL.md 6.4). */
typedef struct model_pairs {
    double L[2];              /* load sharing ratio of pair 1 (incoming) and 2 */
    double kp[2];             /* normalised single-pair stiffness kp_c/k_av */
    double f[2];              /* per-pair friction factor 1 + s_j mu sigma Lambda (1 if none) */
} model_pairs;

typedef struct model {
    /* Dimensionless parameters (copies, MODEL.md 6.1). */
    double Fm;                /* mean load coefficient */
    double omega;             /* mesh frequency ratio */
    double xi;                /* damping ratio */
    double eps;               /* transmission error amplitude */
    double D;                 /* half backlash (the gap is |x| <= D) */
    double phase0;            /* drive mesh phase at tau = 0, [0,1) */
    int xi_factor;            /* c_xi */
    double c;                 /* c_xi xi, the damping coefficient of the EOM */
    double T;                 /* forcing period 2 pi/omega */
    double invT;              /* 1/T */
    double famp;              /* eps omega^2, forcing amplitude */
    /* Impact model (5.3, 6.4). */
    int impacts;              /* SD_IMPACTS_* */
    int backside;             /* SD_BACKSIDE_* */
    int damping_law;          /* SD_DL_* */
    double e;                 /* restitution */
    double n;                 /* contact index */
    double cv;                /* c_v, viscous damping kept in impacts */
    double a_s1;              /* pulse scale a_S1 (impacts full) */
    int preload;              /* SD_ON: switching-impact preload of 5.7 */
    double lam_coef;          /* lambda-bar = lam_coef k / max(v-, 1e-9) */
    int rlaw;                 /* SD_RL_*: restitution fixed, or viscous (per episode) */
    int caprule;              /* SD_CAP_*: capture by rule 3 alone, or also the load rule */
    double I_el;              /* I(n) = B(1/(n+1), 1/2)/(n+1), for T_el = 2 I Delta/v */
    /* Numerics. */
    int method;               /* SD_METHOD_* */
    int impact_steps;         /* SD_ISTEP_* (graded sub-steps at episode ends) */
    int steps;                /* RK4 steps per forcing period */
    double tol;               /* adaptive-method error tolerance */
    double period_tol;        /* period detection tolerance (units of D) */
    double lyap_tol;          /* exponent threshold per unit tau */
    int transient, keep;      /* forcing periods discarded / kept */
    double x0, v0;            /* initial state ("from rest") */
    double xbound;            /* runaway bound on |x|: 1e6 max(D, 1) */
    /* Mesh. */
    double phi_s;             /* zone boundary eps_m - 1 */
    double dphi_k;            /* back-side phase offset (0 with backside_phase zero) */
    int kwave;                /* SD_KW_* */
    double kratio, k_hi, k_lo;/* square wave: ratio, double- and single-zone stiffness */
    double kamp;              /* sine wave amplitude */
    const mesh_tables *tab;   /* borrowed mesh tables, or NULL */
    int tab_k;                /* 1: k and kp from tab (mesh_stiffness table) */
    int tab_c;                /* 1: L, f, h from tab (contact tables built) */
    double inv_kav;           /* 1/k_av (tab_k) */
    /* Period grid. */
    int nivl;                 /* intervals per period */
    model_ivl *ivl;           /* nivl intervals, owned */
    int cap_ivl;              /* allocated intervals */
    uint64_t gen;             /* successful builds so far: a lane's tables know
                                 when its model changed (integrate-batch.c) */
} model;

/* Zero a model (no allocation). */
void model_init(model *m);
/* Release what model_build allocated; the model can be built again. */
void model_free(model *m);
/* Build (or rebuild, reusing the grid memory) the model from the parameters,
 * the geometry and the mesh tables t (NULL allowed unless mesh_stiffness is
 * table).  t is borrowed and must outlive the model.  SD_EINVAL names a bad
 * value; on failure m keeps its previous content. */
int model_build(model *m, const sd_params *p, const geom_pair *g, const mesh_tables *t,
                sd_err *err);

/* Coefficients at local time u inside interval iv (the interval's zones). */
void model_eval(const model *m, const model_ivl *iv, double u, model_stage *s);
/* The same for one side only: F, and k, h (kd, hd or kk, hk) of side j,
 * the same doubles as model_eval's (F alone for side < 0); the other
 * side's fields and A, B are left as they are. */
void model_eval_side(const model *m, const model_ivl *iv, double u, int side, model_stage *s);
/* Mesh phase of side j at local time u, in [0,1). */
double model_phase(const model *m, int side, double u);
/* Normalised stiffness of side j in a given zone at phase phi. */
double model_k(const model *m, int side, int zone, double phi);
/* h_j of side j in a given zone at phase phi. */
double model_h(const model *m, int side, int zone, double phi);
/* Per-pair data of side j in a given zone at phase phi. */
void model_pairs_at(const model *m, int side, int zone, double phi, model_pairs *out);
/* lambda-bar of the impact law for stiffness k and approach velocity v. */
double model_lambda(const model *m, double k, double v);
/* The same for a restitution e of one episode (restitution_law viscous). */
double model_lambda_e(const model *m, double e, double k, double v);
/* Restitution of the linear spring-dashpot h (k d + c d') with the model's
 * damping c = c_xi xi and mass 1 (MODEL.md 6.4, restitution_law viscous):
 * zeta = c sqrt(h/k)/2, e = exp(-pi zeta/sqrt(1 - zeta^2)); 0 (no rebound,
 * a capture) when zeta >= 1 or e < MODEL_E_MIN. */
double model_visc_restitution(const model *m, double k, double h);
#define MODEL_E_MIN 0.01      /* smallest restitution the registry accepts */
/* The interval index containing local time u (binary search). */
int model_find_ivl(const model *m, double u);
/* RK4's stability limit on the linear mesh (MODEL.md 7): the largest
 * |lambda| of x'' + c x' + hk x = 0 over both sides' phases (hk sampled in
 * each zone), and the fewest steps per forcing period that keep
 * h |lambda| below RK4_STABLE, where the stability region of RK4 ends on
 * the negative real axis (2.785; 2.828 on the imaginary one).  Impact
 * episodes stiffen beyond this (k n d^(n-1) grows with d). */
#define RK4_STABLE 2.785
double model_lambda_max(const model *m);
int model_rk4_steps_min(const model *m);

/* Name of a mode-independent setting, for headers: "rk4" etc. */
const char *model_method_name(int method);

#endif /* SD_MODEL_H */
