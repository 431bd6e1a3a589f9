/* geometry.c - involute spur pair geometry (see geometry.h, MODEL.md 1). */
#include <config.h>
#include "geometry.h"

#include <math.h>

const char *const geom_pos_names[GEOM_NPOS] = {"Mi", "A", "P", "C", "Mo"};

static double
inv(double a)
{
    return tan(a) - a;
}

int
geom_compute(const sd_params *p, geom_pair *out, sd_err *err)
{
    geom_pair g;
    const char *name[2] = {"pinion", "gear"};

    g.z[0] = p->z1;
    g.z[1] = p->z2;
    g.m = p->module;
    g.alpha0 = p->alpha;
    g.ha = p->addendum_coef;
    g.cs = p->clearance_coef;
    g.rho_star = p->tip_mode == SD_TIP_VALUE ? p->tip_radius
                                             : g.cs / (1.0 - sin(g.alpha0));

    for (int l = 0; l < 2; l++) {
        g.r[l] = g.m * g.z[l] / 2.0;
        g.rb[l] = g.r[l] * cos(g.alpha0);
        g.ra[l] = g.r[l] + g.ha * g.m;
        g.rf[l] = g.r[l] - (g.ha + g.cs) * g.m;
        g.alpha2[l] = M_PI / (2.0 * g.z[l]) + inv(g.alpha0);
        g.root_above_base[l] = g.rf[l] >= g.rb[l];
    }
    g.a = g.r[0] + g.r[1];
    g.pb = M_PI * g.m * cos(g.alpha0);
    g.N1N2 = g.a * sin(g.alpha0);

    double s_mi = g.N1N2 - sqrt(g.ra[1] * g.ra[1] - g.rb[1] * g.rb[1]);
    double s_mo = sqrt(g.ra[0] * g.ra[0] - g.rb[0] * g.rb[0]);
    g.s[GEOM_MI] = s_mi;
    g.s[GEOM_MO] = s_mo;
    g.s[GEOM_A] = s_mo - g.pb;
    g.s[GEOM_C] = s_mi + g.pb;
    g.s[GEOM_P] = g.rb[0] * tan(g.alpha0);
    g.eps_m = (s_mo - s_mi) / g.pb;

    /* Checks of MODEL.md 1.2, and the rack tip radius that fits the dedendum. */
    if (g.rho_star > g.cs / (1.0 - sin(g.alpha0)) + 1e-12)
        return sd_err_set(err, SD_EGEOM,
                          "tip_radius %.4g is larger than the clearance allows "
                          "(at most c*/(1-sin alpha0) = %.4g)",
                          g.rho_star, g.cs / (1.0 - sin(g.alpha0)));
    for (int l = 0; l < 2; l++) {
        if (g.rf[l] <= 0.0)
            return sd_err_set(err, SD_EGEOM, "%s root radius is not positive", name[l]);
        /* Tooth thickness at the tip: half angle alpha2 - inv(alpha_a) > 0. */
        double alpha_a = acos(g.rb[l] / g.ra[l]);
        if (g.alpha2[l] - inv(alpha_a) <= 0.0)
            return sd_err_set(err, SD_EGEOM, "%s teeth are pointed (z%d = %d): "
                              "no tooth thickness at the tip circle",
                              name[l], l + 1, g.z[l]);
    }
    /* The generated involute starts where the rack tip line meets the LOA. */
    double lim_p = g.r[0] * sin(g.alpha0) - g.ha * g.m / sin(g.alpha0);
    double lim_g = g.r[1] * sin(g.alpha0) - g.ha * g.m / sin(g.alpha0);
    if (lim_p < 0.0)
        lim_p = 0.0;
    if (lim_g < 0.0)
        lim_g = 0.0;
    if (!(s_mi > lim_p))
        return sd_err_set(err, SD_EGEOM,
                          "interference: contact would start below the pinion's "
                          "involute (s_Mi = %.4g mm, needs > %.4g mm)",
                          s_mi * 1e3, lim_p * 1e3);
    if (!(g.N1N2 - s_mo > lim_g))
        return sd_err_set(err, SD_EGEOM,
                          "interference: contact would end below the gear's "
                          "involute (N1N2 - s_Mo = %.4g mm, needs > %.4g mm)",
                          (g.N1N2 - s_mo) * 1e3, lim_g * 1e3);
    if (!(g.eps_m > 1.0 && g.eps_m < 2.0))
        return sd_err_set(err, SD_EGEOM,
                          "contact ratio %.6g is outside (1, 2): only pairs with one "
                          "or two teeth in contact are supported", g.eps_m);

    /* Back-side phase offset, MODEL.md 6.3. */
    double q = (s_mi + s_mo - 2.0 * g.rb[0] * (g.alpha0 + g.alpha2[0])) / g.pb;
    g.dphi_k = q - floor(q);

    *out = g;
    return SD_OK;
}

double
geom_zeta(const geom_pair *g, double s)
{
    return s / g->pb;
}

double
geom_phase(const geom_pair *g, double s)
{
    double q = (s - g->s[GEOM_MI]) / g->pb;
    return q - floor(q);
}

double
geom_contact_radius(const geom_pair *g, int l, double s)
{
    double t = l == 0 ? s : g->N1N2 - s;
    return sqrt(g->rb[l] * g->rb[l] + t * t);
}

double
geom_pressure_angle(const geom_pair *g, int l, double s)
{
    double t = l == 0 ? s : g->N1N2 - s;
    return atan2(t, g->rb[l]);
}

double
geom_alpha1(const geom_pair *g, int l, double s)
{
    double t = l == 0 ? s : g->N1N2 - s;
    return t / g->rb[l] - g->alpha2[l];
}

double
geom_rho(const geom_pair *g, int l, double s)
{
    return l == 0 ? s : g->N1N2 - s;
}

double
geom_mesh_period(const geom_pair *g, double n_rpm)
{
    return 60.0 / (n_rpm * g->z[0]);
}
