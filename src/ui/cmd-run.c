/* cmd-run.c - run: integrate more forcing periods from the current state. */
#include <config.h>
#include <stdio.h>
#include <string.h>
#include "cmd.h"
#include "core/integrate.h"
#include "core/operating.h"
#include "core/trajectory.h"
#include "dyn.h"
#include "progress.h"
#include "session.h"

/* Under mapping operating or units engineering, with a backlash: the kept
 * window in engineering units (MODEL.md 6.7; the peak of the first line is
 * the run's, its transient included), and its boundary impacts in real
 * time. */
static void
run_engineering(struct session *s, const traj *t)
{
    const sd_params *p = &s->params;
    if (!sess_units_eng(s) || p->backlash_mode != SD_BACKLASH_VALUE)
        return;
    /* The speed and torque omega and Fm mean (under the mapping: the
     * operating point's own, to rounding). */
    const mesh_tables *mt = &s->pipe.mesh;
    const double rpm = op_speed_of_omega(sess_geom(s), mt->omega_n, p->omega);
    const double Nm = op_torque_of_Fm(sess_geom(s), mt->k_av, 0.5 * p->backlash, p->Fm);
    traj_hist_stats hs;
    if (traj_hist_stats_of(t, &hs) == 0)
        fprintf(s->out, "run: at %.6g rpm, %.6g N m, the last %d periods: dynamic transmission "
                "error %.6g um peak to peak, %.6g um rms; peak mesh force %.6g N, Kv %.6g\n",
                rpm, Nm, s->params.keep,
                op_length_m(&s->params, hs.xmax - hs.xmin) * 1e6,
                op_length_m(&s->params, hs.rms) * 1e6,
                op_force_N(&s->params, &s->pipe.mesh, hs.pmax), op_kv(&s->params, hs.pmax));
    /* ... and the boundary impacts of that window in real time. */
    if (s->params.impacts != SD_IMPACTS_OFF) {
        int64_t m_from = traj_periods(t) - s->params.keep;
        traj_istats is;
        traj_impact_stats(t, m_from > 0 ? m_from : 0, &is);
        double np = (double)(is.m_to - is.m_from);
        uint64_t nimp = is.impact[0][0] + is.impact[0][1] + is.impact[1][0] + is.impact[1][1];
        if (np > 0 && nimp > 0)
            fprintf(s->out, "run: boundary impacts %.6g per s (drive %.6g, back %.6g), largest "
                    "impact force %.6g N\n",
                    op_rate_per_s(&s->params, &s->pipe.mesh, (double)nimp / np),
                    op_rate_per_s(&s->params, &s->pipe.mesh,
                                  (double)(is.impact[0][0] + is.impact[0][1]) / np),
                    op_rate_per_s(&s->params, &s->pipe.mesh,
                                  (double)(is.impact[1][0] + is.impact[1][1]) / np),
                    op_force_N(&s->params, &s->pipe.mesh,
                               fmax(is.fpeak_max[0], is.fpeak_max[1])));
    }
}

