/* loadshare.c - load sharing laws (see loadshare.h, MODEL.md 3 and 2.7). */
#include <config.h>
#include "loadshare.h"

#include <string.h>
#include "pcurve.h"

double
lsr_linear_branch(const geom_pair *g, double s, int branch)
{
    double zeta = s / g->pb;
    double d = g->eps_m - 1.0;
    if (branch == LSR_RISING)
        return (1.0 + (zeta - g->s[GEOM_MI] / g->pb) / d) / 3.0;
    return (1.0 + (g->s[GEOM_MO] / g->pb - zeta) / d) / 3.0;
}

double
lsr_linear(const geom_pair *g, double s)
{
    /* The zone bounds are compared in s, where they are exact: zeta_Mo - 1
     * is s_A/pb and zeta_Mi + 1 is s_C/pb. */
    if (s < g->s[GEOM_MI] || s > g->s[GEOM_MO])
        return 0.0;
    if (s < g->s[GEOM_A])
        return lsr_linear_branch(g, s, LSR_RISING);
    if (s < g->s[GEOM_C])
        return 1.0;
    return lsr_linear_branch(g, s, LSR_FALLING);
}

/* In the double zone a pair in the first half of the path of contact (up to
 * A) is on the rising branch, one in the second half (from C) on the
 * falling branch.  The midpoint of A and C separates them on both sides. */
static int
branch_of(const geom_pair *g, double s)
{
    return s < 0.5 * (g->s[GEOM_A] + g->s[GEOM_C]) ? LSR_RISING : LSR_FALLING;
}

int
lsr_from_mesh(const geom_pair *g, int law, const stiff_mesh *k, double L[2], sd_err *err)
{
    if (k->npairs == 1) {
        L[0] = 1.0;
        L[1] = 0.0;
        return SD_OK;
    }
    switch (law) {
    case SD_LSR_LINEAR:
        /* L1 + L2 = 1 holds exactly in exact arithmetic (MODEL.md 3); take
         * L2 as the complement so that it also holds in floating point. */
        L[0] = lsr_linear_branch(g, k->s[0], branch_of(g, k->s[0]));
        L[1] = 1.0 - L[0];
        return SD_OK;
    case SD_LSR_STIFFNESS:
        L[0] = k->L_stiff[0];
        L[1] = k->L_stiff[1];
        return SD_OK;
    case SD_LSR_COUPLED:
        L[0] = k->L_cpl[0];
        L[1] = k->L_cpl[1];
        return SD_OK;
    default:
        return sd_err_set(err, SD_EINVAL, "unknown load sharing law %d", law);
    }
}

int
lsr_at(const stiff_model *m, const geom_pair *g, int law, int side, double phi, int zone,
       double L[2], sd_err *err)
{
    stiff_mesh k;
    if (law == SD_LSR_LINEAR) {
        memset(&k, 0, sizeof k);
        k.npairs = stiff_positions(g, side, phi, zone, k.s);
        return lsr_from_mesh(g, law, &k, L, err);
    }
    if (law != SD_LSR_STIFFNESS && law != SD_LSR_COUPLED)
        return sd_err_set(err, SD_EINVAL, "unknown load sharing law %d", law);
    if (m == NULL)
        return sd_err_set(err, SD_EINVAL, "the %s load sharing law needs the stiffness model",
                          lsr_name(law));
    int st = stiff_mesh_at(m, side, phi, zone, &k, err);
    if (st != SD_OK)
        return st;
    return lsr_from_mesh(g, law, &k, L, err);
}

const char *
lsr_name(int law)
{
    switch (law) {
    case SD_LSR_LINEAR: return "linear";
    case SD_LSR_STIFFNESS: return "stiffness";
    case SD_LSR_COUPLED: return "coupled";
    default: return "unknown";
    }
}
