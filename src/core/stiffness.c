/* stiffness.c - potential-energy mesh stiffness (see stiffness.h, MODEL.md 2). */
#include <config.h>
#include "stiffness.h"

#include <math.h>
#include <string.h>
#include "pcurve.h"

/* ===== Sainsot et al. 2004 coefficients (MODEL.md 2.5) ===== */

/* Rows L*, M*, P*, Q*; columns A_i .. F_i of
 * X* = A/theta_f^2 + B h_f^2 + C h_f/theta_f + D/theta_f + E h_f + F. */
static const double sainsot[4][6] = {
    {-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045},
    {60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086},
    {-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236},
    {-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904},
};

static double
sainsot_fit(int row, double h_f, double th)
{
    const double *c = sainsot[row];
    return c[0] / (th * th) + c[1] * h_f * h_f + c[2] * h_f / th + c[3] / th
           + c[4] * h_f + c[5];
}

/* ===== Model ===== */

int
stiff_init(stiff_model *m, const sd_params *p, const geom_pair *g, sd_err *err)
{
    memset(m, 0, sizeof *m);
    const double E[2] = {p->E1, p->E2};
    const double nu[2] = {p->nu1, p->nu2};
    const double B[2] = {p->face1, p->face2};
    for (int l = 0; l < 2; l++) {
        if (!(E[l] > 0.0) || !(nu[l] >= 0.0 && nu[l] < 0.5) || !(B[l] > 0.0))
            return sd_err_set(err, SD_EINVAL,
                              "%s material or width unusable (E %g Pa, nu %g, B %g m)",
                              l == 0 ? "pinion" : "gear", E[l], nu[l], B[l]);
    }
    if (!(p->hub_ratio > 0.0 && p->hub_ratio < 1.0))
        return sd_err_set(err, SD_EINVAL, "hub_ratio must be in (0, 1), got %g",
                          p->hub_ratio);
    if (!(p->coupling >= 0.0 && p->coupling <= 1.0))
        return sd_err_set(err, SD_EINVAL, "coupling must be in [0, 1], got %g", p->coupling);

    m->g = *g;
    m->kappa = p->coupling;
    m->Bc = B[0] < B[1] ? B[0] : B[1];
    /* Hertz, 2.4: 1/kh = (2/(pi Bc)) sum (1 - nu^2)/E. */
    double sum = 0.0;
    for (int l = 0; l < 2; l++) {
        m->E[l] = E[l];
        m->nu[l] = nu[l];
        m->B[l] = B[l];
        sum += (1.0 - nu[l] * nu[l]) / E[l];
    }
    m->kh = M_PI * m->Bc / (2.0 * sum);

    for (int l = 0; l < 2; l++) {
        double rb = g->rb[l], rf = g->rf[l], a2 = g->alpha2[l];
        /* Root half angle of the rack-generated tooth (2.5). */
        m->theta_f[l] = (M_PI / 2.0 + 2.0 * tan(g->alpha0) * (g->ha - g->rho_star)
                         + 2.0 * g->rho_star / cos(g->alpha0)) / g->z[l];
        m->h_f[l] = 1.0 / p->hub_ratio;
        m->Ls[l] = sainsot_fit(0, m->h_f[l], m->theta_f[l]);
        m->Ms[l] = sainsot_fit(1, m->h_f[l], m->theta_f[l]);
        m->Ps[l] = sainsot_fit(2, m->h_f[l], m->theta_f[l]);
        m->Qs[l] = sainsot_fit(3, m->h_f[l], m->theta_f[l]);
        if (rf < rb) {
            /* Uniform beam from the root circle to the base circle (2.3). */
            m->hb[l] = rb * sin(a2);
            if (!(rf > m->hb[l]))
                return sd_err_set(err, SD_EINVAL, "%s root circle too small for the "
                                  "root-to-base section", l == 0 ? "pinion" : "gear");
            m->hr[l] = rb * cos(a2) - sqrt(rf * rf - m->hb[l] * m->hb[l]);
            m->alpha_up[l] = a2;
        } else {
            /* The involute reaches the root circle: stop the integrals there. */
            m->hb[l] = rb * sin(a2);
            m->hr[l] = 0.0;
            m->alpha_up[l] = a2 - sqrt((rf / rb) * (rf / rb) - 1.0);
        }
    }

    m->quad = STIFF_QUAD_GL;
    m->gl = gsl_integration_glfixed_table_alloc(STIFF_GL_NODES);
    m->ws = gsl_integration_workspace_alloc(1000);
    if (m->gl == NULL || m->ws == NULL) {
        stiff_free(m);
        return sd_err_set(err, SD_ENOMEM, "out of memory for the stiffness quadrature");
    }
    return SD_OK;
}

