/* cmd-reset.c - reset: parameters back to their defaults. */
#include <config.h>
#include <string.h>
#include "cmd.h"
#include "format.h"
#include "session.h"

static const char *const reset_words[] = {
    "all", "gear", "operating", "lubricant", "model", "study", "numerics", "display", NULL
};

static enum cmd_retval
cmd_reset_exec(struct session *s, const struct cmd_args *a)
{
    int argc = a->argc;
    char **argv = a->argv;
    sd_params p = s->params, before = s->params;
    sd_err err;

    int all = argc == 1;
    for (int i = 1; i < argc; i++) {
        const char *word;
        const param_desc *d;
        char msg[512];
        int r = fmt_resolve(argv[i], reset_words, &word, &d, msg, sizeof msg);
        if (r == 0) {
            sess_error(s, "reset: %s", msg);
            return CMD_ERROR;
        }
        if (r == 1 && strcmp(word, "all") == 0) {
            if (argc > 2) {
                sess_error(s, "reset: all resets everything and takes no other argument; "
                              "nothing changed");
                return CMD_ERROR;
            }
            all = 1;
        } else if (r == 1) {
            for (size_t k = 0; k < params_count; k++)
                if (strcmp(params_table[k].group, word) == 0)
                    params_reset_one(&p, &params_table[k]);
        } else {
            params_reset_one(&p, d);
        }
    }
    if (all)
        params_default(&p);
    int crc = sess_commit_params(s, &p, &err);
    if (crc != SD_OK) {
        /* As set: the operating point's refusals (SD_EPOINT) name
         * themselves; it was "gear pair refused" for them too. */
        sess_error(s, crc == SD_EPOINT ? "reset: %s; nothing changed"
                                       : "reset: gear pair refused: %s; nothing changed",
                   err.msg);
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

const struct cmd_entry cmd_reset_entry = {
    .name = "reset",
    .args = "[all|GROUP|NAME]...",
    .help = "restore defaults (all, a group, or named parameters)",
    .longhelp =
        "Restores parameters to their defaults: all of them (no argument or\n"
        "`all`, which also restarts the trajectory from rest at the next\n"
        "`run`), one group, or the named ones. Like `set`, all or nothing.\n"
        "Words and names may be abbreviated to a prefix unique among both.",
    .min_args = 0, .max_args = -1,
    .complete = CMPL_PARAM,
    .words = reset_words,
    /* Not CMD_STATE: a full reset records `reset`, a partial one the
     * canonical `set` of what it changed. */
    .exec = cmd_reset_exec
};
