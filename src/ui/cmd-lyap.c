/* cmd-lyap.c - lyap: top Lyapunov exponent of the current attractor. */
#include <config.h>
#include <math.h>
#include <string.h>
#include "cmd.h"
#include "core/orbit.h"
#include "dyn.h"
#include "progress.h"
#include "session.h"

#define LYAP_UNTIL_CAP 1048576  /* periods --until may reach */

static enum cmd_retval
cmd_lyap_exec(struct session *s, const struct cmd_args *args)
{
    long n = 0;
    int method = cmd_flag(args, "--variational") ? 2 : 1, both = cmd_flag(args, "--both");
    double until = -1.0;
    const char *u = cmd_opt(args, "--until");
    if (u != NULL) {
        if (cmd_arg_double(s, u, "lyap: --until", &until) != 0)
            return CMD_ERROR;
        if (!(until > 0.0)) {
            sess_error(s, "lyap: --until needs a positive standard error (got %g)", until);
            return CMD_ERROR;
        }
    }
    if (args->argc > 1 && cmd_arg_int(s, args->argv[1], "lyap: periods", 1, 100000000, &n) != 0)
        return CMD_ERROR;
    if ((method == 2 || both) && s->params.impacts == SD_IMPACTS_FULL) {
        sess_error(s, "lyap: the variational method needs no switching-impact pulses (set "
                      "impacts boundary or off); Benettin works with impacts full");
        return CMD_ERROR;
    }
    if (!s->tr.started) {
        sess_error(s, "lyap: no trajectory yet: use `run` first");
        return CMD_ERROR;
    }
    lyap_result a, b;
    /* The progress line at the prompt, each doubling of --until a stage. */
    struct progress pr;
    progress_begin(s, &pr, "lyap", "periods");
    s->progress = &pr;
    int lrc = dyn_lyap(s, both ? 1 : method, n, &a);
    /* --until: double the periods until the batch-means standard error is
     * below the target, at most LYAP_UNTIL_CAP periods (Ctrl-C stops); a
     * line per doubling as it ends, so a long estimate shows its way. */
    int64_t nn = a.periods;
    while (lrc == 0 && until > 0.0 && !(a.se < until) && nn < LYAP_UNTIL_CAP) {
        fprintf(s->out, "lyap --until %g: %lld periods: lambda1 = %.6g, standard error %.3g; "
                "doubling\n", until, (long long)a.periods, a.lambda, a.se);
        fflush(s->out);
        nn = 2 * nn < LYAP_UNTIL_CAP ? 2 * nn : LYAP_UNTIL_CAP;
        lrc = dyn_lyap(s, both ? 1 : method, nn, &a);
    }
    s->progress = NULL;
    progress_end(&pr);
    if (lrc != 0)
        return CMD_ERROR;
    const char *what = a.lambda > s->params.lyap_tol     ? "positive: chaos"
                       : fabs(a.lambda) <= s->params.lyap_tol ? "about zero: quasi-periodic"
                                                             : "negative: a stable orbit";
    fprintf(s->out, "lambda1 = %.6g per unit tau (%s, %lld periods from the current state; %s)\n",
            a.lambda, s->lyap_method == 1 ? "Benettin, d0 1e-8" : "variational",
            (long long)a.periods, what);
    fprintf(s->out, "standard error %.3g per unit tau (%d batches of the %lld periods)%s\n",
            a.se, a.nbatch, (long long)a.periods,
            until > 0.0 && !(a.se < until) ? "; --until: the cap of periods reached first" : "");
    /* A periodic orbit has an exact exponent: the Floquet multipliers. */
    dyn_motion dm;
    if (!both && traj_npoints(&s->tr) >= 2 && dyn_motion_of(s, &dm) == 0
        && dm.cls == PERIOD_PERIODIC) {
        lyap_floquet fq;
        sd_err e;
        int rc;
        if (!integ_mode_is_impact(s->tr.st.mode)) {
            rc = lyap_floquet_of(&s->mdl, &s->tr.st, dm.pi.p, &fq, &e);
        } else {
            /* The state is inside an impact episode, whose force depends on
             * its entry: the orbit through it from a section outside. */
            orbit_result r;
            rc = orbit_shoot(&s->mdl, &s->tr.st, dm.pi.p, NULL, &sd_interrupted, &r, &e);
            if (rc == SD_OK) {
                memcpy(fq.M, r.M, sizeof fq.M);
                memcpy(fq.mu_re, r.mu_re, sizeof fq.mu_re);
                memcpy(fq.mu_im, r.mu_im, sizeof fq.mu_im);
                fq.lambda = r.lambda;
                fq.p = r.N;
            }
        }
        if (rc == SD_OK)
            fprintf(s->out, "lambda1 = %.6g per unit tau (Floquet, P-%d: multipliers |mu| = "
                    "%.6g, %.6g%s; the orbit's own exponent, no window)\n", fq.lambda, fq.p,
                    hypot(fq.mu_re[0], fq.mu_im[0]), hypot(fq.mu_re[1], fq.mu_im[1]),
                    fq.mu_im[0] != 0.0 ? ", complex" : "");
        else
            fprintf(s->out, "Floquet: not available (%s); the windowed estimate stands\n",
                    e.msg);
    }
    if (both) {
        if (dyn_lyap(s, 2, nn, &b) != 0)
            return CMD_ERROR;
        fprintf(s->out, "lambda1 = %.6g per unit tau (variational, saltation matrices); "
                "difference %.3g\n", b.lambda, fabs(a.lambda - b.lambda));
    }
    return CMD_OK;
}

static const struct cmd_opt lyap_opts[] = {
    {"--benettin", OPT_FLAG, NULL, "two trajectories, same event logic (the default)", 0, 0, 1},
    {"--variational", OPT_FLAG, NULL, "tangent dynamics with saltation matrices (not with "
     "impacts full)", 0, 0, 1},
    {"--both", OPT_FLAG, NULL, "both methods and their difference", 0, 0, 1},
    {"--until", OPT_NUMBER, "SE", "double the periods until the standard error is below SE",
     0, 0, 0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_lyap_entry = {
    .name = "lyap",
    .args = "[N]",
    .help = "top Lyapunov exponent of the current attractor",
    .longhelp =
        "Computes the top Lyapunov exponent over N forcing periods (default\n"
        "`keep`) from the current state, without advancing the trajectory:\n"
        "Benettin's two-trajectory method with the same event logic in each\n"
        "copy (default; any impact setting), or the variational method with\n"
        "saltation matrices at every event, through impact episodes too (not\n"
        "with impacts full, whose pulses carry no tangent). --both\n"
        "prints both. Negative for a periodic orbit, positive for chaos.\n"
        "The standard error comes from 10 batches of the periods (batch\n"
        "means); --until SE doubles the periods until it is below SE (at\n"
        "most 1048576 periods; Ctrl-C stops). For a periodic orbit the\n"
        "exponent is also computed from the Floquet multipliers of the orbit\n"
        "(the variational monodromy over its period, impacts included), which\n"
        "does not depend on where a window starts; with impacts full the\n"
        "variational path is not available and the windowed estimate stands.",
    .min_args = 0, .max_args = 1,
    .flags = CMD_SLOW,
    .opts = lyap_opts,
    .exec = cmd_lyap_exec
};
