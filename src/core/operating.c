/* operating.c - the operating point in the model's variables (see
 * operating.h; MODEL.md 6.7). */
#include <config.h>
#include "operating.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

double
op_torque(const sd_params *p)
{
    if (p->torque_mode == SD_TORQUE_VALUE)
        return p->torque;
    return p->power / (2.0 * M_PI * p->speed / 60.0);
}

double
op_omega_of_speed(const geom_pair *g, double omega_n, double rpm)
{
    return g->z[0] * (2.0 * M_PI * rpm / 60.0) / omega_n;
}

double
op_speed_of_omega(const geom_pair *g, double omega_n, double omega)
{
    return omega * omega_n * 60.0 / (2.0 * M_PI * g->z[0]);
}

double
op_Fm_of_torque(const geom_pair *g, double k_av, double D_c, double T)
{
    return T / g->rb[0] / (k_av * D_c);
}

double
op_torque_of_Fm(const geom_pair *g, double k_av, double D_c, double Fm)
{
    return Fm * (k_av * D_c) * g->rb[0];
}

/* v within d's range, else the reason in err. */
static int
in_range(const char *name, double v, const char *from, sd_err *err)
{
    const param_desc *d = params_lookup(name, NULL);
    if (d != NULL && isfinite(v) && v >= d->lo && v <= d->hi)
        return SD_OK;
    return sd_err_set(err, SD_EPOINT, "mapping operating: %s gives %s %.6g, outside %g..%g",
                      from, name, v, d != NULL ? d->lo : 0.0, d != NULL ? d->hi : 0.0);
}

int
op_resolve(sd_params *p, const geom_pair *g, const mesh_tables *t, sd_err *err)
{
    if (p->mapping != SD_MAP_OPERATING)
        return SD_OK;
    if (p->backlash_mode != SD_BACKLASH_VALUE || !(p->backlash > 0.0))
        return sd_err_set(err, SD_EPOINT, "mapping operating needs a backlash (it is the "
                          "length unit: Fm = F/(k_av D_c), D_c = backlash/2)");
    if (t == NULL || !(t->k_av > 0.0) || !(t->omega_n > 0.0))
        return sd_err_set(err, SD_EPOINT, "mapping operating needs the mesh tables (k_av, "
                          "w_n)");
    const double D_c = 0.5 * p->backlash;
    char from[80];
    const double omega = op_omega_of_speed(g, t->omega_n, p->speed);
    snprintf(from, sizeof from, "speed %g rpm", p->speed);
    int rc = in_range("omega", omega, from, err);
    const double T = op_torque(p);
    const double Fm = op_Fm_of_torque(g, t->k_av, D_c, T);
    snprintf(from, sizeof from, "torque %g N m", T);
    if (rc == SD_OK)
        rc = in_range("Fm", Fm, from, err);
    double eps = p->eps;
    if (p->ste_mode == SD_STE_VALUE) {
        eps = p->ste / D_c;
        snprintf(from, sizeof from, "static_te %g um", p->ste * 1e6);
        if (rc == SD_OK)
            rc = in_range("eps", eps, from, err);
    }
    /* The model's damping term c_xi xi x' is the force C x' over
     * m_e D_c w_n^2 (tau = w_n t), so xi = C/(c_xi m_e w_n). */
    double xi = p->xi;
    if (p->cmesh_mode == SD_CMESH_VALUE) {
        xi = p->cmesh / ((double)p->xi_factor * t->m_e * t->omega_n);
        snprintf(from, sizeof from, "mesh_damping %g N s/m", p->cmesh);
        if (rc == SD_OK)
            rc = in_range("xi", xi, from, err);
    }
    if (rc != SD_OK)
        return rc;
    p->omega = omega;
    p->Fm = Fm;
    p->eps = eps;
    p->xi = xi;
    return SD_OK;
}

int
op_follows(const sd_params *p, const param_desc *d)
{
    if (p->mapping != SD_MAP_OPERATING)
        return 0;
    return strcmp(d->name, "omega") == 0 || strcmp(d->name, "Fm") == 0
           || (strcmp(d->name, "eps") == 0 && p->ste_mode == SD_STE_VALUE)
           || (strcmp(d->name, "xi") == 0 && p->cmesh_mode == SD_CMESH_VALUE);
}

double
op_force_N(const sd_params *p, const mesh_tables *t, double pbar)
{
    if (p->backlash_mode != SD_BACKLASH_VALUE || t == NULL)
        return NAN;
    return pbar * t->k_av * (0.5 * p->backlash);
}

double
op_kv(const sd_params *p, double pbar)
{
    return p->Fm > 0.0 ? pbar / p->Fm : NAN;
}

int
op_sets_model(const param_desc *d)
{
    return strcmp(d->name, "static_te") == 0 || strcmp(d->name, "mesh_damping") == 0;
}

const char *
op_input_of(const param_desc *d)
{
    return strcmp(d->name, "omega") == 0 ? "speed"
           : strcmp(d->name, "Fm") == 0 ? "torque or power"
           : strcmp(d->name, "xi") == 0 ? "mesh_damping" : "static_te";
}

double
op_hz(const mesh_tables *t, double wbar)
{
    if (t == NULL || !(t->omega_n > 0.0))
        return NAN;
    return wbar * t->omega_n / (2.0 * M_PI);
}

double
op_rate_per_s(const sd_params *p, const mesh_tables *t, double per_period)
{
    return per_period * op_hz(t, p->omega);
}

double
op_length_m(const sd_params *p, double x)
{
    if (p->backlash_mode != SD_BACKLASH_VALUE)
        return NAN;
    return x * (0.5 * p->backlash);
}
