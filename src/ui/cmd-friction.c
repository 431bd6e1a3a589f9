/* cmd-friction.c - friction: the time-varying friction over one mesh cycle. */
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
cmd_friction_exec(struct session *s, const struct cmd_args *a)
{
    int nrows, side, plot = cmd_flag(a, "--plot");
    phaserows_args(a, &nrows, &side);
    const geom_pair *g = sess_geom(s);
    const sd_params *p = &s->params;
    double T = geom_mesh_period(g, p->speed);
    char title[240];
    snprintf(title, sizeof title,
             "friction over one mesh cycle, %s side: Xu et al., %g rpm, %g W, %g cP, "
             "S %g um, %s law%s", side == MESH_DRIVE ? "drive" : "back", p->speed, p->power,
             p->viscosity * 1e3, p->roughness * 1e6, lsr_name(p->lsr),
             p->friction == SD_ON ? "" : " (friction off: mu = 0)");
    struct table *t = table_new("friction", title);
    table_col(t, side == MESH_DRIVE ? "phi" : "phi_k", "", "%.5f");
    static const struct table_coldef columns[] = {
        {"t", "us", "%.2f"},
        {"s1", "mm", "%.4f"},
        {"s2", "mm", "%.4f"},
        {"L1", "", "%.4f"},
        {"L2", "", "%.4f"},
        {"mu1", "", "%.5f"},
        {"mu2", "", "%.5f"},
        {"sig1", "", "%+.0f"},
        {"sig2", "", "%+.0f"},
        {"SR1", "", "%.4f"},
        {"Ve1", "m/s", "%.4f"},
        {"Ph1", "GPa", "%.4f"},
        {"f1", "", "%.6f"},
        {"f2", "", "%.6f"},
        {"h", "", "%.6f"},
        {NULL, NULL, NULL}};
    table_cols(t, columns);
    table_tagcol(t, "zone");

    struct phaserow *rows = xmalloc(PHASEROWS_MAX * sizeof *rows);
    size_t nr = phaserows_make(g, side, nrows, rows);
    sd_err err;
    double lambda = NAN;
    for (size_t r = 0; r < nr; r++) {
        mesh_point mp;
        if (pipe_eval(&s->pipe, side, rows[r].phi, rows[r].zone, 0, &mp, &err) != SD_OK) {
            sess_error(s, "friction: %s", err.msg);
            table_free(t);
            free(rows);
            return CMD_ERROR;
        }
        int two = mp.npairs > 1;
        double v[] = {
            rows[r].phi, rows[r].phi * T * 1e6, mp.s[0] * 1e3, two ? mp.s[1] * 1e3 : NAN,
            mp.L[0], two ? mp.L[1] : NAN, mp.fr[0].mu, two ? mp.fr[1].mu : NAN,
            mp.sigma[0], two ? mp.sigma[1] : NAN, mp.fr[0].SR, mp.fr[0].Ve,
            mp.fr[0].Ph * 1e-9, mp.f[0], two ? mp.f[1] : NAN, mp.h
        };
        lambda = mp.fr[0].Lambda;
        table_row(t, v, rows[r].tag);
    }
    free(rows);
    table_note(t, "F = %.6g N total normal load; Lambda = %.6f (tan alpha0 = %.6f)",
               s->pipe.fric.F, lambda, tan(g->alpha0));
    table_note(t, "h = L1 f1 + L2 f2 with f = 1 %s mu sigma Lambda; sigma = -1 in approach, "
                  "+1 in recess", side == MESH_DRIVE ? "+" : "-");
    int rc = 0;
    if (plot) {
        static const char *const mu[] = {"mu1", "mu2"};
        rc = tableplot(s, t, side == MESH_DRIVE ? "phi" : "phi_k", mu, 2, NULL);
    } else
        table_print(s->out, t);
    sess_keep_table(s, t);
    return rc == 0 ? CMD_OK : CMD_ERROR;
}

static const struct cmd_opt friction_opts[] = {
    PHASEROWS_OPTS,
    {"--plot", OPT_FLAG, NULL, "draw mu1 and mu2 instead of the table", 0, 0, 0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_friction_entry = {
    .name = "friction",
    .args = "",
    .help = "friction coefficient, sliding, Hertz pressure and h over one mesh cycle",
    .longhelp =
        "Tabulates the friction of both pairs over one mesh period at the\n"
        "operating point (`speed`, `power`) and lubricant (`viscosity`,\n"
        "`roughness`): load share, friction coefficient (Xu et al.), sliding\n"
        "sign, slide-to-roll ratio, entrainment velocity, maximum Hertz\n"
        "pressure, the per-pair factors 1 +- mu sigma Lambda and their\n"
        "load-weighted sum h that enters the equation of motion.\n"
        "`set friction off` sets mu to 0. The switch instants and the pitch\n"
        "point (mu = 0) are rows of their own; --plot draws mu1 and mu2.",
    .min_args = 0, .max_args = 0,
    .opts = friction_opts,
    .flags = CMD_STATE,
    .results = "friction",
    .exec = cmd_friction_exec
};
