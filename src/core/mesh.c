/* mesh.c - the mesh tables of both sides over the mesh phase (see mesh.h). */
#include <config.h>
#include "mesh.h"

#include <math.h>
#include <string.h>
#include "loadshare.h"
#include "operating.h"

void
mesh_tables_init(mesh_tables *t)
{
    memset(t, 0, sizeof *t);
}

/* The curves of one side, in a fixed order, for bulk handling. */
enum { C_K, C_KP1, C_KP2, C_L1, C_L2, C_MU1, C_MU2, C_SIG1, C_SIG2, C_F1, C_F2, C_H, C_N };

static pcurve *
side_curve(mesh_side *ms, int i)
{
    pcurve *c[C_N] = {&ms->k, &ms->kp1, &ms->kp2, &ms->L1, &ms->L2, &ms->mu1, &ms->mu2,
                      &ms->sig1, &ms->sig2, &ms->f1, &ms->f2, &ms->h};
    return c[i];
}

void
mesh_tables_free(mesh_tables *t)
{
    if (t == NULL)
        return;
    for (int i = 0; i < C_N; i++) {
        pcurve_free(side_curve(&t->drive, i));
        pcurve_free(side_curve(&t->back, i));
    }
    mesh_tables_init(t);
}

/* ===== Point evaluation ===== */

double
mesh_pitch_phase(const geom_pair *g, int side)
{
    if (side == MESH_DRIVE)
        return (g->s[GEOM_P] - g->s[GEOM_MI]) / g->pb;
    return (g->s[GEOM_MO] - g->s[GEOM_P]) / g->pb;
}

int
mesh_eval(const stiff_model *m, const fric_op *op, const geom_pair *g, int lsr, int side,
          double phi, int zone, unsigned flags, mesh_point *out, sd_err *err)
{
    int st;
    memset(out, 0, sizeof *out);
    if (!(phi >= 0.0 && phi <= 1.0))
        return sd_err_set(err, SD_EINVAL, "mesh phase %g outside [0, 1]", phi);
    if (zone != PC_DOUBLE && zone != PC_SINGLE)
        return sd_err_set(err, SD_EINVAL, "unknown zone %d", zone);
    if (side != MESH_DRIVE && side != MESH_BACK)
        return sd_err_set(err, SD_EINVAL, "unknown mesh side %d", side);
    out->side = side;
    out->zone = zone;
    out->phi = phi;
    out->law = lsr;
    out->npairs = stiff_positions(g, side, phi, zone, out->s);

    if (m != NULL) {
        st = stiff_mesh_at(m, side, phi, zone, &out->k, err);
        if (st != SD_OK)
            return st;
        for (int c = 0; c < out->npairs; c++) {
            out->L_stiff[c] = out->k.L_stiff[c];
            out->L_cpl[c] = out->k.L_cpl[c];
        }
        if (flags & MESH_EVAL_COMPONENTS) {
            for (int c = 0; c < out->npairs; c++) {
                st = stiff_components(m, out->s[c], &out->comp[c], err);
                if (st != SD_OK)
                    return st;
            }
        }
    } else if (lsr != SD_LSR_LINEAR) {
        return sd_err_set(err, SD_EINVAL, "the %s load sharing law needs the stiffness model",
                          lsr_name(lsr));
    } else {
        out->k.npairs = out->npairs;
        out->k.s[0] = out->s[0];
        out->k.s[1] = out->s[1];
    }
    st = lsr_from_mesh(g, SD_LSR_LINEAR, &out->k, out->L_lin, err);
    if (st != SD_OK)
        return st;
    st = lsr_from_mesh(g, lsr, &out->k, out->L, err);
    if (st != SD_OK)
        return st;

    out->h = 0.0;
    for (int c = 0; c < out->npairs; c++) {
        out->sigma[c] = fric_sigma(g, out->s[c]);
        if (op != NULL) {
            /* Shares are clamped at 1: the stiffness laws may exceed it by
             * a rounding error. */
            double L = out->L[c] > 1.0 ? 1.0 : out->L[c];
            st = fric_eval(op, side, out->s[c], L, &out->fr[c], err);
            if (st != SD_OK)
                return st;
            out->f[c] = out->fr[c].factor;
        } else {
            out->f[c] = 1.0;
        }
        out->h += out->L[c] * out->f[c];
    }
    return SD_OK;
}

