/*
 * mesh.h - the mesh tables: everything the equation of motion reads from
 * the gear pair, as functions of the mesh phase (MODEL.md 2, 3, 4, 6.3, 6.5).
 *
 * Two pipeline stages fill one mesh_tables:
 *   mesh_build_stiffness  (stage SD_ST_MESH)    k tables, k_av, m_e
 *   mesh_build_contact    (stage SD_ST_CONTACT) L, friction factors, h
 * Drive-side curves are over the drive phase phi_d in [0,1) (phi_d = 0 at
 * meshing-in of pair i); back-side curves over the back phase phi_k in
 * [0,1), looked up at phi_k = frac(phi_d + g->dphi_k).  Pair index 1 is the
 * incoming pair (i), 2 the older pair (i-1); pair 2 exists only in the double
 * zone (its curves are 0 in the single zone).  Dimensional: k in N/m.
 * All pcurves are owned by the mesh_tables; mesh_tables_free releases them.
 */
#ifndef SD_MESH_H
#define SD_MESH_H

#include "sd.h"
#include "params.h"
#include "geometry.h"
#include "pcurve.h"
#include "stiffness.h"
#include "friction.h"

typedef struct mesh_side {
    pcurve k;                 /* total mesh stiffness k_j(phi), N/m */
    pcurve kp1, kp2;          /* single-pair stiffness of pair 1 and 2 at their positions, N/m */
    pcurve L1, L2;            /* load sharing ratios */
    pcurve mu1, mu2;          /* friction coefficients (0 with friction off) */
    pcurve sig1, sig2;        /* sliding signs sigma_jc (+-1, 0 at the pitch point) */
    pcurve f1, f2;            /* per-pair friction factors 1 + s_j mu sigma Lambda */
    pcurve h;                 /* h_j = L1 f1 + L2 f2 */
} mesh_side;

typedef struct mesh_tables {
    int have_stiffness;       /* 1 after mesh_build_stiffness */
    int have_contact;         /* 1 after mesh_build_contact */
    double m_e;               /* equivalent mass, kg */
    double k_av;              /* mean drive-side stiffness over a period, N/m */
    double omega_n;           /* sqrt(k_av/m_e), rad/s */
    double Lambda;            /* friction arm factor (tan alpha0 for the reference pair) */
    mesh_side drive;          /* over phi_d */
    mesh_side back;           /* over phi_k */
} mesh_tables;

/* Zero a mesh_tables (no allocation). */
void mesh_tables_init(mesh_tables *t);
void mesh_tables_free(mesh_tables *t);

/* Both builders size their curves by p->table_size and leave t untouched
 * on failure (the new curves are built aside and swapped in at the end).
 * mesh_build_stiffness fills k, kp1, kp2 of both sides (k with kappa =
 * coupling), k_av (Gauss-Legendre on each zone of the exact k_d, not a
 * sample mean), m_e and omega_n.  mesh_build_contact fills L1, L2, mu1, mu2,
 * sig1, sig2, f1, f2, h of both sides and Lambda (its value at the pitch
 * point; the factor tables use the position-dependent Lambda_c of 4.4). */
int mesh_build_stiffness(const sd_params *p, const geom_pair *g, mesh_tables *t, sd_err *err);
int mesh_build_contact(const sd_params *p, const geom_pair *g, mesh_tables *t, sd_err *err);

/* ===== Point evaluation (the data behind the tables; for the UI) ===== */

enum { MESH_DRIVE = STIFF_DRIVE, MESH_BACK = STIFF_BACK };   /* sides */

/* mesh_eval flags. */
#define MESH_EVAL_COMPONENTS 1u   /* also fill comp[] (component breakdown per pair) */

/* Every mesh quantity at one phase of one side, in one zone. */
typedef struct mesh_point {
    int side;                 /* MESH_DRIVE or MESH_BACK */
    int zone;                 /* PC_DOUBLE or PC_SINGLE */
    int npairs;               /* 2 in the double zone, 1 in the single zone */
    double phi;               /* phase of that side */
    double s[2];              /* positions of pair 1 and 2 along the LOA, m (0 if absent) */
    stiff_mesh k;             /* stiffness: pairs, coupled and uncoupled totals (m != NULL) */
    stiff_comp comp[2];       /* components per pair (MESH_EVAL_COMPONENTS) */
    int law;                  /* SD_LSR_* of L[] */
    double L[2];              /* load shares of the selected law */
    double L_lin[2];          /* linear law */
    double L_stiff[2];        /* stiffness-based law (m != NULL) */
    double L_cpl[2];          /* coupled law (m != NULL) */
    fric_point fr[2];         /* friction of pair 1 and 2 with L[] (op != NULL) */
    double sigma[2];          /* sliding signs (also without op) */
    double f[2];              /* per-pair factors 1 +- mu sigma Lambda (0 if absent) */
    double h;                 /* L1 f1 + L2 f2 */
} mesh_point;

/* Evaluate at phase phi of a side in zone.  m may be NULL (no stiffness;
 * only the linear law then); op may be NULL (no friction: mu = 0, factors
 * 1).  The stiffness laws need m. */
int mesh_eval(const stiff_model *m, const fric_op *op, const geom_pair *g, int lsr,
              int side, double phi, int zone, unsigned flags, mesh_point *out, sd_err *err);

/* Phase at which pair 1 of a side passes the pitch point (the sliding sign
 * flips there): (s_P - s_Mi)/pb on the drive side, (s_Mo - s_P)/pb on the
 * back side.  The zone switches are at 0 and eps_m - 1 on both sides. */
double mesh_pitch_phase(const geom_pair *g, int side);

/* ===== What the dimensionless point means dimensionally (MODEL.md 6.1) ===== */

/* Conversions between the dimensionless parameters and the gear pair at
 * its operating point (pinion speed n_p, power P): Omega_p = 2 pi n_p/60. */
typedef struct mesh_derived {
    double m_e;               /* equivalent mass, kg (the tables', stiff_m_e) */
    double k_av;              /* mean drive-side mesh stiffness, N/m (the tables') */
    double omega_n;           /* w_n = sqrt(k_av/m_e), rad/s (the tables') */
    double torque;            /* pinion torque T_p = P/Omega_p, N m */
    double force;             /* mesh force F = T_p/rb_p, N */
    double T;                 /* mesh period 60/(n_p z_p), s */
    double w_h;               /* circular mesh frequency w_h = z_p Omega_p, rad/s */
    double omega_here;        /* omega at this speed, w_h/w_n */
    double speed_of_omega;    /* pinion speed whose omega is p->omega: omega w_n 60/(2 pi z_p),
                                 r/min */
    double C;                 /* damping meant by xi: C = 2 m_e w_n xi, N s/m */
    double C_model;           /* damping the model's term c_xi xi x' applies:
                                 c_xi m_e w_n xi, N s/m (= C with c_xi 2) */
    int have_backlash;        /* 1: backlash given (the four below; NaN otherwise) */
    double D_c;               /* half backlash D_c = backlash/2, m */
    double F_m;               /* load meant by Fm: F_m = Fm k_av D_c, N */
    double Fm_here;           /* Fm at this power: F/(k_av D_c) */
    double e_a;               /* TE amplitude meant by eps: e_a = eps D_c, m */
} mesh_derived;

/* Fill out from the parameters, their geometry and tables after
 * mesh_build_stiffness (k_av, m_e, omega_n). */
void mesh_derive(const sd_params *p, const geom_pair *g, const mesh_tables *t,
                 mesh_derived *out);

#endif /* SD_MESH_H */
