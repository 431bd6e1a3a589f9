/*
 * loadshare.h - load sharing ratio between the tooth pairs (MODEL.md 3, 2.7).
 *
 * Three laws (SD_LSR_* of params.h):
 *   linear     the reconstructed Pedrero-type law of MODEL.md 3 (default):
 *              1/3 -> 2/3 over the first double zone, 1 in the single zone,
 *              2/3 -> 1/3 over the second double zone;
 *   stiffness  L_c = k_c / sum k, uncoupled single-pair stiffnesses;
 *   coupled    L_1 = (c22 - c12)/(c11 + c22 - 2 c12) of the compliance
 *              matrix (2.7) with kappa = coupling.
 * Evaluation by phase names the zone (pcurve.h), so the one-sided values at
 * the switches are explicit; both sides use the same functions at their own
 * pair positions (MODEL.md 6.3).
 */
#ifndef SD_LOADSHARE_H
#define SD_LOADSHARE_H

#include "sd.h"
#include "geometry.h"
#include "stiffness.h"

enum { LSR_RISING = 0, LSR_FALLING = 1 };   /* branches of the linear law */

/* The linear law at contact position s on the zeta intervals of MODEL.md 3
 * (half open: zeta_A and zeta_C belong to the single zone; 0 outside the
 * path of contact [s_Mi, s_Mo]). */
double lsr_linear(const geom_pair *g, double s);
/* One double-zone branch of the linear law at s, without the interval test:
 * rising 1/3 (1 + (zeta - zeta_Mi)/(eps_m - 1)), falling
 * 1/3 (1 + (zeta_Mo - zeta)/(eps_m - 1)). */
double lsr_linear_branch(const geom_pair *g, double s, int branch);

/* Shares of pair 1 and 2 by law from an evaluated mesh point k (the
 * stiffness laws read k; the linear law reads only the positions). */
int lsr_from_mesh(const geom_pair *g, int law, const stiff_mesh *k, double L[2],
                  sd_err *err);
/* Shares at phase phi of a side in a zone.  m may be NULL for the linear
 * law; the stiffness laws need it.  Single zone: L = {1, 0}. */
int lsr_at(const stiff_model *m, const geom_pair *g, int law, int side, double phi,
           int zone, double L[2], sd_err *err);

/* Name of a law ("linear", "stiffness", "coupled"). */
const char *lsr_name(int law);

#endif /* SD_LOADSHARE_H */
