/*
 * geometry.h - involute geometry of a standard spur pair (MODEL.md section 1):
 * radii, line of action, meshing positions Mi A P C Mo, contact ratio, the
 * position parameter zeta = s/pb, the back-side phase offset, and the cycle
 * timing law.  Index 0 is the pinion (driver), 1 the gear.  Lengths in m,
 * angles in rad.  Contact positions s are measured along the line of action
 * from the pinion tangency point N1.
 */
#ifndef SD_GEOMETRY_H
#define SD_GEOMETRY_H

#include "sd.h"
#include "params.h"

enum { GEOM_MI, GEOM_A, GEOM_P, GEOM_C, GEOM_MO, GEOM_NPOS };

typedef struct geom_pair {
    int z[2];                 /* tooth numbers */
    double m;                 /* module, m */
    double alpha0;            /* pressure angle, rad */
    double ha, cs;            /* addendum and clearance coefficients ha*, c* */
    double rho_star;          /* rack tip radius / m */
    double r[2], rb[2];       /* pitch and base radii, m */
    double ra[2], rf[2];      /* addendum and root radii, m */
    double a;                 /* centre distance, m */
    double pb;                /* base pitch, m */
    double N1N2;              /* line of action between tangency points, m */
    double alpha2[2];         /* half tooth angle at the base circle, rad */
    double s[GEOM_NPOS];      /* meshing positions Mi A P C Mo along the LOA, m */
    double eps_m;             /* contact ratio */
    double dphi_k;            /* back-side phase offset Delta phi_k (derived) */
    int root_above_base[2];   /* 1 when r_f >= r_b (section 2.3 is omitted) */
} geom_pair;

/* Compute the geometry of the pair in p; refuse impossible or unsupported
 * pairs (interference/undercut, pointed teeth, contact ratio outside (1,2))
 * with SD_EGEOM naming the failed check.  g is filled only on success. */
int geom_compute(const sd_params *p, geom_pair *g, sd_err *err);

extern const char *const geom_pos_names[GEOM_NPOS];   /* "Mi" "A" "P" "C" "Mo" */

/* zeta = s/pb. */
double geom_zeta(const geom_pair *g, double s);
/* Mesh phase phi = (s - s_Mi)/pb mod 1 in [0,1). */
double geom_phase(const geom_pair *g, double s);
/* Contact radius on gear l at LOA position s. */
double geom_contact_radius(const geom_pair *g, int l, double s);
/* Pressure angle at the contact radius on gear l. */
double geom_pressure_angle(const geom_pair *g, int l, double s);
/* Load angle alpha1 of section 2 on gear l: s_l/rb_l - alpha2_l. */
double geom_alpha1(const geom_pair *g, int l, double s);
/* Profile radius of curvature (friction arm) on gear l: s or N1N2 - s. */
double geom_rho(const geom_pair *g, int l, double s);

/* Mesh period T = 60/(n_p z_p), s, at pinion speed n (r/min). */
double geom_mesh_period(const geom_pair *g, double n_rpm);

#endif /* SD_GEOMETRY_H */
