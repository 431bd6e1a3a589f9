/* cmd-poincare.c - poincare: the Poincare map as a text plot. */
#include <config.h>
#include <stdlib.h>
#include "cmd.h"
#include "core/trajectory.h"
#include "dyn.h"
#include "session.h"
#include "textplot.h"
#include "util.h"

static enum cmd_retval
cmd_poincare_exec(struct session *s, const struct cmd_args *a)
{
    long periods = cmd_opt_long(a, "--periods", 0);
    const traj *t = &s->tr;
    size_t np = traj_npoints(t);
    if (!t->started || np < 1) {
        sess_error(s, "poincare: no Poincare points yet: use `run` first");
        return CMD_ERROR;
    }
    size_t keep = (size_t)(periods > 0 ? periods : s->params.keep);
    size_t p0 = np > keep ? np - keep : 0;
    const traj_point *pt = traj_points(t);
    /* In engineering units x in um and x' in m/s (dyn_eng_scales). */
    double sc[4];
    const int eng = dyn_eng_scales(s, sc);
    double *x = xmalloc((np - p0) * sizeof *x), *v = xmalloc((np - p0) * sizeof *v);
    for (size_t i = p0; i < np; i++) {
        x[i - p0] = pt[i].x * sc[1];
        v[i - p0] = pt[i].v * sc[2];
    }
    tplot_series sr = {x, v, np - p0, TPLOT_SCATTER, 0, '*'};
    dyn_motion dm;
    char motion[40] = "", pars[200], title[300];
    if (np >= 2 && dyn_motion_of(s, &dm) == 0)
        dyn_motion_name(&dm, motion, sizeof motion);
    textplot_title_params(s, pars, sizeof pars);
    snprintf(title, sizeof title, "Poincare map, %zu points at tau = m 2pi/omega (%s), %s",
             np - p0, motion, pars);
    tplot_opts o;
    tplot_opts_init(&o);
    textplot_setup(s, &o);
    o.height = s->params.plot_height;
    o.title = title;
    o.xlabel = eng ? "x (um)" : "x";
    o.ylabel = eng ? "x' (m/s)" : "v = x'";
    int rc = textplot_print(s, &o, &sr, 1);
    free(x);
    free(v);
    return rc == 0 ? CMD_OK : CMD_ERROR;
}

static const struct cmd_opt poincare_opts[] = {
    {"--periods", OPT_INT, "N", "only the last N periods (default: every kept one)", 1, 1000000, 0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_poincare_entry = {
    .name = "poincare",
    .alias = "pc",
    .args = "",
    .help = "Poincare map (stroboscopic points) as a text plot",
    .longhelp =
        "Draws the Poincare points (x, x') sampled once per forcing period\n"
        "over the last `keep` periods (or the last N). A P-n orbit shows n\n"
        "points; chaos a fractal cloud. In engineering units (a backlash\n"
        "under `mapping operating` or `units engineering`) x in um and x' in\n"
        "m/s.",
    .min_args = 0, .max_args = 0,
    .opts = poincare_opts,
    .exec = cmd_poincare_exec
};
