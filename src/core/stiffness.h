/*
 * stiffness.h - mesh stiffness by the potential-energy method (MODEL.md 2).
 *
 * A stiff_model is built once from the parameters and the geometry.  It
 * holds the material data, the Hertz stiffness, the Sainsot coefficients,
 * the root-to-base section and a Gauss-Legendre table, so that evaluating
 * a contact position allocates nothing.  With the default Gauss-Legendre
 * quadrature every evaluation function only reads the model and may be
 * called from several threads at once; the adaptive cross-check
 * (STIFF_QUAD_QAG) shares one GSL workspace and must not be.
 *
 * Positions s are measured along the line of action from N1 (as in
 * geometry.h).  Compliances are in m/N, stiffnesses in N/m.  Gear index 0
 * is the pinion, 1 the gear.  Pair 1 is the incoming pair (i), pair 2 the
 * older one (i-1), which exists only in the double-tooth zone.
 */
#ifndef SD_STIFFNESS_H
#define SD_STIFFNESS_H

#include <gsl/gsl_integration.h>
#include "sd.h"
#include "params.h"
#include "geometry.h"

enum { STIFF_DRIVE = 0, STIFF_BACK = 1 };       /* mesh sides */
enum { STIFF_QUAD_GL = 0, STIFF_QUAD_QAG = 1 };  /* quadrature of 2.1 */

/* Gauss-Legendre nodes for the integrals of 2.1 (MODEL.md: 40 to 80 nodes;
 * the unit test checks 64 against adaptive Gauss-Kronrod to 1e-10). */
#define STIFF_GL_NODES 64

typedef struct stiff_model {
    geom_pair g;              /* copy of the geometry the model was built on */
    double E[2];              /* Young's moduli, Pa */
    double nu[2];             /* Poisson's ratios */
    double B[2];              /* face widths (the tooth width L of 2.1), m */
    double Bc;                /* contact width min(B1, B2), m */
    double kh;                /* Hertz contact stiffness (2.4), N/m */
    double theta_f[2];        /* root half angle theta_f of 2.5, rad */
    double h_f[2];            /* r_f / r_int of 2.5 */
    double Ls[2], Ms[2], Ps[2], Qs[2];  /* Sainsot L*, M*, P*, Q* per gear */
    double hb[2];             /* root-to-base section half thickness (2.3), m */
    double hr[2];             /* root-to-base section length (2.3), m; 0 when rf >= rb */
    double alpha_up[2];       /* upper limit of 2.1: alpha2, or alpha3 when rf >= rb, rad */
    double kappa;             /* adjacent-tooth coupling of 2.7 */
    int quad;                 /* STIFF_QUAD_GL (default) or STIFF_QUAD_QAG */
    gsl_integration_glfixed_table *gl;  /* owned: Gauss-Legendre table */
    gsl_integration_workspace *ws;      /* owned: adaptive workspace (QAG only) */
} stiff_model;

/* One gear's tooth at a contact position: compliances in m/N. */
typedef struct stiff_tooth {
    double alpha1;            /* load angle s_l/rb_l - alpha2_l, rad */
    double cb, cs, ca;        /* bending, shear, axial of the involute part (2.1) */
    double cb_r, cs_r, ca_r;  /* the same for the root-to-base section (2.3) */
    double cf;                /* fillet-foundation, Sainsot (2.5) */
} stiff_tooth;

/* The stiffness breakdown of one tooth pair at position s (N/m).  kb, ks
 * and ka include the root-to-base section. */
typedef struct stiff_comp {
    double s;                 /* contact position, m */
    double alpha1[2];         /* load angles, rad */
    double kh;                /* Hertz */
    double kb[2], ks[2], ka[2], kf[2];  /* per gear: bending, shear, axial, foundation */
    double kb_r[2], ks_r[2], ka_r[2];   /* the root-to-base part alone (inf when absent) */
    double c_pair;            /* single-pair compliance c_pair(s), m/N */
    double k_pair;            /* 1/c_pair, N/m */
} stiff_comp;

