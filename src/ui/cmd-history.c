/* cmd-history.c - history: the lines executed in this session. */
#include <config.h>
#include <stdio.h>
#include "cmd.h"
#include "session.h"

static enum cmd_retval
cmd_history_exec(struct session *s, int argc, char **argv)
{
    long n = (long)s->hist_n;
    if (argc > 1 && cmd_arg_int(s, argv[1], "count", 0, SESS_HISTORY_MAX, &n) != 0)
        return CMD_ERROR;
    if (n > (long)s->hist_n)
        n = (long)s->hist_n;
    for (size_t k = s->hist_total - (size_t)n; k < s->hist_total; k++)
        fprintf(s->out, "%5zu  %s\n", k + 1, s->hist[k % SESS_HISTORY_MAX]);
    return CMD_OK;
}

const struct cmd_entry cmd_history_entry = {
    .name = "history",
    .usage = "[N]",
    .help = "list the last N command lines of this session",
    .longhelp = "Lists the command lines entered so far (at most 1000 are kept).\n"
                "At the prompt, the history is also saved in\n"
                "$XDG_STATE_HOME/spurdyn/history ($SPURDYN_HISTORY overrides).",
    .min_args = 0, .max_args = 1,
    .exec = cmd_history_exec
};
