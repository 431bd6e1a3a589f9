/* impact.c - energy-method, integrated and impulse-method impacts (see impact.h). */
#include <config.h>
#include "impact.h"

#include <math.h>
#include <string.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_sf_gamma.h>

/* ===== Damping laws ===== */

double
imp_lambda_ratio(int law, double e)
{
    switch (law) {
    case SD_DL_PAPER: return 1.5 * (1.0 - e * e) / e;
    case SD_DL_HC: return 1.5 * (1.0 - e);
    case SD_DL_LN: return 0.75 * (1.0 - e * e);
    case SD_DL_FLORES: return 1.6 * (1.0 - e) / e;
    case SD_DL_HUGUO: return 1.5 * (1.0 - e) / e;
    default: return NAN;
    }
}

const char *
imp_law_name(int law)
{
    switch (law) {
    case SD_DL_PAPER: return "paper";
    case SD_DL_HC: return "hc";
    case SD_DL_LN: return "ln";
    case SD_DL_FLORES: return "flores";
    case SD_DL_HUGUO: return "huguo";
    default: return "unknown";
    }
}

static int
check_kev(double k, double e, double v, sd_err *err)
{
    if (!(v > 0.0) || !isfinite(v))
        return sd_err_set(err, SD_EINVAL, "impact velocity must be positive, got %g m/s", v);
    if (!(k > 0.0) || !isfinite(k))
        return sd_err_set(err, SD_EINVAL, "contact stiffness must be positive, got %g N/m", k);
    if (!(e > 0.0 && e <= 1.0))
        return sd_err_set(err, SD_EINVAL, "restitution must be in (0, 1], got %g", e);
    return SD_OK;
}

int
imp_lambda(int law, double k, double e, double v, double *lambda, sd_err *err)
{
    int st = check_kev(k, e, v, err);
    if (st != SD_OK)
        return st;
    double r = imp_lambda_ratio(law, e);
    if (isnan(r))
        return sd_err_set(err, SD_EINVAL, "unknown damping law %d", law);
    *lambda = r * k / v;
    return SD_OK;
}

double
imp_I(double n)
{
    double m = n + 1.0;
    return gsl_sf_beta(1.0 / m, 0.5) / m;
}

double
imp_impulse_ct(void)
{
    return 2.0 * imp_I(1.5) * pow(1.25, 0.4);
}

void
imp_spec_from_params(imp_spec *s, const sd_params *p, double m_e, double k)
{
    memset(s, 0, sizeof *s);
    s->m_e = m_e;
    s->k = k;
    s->n = p->contact_index;
    s->e = p->restitution;
    s->law = p->damping_law;
}

static int
check_spec(const imp_spec *s, double v, sd_err *err)
{
    int st = check_kev(s->k, s->e, v, err);
    if (st != SD_OK)
        return st;
    if (!(s->m_e > 0.0) || !isfinite(s->m_e))
        return sd_err_set(err, SD_EINVAL, "equivalent mass must be positive, got %g kg",
                          s->m_e);
    if (!(s->n > 0.0) || !isfinite(s->n))
        return sd_err_set(err, SD_EINVAL, "contact index must be positive, got %g", s->n);
    if (!(s->delta_minus >= 0.0))
        return sd_err_set(err, SD_EINVAL, "preload deformation must be >= 0, got %g m",
                          s->delta_minus);
    return SD_OK;
}

/* ===== Energy method (5.3, 5.4) ===== */

