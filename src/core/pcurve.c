/* pcurve.c - piecewise mesh-phase curves (see pcurve.h). */
#include <config.h>
#include "pcurve.h"

#include <stdlib.h>
#include <string.h>

int
pcurve_alloc(pcurve *c, double phi_s, size_t n, sd_err *err)
{
    if (!(phi_s > 0.0 && phi_s < 1.0))
        return sd_err_set(err, SD_EINVAL, "zone boundary %g outside (0,1)", phi_s);
    size_t n1 = (size_t)(phi_s * (double)n + 0.5) + 1;
    size_t n2 = (size_t)((1.0 - phi_s) * (double)n + 0.5) + 1;
    if (n1 < 8)
        n1 = 8;
    if (n2 < 8)
        n2 = 8;
    c->phi_s = phi_s;
    c->n1 = n1;
    c->n2 = n2;
    c->v = calloc(n1 + n2, sizeof *c->v);
    c->d2 = NULL;
    if (c->v == NULL)
        return sd_err_set(err, SD_ENOMEM, "out of memory for a %zu-node table", n1 + n2);
    return SD_OK;
}

void
pcurve_free(pcurve *c)
{
    if (c != NULL) {
        free(c->v);
        free(c->d2);
        c->v = NULL;
        c->d2 = NULL;
        c->n1 = c->n2 = 0;
    }
}

int
pcurve_copy(pcurve *dst, const pcurve *src, sd_err *err)
{
    size_t n = src->n1 + src->n2;
    dst->v = malloc(n * sizeof *dst->v);
    if (dst->v == NULL)
        return sd_err_set(err, SD_ENOMEM, "out of memory copying a table");
    memcpy(dst->v, src->v, n * sizeof *dst->v);
    dst->d2 = NULL;
    if (src->d2 != NULL) {
        dst->d2 = malloc(n * sizeof *dst->d2);
        if (dst->d2 == NULL) {
            free(dst->v);
            dst->v = NULL;
            return sd_err_set(err, SD_ENOMEM, "out of memory copying a table");
        }
        memcpy(dst->d2, src->d2, n * sizeof *dst->d2);
    }
    dst->phi_s = src->phi_s;
    dst->n1 = src->n1;
    dst->n2 = src->n2;
    return SD_OK;
}

double
pcurve_node_phi(const pcurve *c, size_t i)
{
    if (i < c->n1)
        return c->phi_s * (double)i / (double)(c->n1 - 1);
    i -= c->n1;
    return c->phi_s + (1.0 - c->phi_s) * (double)i / (double)(c->n2 - 1);
}

int
pcurve_node_zone(const pcurve *c, size_t i)
{
    return i < c->n1 ? PC_DOUBLE : PC_SINGLE;
}

/* Clamped cubic spline through the n >= 4 uniform nodes v of one zone of
 * length len: the moments d2 solve the symmetric tridiagonal system
 *     d2_{i-1} + 4 d2_i + d2_{i+1} = 6 (v_{i+1} - 2 v_i + v_{i-1})/dx^2
 * with the clamped end rows 2 d2_0 + d2_1 = 6 ((v_1 - v_0)/dx - s_0)/dx and
 * d2_{n-2} + 2 d2_{n-1} = 6 (s_n - (v_{n-1} - v_{n-2})/dx)/dx.  The end
 * slopes s_0, s_n are the four-point one-sided differences (exact for
 * cubics).  The matrix is strictly diagonally dominant, so elimination
 * without pivoting is stable; w (n values) is scratch. */
static void
zone_spline(const double *v, size_t n, double len, double *d2, double *w)
{
    double dx = len / (double)(n - 1);
    double s0 = (-11.0 * v[0] + 18.0 * v[1] - 9.0 * v[2] + 2.0 * v[3]) / (6.0 * dx);
    double sn = (11.0 * v[n - 1] - 18.0 * v[n - 2] + 9.0 * v[n - 3] - 2.0 * v[n - 4])
                / (6.0 * dx);
    /* Right-hand sides into d2, forward elimination (w: modified diagonal). */
    d2[0] = 6.0 * ((v[1] - v[0]) / dx - s0) / dx;
    for (size_t i = 1; i + 1 < n; i++)
        d2[i] = 6.0 * (v[i + 1] - 2.0 * v[i] + v[i - 1]) / (dx * dx);
    d2[n - 1] = 6.0 * (sn - (v[n - 1] - v[n - 2]) / dx) / dx;
    w[0] = 2.0;
    for (size_t i = 1; i < n; i++) {
        double r = 1.0 / w[i - 1];
        w[i] = (i + 1 < n ? 4.0 : 2.0) - r;
        d2[i] -= r * d2[i - 1];
    }
    d2[n - 1] /= w[n - 1];
    for (size_t i = n - 1; i-- > 0;)
        d2[i] = (d2[i] - d2[i + 1]) / w[i];
}

int
pcurve_spline(pcurve *c, sd_err *err)
{
    size_t n = c->n1 + c->n2;
    if (c->v == NULL || c->n1 < 4 || c->n2 < 4)
        return sd_err_set(err, SD_EINVAL, "a spline needs at least 4 nodes per zone");
    double *w = malloc(n * sizeof *w);
    if (w == NULL)
        return sd_err_set(err, SD_ENOMEM, "out of memory for a %zu-node spline", n);
    if (c->d2 == NULL) {
        c->d2 = malloc(n * sizeof *c->d2);
        if (c->d2 == NULL) {
            free(w);
            return sd_err_set(err, SD_ENOMEM, "out of memory for a %zu-node spline", n);
        }
    }
    zone_spline(c->v, c->n1, c->phi_s, c->d2, w);
    zone_spline(c->v + c->n1, c->n2, 1.0 - c->phi_s, c->d2 + c->n1, w);
    free(w);
    return SD_OK;
}

/* Exact integral of the evaluated curve over one zone's uniform grid: the
 * trapezoid rule (exact for the linear interpolant) plus, for a spline,
 * -dx^3/24 (d2_i + d2_{i+1}) per interval, so the mean matches the curve. */
static double
zone_integral(const double *v, const double *d2, size_t n, double len)
{
    double dx = len / (double)(n - 1);
    double s = 0.5 * (v[0] + v[n - 1]);
    for (size_t i = 1; i + 1 < n; i++)
        s += v[i];
    s *= dx;
    if (d2 != NULL) {
        double m = 0.5 * (d2[0] + d2[n - 1]);
        for (size_t i = 1; i + 1 < n; i++)
            m += d2[i];
        s -= m * dx * dx * dx / 12.0;
    }
    return s;
}

double
pcurve_mean(const pcurve *c)
{
    return zone_integral(c->v, c->d2, c->n1, c->phi_s)
           + zone_integral(c->v + c->n1, c->d2 != NULL ? c->d2 + c->n1 : NULL, c->n2,
                           1.0 - c->phi_s);
}