void
stiff_free(stiff_model *m)
{
    if (m == NULL)
        return;
    if (m->gl != NULL)
        gsl_integration_glfixed_table_free(m->gl);
    if (m->ws != NULL)
        gsl_integration_workspace_free(m->ws);
    m->gl = NULL;
    m->ws = NULL;
}

int
stiff_positions(const geom_pair *g, int side, double phi, int zone, double s[2])
{
    if (side == STIFF_DRIVE) {
        s[0] = g->s[GEOM_MI] + phi * g->pb;
        s[1] = s[0] + g->pb;
    } else {
        s[0] = g->s[GEOM_MO] - phi * g->pb;
        s[1] = s[0] - g->pb;
    }
    if (zone != PC_DOUBLE) {
        s[1] = 0.0;
        return 1;
    }
    return 2;
}

/* ===== Integrals of 2.1 ===== */

/* The bending, shear and axial integrands of 2.1 at alpha (without 1/(E L));
 * ca1, sa1 are cos and sin of the load angle a1, constant over the integral
 * (taken out of the node loop: they were 2 of the 5 trigonometric calls per
 * node, the larger part of a stiffness build). */
static void
integrands(double a, double ca1, double sa1, double a2, double nu, double out[3])
{
    double w = (a2 - a) * cos(a);
    double den = sin(a) + w;
    double num = 1.0 + ca1 * ((a2 - a) * sin(a) - cos(a));
    out[0] = 3.0 * num * num * w / (2.0 * den * den * den);
    out[1] = 1.2 * (1.0 + nu) * w * ca1 * ca1 / den;
    out[2] = w * sa1 * sa1 / (2.0 * den);
}

typedef struct qag_arg {
    double a1, a2, nu;        /* load angle, half base angle, Poisson's ratio */
    int which;                /* 0 bending, 1 shear, 2 axial */
} qag_arg;

static double
qag_fn(double a, void *vp)
{
    const qag_arg *q = vp;
    double v[3];
    integrands(a, cos(q->a1), sin(q->a1), q->a2, q->nu, v);
    return v[q->which];
}

/* The three integrals (times E L) over [-alpha1, alpha_up]. */
static int
involute_integrals(const stiff_model *m, int l, double a1, double out[3], sd_err *err)
{
    double lo = -a1, hi = m->alpha_up[l], a2 = m->g.alpha2[l];
    out[0] = out[1] = out[2] = 0.0;
    if (m->quad == STIFF_QUAD_GL) {
        double ca1 = cos(a1), sa1 = sin(a1);
        for (size_t i = 0; i < STIFF_GL_NODES; i++) {
            double x, w, v[3];
            int st = gsl_integration_glfixed_point(lo, hi, i, &x, &w, m->gl);
            if (st != GSL_SUCCESS)
                return sd_err_set(err, st, "Gauss-Legendre node %zu: %s", i,
                                  gsl_strerror(st));
            integrands(x, ca1, sa1, a2, m->nu[l], v);
            for (int j = 0; j < 3; j++)
                out[j] += w * v[j];
        }
        return SD_OK;
    }
    for (int j = 0; j < 3; j++) {
        qag_arg q = {a1, a2, m->nu[l], j};
        gsl_function f = {qag_fn, &q};
        double r, e;
        int st = gsl_integration_qag(&f, lo, hi, 0.0, 1e-13, 1000, GSL_INTEG_GAUSS61,
                                     m->ws, &r, &e);
        if (st != GSL_SUCCESS)
            return sd_err_set(err, st, "tooth compliance integral: %s", gsl_strerror(st));
        out[j] = r;
    }
    return SD_OK;
}

