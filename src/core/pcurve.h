/*
 * pcurve.h - functions of the mesh phase with sharp jumps.
 *
 * Every mesh quantity (stiffness, load sharing, friction, h) is smooth inside
 * the double-tooth zone phi in [0, phi_s) and the single-tooth zone
 * [phi_s, 1), phi_s = eps_m - 1, and jumps at 0 and phi_s.  A pcurve stores
 * each zone on its own uniform grid with both end nodes (the left and right
 * limits at the jumps are nodes of their own, MODEL.md 2.8), so no
 * interpolation ever crosses a switch.  Evaluation names the zone
 * explicitly: an integrator step that ends exactly at a switch evaluates the
 * zone it is integrating, not the one that starts at its end point.
 *
 * Storage: v[0 .. n1-1] holds zone 0 at phi_i = i phi_s/(n1-1); v[n1 ..
 * n1+n2-1] holds zone 1 at phi_s + j (1-phi_s)/(n2-1).  Owned by the pcurve.
 */
#ifndef SD_PCURVE_H
#define SD_PCURVE_H

#include <stddef.h>
#include "sd.h"

enum { PC_DOUBLE = 0, PC_SINGLE = 1 };   /* zone indices */

typedef struct pcurve {
    double phi_s;             /* zone boundary eps_m - 1, in (0,1) */
    size_t n1, n2;            /* nodes in zone 0 and zone 1 (>= 2 each) */
    double *v;                /* n1 + n2 values, owned */
} pcurve;

/* Allocate a curve for a table of about n nodes per period, split between
 * the zones in proportion to their length (at least 8 nodes each). */
int pcurve_alloc(pcurve *c, double phi_s, size_t n, sd_err *err);
void pcurve_free(pcurve *c);
int pcurve_copy(pcurve *dst, const pcurve *src, sd_err *err);

/* Phase of node i (0 <= i < n1 + n2) and its zone. */
double pcurve_node_phi(const pcurve *c, size_t i);
int pcurve_node_zone(const pcurve *c, size_t i);

/* The zone of phase phi in [0,1): PC_DOUBLE below phi_s, else PC_SINGLE. */
static inline int
pcurve_zone(const pcurve *c, double phi)
{
    return phi < c->phi_s ? PC_DOUBLE : PC_SINGLE;
}

/* Linear interpolation in the given zone; phi is clamped into that zone's
 * closed interval, so zone-end evaluations give the one-sided limits. */
static inline double
pcurve_eval_zone(const pcurve *c, int zone, double phi)
{
    double u;
    const double *v;
    size_t n;
    if (zone == PC_DOUBLE) {
        u = phi / c->phi_s;
        v = c->v;
        n = c->n1;
    } else {
        u = (phi - c->phi_s) / (1.0 - c->phi_s);
        v = c->v + c->n1;
        n = c->n2;
    }
    u *= (double)(n - 1);
    if (u <= 0.0)
        return v[0];
    if (u >= (double)(n - 1))
        return v[n - 1];
    size_t i = (size_t)u;
    double f = u - (double)i;
    return v[i] + f * (v[i + 1] - v[i]);
}

/* Evaluation in the zone phi falls in (right-continuous at the jumps). */
static inline double
pcurve_eval(const pcurve *c, double phi)
{
    return pcurve_eval_zone(c, pcurve_zone(c, phi), phi);
}

/* Mean over one period by composite Simpson/trapezoid on each zone (the
 * zones are integrated separately, so the jumps cost no accuracy). */
double pcurve_mean(const pcurve *c);

#endif /* SD_PCURVE_H */