/* The mesh stiffness at one phase of one side. */
typedef struct stiff_mesh {
    int side;                 /* STIFF_DRIVE or STIFF_BACK */
    int zone;                 /* PC_DOUBLE (0) or PC_SINGLE (1) of pcurve.h */
    int npairs;               /* 2 in the double zone, 1 in the single zone */
    double phi;               /* phase of that side, [0,1] */
    double s[2];              /* positions of pair 1 and 2 (s[1] = 0 when absent), m */
    double c11, c22, c12;     /* compliance matrix of 2.7 with the model's kappa, m/N */
    double cf1[2], cf2[2];    /* foundation compliances of pair 1 and 2 per gear, m/N */
    double kp[2];             /* single-pair stiffnesses 1/c11, 1/c22 (0 when absent), N/m */
    double k_unc;             /* total stiffness without coupling (2.6), N/m */
    double k_cpl;             /* total stiffness with the model's kappa (2.7), N/m */
    double L_stiff[2];        /* stiffness-based load sharing kp_c / sum kp */
    double L_cpl[2];          /* coupled load sharing of 2.7 */
} stiff_mesh;

/* Build a model from p (materials, widths, hub_ratio, coupling) and g.
 * Fails with SD_EINVAL on unusable values, SD_ENOMEM on allocation; on
 * failure m holds nothing that needs freeing. */
int stiff_init(stiff_model *m, const sd_params *p, const geom_pair *g, sd_err *err);
/* Release the model's tables (safe on a zeroed or freed model). */
void stiff_free(stiff_model *m);

/* Positions of the pairs at phase phi of a side in the given zone:
 * drive s1 = s_Mi + phi pb, s2 = s1 + pb; back s1 = s_Mo - phi pb,
 * s2 = s1 - pb (MODEL.md 6.3).  Returns the number of pairs (2 or 1). */
int stiff_positions(const geom_pair *g, int side, double phi, int zone, double s[2]);

/* One tooth of gear l at contact position s (0 < s_l < N1N2 needed). */
int stiff_tooth_eval(const stiff_model *m, int l, double s, stiff_tooth *out, sd_err *err);
/* The pair at position s: all components and c_pair (2.6). */
int stiff_components(const stiff_model *m, double s, stiff_comp *out, sd_err *err);
/* Single-pair stiffness k_pair(s) = 1/c_pair(s). */
int stiff_pair(const stiff_model *m, double s, double *k, sd_err *err);
/* The mesh at phase phi of a side in a zone: both pairs, coupled and not. */
int stiff_mesh_at(const stiff_model *m, int side, double phi, int zone, stiff_mesh *out,
                  sd_err *err);
/* Mean of the total stiffness over one period of a side, INT_0^1 k dphi,
 * by Gauss-Legendre on each zone; kappa < 0 means the model's kappa. */
int stiff_mean(const stiff_model *m, int side, double kappa, double *mean, sd_err *err);

/* Double-zone total stiffness and coupled load share of pair 1 from the
 * compliance matrix (2.7): k = (c11 + c22 - 2 c12)/(c11 c22 - c12^2). */
double stiff_double_k(double c11, double c22, double c12);
double stiff_double_L1(double c11, double c22, double c12);

/* The polar inertias the model uses, kg m^2 (MODEL.md 5.2): I1, I2 as given
 * (inertia given), or those of solid blanks (inertia solid): discs of the
 * pitch radius r and face width B with the bore r_int = hub_ratio r_f,
 * I = pi rho B (r^4 - r_int^4)/2. */
void stiff_inertia(const sd_params *p, const geom_pair *g, double I[2]);
/* Equivalent mass m_e = 1/(rb_p^2/I_p + rb_g^2/I_g), kg (MODEL.md 5.2). */
double stiff_m_e(const geom_pair *g, double I1, double I2);

#endif /* SD_STIFFNESS_H */