int
imp_energy(const imp_spec *s, double v, imp_result *out, sd_err *err)
{
    int st = check_spec(s, v, err);
    if (st != SD_OK)
        return st;
    double n = s->n, k = s->k, m = s->m_e;
    double lambda;
    st = imp_lambda(s->law, k, s->e, v, &lambda, err);
    if (st != SD_OK)
        return st;
    /* Compression: elastic in MODEL.md's reading; k + lambda 2v/3 when the
     * damping is kept in compression too (the Hu-Guo derivation). */
    double kc = k + (s->damped_compression ? lambda * 2.0 * v / 3.0 : 0.0);
    memset(out, 0, sizeof *out);
    out->v = v;
    out->lambda = lambda;
    out->Delta = pow((n + 1.0) * m * v * v / (2.0 * kc), 1.0 / (n + 1.0));
    out->delta_max = out->Delta + s->delta_minus;
    out->F_max = k * pow(out->delta_max, n);
    /* Recovery: (1/2) m v+^2 = (k - lambda 2 v+/3) W, a quadratic in v+,
     * solved in the cancellation-free form 2kW/(b + sqrt(b^2 + 2 m k W)). */
    double W = (pow(out->delta_max, n + 1.0) - pow(s->delta_minus, n + 1.0)) / (n + 1.0);
    double b = 2.0 * lambda * W / 3.0;
    out->v_plus = 2.0 * k * W / (b + sqrt(b * b + 2.0 * m * k * W));
    out->e_closed = out->v_plus / v;
    out->T_imp = 1.5 * out->Delta / v + 1.5 * out->Delta / (s->e * v);
    out->T_el = 2.0 * imp_I(n) * out->Delta / v;
    return SD_OK;
}

/* ===== Impulse method (5.5) ===== */

int
imp_impulse(double m_e, double K, double v, imp_impulse_result *out, sd_err *err)
{
    int st = check_kev(K, 1.0, v, err);
    if (st != SD_OK)
        return st;
    if (!(m_e > 0.0) || !isfinite(m_e))
        return sd_err_set(err, SD_EINVAL, "equivalent mass must be positive, got %g kg", m_e);
    out->v = v;
    out->delta_max = pow(1.25 * m_e * v * v / K, 0.4);
    out->F_max = pow(K, 0.4) * pow(1.25 * m_e * v * v, 0.6);
    out->t_imp = imp_impulse_ct() * pow(m_e / K, 0.4) * pow(v, -0.2);
    return SD_OK;
}

/* ===== Direct integration ===== */

/* Scaled contact ODE: x = d/d0 with d0 the elastic maximum
 * [(n+1) m v^2/(2k)]^(1/(n+1)), time in units of d0/v, so x(0) = 0,
 * x'(0) = 1 and x'' = -((n+1)/2) max(x,0)^n (1 + beta x'), beta = lambda v/k.
 * The force is zero for x < 0, so the velocity is frozen after separation. */
typedef struct ode_arg {
    double n;                 /* contact index */
    double beta;              /* lambda v / k */
} ode_arg;

static int
ode_rhs(double t, const double y[], double f[], void *vp)
{
    const ode_arg *a = vp;
    (void)t;
    double xn = y[0] > 0.0 ? pow(y[0], a->n) : 0.0;
    f[0] = y[1];
    f[1] = -0.5 * (a->n + 1.0) * xn * (1.0 + a->beta * y[1]);
    return GSL_SUCCESS;
}

/* Cubic Hermite value at fraction th of a step of length h. */
static double
hermite(double x0, double v0, double x1, double v1, double h, double th)
{
    double t2 = th * th, t3 = t2 * th;
    return (2 * t3 - 3 * t2 + 1) * x0 + (t3 - 2 * t2 + th) * h * v0
           + (-2 * t3 + 3 * t2) * x1 + (t3 - t2) * h * v1;
}

/* Integrator settings: rk8pd with 1e-13 absolute and relative error per
 * step on O(1) scaled variables, and steps capped at 1e-3 of the scaled
 * time (the contact lasts 2 I(n) ~ 3) so that the sampled force maximum is
 * within ~1e-6 of the true one. */
#define ODE_TOL 1e-13
#define ODE_HMAX 1e-3
#define ODE_MAXSTEPS 10000000

