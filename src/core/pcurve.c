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
    if (c->v == NULL)
        return sd_err_set(err, SD_ENOMEM, "out of memory for a %zu-node table", n1 + n2);
    return SD_OK;
}

void
pcurve_free(pcurve *c)
{
    if (c != NULL) {
        free(c->v);
        c->v = NULL;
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

/* Trapezoid rule on one zone's uniform grid: exact for the piecewise-linear
 * interpolant that pcurve_eval uses, so the mean matches the evaluated curve. */
static double
zone_integral(const double *v, size_t n, double len)
{
    double s = 0.5 * (v[0] + v[n - 1]);
    for (size_t i = 1; i + 1 < n; i++)
        s += v[i];
    return s * len / (double)(n - 1);
}

double
pcurve_mean(const pcurve *c)
{
    return zone_integral(c->v, c->n1, c->phi_s)
           + zone_integral(c->v + c->n1, c->n2, 1.0 - c->phi_s);
}
