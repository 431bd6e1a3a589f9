/* cmd-view.c - view: the full-screen explorer (interactive, ncurses). */
#include <config.h>
#include "cmd.h"
#include "session.h"
#include "view.h"

static enum cmd_retval
cmd_view_exec(struct session *s, const struct cmd_args *a)
{
    int argc = a->argc;
    char **argv = a->argv;
    /* Without ncurses view_run says the view is not available. */
    return view_run(s, argc > 1 ? argv[1] : NULL) == 0 ? CMD_OK : CMD_ERROR;
}

static const char *const view_words[] = {"all", "phase", "poincare", "force", "sweep", NULL};

const struct cmd_entry cmd_view_entry = {
    .name = "view",
    .args = "[all|phase|poincare|force|sweep]",
    .help = "full-screen explorer: panes that follow parameter nudges (keys: ?)",
    .longhelp =
        "Takes the terminal (ncurses) for four panes: the phase portrait of\n"
        "the kept periods with their Poincare points (o), the Poincare map,\n"
        "the force history of the last periods, and the current sweep;\n"
        "WHAT shows one of them alone. The status line shows Fm, omega, xi,\n"
        "eps, D and impacts (under `mapping operating`, where omega, Fm and\n"
        "eps follow: torque, speed, xi or mesh_damping, static_te, D and\n"
        "impacts, stepped in N m, rpm, N s/m and um), the period reached and\n"
        "the motion type. A\n"
        "nudge is applied like `set` (same checks; the tables are reused),\n"
        "and the trajectory then runs on from where it is for transient +\n"
        "keep periods, a few periods at a time, while the keys still work.\n"
        "`q` or Ctrl-C returns to the prompt with the parameters and the\n"
        "trajectory kept. Interactive only; not in builds without ncurses.\n"
        "Keys:\n"
        VIEW_KEYS_TEXT,
    .min_args = 0, .max_args = 1,
    .flags = CMD_NEEDS_TTY,
    .complete = CMPL_WORDS,
    .words = view_words,
    .exec = cmd_view_exec
};
