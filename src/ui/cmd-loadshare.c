/* cmd-loadshare.c - loadshare: load sharing ratio over one mesh cycle. */
#include <config.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "core/loadshare.h"
#include "core/mesh.h"
#include "phaserows.h"
#include "session.h"
#include "table.h"
#include "tableplot.h"
#include "util.h"

static enum cmd_retval
cmd_loadshare_exec(struct session *s, const struct cmd_args *a)
{
    int nrows, side, law = s->params.lsr, all = 0, plot = cmd_flag(a, "--plot");
    phaserows_args(a, &nrows, &side);
    const char *w = cmd_opt(a, "--law");   /* a whole word of the declaration */
    if (w != NULL && strcmp(w, "all") == 0)
        all = 1;
    else if (w != NULL)
        law = strcmp(w, "linear") == 0      ? SD_LSR_LINEAR
              : strcmp(w, "stiffness") == 0 ? SD_LSR_STIFFNESS
                                            : SD_LSR_COUPLED;

    const geom_pair *g = sess_geom(s);
    double T = geom_mesh_period(g, s->params.speed);
    char title[200];
    snprintf(title, sizeof title, "load sharing ratio over one mesh cycle, %s side (%s law%s)",
             side == MESH_DRIVE ? "drive" : "back", all ? "every" : lsr_name(law),
             all ? "" : "");
    struct table *t = table_new("loadshare", title);
    table_col(t, side == MESH_DRIVE ? "phi" : "phi_k", "", "%.5f");
    static const struct table_coldef position_cols[] = {
        {"t", "us", "%.2f"},
        {"s1", "mm", "%.4f"},
        {"s2", "mm", "%.4f"},
        {NULL, NULL, NULL}};
    table_cols(t, position_cols);
    if (all) {
        static const struct table_coldef method_cols[] = {
            {"L1_linear", "", "%.5f"},
            {"L1_stiffness", "", "%.5f"},
            {"L1_coupled", "", "%.5f"},
            {"L2_linear", "", "%.5f"},
            {"L2_stiffness", "", "%.5f"},
            {"L2_coupled", "", "%.5f"},
            {NULL, NULL, NULL}};
        table_cols(t, method_cols);
    } else {
        static const struct table_coldef share_cols[] = {
            {"L1", "", "%.5f"},
            {"L2", "", "%.5f"},
            {"L1+L2", "", "%.5f"},
            {NULL, NULL, NULL}};
        table_cols(t, share_cols);
    }
    table_tagcol(t, "zone");

    struct phaserow *rows = xmalloc(PHASEROWS_MAX * sizeof *rows);
    size_t nr = phaserows_make(g, side, nrows, rows);
    sd_err err;
    for (size_t r = 0; r < nr; r++) {
        mesh_point mp;
        if (pipe_eval(&s->pipe, side, rows[r].phi, rows[r].zone, 0, &mp, &err) != SD_OK) {
            sess_error(s, "loadshare: %s", err.msg);
            table_free(t);
            free(rows);
            return CMD_ERROR;
        }
        int two = mp.npairs > 1;
        double v[TABLE_MAX_COLS];
        int c = 0;
        v[c++] = rows[r].phi;
        v[c++] = rows[r].phi * T * 1e6;
        v[c++] = mp.s[0] * 1e3;
        v[c++] = two ? mp.s[1] * 1e3 : NAN;
        const double *L = law == SD_LSR_LINEAR ? mp.L_lin
                          : law == SD_LSR_STIFFNESS ? mp.L_stiff : mp.L_cpl;
        if (all) {
            v[c++] = mp.L_lin[0];
            v[c++] = mp.L_stiff[0];
            v[c++] = mp.L_cpl[0];
            v[c++] = two ? mp.L_lin[1] : NAN;
            v[c++] = two ? mp.L_stiff[1] : NAN;
            v[c++] = two ? mp.L_cpl[1] : NAN;
        } else {
            v[c++] = L[0];
            v[c++] = two ? L[1] : NAN;
            v[c++] = L[0] + (two ? L[1] : 0.0);
        }
        table_row(t, v, rows[r].tag);
    }
    free(rows);
    if (side == MESH_DRIVE)
        table_note(t, "switches: t_Mi (pair i 0 -> L(0+)), t_A (pair i -> 1, pair i-1 -> 0), "
                      "t_C (pair i 1 -> L), t_Mo (pair i-1 L -> 0)");
    int rc = 0;
    if (plot) {
        static const char *const three[] = {"L1_linear", "L1_stiffness", "L1_coupled"};
        static const char *const two[] = {"L1", "L2"};
        rc = tableplot(s, t, side == MESH_DRIVE ? "phi" : "phi_k", all ? three : two,
                       all ? 3 : 2, NULL);
    } else
        table_print(s->out, t);
    sess_keep_table(s, t);
    return rc == 0 ? CMD_OK : CMD_ERROR;
}

static const struct cmd_opt loadshare_opts[] = {
    {"--law", OPT_WORD, "linear|stiffness|coupled|all",
     "another law than `lsr`; all: every law side by side", 0, 0, 0},
    PHASEROWS_OPTS,
    {"--plot", OPT_FLAG, NULL, "draw the shares instead of the table", 0, 0, 0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_loadshare_entry = {
    .name = "loadshare",
    .alias = "lsr",
    .args = "",
    .help = "load sharing ratio of the two pairs over one mesh cycle",
    .longhelp =
        "Tabulates the load shares L1 (incoming pair) and L2 (older pair) over\n"
        "one mesh period with the law of the `lsr` parameter (--law picks\n"
        "another; all prints the pair shares of every law side by side).\n"
        "linear is the reconstructed Pedrero-type law (1/3 -> 2/3 in the\n"
        "double zone, 1 in the single zone); stiffness shares by single-pair\n"
        "stiffness; coupled by the shared-foundation compliance matrix.\n"
        "The switch instants are rows of their own; --plot draws the shares.",
    .min_args = 0, .max_args = 0,
    .opts = loadshare_opts,
    .flags = CMD_STATE,
    .results = "loadshare",
    .exec = cmd_loadshare_exec
};