/* ===== Table builders ===== */

/* Allocate the curves idx[0..n-1] of both sides aside. */
static int
alloc_aside(mesh_side nw[2], const int *idx, int n, double phis, size_t N, sd_err *err)
{
    memset(nw, 0, 2 * sizeof *nw);
    for (int sd = 0; sd < 2; sd++)
        for (int i = 0; i < n; i++) {
            int st = pcurve_alloc(side_curve(&nw[sd], idx[i]), phis, N, err);
            if (st != SD_OK)
                return st;
        }
    return SD_OK;
}

static void
free_aside(mesh_side nw[2], const int *idx, int n)
{
    for (int sd = 0; sd < 2; sd++)
        for (int i = 0; i < n; i++)
            pcurve_free(side_curve(&nw[sd], idx[i]));
}

/* Make the curves idx[0..n-1] of both new sides cubic splines per zone
 * (pcurve_spline): every curve the equation of motion and the switching
 * impacts read.  The friction coefficients and sliding signs, which have a
 * cusp or a jump at the pitch point, stay linear (they are only reported). */
static int
spline_aside(mesh_side nw[2], const int *idx, int n, sd_err *err)
{
    for (int sd = 0; sd < 2; sd++)
        for (int i = 0; i < n; i++) {
            int st = pcurve_spline(side_curve(&nw[sd], idx[i]), err);
            if (st != SD_OK)
                return st;
        }
    return SD_OK;
}

/* Replace the curves idx[] of t by the new ones. */
static void
commit_aside(mesh_tables *t, mesh_side nw[2], const int *idx, int n)
{
    mesh_side *old[2] = {&t->drive, &t->back};
    for (int sd = 0; sd < 2; sd++)
        for (int i = 0; i < n; i++) {
            pcurve_free(side_curve(old[sd], idx[i]));
            *side_curve(old[sd], idx[i]) = *side_curve(&nw[sd], idx[i]);
        }
}

static int
check_table_size(const sd_params *p, const geom_pair *g, sd_err *err)
{
    if (p->table_size < 16)
        return sd_err_set(err, SD_EINVAL, "table_size must be at least 16, got %d",
                          p->table_size);
    if (!(g->eps_m > 1.0 && g->eps_m < 2.0))
        return sd_err_set(err, SD_EINVAL, "contact ratio %g outside (1, 2)", g->eps_m);
    return SD_OK;
}

int
mesh_build_stiffness(const sd_params *p, const geom_pair *g, mesh_tables *t, sd_err *err)
{
    static const int idx[] = {C_K, C_KP1, C_KP2};
    const int n = (int)(sizeof idx / sizeof idx[0]);
    mesh_side nw[2];
    stiff_model m;
    double k_av = 0.0, m_e;

    int st = check_table_size(p, g, err);
    if (st != SD_OK)
        return st;
    double I[2];
    stiff_inertia(p, g, I);
    if (!(I[0] > 0.0 && I[1] > 0.0))
        return sd_err_set(err, SD_EINVAL, "inertias must be positive (I1 %g, I2 %g kg m^2)",
                          I[0], I[1]);
    st = stiff_init(&m, p, g, err);
    if (st != SD_OK)
        return st;
    st = alloc_aside(nw, idx, n, g->eps_m - 1.0, (size_t)p->table_size, err);
    for (int sd = 0; sd < 2 && st == SD_OK; sd++) {
        mesh_side *ms = &nw[sd];
        size_t N = ms->k.n1 + ms->k.n2;
        for (size_t i = 0; i < N && st == SD_OK; i++) {
            stiff_mesh k;
            st = stiff_mesh_at(&m, sd, pcurve_node_phi(&ms->k, i), pcurve_node_zone(&ms->k, i),
                               &k, err);
            if (st == SD_OK) {
                ms->k.v[i] = k.k_cpl;
                ms->kp1.v[i] = k.kp[0];
                ms->kp2.v[i] = k.kp[1];
            }
        }
    }
    if (st == SD_OK)
        st = spline_aside(nw, idx, n, err);
    if (st == SD_OK)
        st = stiff_mean(&m, STIFF_DRIVE, -1.0, &k_av, err);
    stiff_free(&m);
    if (st != SD_OK) {
        free_aside(nw, idx, n);
        return st;
    }
    m_e = stiff_m_e(g, I[0], I[1]);
    commit_aside(t, nw, idx, n);
    t->k_av = k_av;
    t->m_e = m_e;
    t->omega_n = sqrt(k_av / m_e);
    t->have_stiffness = 1;
    return SD_OK;
}

