/* cmd-state.c - state: the end state of the trajectory. */
#include <config.h>
#include "cmd.h"
#include "core/integrate.h"
#include "session.h"

static enum cmd_retval
cmd_state_exec(struct session *s, const struct cmd_args *a)
{
    char **argv = a->argv;
    (void)argv;
    if (sess_model(s) != 0)
        return CMD_ERROR;
    const integ_state *st = &s->tr.st;
    if (!s->tr.started || s->tr_dirty) {
        fprintf(s->out, "state: at rest, not started (x0 %g, v0 %g): `run` starts here\n",
                s->params.x0, s->params.v0);
        return CMD_OK;
    }
    fprintf(s->out, "period %lld, tau %.17g: x %.17g, v %.17g, mode %s\n",
            (long long)st->m, integ_tau(st, &s->mdl), st->x, st->v, integ_mode_name(st->mode));
    return CMD_OK;
}

const struct cmd_entry cmd_state_entry = {
    .name = "state",
    .args = "",
    .help = "the current state: period, tau, x, v, contact mode",
    .longhelp = "Prints where the next `run` continues from.",
    .min_args = 0, .max_args = 0,
    .exec = cmd_state_exec
};
