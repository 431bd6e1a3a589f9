/* cmd-transient.c - transient: periods from the start to steady state. */
#include <config.h>
#include <stdio.h>
#include "cmd.h"
#include "core/period.h"
#include "dyn.h"
#include "session.h"

static enum cmd_retval
cmd_transient_exec(struct session *s, const struct cmd_args *a)
{
    double band = PERIOD_SETTLE_BAND;
    const char *w = cmd_opt(a, "--band");
    if (w != NULL) {
        if (cmd_arg_double(s, w, "transient: --band", &band) != 0)
            return CMD_ERROR;
        if (!(band > 0.0 && band < 100.0)) {
            sess_error(s, "transient: --band %g is not in (0, 100) %%", band);
            return CMD_ERROR;
        }
        band /= 100.0;
    }
    dyn_motion dm;
    if (!s->tr.started) {
        sess_error(s, "transient: no trajectory yet: use `run` first");
        return CMD_ERROR;
    }
    if (traj_npoints(&s->tr) < 2) {
        sess_error(s, "transient: %zu Poincare point%s: the period needs at least 2; run more "
                   "periods", traj_npoints(&s->tr), traj_npoints(&s->tr) == 1 ? "" : "s");
        return CMD_ERROR;
    }
    if (dyn_motion_of(s, &dm) != 0)
        return CMD_ERROR;
    char name[40];
    dyn_motion_name(&dm, name, sizeof name);
    period_settle_info si;
    sd_err err;
    if (period_settle(&s->tr, &s->mdl, band, &si, &err) != SD_OK) {
        sess_error(s, "transient: %s", err.msg);
        return CMD_ERROR;
    }
    const char *start = s->start_desc[0] != '\0' ? s->start_desc : "rest";
    if (si.m < 0)
        fprintf(s->out, "transient: not settled before the reference window (%s; the last "
                "Poincare point before it lies %.3g of the attractor's extent away, band "
                "%.3g %%; start: %s)\n", name, si.dlast, 100.0 * band, start);
    else
        fprintf(s->out, "transient: %lld forcing period%s (= mesh period%s) to steady state "
                "(%s; every later Poincare point within %.3g %% of the attractor's extent, "
                "x %.4g, x' %.4g, over the last %zu periods; start: %s)\n", (long long)si.m,
                si.m == 1 ? "" : "s", si.m == 1 ? "" : "s", name, 100.0 * band, si.ax, si.av, si.nref, start);
    /* The numerical measure beside it: recurrence within period_tol. */
    if (dm.cls != PERIOD_PERIODIC || dm.pi.transient < 0)
        fprintf(s->out, "recurrence: not within period_tol %.3g (%zu points since the start)\n",
                dm.pi.tol, traj_npoints(&s->tr));
    else
        fprintf(s->out, "recurrence: %lld periods until the Poincare points recur within "
                "period_tol %.3g (confirmed over %d periods)\n", (long long)dm.pi.transient,
                dm.pi.tol, PERIOD_WINDOW);
    return CMD_OK;
}

static const struct cmd_opt transient_opts[] = {
    {"--band", OPT_NUMBER, "PCT", "the settling band in % of the attractor's extent (default 2)",
     0, 0, 0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_transient_entry = {
    .name = "transient",
    .args = "",
    .help = "forcing (mesh) periods from the start to steady state",
    .longhelp =
        "Steady state by a physical criterion (MODEL.md 7.5): the first period\n"
        "from which every Poincare point lies within 2 % (--band PCT) of the\n"
        "attractor, in units of the motion's peak-to-peak size in x and x' over\n"
        "the reference window (the last keep periods, at most half the run),\n"
        "counted from the trajectory's start (`start`, `run --from-rest`).\n"
        "The second line is the numerical measure: the first period m after\n"
        "which |P(m'+p) - P(m')| < period_tol holds for every later m'\n"
        "(confirmed over 50 periods), p the detected period; it depends on\n"
        "period_tol.",
    .min_args = 0, .max_args = 0,
    .opts = transient_opts,
    .exec = cmd_transient_exec
};
