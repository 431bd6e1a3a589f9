/*
 * friction.h - time-varying tooth friction (MODEL.md 4, 6.2).
 *
 * The friction coefficient is the 9-constant formula of Xu, Kahraman,
 * Anderson & Maddock (J. Mech. Des. 129 (2007) 58) evaluated once at a
 * dimensional operating point (pinion speed and power, MODEL.md 4.2), from
 * the contact kinematics of 4.1.  Sliding sign and friction arms follow 4.3;
 * the arm factor Lambda and the per-pair factor 1 +- mu sigma Lambda of
 * h(phi) follow 4.4 and 6.2 (plus on the drive side, minus on the back
 * side).  SI units throughout, except inside fric_xu, which takes the
 * formula's own units.
 */
#ifndef SD_FRICTION_H
#define SD_FRICTION_H

#include "sd.h"
#include "params.h"
#include "geometry.h"

/* The constants b1 .. b9 of Xu et al. (index 0 is b1). */
extern const double fric_xu_b[9];

/* The operating point and lubricant of the friction tables. */
typedef struct fric_op {
    geom_pair g;              /* copy of the geometry */
    int on;                   /* SD_ON: Xu's law; SD_OFF: mu = 0 */
    double speed;             /* pinion speed n_p, r/min */
    double power;             /* transmitted power, W */
    double Omega[2];          /* angular speeds of pinion and gear, rad/s */
    double F;                 /* total normal load W/(Omega_p rb_p), N */
    double Estar;             /* 1/sum (1 - nu^2)/E, Pa */
    double Bc;                /* contact width min(B1, B2), m */
    double nu0;               /* inlet dynamic viscosity, Pa s */
    double S;                 /* composite RMS roughness, m */
    double I[2];              /* polar inertias, kg m^2 (for Lambda) */
    double m_e;               /* equivalent mass, kg */
} fric_op;

/* Friction quantities of one pair at one contact position. */
typedef struct fric_point {
    double s;                 /* contact position along the LOA, m */
    double L;                 /* load share of the pair */
    double rho[2];            /* profile radii = friction arms S_p, S_g, m */
    double u[2];              /* surface (rolling) speeds, m/s */
    double SR;                /* slide-to-roll ratio 2(u_p - u_g)/(u_p + u_g) */
    double Ve;                /* entrainment velocity (u_p + u_g)/2, m/s */
    double R;                 /* effective radius of curvature, m */
    double w;                 /* load per unit face width, N/m */
    double Ph;                /* maximum Hertz pressure, Pa */
    double mu;                /* friction coefficient (0 with friction off) */
    double sigma;             /* sliding sign sgn(s - s_P): -1, 0 or +1 */
    double Lambda;            /* arm factor m_e (rb_p rho_p/I_p + rb_g rho_g/I_g) */
    double factor;            /* 1 + mu sigma Lambda (drive), 1 - mu sigma Lambda (back) */
} fric_point;

/* Set up the operating point from p (speed, power, viscosity, roughness,
 * friction, materials, widths, inertias).  SD_EINVAL on a non-positive
 * speed, power, viscosity, roughness or inertia. */
int fric_op_init(fric_op *op, const sd_params *p, const geom_pair *g, sd_err *err);

/* Evaluate pair quantities at position s carrying the load share L, on side
 * STIFF_DRIVE (0) or STIFF_BACK (1).  SD_EINVAL when s is off the line of
 * action or L is outside [0, 1]. */
int fric_eval(const fric_op *op, int side, double s, double L, fric_point *out, sd_err *err);

/* Xu's formula in its own units: Ph in GPa, SR dimensionless, Ve in m/s,
 * nu0 in cP (mPa s), R in m, S in um.  Returns 0 when SR or Ph is 0. */
double fric_xu(double Ph_GPa, double SR, double Ve, double nu0_cP, double R, double S_um);

/* The arm factor Lambda at position s (MODEL.md 4.4); tan(alpha0) whenever
 * I_p/rb_p = I_g/rb_g. */
double fric_lambda(const geom_pair *g, double I1, double I2, double s);

/* Sliding sign sgn(s - s_P). */
double fric_sigma(const geom_pair *g, double s);

/* Effective modulus E* = 1/[(1 - nu1^2)/E1 + (1 - nu2^2)/E2], Pa. */
double fric_estar(double E1, double nu1, double E2, double nu2);

#endif /* SD_FRICTION_H */
