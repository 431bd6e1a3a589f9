/* cmd-period.c - period: motion type of the current trajectory. */
#include <config.h>
#include "cmd.h"
#include "dyn.h"
#include "session.h"

static enum cmd_retval
cmd_period_exec(struct session *s, int argc, char **argv)
{
    (void)argc;
    (void)argv;
    dyn_motion dm;
    if (dyn_motion_of(s, &dm) != 0)
        return CMD_ERROR;
    char name[40];
    dyn_motion_name(&dm, name, sizeof name);
    if (dm.cls == PERIOD_PERIODIC)
        fprintf(s->out, "motion: %s (max |P(m+%d) - P(m)| = %.3g < tol %.3g over %zu points)\n",
                name, dm.pi.p, dm.pi.resid, dm.pi.tol, dm.pi.npts);
    else
        fprintf(s->out, "motion: %s (no period <= %d: smallest residual %.3g > tol %.3g over "
                "%zu points; lambda1 = %.6g per unit tau, lyap_tol %g)\n", name, PERIOD_PMAX,
                dm.pi.resid, dm.pi.tol, dm.pi.npts, dm.lambda, s->params.lyap_tol);
    return CMD_OK;
}

const struct cmd_entry cmd_period_entry = {
    .name = "period",
    .usage = "",
    .help = "motion type: P-n from the Poincare points, else by the exponent",
    .longhelp =
        "Looks for the smallest p <= 64 with max |P(m+p) - P(m)| < tol (in\n"
        "units of D) over the last `keep` Poincare points. Without a period,\n"
        "the top Lyapunov exponent decides: chaos above `lyap_tol`, else\n"
        "quasi-periodic (or a transient still running).",
    .min_args = 0, .max_args = 0,
    .exec = cmd_period_exec
};
