/* cmd-stiffness.c - stiffness: mesh stiffness over one mesh cycle. */
#include <config.h>
#include <math.h>
#include <string.h>
#include "cmd.h"
#include "core/mesh.h"
#include "core/pipeline.h"
#include "phaserows.h"
#include "session.h"
#include "table.h"
#include "tableplot.h"
#include "util.h"

enum { K_MODEL, K_COUPLED, K_UNCOUPLED, K_BOTH };

/* The table's columns: phase, time, positions, the pairs' stiffness, the
 * mesh stiffness of the mode (both: uncoupled, coupled and their ratio),
 * the components with --components, the zone. */
static struct table *
stiffness_table(const char *title, int side, int mode, int comps)
{
    struct table *t = table_new("stiffness", title);
    table_col(t, side == MESH_DRIVE ? "phi" : "phi_k", "", "%.5f");
    static const struct table_coldef position_cols[] = {
        {"t", "us", "%.2f"},
        {"s1", "mm", "%.4f"},
        {"s2", "mm", "%.4f"},
        {"k1", "N/m", "%.5g"},
        {"k2", "N/m", "%.5g"},
        {NULL, NULL, NULL}};
    table_cols(t, position_cols);
    if (mode == K_BOTH) {
        static const struct table_coldef both_cols[] = {
            {"k_uncoupled", "N/m", "%.5g"},
            {"k_coupled", "N/m", "%.5g"},
            {"ratio", "", "%.4f"},
            {NULL, NULL, NULL}};
        table_cols(t, both_cols);
    } else {
        table_col(t, mode == K_UNCOUPLED ? "k_uncoupled" : "k", "N/m", "%.5g");
    }
    if (comps) {
        static const char *const cn[] = {"kh", "kb_p", "ks_p", "ka_p", "kf_p",
                                         "kb_g", "ks_g", "ka_g", "kf_g"};
        for (int c = 0; c < 9; c++)
            table_col(t, cn[c], "N/m", "%.4g");
    }
    table_tagcol(t, "zone");

    return t;
}

/* A row per phase of the cycle into t, with the zones' extremes of the
 * mesh stiffness (zmin, zmax); -1 after reporting. */
static int
stiffness_rows(struct session *s, struct table *t, int side, int mode, int comps, int nrows,
               double T, double zmin[2], double zmax[2])
{
    const geom_pair *g = sess_geom(s);
    struct phaserow *rows = xmalloc(PHASEROWS_MAX * sizeof *rows);
    size_t nr = phaserows_make(g, side, nrows, rows);
    sd_err err;
    for (size_t r = 0; r < nr; r++) {
        mesh_point mp;
        if (pipe_eval(&s->pipe, side, rows[r].phi, rows[r].zone,
                      comps ? MESH_EVAL_COMPONENTS : 0, &mp, &err) != SD_OK) {
            sess_error(s, "stiffness: %s", err.msg);
            free(rows);
            return -1;
        }
        double v[TABLE_MAX_COLS];
        int c = 0;
        int two = mp.npairs > 1;
        v[c++] = rows[r].phi;
        v[c++] = rows[r].phi * T * 1e6;
        v[c++] = mp.s[0] * 1e3;
        v[c++] = two ? mp.s[1] * 1e3 : NAN;
        v[c++] = mp.k.kp[0];
        v[c++] = two ? mp.k.kp[1] : NAN;
        double k = mode == K_UNCOUPLED ? mp.k.k_unc : mp.k.k_cpl;
        if (mode == K_BOTH) {
            v[c++] = mp.k.k_unc;
            v[c++] = mp.k.k_cpl;
            v[c++] = mp.k.k_cpl / mp.k.k_unc;
        } else {
            v[c++] = k;
        }
        if (comps) {
            const stiff_comp *cp = &mp.comp[0];
            v[c++] = cp->kh;
            for (int l = 0; l < 2; l++) {
                v[c++] = cp->kb[l];
                v[c++] = cp->ks[l];
                v[c++] = cp->ka[l];
                v[c++] = cp->kf[l];
            }
        }
        if (k < zmin[rows[r].zone])
            zmin[rows[r].zone] = k;
        if (k > zmax[rows[r].zone])
            zmax[rows[r].zone] = k;
        table_row(t, v, rows[r].tag);
    }
    free(rows);

    return 0;
}

/* The notes: the zones' ranges, the means over a mesh period with and
 * without the coupling, the model's k_av, m_e and omega_n; -1 after
 * reporting. */
