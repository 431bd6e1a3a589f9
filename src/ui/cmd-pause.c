/* cmd-pause.c - pause: wait, interruptibly (gnuplot's pause). */
#include <config.h>
#include <time.h>
#include "cmd.h"
#include "session.h"

static enum cmd_retval
cmd_pause_exec(struct session *s, const struct cmd_args *a)
{
    char **argv = a->argv;
    double sec;
    if (cmd_arg_double(s, argv[1], "pause: seconds", &sec) != 0)
        return CMD_ERROR;
    if (sec < 0 || sec > 86400) {
        sess_error(s, "pause: seconds must be in [0, 86400], got %s", argv[1]);
        return CMD_ERROR;
    }
    /* Sleep in 10 ms slices so Ctrl-C is noticed at once. */
    long slices = (long)(sec * 100.0 + 0.5);
    struct timespec ts = {0, 10 * 1000 * 1000};
    for (long i = 0; i < slices; i++) {
        if (sd_interrupted) {
            sess_error(s, "pause: interrupted");
            return CMD_ERROR;
        }
        nanosleep(&ts, NULL);
    }
    return CMD_OK;
}

const struct cmd_entry cmd_pause_entry = {
    .name = "pause",
    .args = "SECONDS",
    .help = "wait SECONDS (Ctrl-C interrupts)",
    .longhelp = "Waits, for demonstrations and scripted screens. Like every long\n"
                "command it stops at Ctrl-C and returns to the prompt.",
    .min_args = 1, .max_args = 1,
    .flags = CMD_SLOW,
    .exec = cmd_pause_exec
};
