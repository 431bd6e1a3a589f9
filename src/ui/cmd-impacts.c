/* cmd-impacts.c - impacts: boundary and switching impact statistics. */
#include <config.h>
#include <string.h>
#include <math.h>
#include "cmd.h"
#include "core/integrate.h"
#include "core/trajectory.h"
#include "dyn.h"
#include "session.h"
#include "core/operating.h"

static const char *const side_name[2] = {"drive", "back"};
static const char *const zone_name[2] = {"double", "single"};

static void
list_events(struct session *s, int64_t m_from, int switches)
{
    const traj *t = &s->tr;
    fprintf(s->out, "%12s %8s %8s %-6s %-6s %10s %10s %10s %-8s\n", "tau_in", "m", "phi_in",
            "side", "zone", "v_in", "f_peak", "duration", "end");
    size_t shown = 0;
    for (size_t i = 0; i < traj_nevents(t); i++) {
        const integ_event *e = traj_event_at(t, i);
        if (e->m < m_from)
            continue;
        if (e->type == INTEG_EV_BOUNCE || e->type == INTEG_EV_CAPTURE) {
            fprintf(s->out, "%12.5f %8lld %8.5f %-6s %-6s %10.5g %10.5g %10.5g %-8s%s\n",
                    e->tau_in, (long long)e->m, e->phi_in, side_name[e->side],
                    zone_name[e->zone_in], e->v_in, e->f_peak, e->dur,
                    e->type == INTEG_EV_BOUNCE ? "bounce" : "capture",
                    e->no_capture ? " (rule 5: no capture)" : "");
            shown++;
        } else if (switches && e->type == INTEG_EV_SWITCH) {
            /* The pair's own event (MODEL.md 5.7): at phi = 0 the incoming pair
             * meshes in (Mi) and the older one goes from single to double (C);
             * at eps_m - 1 pair 1 goes from double to single (A) and pair 2
             * meshes out (Mo).  v_in is the velocity of the force mutation. */
            static const char *const what[2][2] = {{"Mi", "C"}, {"A", "Mo"}};
            fprintf(s->out, "%12.5f %8lld %8.5f %-6s %-6s %10.5g %10.5g %10.5g switch p%d (%s)\n",
                    e->tau, (long long)e->m, e->phi, side_name[e->side], zone_name[e->zone],
                    e->v_in, e->f_sw, e->t_imp, e->pair,
                    what[e->at_switch != 0][e->pair == 2]);
            shown++;
        }
    }
    if (shown == 0)
        fprintf(s->out, "(no impact episode ended in the window)\n");
}

