/* cmd-quit.c - quit: leave spurdyn. */
#include <config.h>
#include "cmd.h"
#include "session.h"

static enum cmd_retval
cmd_quit_exec(struct session *s, const struct cmd_args *a)
{
    int argc = a->argc;
    char **argv = a->argv;
    long code = s->nerr > 0 && !s->interactive ? 1 : 0;
    if (argc > 1 && cmd_arg_int(s, argv[1], "quit: exit status", 0, 255, &code) != 0)
        return CMD_ERROR;
    s->quit = 1;
    s->quit_status = (int)code;
    s->quit_given = argc > 1;
    s->quit_nerr = s->nerr;
    return CMD_EXIT;
}

const struct cmd_entry cmd_quit_entry = {
    .name = "quit",
    .alias = "exit",
    .args = "[STATUS]",
    .help = "leave spurdyn (Ctrl-D does the same)",
    .longhelp = "Leaves the program. The exit status is STATUS if given, else 1 if\n"
                "a command failed in a script or batch run, else 0.",
    .min_args = 0, .max_args = 1,
    .exec = cmd_quit_exec
};
