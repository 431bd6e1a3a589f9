/* cmd-echo.c - echo: print its arguments (readable logs and golden files). */
#include <config.h>
#include <stdio.h>
#include "cmd.h"
#include "session.h"

static enum cmd_retval
cmd_echo_exec(struct session *s, const struct cmd_args *a)
{
    int argc = a->argc;
    char **argv = a->argv;
    for (int i = 1; i < argc; i++)
        fprintf(s->out, "%s%s", i > 1 ? " " : "", argv[i]);
    fputc('\n', s->out);
    return CMD_OK;
}

const struct cmd_entry cmd_echo_entry = {
    .name = "echo",
    .args = "[TEXT]...",
    .help = "print TEXT (quote it to keep spaces or ';')",
    .longhelp = "Prints its arguments separated by single spaces. Useful to label\n"
                "the output of command files.",
    .min_args = 0, .max_args = -1,
    .flags = CMD_FREE_WORDS,
    .exec = cmd_echo_exec
};
