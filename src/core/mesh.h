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

int mesh_build_stiffness(const sd_params *p, const geom_pair *g, mesh_tables *t, sd_err *err);
int mesh_build_contact(const sd_params *p, const geom_pair *g, mesh_tables *t, sd_err *err);

#endif /* SD_MESH_H */