int
stiff_tooth_eval(const stiff_model *m, int l, double s, stiff_tooth *out, sd_err *err)
{
    const geom_pair *g = &m->g;
    double sl = geom_rho(g, l, s);
    if (!(sl > 0.0 && sl < g->N1N2))
        return sd_err_set(err, SD_EINVAL,
                          "contact position %.6g mm is off the line of action (0, %.6g mm)",
                          s * 1e3, g->N1N2 * 1e3);
    double a1 = geom_alpha1(g, l, s), a2 = g->alpha2[l];
    if (!(-a1 < m->alpha_up[l]))
        return sd_err_set(err, SD_EINVAL,
                          "contact position %.6g mm lies below the %s root circle",
                          s * 1e3, l == 0 ? "pinion" : "gear");
    double EL = m->E[l] * m->B[l];
    double I[3];
    int st = involute_integrals(m, l, a1, I, err);
    if (st != SD_OK)
        return st;
    out->alpha1 = a1;
    out->cb = I[0] / EL;
    out->cs = I[1] / EL;
    out->ca = I[2] / EL;

    double ca1 = cos(a1), sa1 = sin(a1);
    double hr = m->hr[l], hb = m->hb[l], rb = g->rb[l];
    if (hr > 0.0) {
        /* 2.3: d is the distance of the contact point above the base circle
         * along the centreline, h its half thickness (2.2). */
        double d = rb * (ca1 + (a1 + a2) * sa1 - cos(a2));
        double h = rb * ((a1 + a2) * ca1 - sa1);
        double A = ca1 * (d + hr) - h * sa1;
        double Bm = A - hr * ca1;
        out->cb_r = (A * A * A - Bm * Bm * Bm) / (2.0 * EL * hb * hb * hb * ca1);
        out->cs_r = 1.2 * (1.0 + m->nu[l]) * hr * ca1 * ca1 / (EL * hb);
        out->ca_r = hr * sa1 * sa1 / (2.0 * EL * hb);
    } else {
        out->cb_r = out->cs_r = out->ca_r = 0.0;
    }

    /* 2.5: u_f from the root circle to where the load line crosses the
     * centreline, S_f the root chord 2 rf theta_f. */
    double uf = rb / ca1 - g->rf[l];
    double Sf = 2.0 * g->rf[l] * m->theta_f[l];
    double r = uf / Sf, t = sa1 / ca1;
    out->cf = ca1 * ca1 / EL * (m->Ls[l] * r * r + m->Ms[l] * r
                                + m->Ps[l] * (1.0 + m->Qs[l] * t * t));
    if (!(out->cf > 0.0) || !isfinite(out->cb) || !(out->cb > 0.0))
        return sd_err_set(err, SD_EFAILED,
                          "non-positive tooth compliance at s = %.6g mm (gear %d)",
                          s * 1e3, l + 1);
    return SD_OK;
}

static double
inv_or_inf(double c)
{
    return c > 0.0 ? 1.0 / c : INFINITY;
}

int
stiff_components(const stiff_model *m, double s, stiff_comp *out, sd_err *err)
{
    double c = 1.0 / m->kh;
    out->s = s;
    out->kh = m->kh;
    for (int l = 0; l < 2; l++) {
        stiff_tooth t;
        int st = stiff_tooth_eval(m, l, s, &t, err);
        if (st != SD_OK)
            return st;
        out->alpha1[l] = t.alpha1;
        out->kb[l] = 1.0 / (t.cb + t.cb_r);
        out->ks[l] = 1.0 / (t.cs + t.cs_r);
        out->ka[l] = 1.0 / (t.ca + t.ca_r);
        out->kf[l] = 1.0 / t.cf;
        out->kb_r[l] = inv_or_inf(t.cb_r);
        out->ks_r[l] = inv_or_inf(t.cs_r);
        out->ka_r[l] = inv_or_inf(t.ca_r);
        c += t.cb + t.cb_r + t.cs + t.cs_r + t.ca + t.ca_r + t.cf;
    }
    out->c_pair = c;
    out->k_pair = 1.0 / c;
    return SD_OK;
}

int
stiff_pair(const stiff_model *m, double s, double *k, sd_err *err)
{
    stiff_comp c;
    int st = stiff_components(m, s, &c, err);
    if (st == SD_OK)
        *k = c.k_pair;
    return st;
}

/* c_pair(s) and the foundation compliances per gear. */
static int
pair_compliance(const stiff_model *m, double s, double *c, double cf[2], sd_err *err)
{
    double sum = 1.0 / m->kh;
    for (int l = 0; l < 2; l++) {
        stiff_tooth t;
        int st = stiff_tooth_eval(m, l, s, &t, err);
        if (st != SD_OK)
            return st;
        cf[l] = t.cf;
        sum += t.cb + t.cb_r + t.cs + t.cs_r + t.ca + t.ca_r + t.cf;
    }
    *c = sum;
    return SD_OK;
}