static enum cmd_retval
cmd_run_exec(struct session *s, const struct cmd_args *a)
{
    long n = -1;
    int from_rest = cmd_flag(a, "--from-rest"), restarted = 0;
    if (a->argc > 1 && cmd_arg_int(s, a->argv[1], "run: periods", 1, 100000000, &n) != 0)
        return CMD_ERROR;
    if (sess_model(s) != 0)
        return CMD_ERROR;
    sd_err err;
    traj *t = &s->tr;
    int restart = from_rest || s->tr_dirty || !t->started;
    long want = n >= 0 ? n
                : restart ? (long)s->params.transient + s->params.keep : s->params.keep;
    /* Refused before anything changes: the estimate against mem_limit. */
    double need = traj_mem_estimate(t, &s->mdl, want, restart);
    if (need > (double)s->params.mem_limit * 1048576.0) {
        sess_error(s, "run: %ld period%s with keep %d and steps %d need about %.0f MiB, more "
                   "than mem_limit %d MiB; nothing run (`set mem_limit N` raises it)", want,
                   want == 1 ? "" : "s", s->params.keep, s->params.steps, need / 1048576.0,
                   s->params.mem_limit);
        return CMD_ERROR;
    }
    /* And what cannot be estimated, bounded as it grows: the history
     * ring's growth (impact episodes' sub-steps) stops at mem_limit. */
    traj_set_budget(t, &s->mdl, want, restart, (double)s->params.mem_limit * 1048576.0);
    char desc[80];
    snprintf(desc, sizeof desc, "%ld periods", want);
    progress_estimate(s, "run", desc, (double)want, 1);
    if (restart) {
        if (traj_reset(t, &s->mdl, &err) != SD_OK) {
            sess_error(s, "run: %s", err.msg);
            return CMD_ERROR;
        }
        s->tr_dirty = 0;
        restarted = 1;
        snprintf(s->start_desc, sizeof s->start_desc, "rest");
    }
    if (n < 0)
        n = traj_periods(t) == 0 ? (long)s->params.transient + s->params.keep : s->params.keep;
    int64_t before = traj_periods(t);
    /* The progress line (at the prompt, after a second): the periods, then
     * the exponent when the motion type needs one (dyn_lyap's stage). */
    struct progress pr;
    progress_begin(s, &pr, "run", "periods");
    progress_stage(&pr, NULL, "periods", n);
    t->progress = &pr.pg;
    s->progress = &pr;
    int rc = traj_run(t, &s->mdl, n, &sd_interrupted, &err);
    t->progress = NULL;
    int64_t done = traj_periods(t) - before;
    /* `save` replays the periods integrated, not those asked for (an
     * interrupted run kept fewer; a bare `run` took transient+keep): after
     * a restart from rest they start there, which --from-rest makes sure
     * of in the replay too. */
    sess_replay_run(s, done, restarted);
    if (rc != SD_OK) {
        s->progress = NULL;
        progress_end(&pr);
    }
    if (t->hist_short)
        sess_warn(s, "run: the time history holds fewer than the last %d periods: its "
                  "samples reached what mem_limit %d MiB leaves it (`set mem_limit N` raises "
                  "it)", s->params.keep, s->params.mem_limit);
    if (rc == SD_EINTR) {
        sess_error(s, "run: interrupted after %lld of %ld periods (kept; `run` continues)",
                   (long long)done, n);
        return CMD_ERROR;
    }
    if (rc != SD_OK) {
        sess_error(s, "run: %s; the trajectory stays at period %lld (tau %.6g)", err.msg,
                   (long long)traj_periods(t), integ_tau(&t->st, &s->mdl));
        return CMD_ERROR;
    }

    dyn_motion dm;
    char motion[40] = "unresolved", modes[160];
    if (traj_npoints(t) >= 2 && dyn_motion_of(s, &dm) == 0)
        dyn_motion_name(&dm, motion, sizeof motion);
    s->progress = NULL;
    progress_end(&pr);
    dyn_modes(t->last.modes, modes, sizeof modes);
    /* Back-side impacts (events on the back flank) and back-side meshing
     * (the MESH_K mode) apart: under `backside literal` the flank can bounce
     * off without ever meshing. */
    int back_mesh = (t->last.modes & (1u << INTEG_MESH_K)) != 0;
    fprintf(s->out,
            "run: %lld periods (now %lld, tau %.6g): %s; contact: %s; boundary impacts: "
            "drive %llu, back %llu; back side: impacts %llu, meshing %s; peak force %.6g\n",
            (long long)done, (long long)traj_periods(t), integ_tau(&t->st, &s->mdl), motion,
            modes, (unsigned long long)t->last.impacts[0], (unsigned long long)t->last.impacts[1],
            (unsigned long long)t->last.impacts[1], back_mesh ? "yes" : "no", t->last.pmax);
    run_engineering(s, t);
    return CMD_OK;
}

static const struct cmd_opt run_opts[] = {
    {"--from-rest", OPT_FLAG, NULL, "restart from (x0, v0) instead of continuing", 0, 0, 0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_run_entry = {
    .name = "run",
    .args = "[N]",
    .help = "integrate N more forcing periods and summarise the motion",
    .longhelp =
        "Integrates the dimensionless equation of motion for N forcing periods\n"
        "(default transient+keep the first time, then keep) from where the last\n"
        "run ended, so after `set omega ...` the attractor is followed (natural\n"
        "continuation); the mesh tables are reused. --from-rest (or `reset`)\n"
        "restarts from (x0, v0). Prints the motion type (P-n, or by the\n"
        "exponent quasi-periodic or chaos), the contact states visited, the\n"
        "boundary impacts per side, the back side's impacts and whether it\n"
        "meshed (`back side: impacts N, meshing yes|no`: a flank can be hit\n"
        "without meshing, see `backside literal`) and the peak dynamic mesh\n"
        "force; with a backlash under `mapping operating` or `units\n"
        "engineering` a second line gives the kept window\n"
        "in engineering units (the dynamic transmission error peak to peak and\n"
        "rms in um, the peak mesh force in N, Kv) and a third its boundary\n"
        "impacts per second and largest impact force in N. Ctrl-C\n"
        "stops at a period boundary and keeps what was done. A run whose memory\n"
        "(history, event log, Poincare points) would exceed mem_limit MiB is\n"
        "refused before it starts, with the estimate. At the prompt a run\n"
        "longer than a second shows its progress on stderr, then that of the\n"
        "exponent the motion type needs.",
    .min_args = 0, .max_args = 1,
    .flags = CMD_SLOW,        /* not CMD_STATE: sess_replay_run records what ran */
    .opts = run_opts,
    .results = "trajectory history poincare impacts events",
    .exec = cmd_run_exec
};
