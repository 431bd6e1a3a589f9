/* meshforce.c - the dimensional meshing cycle (see meshforce.h, MODEL.md 5.7). */
#include <config.h>
#include "meshforce.h"

#include <math.h>
#include <string.h>
#include "loadshare.h"
#include "impact.h"
#include "pcurve.h"

const char *const mforce_event_names[MF_NEVENTS] = {
    "meshing-in", "double-to-single", "single-to-double", "meshing-out"
};
const char *const mforce_phase_names[MF_NPHASES] = {
    "meshing-in impact", "first double zone", "double-to-single impact", "single zone",
    "single-to-double impact", "second double zone", "meshing-out impact"
};
const int mforce_event_pos[MF_NEVENTS] = {GEOM_MI, GEOM_A, GEOM_C, GEOM_MO};

int
mforce_study_k(const sd_params *p, const stiff_model *m, int pos, double *k, sd_err *err)
{
    if (p->impact_k_mode == SD_IMPK_VALUE) {
        if (!(p->impact_k > 0.0))
            return sd_err_set(err, SD_EINVAL, "impact_k must be positive, got %g N/m",
                              p->impact_k);
        *k = p->impact_k;
        return SD_OK;
    }
    if (pos < 0 || pos >= GEOM_NPOS)
        return sd_err_set(err, SD_EINVAL, "unknown event position %d", pos);
    if (p->impact_k_mode == SD_IMPK_MI)
        pos = GEOM_MI;
    return stiff_pair(m, m->g.s[pos], k, err);
}

int
mforce_prepare(mforce_setup *su, const sd_params *p, const stiff_model *m, sd_err *err)
{
    const geom_pair *g = &m->g;
    double phis = g->eps_m - 1.0;
    double La[2], Lb[2];
    int st;

    memset(su, 0, sizeof *su);
    su->g = *g;
    double I[2];
    stiff_inertia(p, g, I);
    if (!(I[0] > 0.0 && I[1] > 0.0))
        return sd_err_set(err, SD_EINVAL, "inertias must be positive");
    su->m_e = stiff_m_e(g, I[0], I[1]);
    su->n = p->contact_index;
    su->e = p->restitution;
    su->preload = p->preload;

    /* One pair's shares at its four events, from the drive-side law:
     * meshing-in at phi = 0+ as pair 1, double-to-single at phi_s as pair 1,
     * single-to-double at phi = 0+ as pair 2, meshing-out at phi_s- as
     * pair 2. */
    st = lsr_at(m, g, p->lsr, STIFF_DRIVE, 0.0, PC_DOUBLE, La, err);
    if (st != SD_OK)
        return st;
    st = lsr_at(m, g, p->lsr, STIFF_DRIVE, phis, PC_DOUBLE, Lb, err);
    if (st != SD_OK)
        return st;
    su->L_minus[MF_EV_IN] = 0.0;
    su->L_plus[MF_EV_IN] = La[0];
    su->L_minus[MF_EV_DS] = Lb[0];
    su->L_plus[MF_EV_DS] = 1.0;
    su->L_minus[MF_EV_SD] = 1.0;
    su->L_plus[MF_EV_SD] = La[1];
    su->L_minus[MF_EV_OUT] = Lb[1];
    su->L_plus[MF_EV_OUT] = 0.0;
    for (int i = 0; i < MF_NEVENTS; i++) {
        su->s[i] = g->s[mforce_event_pos[i]];
        st = mforce_study_k(p, m, mforce_event_pos[i], &su->k[i], err);
        if (st != SD_OK)
            return st;
    }
    return SD_OK;
}

int
mforce_event_eval(double F, double L_minus, double L_plus, double k, double m_e, double n,
                  double e, int preload, mforce_event *out, sd_err *err)
{
    memset(out, 0, sizeof *out);
    if (!(F > 0.0) || !isfinite(F))
        return sd_err_set(err, SD_EINVAL, "mesh force must be positive, got %g N", F);
    if (!(k > 0.0) || !isfinite(k))
        return sd_err_set(err, SD_EINVAL, "impact stiffness must be positive, got %g N/m", k);
    if (!(m_e > 0.0) || !(n > 0.0) || !(e > 0.0 && e <= 1.0))
        return sd_err_set(err, SD_EINVAL, "unusable impact constants (m_e %g, n %g, e %g)",
                          m_e, n, e);
    out->L_minus = L_minus;
    out->L_plus = L_plus;
    out->k = k;
    out->dF = fabs(L_plus - L_minus) * F;
    /* A pair loaded on both sides of the event carries a preload. */
    int both = L_minus > 0.0 && L_plus > 0.0;
    out->F_pre = preload == SD_ON && both ? fmax(L_minus, L_plus) * F : 0.0;
    out->delta0 = pow(out->dF / k, 1.0 / n);
    out->v_minus = sqrt(2.0 * k * pow(out->delta0, n + 1.0) / ((n + 1.0) * m_e));
    out->delta_minus = pow(out->F_pre / k, 1.0 / n);
    out->delta_max = out->delta0 + out->delta_minus;
    out->F_peak = k * pow(out->delta_max, n);
    out->F_inc = out->F_peak - out->F_pre;
    if (out->v_minus > 0.0) {
        out->T_imp = 1.5 * out->delta0 / out->v_minus
                     + 1.5 * out->delta0 / (e * out->v_minus);
        out->T_el = 2.0 * imp_I(n) * out->delta0 / out->v_minus;
    }
    return SD_OK;
}

int
mforce_cycle_at(const mforce_setup *su, double speed, double power, mforce_cycle *out,
                sd_err *err)
{
    const geom_pair *g = &su->g;
    memset(out, 0, sizeof *out);
    if (!(speed > 0.0) || !isfinite(speed))
        return sd_err_set(err, SD_EINVAL, "speed must be positive, got %g r/min", speed);
    if (!(power > 0.0) || !isfinite(power))
        return sd_err_set(err, SD_EINVAL, "power must be positive, got %g W", power);
    out->speed = speed;
    out->power = power;
    out->Omega_p = 2.0 * M_PI * speed / 60.0;
    out->T = geom_mesh_period(g, speed);
    out->F = power / (out->Omega_p * g->rb[0]);
    for (int i = 0; i < MF_NEVENTS; i++) {
        int st = mforce_event_eval(out->F, su->L_minus[i], su->L_plus[i], su->k[i], su->m_e,
                                   su->n, su->e, su->preload, &out->ev[i], err);
        if (st != SD_OK)
            return st;
        out->ev[i].pos = mforce_event_pos[i];
        out->ev[i].s = su->s[i];
    }
    out->dur[MF_PH_IN] = out->ev[MF_EV_IN].T_imp;
    out->dur[MF_PH_DOUBLE1] = (g->eps_m - 1.0) * out->T;
    out->dur[MF_PH_DS] = out->ev[MF_EV_DS].T_imp;
    out->dur[MF_PH_SINGLE] = (2.0 - g->eps_m) * out->T;
    out->dur[MF_PH_SD] = out->ev[MF_EV_SD].T_imp;
    out->dur[MF_PH_DOUBLE2] = (g->eps_m - 1.0) * out->T;
    out->dur[MF_PH_OUT] = out->ev[MF_EV_OUT].T_imp;
    out->total = 0.0;
    for (int i = 0; i < MF_NPHASES; i++)
        out->total += out->dur[i];
    for (int i = 0; i < MF_NPHASES; i++)
        out->share[i] = 100.0 * out->dur[i] / out->total;
    return SD_OK;
}
