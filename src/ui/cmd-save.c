/* cmd-save.c - save: a command file that reproduces the current state. */
#include <config.h>
#include <stdio.h>
#include <string.h>
#include "cmd.h"
#include "session.h"
#include "util.h"

static enum cmd_retval
cmd_save_exec(struct session *s, const struct cmd_args *args)
{
    char **argv = args->argv;
    afile a;
    char msg[300];
    fflush(s->out);   /* "-" writes to standard output: keep the order */
    if (afile_open(&a, argv[1], msg, sizeof msg) != 0) {
        sess_error(s, "save: %s", msg);
        return CMD_ERROR;
    }
    fprintf(a.f, "# spurdyn %s session: `source` this file (or spurdyn -b FILE) to rebuild\n"
                 "# the parameters and the current results, in the order they were made.\n"
                 "reset\n", PACKAGE_VERSION);
    size_t first = 0;
    for (size_t i = 0; i < s->nreplay; i++)
        if (strncmp(s->replay[i], "reset", 5) == 0
            && (s->replay[i][5] == '\0' || strcmp(s->replay[i] + 5, " all") == 0))
            first = i + 1;   /* "reset" is written above */
    for (size_t i = first; i < s->nreplay; i++)
        fprintf(a.f, "%s\n", s->replay[i]);
    if (afile_commit(&a, msg, sizeof msg) != 0) {
        sess_error(s, "save: %s", msg);
        return CMD_ERROR;
    }
    return CMD_OK;
}

const struct cmd_entry cmd_save_entry = {
    .name = "save",
    .args = "FILE|-",
    .help = "write a command file that reproduces the current state",
    .longhelp =
        "Writes the commands that changed the parameters or built the current\n"
        "results since the last full reset, in order, after a `reset`: `source\n"
        "FILE` in a new session rebuilds the same state, trajectory included.\n"
        "Parameters are written as `set NAME=VALUE` with full names and exact\n"
        "values, whatever was typed and however they changed (set, reset NAME,\n"
        "gear load, the keys of `view`); runs as the periods actually\n"
        "integrated (an interrupted `run` as the part it kept, a bare `run` as\n"
        "its count); an interrupted sweep is replayed whole. Output-only\n"
        "commands (show, plot, export, ...) are not written. `-` writes to\n"
        "standard output; a symbolic link keeps pointing at the new file.",
    .min_args = 1, .max_args = 1,
    .flags = CMD_WRITES,
    .complete = CMPL_FILE,
    .exec = cmd_save_exec
};
