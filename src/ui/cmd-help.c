/* cmd-help.c - help: commands, one command, a parameter, or a search. */
#include <config.h>
#include <string.h>
#include "cmd.h"
#include "format.h"
#include "session.h"

static void
help_entry(struct session *s, const struct cmd_entry *e)
{
    char u[1200];
    cmd_usage_text(e, NULL, u, sizeof u);
    fprintf(s->out, "usage: %s\n", u);
    fprintf(s->out, "  %s\n", e->help);
    if (e->alias != NULL)
        fprintf(s->out, "  alias: %s\n", e->alias);
    cmd_help_options(s->out, e);
    if (e->longhelp != NULL) {
        fputc('\n', s->out);
        const char *c = e->longhelp;
        while (*c) {
            const char *nl = strchr(c, '\n');
            size_t n = nl ? (size_t)(nl - c) : strlen(c);
            fprintf(s->out, "  %.*s\n", (int)n, c);
            c += n + (nl ? 1 : 0);
        }
    }
}

static void
help_param(struct session *s, const param_desc *d)
{
    char range[200], def[48];
    params_format_range(d, range, sizeof range);
    params_format_default(d, def, sizeof def);
    fprintf(s->out, "parameter %s (group %s): %s\n", d->name, d->group, d->help);
    fprintf(s->out, "  value: %s\n", range);
    fprintf(s->out, "  default: %s%s%s\n", def, d->unit[0] ? " " : "", d->unit);
    if (d->dim != SD_DIM_NONE)
        fprintf(s->out, "  units accepted: %s\n", params_units(d->dim));
    fmt_param_header(s->out);
    fmt_param_row(s->out, &s->params, d);
}

static enum cmd_retval
cmd_help_exec(struct session *s, const struct cmd_args *a)
{
    int argc = a->argc;
    char **argv = a->argv;
    if (cmd_flag(a, "--names") || cmd_flag(a, "-names")) {
        for (int i = 0; s->cmds[i] != NULL; i++)
            fprintf(s->out, "%s\n", s->cmds[i]->name);
        return CMD_OK;
    }
    if (argc == 1) {
        fprintf(s->out, "Commands (any unique prefix works; `help NAME` for details):\n");
        for (int i = 0; s->cmds[i] != NULL; i++)
            fprintf(s->out, "  %-12s %s\n", s->cmds[i]->name, s->cmds[i]->help);
        fprintf(s->out, "Lines: ';' separates commands, '#' starts a comment, a trailing\n"
                        "'\\' continues the line, double quotes group words.\n"
                        "`help NAME` also explains a parameter; `show` lists them all.\n");
        return CMD_OK;
    }
    const char *w = argv[1];
    const struct cmd_entry *e = cmd_find(s->cmds, w, NULL, 0);
    if (e != NULL) {
        help_entry(s, e);
        return CMD_OK;
    }
    const param_desc *d = params_lookup(w, NULL);
    if (d != NULL) {
        help_param(s, d);
        return CMD_OK;
    }
    /* Substring search over the one-line help texts (sqlite3's showHelp). */
    int found = 0;
    for (int i = 0; s->cmds[i] != NULL; i++)
        if (strstr(s->cmds[i]->help, w) != NULL || strstr(s->cmds[i]->name, w) != NULL) {
            fprintf(s->out, "  %-12s %s\n", s->cmds[i]->name, s->cmds[i]->help);
            found++;
        }
    for (size_t i = 0; i < params_count; i++)
        if (strstr(params_table[i].help, w) != NULL) {
            fprintf(s->out, "  %-10s (parameter) %s\n", params_table[i].name,
                    params_table[i].help);
            found++;
        }
    if (!found) {
        /* The nearest command (cmd_find says it), else the nearest parameter. */
        char hint[100] = "";
        const char *c = cmd_nearest_name(s->cmds, w), *p = params_suggest(w);
        if (c != NULL)
            snprintf(hint, sizeof hint, "; did you mean '%s'?", c);
        else if (p != NULL)
            snprintf(hint, sizeof hint, "; did you mean '%s'?", p);
        sess_error(s, "help: no command, parameter or help text matches '%s'%s (`help` lists "
                      "the commands, `show` the parameters)", w, hint);
        return CMD_ERROR;
    }
    return CMD_OK;
}

static const struct cmd_opt help_opts[] = {
    {"--names", OPT_FLAG, NULL, "the command names only, one a line", 0, 0, 0},
    /* The old spelling, one dash unlike every other option: still read. */
    {"-names", OPT_FLAG, NULL, "the same as --names (the old spelling)", 0, 0, 0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_help_entry = {
    .name = "help",
    .alias = "?",
    .args = "[COMMAND|PARAMETER|WORD]",
    .help = "list commands, or explain a command or a parameter",
    .longhelp = "Without an argument lists the commands. `help NAME` prints the usage\n"
                "and description of a command or the range, unit and default of a\n"
                "parameter; any other word searches the help texts.\n"
                "`help --names` prints the command names only.",
    .min_args = 0, .max_args = 1,
    .flags = CMD_FREE_WORDS,
    .complete = CMPL_PARAM,
    .opts = help_opts,
    .exec = cmd_help_exec
};
