/* cmd-reset.c - reset: parameters back to their defaults. */
#include <config.h>
#include <string.h>
#include "cmd.h"
#include "format.h"
#include "session.h"

static enum cmd_retval
cmd_reset_exec(struct session *s, const struct cmd_args *a)
{
    int argc = a->argc;
    char **argv = a->argv;
    sd_params p = s->params, before = s->params;
    sd_err err;

    int all = argc == 1 || (argc == 2 && strcmp(argv[1], "all") == 0);
    if (all) {
        params_default(&p);
    } else {
        for (int i = 1; i < argc; i++) {
            if (fmt_is_group(argv[i])) {
                for (size_t k = 0; k < params_count; k++)
                    if (strcmp(params_table[k].group, argv[i]) == 0)
                        params_reset_one(&p, &params_table[k]);
                continue;
            }
            const param_desc *d = params_lookup(argv[i], &err);
            if (d == NULL) {
                sess_error(s, "reset: %s", err.msg);
                return CMD_ERROR;
            }
            params_reset_one(&p, d);
        }
    }
    if (sess_commit_params(s, &p, &err) != SD_OK) {
        sess_error(s, "reset: gear pair refused: %s; nothing changed", err.msg);
        return CMD_ERROR;
    }
    if (all) {
        s->tr_dirty = 1;      /* the next run starts from rest */
        char *words[1] = {(char *)"reset"};
        sess_replay_add(s, 1, words);   /* forgets what came before */
    } else {
        sess_replay_params(s, &before);
    }
    return CMD_OK;
}

static const char *const reset_words[] = {
    "all", "gear", "operating", "lubricant", "model", "study", "numerics", "display", NULL
};

const struct cmd_entry cmd_reset_entry = {
    .name = "reset",
    .args = "[all|GROUP|NAME]...",
    .help = "restore defaults (all, a group, or named parameters)",
    .longhelp =
        "Restores parameters to their defaults: all of them (no argument or\n"
        "`all`, which also restarts the trajectory from rest at the next\n"
        "`run`), one group, or the named ones. Like `set`, all or nothing.",
    .min_args = 0, .max_args = -1,
    .complete = CMPL_PARAM,
    .words = reset_words,
    /* Not CMD_STATE: a full reset records `reset`, a partial one the
     * canonical `set` of what it changed. */
    .exec = cmd_reset_exec
};
