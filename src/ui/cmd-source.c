/* cmd-source.c - source: run a command file. */
#include <config.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include "cmd.h"
#include "repl.h"
#include "session.h"

static enum cmd_retval
cmd_source_exec(struct session *s, const struct cmd_args *a)
{
    char **argv = a->argv;
    /* A file that cannot be opened, in the command's words (repl_run_file
     * also runs the program's own scripts, and said "cannot open" alone). */
    if (argv[1][0] == '\0') {
        sess_error(s, "source: the file name is empty");
        return CMD_ERROR;
    }
    if (strcmp(argv[1], "-") != 0) {
        FILE *f = fopen(argv[1], "r");
        if (f == NULL) {
            sess_error(s, "source: cannot open %s: %s", argv[1], strerror(errno));
            return CMD_ERROR;
        }
        fclose(f);
    }
    return repl_run_file(s, argv[1]) == 0 ? CMD_OK : CMD_ERROR;
}

const struct cmd_entry cmd_source_entry = {
    .name = "source",
    .alias = "load",
    .args = "FILE",
    .help = "run the commands of FILE",
    .longhelp = "Runs FILE line by line as if typed (\"-\" is standard input).\n"
                "Errors name FILE:LINE. Files may source others, up to 16 deep and\n"
                "100000 lines from nested files in all; past either every file stops.\n"
                "A line over 1 MiB, or a file that cannot be read (a directory), is\n"
                "an error. With -e the first failing command stops every file; Ctrl-C\n"
                "stops the command running and the rest of every file being sourced.",
    .min_args = 1, .max_args = 1,
    .complete = CMPL_FILE,
    .exec = cmd_source_exec
};