double
stiff_double_k(double c11, double c22, double c12)
{
    return (c11 + c22 - 2.0 * c12) / (c11 * c22 - c12 * c12);
}

double
stiff_double_L1(double c11, double c22, double c12)
{
    return (c22 - c12) / (c11 + c22 - 2.0 * c12);
}

/* Cross compliance of 2.7 for a given kappa. */
static double
cross_compliance(double kappa, const double cf1[2], const double cf2[2])
{
    return kappa * (sqrt(cf1[0] * cf2[0]) + sqrt(cf1[1] * cf2[1]));
}

int
stiff_mesh_at(const stiff_model *m, int side, double phi, int zone, stiff_mesh *out,
              sd_err *err)
{
    memset(out, 0, sizeof *out);
    if (!(phi >= 0.0 && phi <= 1.0))
        return sd_err_set(err, SD_EINVAL, "mesh phase %g outside [0, 1]", phi);
    out->side = side;
    out->zone = zone;
    out->phi = phi;
    out->npairs = stiff_positions(&m->g, side, phi, zone, out->s);
    int st = pair_compliance(m, out->s[0], &out->c11, out->cf1, err);
    if (st != SD_OK)
        return st;
    out->kp[0] = 1.0 / out->c11;
    if (out->npairs == 1) {
        out->k_unc = out->k_cpl = out->kp[0];
        out->L_stiff[0] = out->L_cpl[0] = 1.0;
        return SD_OK;
    }
    st = pair_compliance(m, out->s[1], &out->c22, out->cf2, err);
    if (st != SD_OK)
        return st;
    out->kp[1] = 1.0 / out->c22;
    out->c12 = cross_compliance(m->kappa, out->cf1, out->cf2);
    out->k_unc = out->kp[0] + out->kp[1];
    out->k_cpl = stiff_double_k(out->c11, out->c22, out->c12);
    out->L_stiff[0] = out->kp[0] / out->k_unc;
    out->L_stiff[1] = 1.0 - out->L_stiff[0];
    out->L_cpl[0] = stiff_double_L1(out->c11, out->c22, out->c12);
    out->L_cpl[1] = 1.0 - out->L_cpl[0];
    return SD_OK;
}

int
stiff_mean(const stiff_model *m, int side, double kappa, double *mean, sd_err *err)
{
    double phis = m->g.eps_m - 1.0;
    const double lo[2] = {0.0, phis}, hi[2] = {phis, 1.0};
    double sum = 0.0;
    if (kappa < 0.0)
        kappa = m->kappa;
    for (int z = 0; z < 2; z++) {
        for (size_t i = 0; i < STIFF_GL_NODES; i++) {
            double x, w;
            stiff_mesh k;
            int st = gsl_integration_glfixed_point(lo[z], hi[z], i, &x, &w, m->gl);
            if (st != GSL_SUCCESS)
                return sd_err_set(err, st, "Gauss-Legendre node %zu: %s", i,
                                  gsl_strerror(st));
            st = stiff_mesh_at(m, side, x, z, &k, err);
            if (st != SD_OK)
                return st;
            if (k.npairs == 2)
                sum += w * stiff_double_k(k.c11, k.c22,
                                          cross_compliance(kappa, k.cf1, k.cf2));
            else
                sum += w * k.kp[0];
        }
    }
    *mean = sum;
    return SD_OK;
}

void
stiff_inertia(const sd_params *p, const geom_pair *g, double I[2])
{
    I[0] = p->I1;
    I[1] = p->I2;
    if (p->inertia != SD_INERTIA_SOLID)
        return;
    const double B[2] = {p->face1, p->face2};
    for (int l = 0; l < 2; l++) {
        /* A disc of the pitch radius with the bore the foundation term
         * assumes (r_int = hub_ratio r_f): the teeth's missing and added
         * material about the pitch circle roughly cancel (MODEL.md 5.2). */
        const double r = g->r[l], ri = p->hub_ratio * g->rf[l];
        I[l] = 0.5 * M_PI * p->density * B[l] * (r * r * r * r - ri * ri * ri * ri);
    }
}

double
stiff_m_e(const geom_pair *g, double I1, double I2)
{
    return 1.0 / (g->rb[0] * g->rb[0] / I1 + g->rb[1] * g->rb[1] / I2);
}
