/* cmd-export.c - export: write a computed result as .csv, .tsv or .dat. */
#include <config.h>
#include <string.h>
#include "cmd.h"
#include "dyn.h"
#include "session.h"
#include "table.h"

static enum cmd_retval
cmd_export_exec(struct session *s, const struct cmd_args *a)
{
    char **argv = a->argv;
    struct table *t = dyn_find_table_all(s, argv[1], cmd_flag(a, "--all"));
    if (t == NULL) {
        char have[256] = "";
        for (int i = 0; i < SESS_MAX_TABLES; i++)
            if (s->tables[i] != NULL) {
                if (have[0])
                    strncat(have, ", ", sizeof have - strlen(have) - 1);
                strncat(have, s->tables[i]->name, sizeof have - strlen(have) - 1);
            }
        sess_error(s, "export: no '%s' result yet: run the command first (%s%s)", argv[1],
                   have[0] ? "available: " : "nothing computed yet", have);
        return CMD_ERROR;
    }
    char msg[300];
    if (table_export(&s->params, t, argv[2], msg, sizeof msg) != 0) {
        sess_error(s, "export: %s", msg);
        return CMD_ERROR;
    }
    return CMD_OK;
}

static const struct cmd_opt export_opts[] = {
    {"--all", OPT_FLAG, NULL, "poincare: every period since the start, not the kept ones", 0, 0,
     0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_export_entry = {
    .name = "export",
    .args = "WHAT FILE.csv|FILE.tsv|FILE.dat",
    .help = "write the last result of a command (WHAT) to a data file",
    .longhelp =
        "Writes the latest result of the command WHAT (stiffness, loadshare,\n"
        "friction, impact, meshforce, ...; of the trajectory: trajectory,\n"
        "poincare, impacts) to FILE: comma-separated for .csv, tab-separated\n"
        "for .tsv, space-separated with '#' comments for .dat. The trajectory\n"
        "and its Poincare points are those of the kept window, the last `keep`\n"
        "periods (what `poincare` and `period` use); `--all` exports every\n"
        "Poincare point since the start. The first header line names the\n"
        "periods.\n"
        "A header records the program version, every parameter, the damping\n"
        "convention and the reading of the model switches (see `reading`);\n"
        "`export impacts` (the event log) adds the named counts of `impacts`\n"
        "as '# count NAME drive back' lines and the back side's impacts and\n"
        "meshing. The file is written to a temporary name and renamed, so a\n"
        "failed export never leaves half a file.",
    .min_args = 2, .max_args = 2,
    .flags = CMD_WRITES,
    .complete = CMPL_FILE,
    .opts = export_opts,
    .exec = cmd_export_exec
};
