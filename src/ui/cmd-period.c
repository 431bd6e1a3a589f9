/* cmd-period.c - period: motion type of the current trajectory. */
#include <config.h>
#include <math.h>
#include "cmd.h"
#include "dyn.h"
#include "session.h"

static enum cmd_retval
cmd_period_exec(struct session *s, const struct cmd_args *a)
{
    char **argv = a->argv;
    (void)argv;
    dyn_motion dm;
    if (!s->tr.started) {   /* (it said "0 Poincare points: run the trajectory first") */
        sess_error(s, "period: no trajectory yet: use `run` first");
        return CMD_ERROR;
    }
    if (traj_npoints(&s->tr) < 2) {
        sess_error(s, "period: %zu Poincare point%s: the period needs at least 2; run more "
                   "periods", traj_npoints(&s->tr), traj_npoints(&s->tr) == 1 ? "" : "s");
        return CMD_ERROR;
    }
    if (dyn_motion_of(s, &dm) != 0)
        return CMD_ERROR;
    char name[40];
    dyn_motion_name(&dm, name, sizeof name);
    const period_fit *f = &dm.pi.fit;
    if (dm.cls == PERIOD_PERIODIC) {
        fprintf(s->out, "motion: %s (max |P(m+%d) - P(m)| = %.3g < period_tol %.3g over %zu "
                "points)\n", name, dm.pi.p, dm.pi.resid, dm.pi.tol, dm.pi.npts);
    } else if (dm.cls == PERIOD_CONVERGING) {
        char at2[80] = "";
        if (!isnan(f->resid2))
            snprintf(at2, sizeof at2, "; at %d: %.3g", 2 * f->cand, f->resid2);
        fprintf(s->out, "motion: %s (max |P(m+%d) - P(m)| = %.3g < period_tol %.3g%s; but "
                "max |P(m+%d) - P(m)| falls from %.3g to %.3g across the %zu points: still "
                "approaching a P-%d or shorter, run longer)\n", name, f->cand, f->resid,
                dm.pi.tol, at2, f->toward, f->r_first, f->r_last, dm.pi.npts, f->toward);
    } else if (dm.need > 0) {
        fprintf(s->out, "motion: %s (%zu < %zu, %s: no period up to %zu among them; run "
                "%zu more, or `orbit N` for a period N you know)\n", name, dm.pi.npts, dm.need,
                dm.need == 2 * PERIOD_PMAX ? "twice the longest period sought"
                                           : "the kept window (`keep`)",
                dm.pi.npts / 2, dm.need - dm.pi.npts);
    } else
        fprintf(s->out, "motion: %s (no period <= %zu: smallest residual %.3g > period_tol %.3g over "
                "%zu points; lambda1 = %.6g per unit tau, lyap_tol %g)\n", name,
                dm.pi.npts / 2 < PERIOD_PMAX ? dm.pi.npts / 2 : (size_t)PERIOD_PMAX,
                dm.pi.resid, dm.pi.tol, dm.pi.npts, dm.lambda, s->params.lyap_tol);
    return CMD_OK;
}

const struct cmd_entry cmd_period_entry = {
    .name = "period",
    .args = "",
    .help = "motion type: P-n from the Poincare points, else by the exponent",
    .longhelp =
        "Looks for the smallest p <= 64 with max |P(m+p) - P(m)| < period_tol\n"
        "(in units of D) over the last `keep` Poincare points. The recurrence\n"
        "must hold at 2p as well, and no residual at p or at a divisor of p\n"
        "may still fall across the points; otherwise the motion is\n"
        "`converging` (the points spiral into an orbit not reached yet: run\n"
        "longer). Without a period, the top Lyapunov exponent decides: chaos\n"
        "above `lyap_tol`, else quasi-periodic (or a transient still running).\n"
        "Fewer points than the kept window (at most 128, twice the longest\n"
        "period sought) give `too few periods` and how many more to run.",
    .min_args = 0, .max_args = 0,
    .exec = cmd_period_exec
};