static int
stiffness_notes(struct session *s, struct table *t, int side, int mode, const double zmin[2],
                const double zmax[2])
{
    const stiff_model *m = &s->pipe.stiff;
    double kappa = s->params.coupling;
    sd_err err;
    double mean_unc, mean_cpl;
    if (stiff_mean(m, side, 0.0, &mean_unc, &err) != SD_OK
        || stiff_mean(m, side, kappa, &mean_cpl, &err) != SD_OK) {
        sess_error(s, "stiffness: %s", err.msg);
        return -1;
    }
    const char *kname = mode == K_UNCOUPLED ? "uncoupled" : "coupled";
    table_note(t, "double-tooth zone k (%s): %.5g .. %.5g N/m", mode == K_BOTH ? "coupled" : kname,
               zmin[PC_DOUBLE], zmax[PC_DOUBLE]);
    table_note(t, "single-tooth zone k: %.5g .. %.5g N/m (coupling leaves it unchanged)",
               zmin[PC_SINGLE], zmax[PC_SINGLE]);
    table_note(t, "mean over a mesh period: uncoupled %.5g N/m, coupled (kappa %g) %.5g N/m",
               mean_unc, kappa, mean_cpl);
    if (side == MESH_DRIVE)
        table_note(t, "k_av = %.6g N/m, m_e = %.6g kg, omega_n = %.6g rad/s",
                   s->pipe.mesh.k_av, s->pipe.mesh.m_e, s->pipe.mesh.omega_n);
    if (kappa == 0.0 && mode != K_UNCOUPLED)
        table_note(t, "coupling = 0: the coupled model equals the uncoupled one");
    return 0;
}

static enum cmd_retval
cmd_stiffness_exec(struct session *s, const struct cmd_args *a)
{
    int nrows, side, mode = K_MODEL;
    int comps = cmd_flag(a, "--components"), plot = cmd_flag(a, "--plot");
    phaserows_args(a, &nrows, &side);
    if (cmd_flag(a, "--coupled"))
        mode = K_COUPLED;
    else if (cmd_flag(a, "--uncoupled"))
        mode = K_UNCOUPLED;
    else if (cmd_flag(a, "--both"))
        mode = K_BOTH;

    const geom_pair *g = sess_geom(s);
    double kappa = s->params.coupling, T = geom_mesh_period(g, s->params.speed);
    char title[200];
    snprintf(title, sizeof title,
             "mesh stiffness over one mesh cycle, %s side (kappa = %g, hub_ratio %g, "
             "%d/%d teeth)", side == MESH_DRIVE ? "drive" : "back", kappa,
             s->params.hub_ratio, g->z[0], g->z[1]);
    struct table *t = stiffness_table(title, side, mode, comps);
    double zmin[2] = {INFINITY, INFINITY}, zmax[2] = {-INFINITY, -INFINITY};
    if (stiffness_rows(s, t, side, mode, comps, nrows, T, zmin, zmax) != 0
        || stiffness_notes(s, t, side, mode, zmin, zmax) != 0) {
        table_free(t);
        return CMD_ERROR;
    }
    int rc = 0;
    if (plot) {
        static const char *const both[] = {"k_uncoupled", "k_coupled"};
        static const char *const one[] = {"k"}, *const unc[] = {"k_uncoupled"};
        rc = tableplot(s, t, side == MESH_DRIVE ? "phi" : "phi_k",
                       mode == K_BOTH ? both : mode == K_UNCOUPLED ? unc : one,
                       mode == K_BOTH ? 2 : 1, NULL);
        fputs(t->notes, s->out);
    } else
        table_print(s->out, t);
    sess_keep_table(s, t);
    return rc == 0 ? CMD_OK : CMD_ERROR;
}

static const struct cmd_opt stiffness_opts[] = {
    {"--components", OPT_FLAG, NULL, "add the stiffness components of pair 1 per gear", 0, 0,
     0},
    {"--coupled", OPT_FLAG, NULL, "the shared-foundation coupling (kappa = `coupling`)", 0, 0, 1},
    {"--uncoupled", OPT_FLAG, NULL, "the pairs in parallel, no coupling", 0, 0, 1},
    {"--both", OPT_FLAG, NULL, "both, and their ratio", 0, 0, 1},
    PHASEROWS_OPTS,
    {"--plot", OPT_FLAG, NULL, "draw the stiffness instead of the table", 0, 0, 0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_stiffness_entry = {
    .name = "stiffness",
    .args = "",
    .help = "mesh stiffness over one mesh cycle (potential-energy method)",
    .longhelp =
        "Tabulates the time-varying mesh stiffness over one mesh period:\n"
        "phase, time at the current speed, contact positions of pair 1\n"
        "(incoming) and pair 2, their single-pair stiffnesses, and the mesh\n"
        "stiffness (coupled by the shared-foundation model with kappa =\n"
        "`coupling` unless --uncoupled; --both prints both and their ratio).\n"
        "The switch instants (Mi, A-, A+, C-) are rows of their own.\n"
        "--components adds the Hertz, bending, shear, axial and foundation\n"
        "stiffnesses of pair 1 per gear. --side back tabulates the back flank\n"
        "over its own phase. --rows sets the grid (default 20 per period).\n"
        "--plot draws the stiffness as a text plot instead of the table.\n"
        "`export stiffness FILE.csv` writes the table.",
    .min_args = 0, .max_args = 0,
    .opts = stiffness_opts,
    .flags = CMD_STATE,
    .results = "stiffness",
    .exec = cmd_stiffness_exec
};