int
imp_integrate(const imp_spec *s, double v, imp_ode_result *out, sd_err *err)
{
    int st = check_spec(s, v, err);
    if (st != SD_OK)
        return st;
    if (s->delta_minus != 0.0)
        return sd_err_set(err, SD_EINVAL, "the integrated contact law takes no preload");
    double lambda;
    st = imp_lambda(s->law, s->k, s->e, v, &lambda, err);
    if (st != SD_OK)
        return st;
    double n = s->n, k = s->k;
    double d0 = pow((n + 1.0) * s->m_e * v * v / (2.0 * k), 1.0 / (n + 1.0));
    ode_arg a = {n, lambda * v / k};
    gsl_odeiv2_system sys = {ode_rhs, NULL, 2, &a};
    gsl_odeiv2_step *step = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, 2);
    gsl_odeiv2_control *con = gsl_odeiv2_control_y_new(ODE_TOL, ODE_TOL);
    gsl_odeiv2_evolve *ev = gsl_odeiv2_evolve_alloc(2);
    if (step == NULL || con == NULL || ev == NULL) {
        st = sd_err_set(err, SD_ENOMEM, "out of memory for the contact integrator");
        goto done;
    }

    double y[2] = {0.0, 1.0}, t = 0.0, h = 1e-4;
    double xmax = 0.0, fmax = 0.0, drift = 0.0, tend = 0.0;
    size_t nsteps = 0;
    memset(out, 0, sizeof *out);
    for (;;) {
        double yp[2] = {y[0], y[1]}, tp = t;
        if (h > ODE_HMAX)
            h = ODE_HMAX;
        st = gsl_odeiv2_evolve_apply(ev, con, step, &sys, &t, 1e6, &h, y);
        if (st != GSL_SUCCESS) {
            st = sd_err_set(err, SD_ENOCONV, "contact integration failed: %s",
                            gsl_strerror(st));
            goto done;
        }
        if (++nsteps > ODE_MAXSTEPS) {
            st = sd_err_set(err, SD_EMAXITER, "contact integration did not separate "
                            "within %d steps", ODE_MAXSTEPS);
            goto done;
        }
        double xp = y[0] > 0.0 ? y[0] : 0.0;
        double E = 0.5 * y[1] * y[1] + 0.5 * pow(xp, n + 1.0);
        if (fabs(2.0 * E - 1.0) > drift)
            drift = fabs(2.0 * E - 1.0);
        double F = pow(xp, n) * (1.0 + a.beta * y[1]);
        if (F > fmax)
            fmax = F;
        if (y[0] > xmax)
            xmax = y[0];
        if (yp[1] > 0.0 && y[1] <= 0.0) {
            /* The maximum lies inside this step: refine it on the Hermite
             * cubic at the zero of the linearly interpolated velocity. */
            double th = yp[1] / (yp[1] - y[1]);
            double xm = hermite(yp[0], yp[1], y[0], y[1], t - tp, th);
            if (xm > xmax)
                xmax = xm;
            double Fm = pow(xm, n);
            if (Fm > fmax)
                fmax = Fm;
        }
        if (y[0] < 0.0 && y[1] < 0.0) {
            /* Separated: with no force beyond x = 0 the motion is uniform,
             * so the crossing time follows from the end state exactly. */
            tend = t - y[0] / y[1];
            break;
        }
    }
    out->v = v;
    out->lambda = lambda;
    out->v_plus = -y[1] * v;
    out->e_real = -y[1];
    out->delta_max = xmax * d0;
    out->F_max = fmax * k * pow(d0, n);
    out->duration = tend * d0 / v;
    out->energy_drift = drift;
    out->steps = nsteps;
    st = SD_OK;
done:
    if (ev != NULL)
        gsl_odeiv2_evolve_free(ev);
    if (con != NULL)
        gsl_odeiv2_control_free(con);
    if (step != NULL)
        gsl_odeiv2_step_free(step);
    return st;
}

/* ===== Dimensionless helpers (6.4) ===== */

double
imp_bar_lambda(int law, double kbar, double e, double vbar)
{
    if (!(kbar > 0.0) || !(e > 0.0 && e <= 1.0))
        return 0.0;
    double r = imp_lambda_ratio(law, e);
    if (isnan(r))
        return 0.0;
    return r * kbar / (vbar > 1e-9 ? vbar : 1e-9);
}

double
imp_bar_fmax(double kbar, double vbar, double n)
{
    return kbar * pow((n + 1.0) * vbar * vbar / (2.0 * kbar), n / (n + 1.0));
}

double
imp_bar_flin(double kbar, double vbar)
{
    return vbar * sqrt(kbar);
}

int
imp_bar_rule5(double kbar, double vbar, double n)
{
    return imp_bar_fmax(kbar, vbar, n) < imp_bar_flin(kbar, vbar);
}
