/* cmd-ic.c - ic: start the trajectory from a given state. */
#include <config.h>
#include <stdio.h>
#include "cmd.h"
#include "session.h"

static enum cmd_retval
cmd_ic_exec(struct session *s, const struct cmd_args *a)
{
    char **argv = a->argv;
    double x, v;
    /* The ranges of x0 and v0 (it took 1e308, which then ran to NaN). */
    if (cmd_arg_param(s, "ic", "x0", argv[1], &x) != 0 || cmd_arg_param(s, "ic", "v0", argv[2], &v) != 0)
        return CMD_ERROR;
    if (sess_model(s) != 0)
        return CMD_ERROR;
    sd_err err;
    if (traj_set_state(&s->tr, &s->mdl, x, v, &err) != SD_OK) {
        sess_error(s, "ic: %s", err.msg);
        return CMD_ERROR;
    }
    s->tr_dirty = 0;
    snprintf(s->start_desc, sizeof s->start_desc, "state");
    return CMD_OK;
}

const struct cmd_entry cmd_ic_entry = {
    .name = "ic",
    .args = "X V",
    .help = "start the trajectory at x = X, x' = V (tau = 0; logs cleared)",
    .longhelp = "Sets the state the next `run` starts from, at tau = 0, and clears the\n"
                "history, Poincare points and logs. The contact mode follows from X.",
    .min_args = 2, .max_args = 2,
    .flags = CMD_STATE,
    .exec = cmd_ic_exec
};
