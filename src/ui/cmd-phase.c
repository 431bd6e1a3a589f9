/* cmd-phase.c - phase: the phase portrait of the kept periods as a text plot. */
#include <config.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "core/trajectory.h"
#include "dyn.h"
#include "session.h"
#include "table.h"
#include "textplot.h"
#include "util.h"

static enum cmd_retval
cmd_phase_exec(struct session *s, const struct cmd_args *a)
{
    long periods = cmd_opt_long(a, "--periods", 0);
    const traj *t = &s->tr;
    size_t nh = traj_hist_count(t);
    if (!t->started || nh < 2) {
        sess_error(s, "phase: no trajectory yet: use `run` first");
        return CMD_ERROR;
    }
    if (sess_model(s) != 0)
        return CMD_ERROR;
    double tau_end = traj_hist_at(t, nh - 1)->tau;
    double tau_from = periods > 0 ? tau_end - (double)periods * s->mdl.T : -INFINITY;
    /* In engineering units (dyn_eng_scales) x in um and x' in m/s, as the
     * figure draws them. */
    double sc[4];
    const int eng = dyn_eng_scales(s, sc);
    const double kx = sc[1], kv = sc[2];
    double *x = xmalloc(nh * sizeof *x), *v = xmalloc(nh * sizeof *v);
    size_t n = 0;
    for (size_t i = 0; i < nh; i++) {
        const integ_sample *sm = traj_hist_at(t, i);
        if (sm->tau < tau_from - 1e-9)
            continue;
        x[n] = sm->x * kx;
        v[n] = sm->v * kv;
        n++;
    }
    /* The Poincare points inside the same window, marked over the orbit. */
    const traj_point *pt = traj_points(t);
    size_t np = traj_npoints(t), keep = (size_t)(periods > 0 ? periods : s->params.keep);
    size_t p0 = np > keep ? np - keep : 0;
    double *px = xmalloc((np - p0 + 1) * sizeof *px), *pv = xmalloc((np - p0 + 1) * sizeof *pv);
    for (size_t i = p0; i < np; i++) {
        px[i - p0] = pt[i].x * kx;
        pv[i - p0] = pt[i].v * kv;
    }
    /* --orbit: the last `orbit` (columns x and v of its table) over it. */
    const struct table *ot = NULL;
    double *ox = NULL, *ov = NULL;
    if (cmd_flag(a, "--orbit")) {
        ot = sess_find_table(s, "orbit");
        if (ot == NULL || ot->ncols < 3 || ot->nrows == 0) {
            sess_error(s, "phase: --orbit draws the last `orbit`: none yet");
            free(x);
            free(v);
            free(px);
            free(pv);
            return CMD_ERROR;
        }
        ox = xmalloc(ot->nrows * sizeof *ox);
        ov = xmalloc(ot->nrows * sizeof *ov);
        for (size_t i = 0; i < ot->nrows; i++) {
            ox[i] = ot->v[i * (size_t)ot->ncols + 1] * kx;
            ov[i] = ot->v[i * (size_t)ot->ncols + 2] * kv;
        }
    }
    tplot_series sr[3] = {
        {x, v, n, TPLOT_LINE, 0, '.'},
        {px, pv, np - p0, TPLOT_SCATTER, 'o', 'o'},
        {ox, ov, ot != NULL ? ot->nrows : 0, TPLOT_LINE, '*', '*'}
    };
    dyn_motion dm;
    char motion[40] = "", pars[200], title[300];
    if (np >= 2 && dyn_motion_of(s, &dm) == 0)
        dyn_motion_name(&dm, motion, sizeof motion);
    textplot_title_params(s, pars, sizeof pars);
    snprintf(title, sizeof title, "phase portrait (%s), %s; o = Poincare points%s", motion, pars,
             ot != NULL ? "; * = the last `orbit`" : "");
    tplot_opts o;
    tplot_opts_init(&o);
    textplot_setup(s, &o);
    o.height = s->params.plot_height;
    o.title = title;
    o.xlabel = eng ? "x (transmission error, um)" : "x (displacement / D_c)";
    o.ylabel = eng ? "x' (m/s)" : "v = x'";
    double vl[2] = {-s->params.D * kx, s->params.D * kx};
    o.vlines = vl;
    o.nv = s->params.D > 0 ? 2 : 1;
    int rc = textplot_print(s, &o, sr, ot != NULL ? 3 : 2);
    free(ox);
    free(ov);
    free(x);
    free(v);
    free(px);
    free(pv);
    return rc == 0 ? CMD_OK : CMD_ERROR;
}

static const struct cmd_opt phase_opts[] = {
    {"--periods", OPT_INT, "N", "only the last N periods (default: every kept one)", 1, 1000000, 0},
    {"--orbit", OPT_FLAG, NULL, "draw the last `orbit` over the portrait ('*' cells)", 0, 0, 0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_phase_entry = {
    .name = "phase",
    .args = "",
    .help = "phase portrait (x, x') of the kept periods as a text plot",
    .longhelp =
        "Draws x' against x over the kept history (the last `keep` periods, or\n"
        "the last N), with the Poincare points marked 'o' and the backlash\n"
        "boundaries x = +-D as dotted rules; --orbit draws the orbit the last\n"
        "`orbit` found over it in '*' cells (an unstable one too). In\n"
        "engineering units (a backlash under `mapping operating` or `units\n"
        "engineering`) x in um and x' in m/s, the rules at +-D D_c (b/2 at\n"
        "D = 1). Braille cells\n"
        "in a UTF-8 locale, ASCII otherwise (`set charset`); the width is the\n"
        "terminal's at the time (COLUMNS when not at a terminal), the height\n"
        "`plot_height`.",
    .min_args = 0, .max_args = 0,
    .opts = phase_opts,
    .exec = cmd_phase_exec
};
