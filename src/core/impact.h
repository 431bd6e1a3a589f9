/*
 * impact.h - the tooth-impact models of MODEL.md 5 (and the dimensionless
 * helpers of 6.4).
 *
 * Contact law F = k d^n + lambda d^n d' (n = 10/9 by default), equivalent
 * mass m_e.  Three ways to look at one impact at approach velocity v:
 *   imp_energy     the equivalent-velocity work-energy closed forms (5.3,
 *                  5.4): delta_max, F_max, rebound velocity, T_imp, T_el;
 *   imp_integrate  direct integration of m_e d'' = -(k d^n + lambda d^n d')
 *                  from d = 0, d' = v until separation: the realised
 *                  restitution of a damping law (5.3 table);
 *   imp_impulse    the classical undamped Hertz sphere law, n = 3/2 (5.5).
 * All dimensional quantities in SI; k is in N/m^n, a plain SI number
 * multiplying d^n with d in m (5.1).
 */
#ifndef SD_IMPACT_H
#define SD_IMPACT_H

#include "sd.h"
#include "params.h"

/* C_t of 5.5, computed as 2 I(3/2) (5/4)^(2/5) = 3.2181 (the doc's 3.218). */
double imp_impulse_ct(void);

/* The hysteresis damping factor lambda(k, e, v) of a law SD_DL_* (5.3):
 *   paper   3k(1-e^2)/(2 e v)     hc      3k(1-e)/(2v)
 *   ln      3k(1-e^2)/(4v)        flores  8k(1-e)/(5 e v)
 *   huguo   3k(1-e)/(2 e v)
 * SD_EINVAL for k <= 0, v <= 0, e outside (0, 1] or an unknown law. */
int imp_lambda(int law, double k, double e, double v, double *lambda, sd_err *err);
/* lambda v / k: depends on the law and e only. */
double imp_lambda_ratio(int law, double e);
/* Name of a damping law ("paper", "hc", "ln", "flores", "huguo"). */
const char *imp_law_name(int law);

/* I(n) = INT_0^1 (1 - x^(n+1))^(-1/2) dx = B(1/(n+1), 1/2)/(n+1)
 * (1.54524 for n = 10/9, 1.47164 for n = 3/2). */
double imp_I(double n);

typedef struct imp_spec {
    double m_e;               /* equivalent mass, kg */
    double k;                 /* contact stiffness, N/m^n */
    double n;                 /* contact index */
    double e;                 /* nominal restitution, (0, 1] */
    int law;                  /* SD_DL_* damping law */
    double delta_minus;       /* preload deformation d-, m (0 in the impact study) */
    int damped_compression;   /* 0: elastic compression (MODEL.md 5.3 reading,
                               * default); 1: k + lambda 2v/3 in compression too */
} imp_spec;

/* Fill s with m_e, k and the parameters' contact_index, restitution and
 * damping_law; no preload, elastic compression. */
void imp_spec_from_params(imp_spec *s, const sd_params *p, double m_e, double k);

/* The closed forms of one impact. */
typedef struct imp_result {
    double v;                 /* approach velocity v-, m/s */
    double lambda;            /* damping factor of the law, N s/m^(n+1) */
    double Delta;             /* compression beyond the preload, delta_max - d-, m */
    double delta_max;         /* maximum deformation Delta + d- (paper form), m */
    double F_max;             /* k delta_max^n, N */
    double v_plus;            /* rebound velocity from the recovery work balance, m/s */
    double e_closed;          /* v_plus / v (= e for the paper law) */
    double T_imp;             /* 1.5 Delta/v + 1.5 Delta/(e v), s (5.4) */
    double T_el;              /* elastic contact time 2 I(n) Delta/v, s (5.4) */
} imp_result;

int imp_energy(const imp_spec *s, double v, imp_result *out, sd_err *err);

/* Direct integration of the contact ODE (no preload). */
typedef struct imp_ode_result {
    double v;                 /* approach velocity, m/s */
    double lambda;            /* damping factor used, N s/m^(n+1) */
    double v_plus;            /* separation velocity, m/s */
    double e_real;            /* realised restitution v_plus / v */
    double delta_max;         /* maximum deformation, m */
    double F_max;             /* largest contact force met on the steps, N */
    double duration;          /* contact time to separation, s */
    double energy_drift;      /* max |E(t)/E(0) - 1| along the path when lambda = 0 */
    size_t steps;             /* accepted integrator steps */
} imp_ode_result;

int imp_integrate(const imp_spec *s, double v, imp_ode_result *out, sd_err *err);

/* The impulse method (Hertz sphere, n = 3/2, undamped), 5.5. */
typedef struct imp_impulse_result {
    double v;                 /* approach velocity, m/s */
    double delta_max;         /* (5 m_e v^2/(4K))^(2/5), m */
    double F_max;             /* K^(2/5) (5 m_e v^2/4)^(3/5), N */
    double t_imp;             /* C_t (m_e/K)^(2/5) v^(-1/5), s */
} imp_impulse_result;

int imp_impulse(double m_e, double K, double v, imp_impulse_result *out, sd_err *err);

/* ===== Dimensionless helpers of 6.4 (m_e = 1) ===== */

/* lambda-bar of a law at k-bar, e and the entry velocity v-bar, with the
 * entry floor max(v-bar, 1e-9) of 6.4.  Returns 0 for unusable input
 * (k-bar <= 0, e outside (0, 1]). */
double imp_bar_lambda(int law, double kbar, double e, double vbar);
/* Closed-form peak F-bar_ikmax = k [(n+1) v^2/(2k)]^(n/(n+1)) (rule 5). */
double imp_bar_fmax(double kbar, double vbar, double n);
/* Peak of the no-impact linear law for the same entry, v-bar sqrt(k-bar). */
double imp_bar_flin(double kbar, double vbar);
/* Rule 5 of 6.4: 1 when F_ikmax < F_k (no back-side meshing is entered). */
int imp_bar_rule5(double kbar, double vbar, double n);

#endif /* SD_IMPACT_H */