static enum cmd_retval
cmd_impacts_exec(struct session *s, const struct cmd_args *a)
{
    int sw = cmd_flag(a, "--switch"), list = sw || cmd_flag(a, "--list");
    int all = cmd_flag(a, "--all");
    const traj *t = &s->tr;
    if (!t->started || traj_periods(t) == 0) {
        sess_error(s, "impacts: no trajectory yet: use `run` first");
        return CMD_ERROR;
    }
    int64_t m_to = traj_periods(t);
    int64_t m_from = all ? 0 : m_to - s->params.keep;
    if (m_from < 0)
        m_from = 0;
    traj_istats st;
    traj_impact_stats(t, m_from, &st);
    const char *imp = s->params.impacts == SD_IMPACTS_OFF ? "off"
                      : s->params.impacts == SD_IMPACTS_BOUNDARY ? "boundary" : "full";
    fprintf(s->out, "impacts %s; window: periods %lld..%lld (%lld periods%s)\n", imp,
            (long long)st.m_from, (long long)st.m_to, (long long)(st.m_to - st.m_from),
            st.complete ? "" : ", event log shorter than the window");
    fprintf(s->out, "%-6s %-7s %9s %11s\n", "side", "zone", "impacts", "per period");
    double np = (double)(st.m_to - st.m_from);
    for (int j = 0; j < 2; j++)
        for (int z = 0; z < 2; z++)
            fprintf(s->out, "%-6s %-7s %9llu %11.4g\n", side_name[j], zone_name[z],
                    (unsigned long long)st.impact[j][z], np > 0 ? st.impact[j][z] / np : 0.0);
    for (int j = 0; j < 2; j++) {
        uint64_t tot = st.impact[j][0] + st.impact[j][1];
        if (tot == 0)
            continue;
        fprintf(s->out, "%s: %llu captures, %llu bounces, largest approach velocity %.6g, "
                "largest peak force %.6g\n", side_name[j], (unsigned long long)st.capture[j],
                (unsigned long long)st.bounce[j], st.vin_max[j], st.fpeak_max[j]);
        /* With a backlash the model's time and force have real units
         * (MODEL.md 6.7): tau = w_n t, forces times k_av D_c. */
        if (sess_units_eng(s) && s->params.backlash_mode == SD_BACKLASH_VALUE && np > 0)
            fprintf(s->out, "%s in real time: %.6g impacts per s, largest peak force %.6g N\n",
                    side_name[j], op_rate_per_s(&s->params, &s->pipe.mesh, (double)tot / np),
                    op_force_N(&s->params, &s->pipe.mesh, st.fpeak_max[j]));
        if (st.runs[j] > 0)
            fprintf(s->out, "%s runs of consecutive impacts: %llu ended in the window, length "
                    "min %d max %d mean %.4g; open run %d\n", side_name[j],
                    (unsigned long long)st.runs[j], st.run_min[j], st.run_max[j],
                    st.run_mean[j], st.open_run[j]);
        if (st.no_capture[j])
            fprintf(s->out, "%s runs: no capture in the window: %.4g impacts per forcing "
                    "period (no capture)\n", side_name[j], st.per_period[j]);
    }
    /* The start-up runs: the first runs after the start of the trajectory. */
    if (t->nfirst > 0) {
        fprintf(s->out, "start-up runs (first %zu after the start):", t->nfirst);
        for (size_t i = 0; i < t->nfirst && i < 8; i++)
            fprintf(s->out, " %s %d (periods %lld-%lld, %s)", side_name[t->first_runs[i].side],
                    t->first_runs[i].n, (long long)t->first_runs[i].m_start,
                    (long long)t->first_runs[i].m_end,
                    t->first_runs[i].end == TRAJ_RUN_CAPTURE ? "capture" : "other side");
        fprintf(s->out, "%s\n", t->nfirst > 8 ? " ..." : "");
    }
    /* The named counts (MODEL.md 7.1): one greppable line each. */
    traj_ncounts nc;
    dyn_count_line cl[DYN_NCOUNT_LINES];
    char settle[200];
    dyn_counts(s, m_from, &nc, cl);
    dyn_counts_settle(s, &nc, settle, sizeof settle);
    fprintf(s->out, "%-65s %8s %8s\n", dyn_counts_title, "drive", "back");
    for (int i = 0; i < DYN_NCOUNT_LINES; i++)
        fprintf(s->out, "  %-16s %-46s %8s %8s\n", cl[i].name, cl[i].what, cl[i].val[0],
                cl[i].val[1]);
    fprintf(s->out, "%s\n", settle);
    /* Back side: impacts on the back flank and meshing on it are different
     * things (with `backside literal` the flank can bounce off and never mesh). */
    fprintf(s->out, "back-side impacts in the window: %llu\n",
            (unsigned long long)nc.back_impacts);
    fprintf(s->out, "back-side meshing in the window: %s (%llu entries into back-side mesh)\n",
            nc.back_meshing ? "yes" : "no", (unsigned long long)nc.back_mesh_entries);
    if (s->params.impacts != SD_IMPACTS_OFF)
        fprintf(s->out, "switching impacts (S0 diagnostics): %llu in the window, largest peak "
                "%.6g (dimensionless)\n", (unsigned long long)st.switches, st.switch_peak);
    if (list)
        list_events(s, m_from, sw);
    return CMD_OK;
}

static const struct cmd_opt impacts_opts[] = {
    {"--list", OPT_FLAG, NULL, "every impact episode of the window", 0, 0, 0},
    {"--switch", OPT_FLAG, NULL, "the episodes and the switching-impact records", 0, 0, 0},
    {"--all", OPT_FLAG, NULL, "since the start, not the last `keep` periods", 0, 0, 0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_impacts_entry = {
    .name = "impacts",
    .args = "",
    .help = "boundary impacts by side and zone, named counts, switching-impact diagnostics",
    .longhelp =
        "Statistics of the boundary impacts over the last `keep` periods\n"
        "(--all: since the start): counts by side and by the zone (single- or\n"
        "double-tooth) where they began, per forcing period, captures and\n"
        "bounces, the runs of consecutive impacts (ended by a capture or an\n"
        "impact on the other side) in the window and at start-up, and the\n"
        "switching-impact diagnostics (S0). With a backlash, under `mapping\n"
        "operating` or `units engineering`, each side's impacts per second\n"
        "and largest peak force in N (MODEL.md 6.7).\n"
        "The named counts of consecutive boundary impacts (MODEL.md 7.1), one\n"
        "line each, drive then back (N+: still going at the end; -: does not\n"
        "apply): episode_startup, episode_max (bounces in one impact sequence),\n"
        "periods_startup, periods_max (consecutive forcing periods with an\n"
        "entry), entries (contact entries from the start until the pair stays\n"
        "in contact for `keep` periods) and entries_rate (per period, when it\n"
        "never does). With impacts off an entry is a contact entry. Back-side\n"
        "impacts and back-side meshing are reported apart.\n"
        "--list prints every impact episode (start, phase, zone, approach\n"
        "velocity, peak force, duration, how it ended); --switch adds the\n"
        "switching-impact records.",
    .min_args = 0, .max_args = 0,
    .opts = impacts_opts,
    .exec = cmd_impacts_exec
};