int
mesh_build_contact(const sd_params *p, const geom_pair *g, mesh_tables *t, sd_err *err)
{
    static const int idx[] = {C_L1, C_L2, C_MU1, C_MU2, C_SIG1, C_SIG2, C_F1, C_F2, C_H};
    const int n = (int)(sizeof idx / sizeof idx[0]);
    mesh_side nw[2];
    stiff_model m;
    fric_op op;
    int have_m = 0;

    int st = check_table_size(p, g, err);
    if (st != SD_OK)
        return st;
    if (p->lsr != SD_LSR_LINEAR && p->lsr != SD_LSR_STIFFNESS && p->lsr != SD_LSR_COUPLED)
        return sd_err_set(err, SD_EINVAL, "unknown load sharing law %d", p->lsr);
    st = fric_op_init(&op, p, g, err);
    if (st != SD_OK)
        return st;
    if (p->lsr != SD_LSR_LINEAR) {
        st = stiff_init(&m, p, g, err);
        if (st != SD_OK)
            return st;
        have_m = 1;
    }
    st = alloc_aside(nw, idx, n, g->eps_m - 1.0, (size_t)p->table_size, err);
    for (int sd = 0; sd < 2 && st == SD_OK; sd++) {
        mesh_side *ms = &nw[sd];
        size_t N = ms->L1.n1 + ms->L1.n2;
        for (size_t i = 0; i < N && st == SD_OK; i++) {
            mesh_point q;
            st = mesh_eval(have_m ? &m : NULL, &op, g, p->lsr, sd,
                           pcurve_node_phi(&ms->L1, i), pcurve_node_zone(&ms->L1, i), 0, &q,
                           err);
            if (st != SD_OK)
                break;
            ms->L1.v[i] = q.L[0];
            ms->L2.v[i] = q.L[1];
            ms->mu1.v[i] = q.fr[0].mu;
            ms->mu2.v[i] = q.fr[1].mu;
            ms->sig1.v[i] = q.sigma[0];
            ms->sig2.v[i] = q.sigma[1];
            ms->f1.v[i] = q.f[0];
            ms->f2.v[i] = q.f[1];
            ms->h.v[i] = q.h;
        }
    }
    if (st == SD_OK) {
        static const int sidx[] = {C_L1, C_L2, C_F1, C_F2, C_H};
        st = spline_aside(nw, sidx, (int)(sizeof sidx / sizeof sidx[0]), err);
    }
    if (have_m)
        stiff_free(&m);
    if (st != SD_OK) {
        free_aside(nw, idx, n);
        return st;
    }
    commit_aside(t, nw, idx, n);
    double I[2];
    stiff_inertia(p, g, I);
    t->Lambda = fric_lambda(g, I[0], I[1], g->s[GEOM_P]);
    t->have_contact = 1;
    return SD_OK;
}

void
mesh_derive(const sd_params *p, const geom_pair *g, const mesh_tables *t, mesh_derived *out)
{
    double Om = 2.0 * M_PI * p->speed / 60.0;
    out->m_e = t->m_e;
    out->k_av = t->k_av;
    out->omega_n = t->omega_n;
    out->torque = op_torque(p);
    out->force = out->torque / g->rb[0];
    out->T = geom_mesh_period(g, p->speed);
    out->w_h = Om * g->z[0];
    out->omega_here = out->w_h / t->omega_n;
    out->speed_of_omega = p->omega * t->omega_n * 60.0 / (2.0 * M_PI * g->z[0]);
    out->C = 2.0 * t->m_e * t->omega_n * p->xi;
    out->C_model = (double)p->xi_factor * t->m_e * t->omega_n * p->xi;
    out->have_backlash = p->backlash_mode == SD_BACKLASH_VALUE;
    out->D_c = out->F_m = out->Fm_here = out->e_a = NAN;
    if (out->have_backlash) {
        out->D_c = p->backlash / 2;
        out->F_m = p->Fm * t->k_av * out->D_c;
        out->Fm_here = out->force / (t->k_av * out->D_c);
        out->e_a = p->eps * out->D_c;
    }
}
