/* cmd-transient.c - transient: periods from rest to steady state. */
#include <config.h>
#include "cmd.h"
#include "dyn.h"
#include "session.h"

static enum cmd_retval
cmd_transient_exec(struct session *s, const struct cmd_args *a)
{
    char **argv = a->argv;
    (void)argv;
    dyn_motion dm;
    if (dyn_motion_of(s, &dm) != 0)
        return CMD_ERROR;
    char name[40];
    dyn_motion_name(&dm, name, sizeof name);
    if (dm.cls != PERIOD_PERIODIC || dm.pi.transient < 0)
        fprintf(s->out, "transient: not settled (%s; %zu points since the start, period_tol %.3g)\n",
                name, traj_npoints(&s->tr), dm.pi.tol);
    else
        fprintf(s->out, "transient: %lld forcing periods (= mesh periods) to steady state "
                "(%s, period_tol %.3g, confirmed over %d periods)\n", (long long)dm.pi.transient,
                name, dm.pi.tol, PERIOD_WINDOW);
    return CMD_OK;
}

const struct cmd_entry cmd_transient_entry = {
    .name = "transient",
    .args = "",
    .help = "forcing (mesh) periods from the start to steady state",
    .longhelp =
        "The first period m after which |P(m'+p) - P(m')| < period_tol holds for\n"
        "every later m' (confirmed over 50 periods), with p the detected\n"
        "period, counted from the start of the trajectory (`run --from-rest`).",
    .min_args = 0, .max_args = 0,
    .exec = cmd_transient_exec
};
