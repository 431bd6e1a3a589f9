/* friction.c - Xu et al. friction, kinematics and factors (see friction.h). */
#include <config.h>
#include "friction.h"

#include <math.h>
#include <string.h>
#include "operating.h"
#include "stiffness.h"

const double fric_xu_b[9] = {
    -8.916465, 1.03303, 1.036077, -0.354068, 2.812084,
    -0.100601, 0.752755, -0.390958, 0.620305
};

double
fric_estar(double E1, double nu1, double E2, double nu2)
{
    return 1.0 / ((1.0 - nu1 * nu1) / E1 + (1.0 - nu2 * nu2) / E2);
}

int
fric_op_init(fric_op *op, const sd_params *p, const geom_pair *g, sd_err *err)
{
    memset(op, 0, sizeof *op);
    if (!(p->speed > 0.0))
        return sd_err_set(err, SD_EINVAL, "speed must be positive, got %g r/min", p->speed);
    if (!(p->power > 0.0))
        return sd_err_set(err, SD_EINVAL, "power must be positive, got %g W", p->power);
    if (!(p->viscosity > 0.0))
        return sd_err_set(err, SD_EINVAL, "viscosity must be positive, got %g Pa s",
                          p->viscosity);
    if (!(p->roughness > 0.0))
        return sd_err_set(err, SD_EINVAL, "roughness must be positive, got %g m",
                          p->roughness);
    double I[2];
    stiff_inertia(p, g, I);
    if (!(I[0] > 0.0 && I[1] > 0.0))
        return sd_err_set(err, SD_EINVAL, "inertias must be positive (I1 %g, I2 %g kg m^2)",
                          I[0], I[1]);
    if (!(p->E1 > 0.0 && p->E2 > 0.0 && p->face1 > 0.0 && p->face2 > 0.0))
        return sd_err_set(err, SD_EINVAL, "moduli and face widths must be positive");
    op->g = *g;
    op->on = p->friction == SD_ON;
    op->speed = p->speed;
    op->power = p->power;
    op->Omega[0] = 2.0 * M_PI * p->speed / 60.0;
    op->Omega[1] = op->Omega[0] * g->z[0] / g->z[1];
    /* The load of the given torque, or as it always was (P/(Omega rb), in
     * that order: the same doubles as before torque existed). */
    op->F = p->torque_mode == SD_TORQUE_VALUE ? p->torque / g->rb[0]
                                               : p->power / (op->Omega[0] * g->rb[0]);
    op->Estar = fric_estar(p->E1, p->nu1, p->E2, p->nu2);
    op->Bc = p->face1 < p->face2 ? p->face1 : p->face2;
    op->nu0 = p->viscosity;
    op->S = p->roughness;
    op->I[0] = I[0];
    op->I[1] = I[1];
    op->m_e = stiff_m_e(g, I[0], I[1]);
    return SD_OK;
}

double
fric_xu(double Ph_GPa, double SR, double Ve, double nu0_cP, double R, double S_um)
{
    const double *b = fric_xu_b;
    double a = fabs(SR);
    if (a == 0.0 || Ph_GPa <= 0.0)
        return 0.0;
    double lg = log10(nu0_cP);
    double f = b[0] + b[3] * a * Ph_GPa * lg + b[4] * exp(-a * Ph_GPa * lg)
               + b[8] * exp(S_um);
    return exp(f) * pow(Ph_GPa, b[1]) * pow(a, b[2]) * pow(Ve, b[5]) * pow(nu0_cP, b[6])
           * pow(R, b[7]);
}

double
fric_lambda(const geom_pair *g, double I1, double I2, double s)
{
    double m_e = stiff_m_e(g, I1, I2);
    return m_e * (g->rb[0] * geom_rho(g, 0, s) / I1 + g->rb[1] * geom_rho(g, 1, s) / I2);
}

double
fric_sigma(const geom_pair *g, double s)
{
    double d = s - g->s[GEOM_P];
    return d > 0.0 ? 1.0 : d < 0.0 ? -1.0 : 0.0;
}

int
fric_eval(const fric_op *op, int side, double s, double L, fric_point *out, sd_err *err)
{
    const geom_pair *g = &op->g;
    memset(out, 0, sizeof *out);
    if (!(s > 0.0 && s < g->N1N2))
        return sd_err_set(err, SD_EINVAL,
                          "contact position %.6g mm is off the line of action (0, %.6g mm)",
                          s * 1e3, g->N1N2 * 1e3);
    if (!(L >= 0.0 && L <= 1.0 + 1e-12))
        return sd_err_set(err, SD_EINVAL, "load share %g outside [0, 1]", L);
    out->s = s;
    out->L = L;
    for (int l = 0; l < 2; l++) {
        out->rho[l] = geom_rho(g, l, s);
        out->u[l] = op->Omega[l] * out->rho[l];
    }
    out->SR = 2.0 * (out->u[0] - out->u[1]) / (out->u[0] + out->u[1]);
    out->Ve = 0.5 * (out->u[0] + out->u[1]);
    out->R = out->rho[0] * out->rho[1] / (out->rho[0] + out->rho[1]);
    out->w = L * op->F / op->Bc;
    out->Ph = sqrt(out->w * op->Estar / (M_PI * out->R));
    out->sigma = fric_sigma(g, s);
    out->Lambda = op->m_e * (g->rb[0] * out->rho[0] / op->I[0]
                             + g->rb[1] * out->rho[1] / op->I[1]);
    out->mu = op->on ? fric_xu(out->Ph * 1e-9, out->SR, out->Ve, op->nu0 * 1e3, out->R,
                               op->S * 1e6)
                     : 0.0;
    double sgn = side == STIFF_BACK ? -1.0 : 1.0;
    out->factor = 1.0 + sgn * out->mu * out->sigma * out->Lambda;
    return SD_OK;
}
