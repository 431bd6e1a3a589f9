/* cmd-export.c - export: write a computed result as .csv, .tsv or .dat. */
#include <config.h>
#include <string.h>
#include "cmd.h"
#include "contui.h"
#include "dyn.h"
#include "session.h"
#include "table.h"

static enum cmd_retval
cmd_export_exec(struct session *s, const struct cmd_args *a)
{
    char **argv = a->argv;
    if (a->argc == 4) {
        /* export branch|locus ID FILE: one of the kept branches or loci. */
        long id;
        int locus = strcmp(argv[1], "locus") == 0;
        if (strcmp(argv[1], "branch") != 0 && !locus) {
            /* WHAT ID FILE for another WHAT: only those two take an ID;
             * WHAT FILE WORD: the word too many is the last (it blamed WHAT). */
            if (strspn(argv[2], "0123456789") == strlen(argv[2]))
                sess_error(s, "export: only `export branch ID FILE` and `export locus ID FILE` "
                              "take an ID (got '%s')", argv[1]);
            else
                sess_error(s, "export: unexpected argument '%s' after '%s %s' (usage: export "
                              "WHAT FILE)", argv[3], argv[1], argv[2]);
            return CMD_ERROR;
        }
        if (cmd_arg_int(s, argv[2], locus ? "export locus: ID" : "export branch: ID", 1,
                        1000000000, &id) != 0)
            return CMD_ERROR;
        struct table *bt = locus ? contui_locus_table(s, id) : contui_branch_table(s, id);
        if (bt == NULL)
            return CMD_ERROR;
        char bmsg[300];
        fflush(s->out);
        int brc = table_export(&s->params, bt, argv[3], cmd_opt(a, "--format"), bmsg,
                               sizeof bmsg);
        table_free(bt);
        if (brc != 0) {
            sess_error(s, "export: %s", bmsg);
            return CMD_ERROR;
        }
        return CMD_OK;
    }
    /* A result's name, or plot's name of the same data (`export phase`,
     * as `plot phase`: the trajectory). */
    const char *name = argv[1];
    if (cmd_result_entry(s->cmds, name) == NULL && cmd_plot_table(name) != NULL)
        name = cmd_plot_table(name);
    const struct cmd_entry *by = cmd_result_entry(s->cmds, name);
    struct table *t = by != NULL ? dyn_find_table_all(s, name, cmd_flag(a, "--all")) : NULL;
    if (by == NULL) {
        /* Not a result name: the names the commands declare (cmd_entry.results). */
        char names[1024], near[64], hint[100] = "";
        cmd_results_text(s->cmds, names, sizeof names);
        if (cmd_result_nearest(s->cmds, argv[1], near, sizeof near) == 0)
            snprintf(hint, sizeof hint, "; did you mean '%s'?", near);
        sess_error(s, "export: no '%s' result%s (choose %s)", argv[1], hint, names);
        return CMD_ERROR;
    }
    if (t == NULL) {
        char have[256] = "";
        for (int i = 0; i < SESS_MAX_TABLES; i++)
            if (s->tables[i] != NULL) {
                if (have[0])
                    strncat(have, ", ", sizeof have - strlen(have) - 1);
                strncat(have, s->tables[i]->name, sizeof have - strlen(have) - 1);
            }
        /* The figure's condition where it has one (kv: a sweep with a
         * backlash under ...; "run `sweep` first" to a user who had). */
        const char *what = cmd_plot_command(argv[1]);
        sess_error(s, "export: no '%s' result yet: run `%s` first (%s%s)", argv[1],
                   what != NULL ? what : by->name,
                   have[0] ? "available: " : "nothing computed yet", have);
        return CMD_ERROR;
    }
    char msg[300];
    fflush(s->out);   /* "-" writes to standard output: keep the order */
    if (table_export(&s->params, t, argv[2], cmd_opt(a, "--format"), msg, sizeof msg) != 0) {
        sess_error(s, "export: %s", msg);
        return CMD_ERROR;
    }
    return CMD_OK;
}

static const struct cmd_opt export_opts[] = {
    {"--format", OPT_WORD, "csv|tsv|dat", "the format, whatever the file's name (default: its "
     "extension; dat for -)", 0, 0, 0},
    {"--all", OPT_FLAG, NULL, "poincare: every period since the start, not the kept ones", 0, 0,
     0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_export_entry = {
    .name = "export",
    .args = "WHAT [ID] FILE.csv|FILE.tsv|FILE.dat|-",
    .help = "write the last result of a command (WHAT) to a data file",
    .longhelp =
        "Writes the latest result of the command WHAT (stiffness, loadshare,\n"
        "friction, impact, meshforce, ...; of the trajectory: trajectory,\n"
        "poincare, impacts; orbit, the last `orbit` over its periods; branch\n"
        "[ID], a continuation branch, the latest without ID; and the names of\n"
        "`plot` for the same data: phase and episode are the trajectory) to\n"
        "FILE: comma-separated for .csv, tab-separated for .tsv,\n"
        "space-separated with '#' comments for .dat (--format picks one\n"
        "whatever the name; `-` writes to standard output, as dat). Tab\n"
        "completes WHAT; another name is refused with the list of results.\n"
        "The trajectory and its Poincare points are those of the kept window,\n"
        "the last `keep` periods (what `poincare` and `period` use); `--all`\n"
        "exports every Poincare point since the start. The first header line\n"
        "names the periods.\n"
        "A header records the program version, every parameter, the damping\n"
        "convention and the reading of the model switches (see `reading`);\n"
        "`export impacts` (the event log) adds the named counts of `impacts`\n"
        "as '# count NAME drive back' lines and the back side's impacts and\n"
        "meshing. The file is written to a temporary name beside it (beside\n"
        "the target of a symbolic link) and renamed, so a failed export never\n"
        "leaves half a file; a device or FIFO is written in place.",
    .min_args = 2, .max_args = 3,
    .flags = CMD_WRITES,
    .complete = CMPL_RESULT,
    .opts = export_opts,
    .exec = cmd_export_exec
};
