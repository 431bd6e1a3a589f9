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
 *
 * Representation between the nodes.  A new curve is piecewise linear.
 * pcurve_spline turns it into a cubic spline per zone (MODEL.md 6.5): d2[]
 * then holds the spline's second derivative at every node, and evaluation
 * and the mean follow the spline.  The spline is C2 inside each zone, so an
 * RK4 step that contains nodes meets only a jump of the third derivative
 * (a local error O(h^5) per node, fourth order overall), where the linear
 * interpolant's slope jumps (O(h^3) per node, second order).  Curves with
 * a jump or a cusp inside a zone (the sliding signs, the friction
 * coefficients at the pitch point) stay linear.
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
    double *d2;               /* n1 + n2 spline second derivatives, owned; NULL: linear */
} pcurve;

/* Allocate a curve for a table of about n nodes per period, split between
 * the zones in proportion to their length (at least 8 nodes each). */
int pcurve_alloc(pcurve *c, double phi_s, size_t n, sd_err *err);
void pcurve_free(pcurve *c);
int pcurve_copy(pcurve *dst, const pcurve *src, sd_err *err);

/* Make the curve a cubic spline through its nodes, one per zone, with end
 * slopes from the four-point one-sided difference of the zone's own nodes
 * (error O(dphi^3), so the spline is O(dphi^4) accurate up to the zone
 * ends; data that is linear or cubic in phi are reproduced exactly).  Call
 * it after the values are filled; calling it again recomputes d2. */
int pcurve_spline(pcurve *c, sd_err *err);

/* Phase of node i (0 <= i < n1 + n2) and its zone. */
double pcurve_node_phi(const pcurve *c, size_t i);
int pcurve_node_zone(const pcurve *c, size_t i);

/* The zone of phase phi in [0,1): PC_DOUBLE below phi_s, else PC_SINGLE. */
static inline int
pcurve_zone(const pcurve *c, double phi)
{
    return phi < c->phi_s ? PC_DOUBLE : PC_SINGLE;
}

/* Interpolation in the given zone (linear, or the spline of
 * pcurve_spline); phi is clamped into that zone's closed interval, so
 * zone-end evaluations give the one-sided limits (the node values). */
static inline double
pcurve_eval_zone(const pcurve *c, int zone, double phi)
{
    double u, len;
    const double *v, *d2;
    size_t n, off;
    if (zone == PC_DOUBLE) {
        u = phi / c->phi_s;
        len = c->phi_s;
        off = 0;
        n = c->n1;
    } else {
        u = (phi - c->phi_s) / (1.0 - c->phi_s);
        len = 1.0 - c->phi_s;
        off = c->n1;
        n = c->n2;
    }
    v = c->v + off;
    u *= (double)(n - 1);
    if (u <= 0.0)
        return v[0];
    if (u >= (double)(n - 1))
        return v[n - 1];
    size_t i = (size_t)u;
    double f = u - (double)i;
    double lin = v[i] + f * (v[i + 1] - v[i]);
    if (c->d2 == NULL)
        return lin;
    /* Cubic spline on [i, i+1] in moment form:
     * s = lin - dx^2/6 f (1 - f) [(2 - f) d2_i + (1 + f) d2_{i+1}]. */
    d2 = c->d2 + off;
    double dx = len / (double)(n - 1), g = 1.0 - f;
    return lin - dx * dx / 6.0 * f * g * ((1.0 + g) * d2[i] + (1.0 + f) * d2[i + 1]);
}

/* Evaluation in the zone phi falls in (right-continuous at the jumps). */
static inline double
pcurve_eval(const pcurve *c, double phi)
{
    return pcurve_eval_zone(c, pcurve_zone(c, phi), phi);
}

/* Mean over one period of the evaluated curve, each zone integrated
 * exactly (trapezoid for a linear curve, plus the spline's correction
 * -dx^3 (d2_i + d2_{i+1})/24 per interval); the zones are integrated
 * separately, so the jumps cost no accuracy. */
double pcurve_mean(const pcurve *c);

#endif /* SD_PCURVE_H */
