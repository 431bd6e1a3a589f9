/* cmd-history.c - history: the command lines of this session, or the time
 * history of a state variable as a text plot. */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "core/integrate.h"
#include "core/trajectory.h"
#include "dyn.h"
#include "session.h"
#include "textplot.h"
#include "util.h"

static const char *const vars[] = {"x", "v", "force", "k", "mode", NULL};

static double
value(const integ_sample *sm, int var)
{
    switch (var) {
    case 0: return sm->x;
    case 1: return sm->v;
    case 2: return sm->P;
    case 3: return sm->k;
    default: return sm->mode;
    }
}

static enum cmd_retval
plot_history(struct session *s, int var, const struct cmd_args *a)
{
    long periods = cmd_opt_long(a, "--periods", 5);
    const traj *t = &s->tr;
    size_t nh = traj_hist_count(t);
    if (!t->started || nh < 2) {
        sess_error(s, "history: no trajectory yet: use `run` first");
        return CMD_ERROR;
    }
    if (sess_model(s) != 0)
        return CMD_ERROR;
    double tau_end = traj_hist_at(t, nh - 1)->tau;
    double tau_from = tau_end - (double)periods * s->mdl.T;
    /* In engineering units (dyn_eng_scales) time in ms, x in um, x' in m/s
     * and the force in N; k and the mode as they are. */
    double sc[4];
    const int eng = dyn_eng_scales(s, sc);
    const double kt = sc[0], ky = var < 3 ? sc[1 + var] : 1.0;
    double *x = xmalloc(2 * nh * sizeof *x), *y = xmalloc(2 * nh * sizeof *y);
    size_t n = 0;
    for (size_t i = 0; i < nh; i++) {
        const integ_sample *sm = traj_hist_at(t, i);
        if (sm->tau < tau_from - 1e-9)
            continue;
        /* The mode is piecewise constant: draw it as steps. */
        if (var == 4 && n > 0 && y[n - 1] != sm->mode) {
            x[n] = sm->tau * kt;
            y[n] = y[n - 1];
            n++;
        }
        x[n] = sm->tau * kt;
        y[n] = value(sm, var) * ky;
        n++;
    }
    tplot_series sr = {x, y, n, TPLOT_LINE, 0, '*'};
    char pars[200], title[300];
    static const char *const what[] = {
        "displacement x", "velocity x'", "dynamic mesh force P", "mesh stiffness k (normalised)",
        "contact mode (0 gap, 1 drive mesh, 2 back mesh, 3 drive impact, 4 back impact)"
    };
    textplot_title_params(s, pars, sizeof pars);
    /* A window longer than the kept history shows what is kept, and says
     * so (the title claimed the periods asked for). */
    double held = (tau_end - traj_hist_at(t, 0)->tau) / s->mdl.T;
    if ((double)periods > held + 1e-6)
        snprintf(title, sizeof title, "%s over the last %.0f periods (all that is kept; "
                 "--periods %ld asked), %s", what[var], floor(held + 0.5), periods, pars);
    else
        snprintf(title, sizeof title, "%s over the last %ld periods, %s", what[var], periods,
                 pars);
    tplot_opts o;
    tplot_opts_init(&o);
    textplot_setup(s, &o);
    o.height = s->params.plot_height;
    o.title = title;
    static const char *const eng_units[] = {"x (um)", "x' (m/s)", "force (N)"};
    o.xlabel = eng ? "t (ms)" : "tau = omega_n t";
    o.ylabel = eng && var < 3 ? eng_units[var] : vars[var];
    /* Forcing-period boundaries as rules. */
    double *vl = xmalloc((size_t)(periods + 2) * sizeof *vl);
    size_t nv = 0;
    double T = s->mdl.T;
    for (double b = ceil(tau_from / T - 1e-9) * T; b <= tau_end + 1e-9 && nv < (size_t)periods + 2;
         b += T)
        vl[nv++] = b * kt;
    o.vlines = vl;
    o.nv = nv;
    int rc = textplot_print(s, &o, &sr, 1);
    free(vl);
    free(x);
    free(y);
    return rc == 0 ? CMD_OK : CMD_ERROR;
}

static enum cmd_retval
cmd_history_exec(struct session *s, const struct cmd_args *a)
{
    int argc = a->argc;
    char **argv = a->argv;
    if (argc > 1)
        for (int k = 0; vars[k] != NULL; k++)
            if (strcmp(argv[1], vars[k]) == 0)
                return plot_history(s, k, a);
    long n = (long)s->hist_n;
    char near[64];
    if (argc > 1 && strspn(argv[1], "+-0123456789") == 0
        && cmd_nearest("x|v|force|k|mode", argv[1], near, sizeof near) == 0) {
        sess_error(s, "history: unknown word '%s'; did you mean '%s'? (a count N, or x, v, "
                      "force, k or mode)", argv[1], near);
        return CMD_ERROR;
    }
    if (argc > 1 && cmd_arg_int(s, argv[1], "history: count (or x|v|force|k|mode)", 0,
                                SESS_HISTORY_MAX, &n) != 0)
        return CMD_ERROR;
    if (n > (long)s->hist_n)
        n = (long)s->hist_n;
    for (size_t k = s->hist_total - (size_t)n; k < s->hist_total; k++)
        fprintf(s->out, "%5zu  %s\n", k + 1, s->hist[k % SESS_HISTORY_MAX]);
    return CMD_OK;
}

static const struct cmd_opt history_opts[] = {
    {"--periods", OPT_INT, "N", "the last N forcing periods (default 5)", 1, 1000000, 0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};
static const struct cmd_sub history_subs[] = {
    {"", "[N]", "the last N command lines (default: all kept)", 0, 1, 0, CMPL_NONE, NULL, NULL,
     NULL},
    {"x|v|force|k|mode", "", "the time history of a variable as a text plot", 0, 0, 0,
     CMPL_NONE, NULL, history_opts, NULL},
    {NULL, NULL, NULL, 0, 0, 0, 0, NULL, NULL, NULL}
};

const struct cmd_entry cmd_history_entry = {
    .name = "history",
    .help = "the last N command lines, or the time history of a variable (text plot)",
    .longhelp =
        "With no argument or a count, lists the command lines entered so far\n"
        "(at most 1000 are kept; at the prompt they are also saved in\n"
        "$XDG_STATE_HOME/spurdyn/history, $SPURDYN_HISTORY overrides).\n"
        "With a variable, draws its time history over the last N forcing\n"
        "periods (default 5) of the kept trajectory: x, v (x'), force (the\n"
        "dynamic mesh force P), k (the normalised stiffness of the side in\n"
        "contact) or mode (the contact state); forcing-period boundaries are\n"
        "dotted rules. In engineering units (a backlash under `mapping\n"
        "operating` or `units engineering`) over t in ms, x in um, x' in m/s\n"
        "and the force in N.",
    .subs = history_subs,
    .exec = cmd_history_exec
};
