/* sweep-early.c - sweeps: the early exit of a point against known periodic
 * orbits (sweep_early in sweep.h; basins.c builds the orbits). */
#include <config.h>
#include "sweep-internal.h"

#include <math.h>
#include "period.h"

static double
dist(double x, double v, double rx, double rv)
{
    return fmax(fabs(x - rx), fabs(v - rv));
}

int
sw_early_match(const sweep_early *ea, const traj_point *pts, size_t n)
{
    for (int r = 0; r < ea->n; r++) {
        int p = ea->period[r];
        if (p <= 0 || n < 2 * (size_t)p)
            continue;
        const double *rx = ea->x + ea->off[r], *rv = ea->v + ea->off[r];
        const traj_point *w = pts + (n - 2 * (size_t)p);
        for (int s = 0; s < p; s++) {
            int k = 0;
            while (k < 2 * p && dist(w[k].x, w[k].v, rx[(s + k) % p], rv[(s + k) % p])
                                <= ea->tol)
                k++;
            if (k == 2 * p)
                return r;
        }
    }
    return -1;
}

int
sw_early_after(const sweep_early *ea, const traj *t, int k, unsigned *ring, int *p, double *resid,
               unsigned *modes)
{
    enum { RING = 2 * PERIOD_PMAX };
    ring[k % RING] = t->last.modes;
    size_t n = traj_npoints(t);
    int r = sw_early_match(ea, traj_points(t), n);
    if (r < 0)
        return 0;
    int q = ea->period[r];
    const traj_point *pts = traj_points(t) + (n - 2 * (size_t)q);
    double res = 0.0;
    for (int u = 0; u < q; u++)
        res = fmax(res, dist(pts[u + q].x, pts[u + q].v, pts[u].x, pts[u].v));
    unsigned md = 0;
    for (int u = 0; u < q && u <= k; u++)
        md |= ring[(k - u) % RING];
    *p = q;
    *resid = res;
    *modes = md;
    return 1;
}

int
sw_early_transient(sweep_ws *w, const sweep *sw, const sweep_env *env, int *p, double *resid,
                   unsigned *modes, sd_err *err)
{
    /* The modes of the latest periods (a match needs 2p <= 2 PERIOD_PMAX). */
    unsigned ring[SW_EARLY_RING];
    traj *t = &w->t;
    *p = 0;
    *resid = 0.0;
    *modes = 0;
    for (int k = 0; k < sw->spec.transient; k++) {
        /* traj_run continues to the last bit: N runs of one period are one
         * run of N. */
        int rc = traj_run(t, &w->m, 1, env->cancel, err);
        w->steps += t->last.steps;
        if (rc != SD_OK)
            return rc;
        if (sw_early_after(env->early, t, k, ring, p, resid, modes))
            return SD_OK;
    }
    return SD_OK;
}
