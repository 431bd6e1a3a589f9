/* cmd-sweep.c - sweep: bifurcation sweeps over one parameter, their table,
 * transitions, files and cache. */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "contui.h"
#include "core/params.h"
#include "core/sweep.h"
#include "session.h"
#include "sweepui.h"


/* A tolerance in the swept parameter's display unit. */
static int
arg_tol(struct session *s, const char *who, const char *text, double *tol)
{
    char what[64];
    snprintf(what, sizeof what, "%s: --refine", who);
    if (cmd_arg_double(s, text, what, tol) != 0)
        return -1;
    if (*tol < 0.0) {
        sess_error(s, "%s: --refine must be >= 0 (0: no bisection), got %s", who, text);
        return -1;
    }
    return 0;
}

/* FROM or TO: a value of the parameter, with a unit if it has one. */
static int
arg_value(struct session *s, const param_desc *d, const char *text, double *x)
{
    param_value v;
    sd_err e;
    if (params_parse(d, text, &v, &e) != SD_OK) {
        sess_error(s, "sweep: %s", e.msg);
        return -1;
    }
    if (d->type == SD_PT_REALENUM && v.mode != params_number(d, 0.0).mode) {
        sess_error(s, "sweep: %s takes numbers here, got '%s'", d->name, text);
        return -1;
    }
    *x = v.x;
    return 0;
}

static enum cmd_retval
sweep_new(struct session *s, const struct cmd_args *a)
{
    char **argv = a->argv;
    sd_err e;
    const param_desc *d = params_lookup(argv[1], &e);
    if (d == NULL) {
        sess_error(s, "sweep: %s", e.msg);
        return CMD_ERROR;
    }
    /* `save` replays the full name: a prefix typed today may become
     * ambiguous when a parameter is added. */
    a->argv[1] = (char *)d->name;
    sweep_spec spec;
    memset(&spec, 0, sizeof spec);
    snprintf(spec.param, sizeof spec.param, "%s", d->name);
    /* The core names a parameter that cannot be swept; parse values only
     * for those that can. */
    if ((d->type == SD_PT_INT || d->type == SD_PT_REAL || d->type == SD_PT_REALENUM)
        && (arg_value(s, d, argv[2], &spec.from) != 0 || arg_value(s, d, argv[3], &spec.to) != 0))
        return CMD_ERROR;
    /* The range is low to high whatever the direction (it once said "use
     * --down" to a user who had). */
    if ((d->type == SD_PT_INT || d->type == SD_PT_REAL || d->type == SD_PT_REALENUM)
        && !(spec.from < spec.to)) {
        sess_error(s, "sweep: %s: FROM must be below TO, got %s and %s (the range goes from "
                   "low to high; --down runs it from TO down to FROM)", d->name, argv[2],
                   argv[3]);
        return CMD_ERROR;
    }
    long n;
    if (cmd_arg_int(s, argv[4], "sweep: N", 2, SWEEP_MAX_POINTS, &n) != 0)
        return CMD_ERROR;
    spec.n = (int)n;
    spec.dirs = cmd_flag(a, "--down") ? SWEEP_DOWN : cmd_flag(a, "--both") ? SWEEP_BOTH : SWEEP_UP;
    const char *w = cmd_opt(a, "--start");   /* a whole word of the declaration */
    spec.start = w != NULL ? sweep_start_parse(w) : SWEEP_START_CONTINUE;
    spec.lyap = cmd_flag(a, "--lyap");
    spec.transient = (int)cmd_opt_long(a, "--transient", s->params.transient);
    spec.keep = (int)cmd_opt_long(a, "--keep", s->params.keep);
    spec.chunk = (int)cmd_opt_long(a, "--chunk", 0);
    double refine = 0.0;
    if ((w = cmd_opt(a, "--refine")) != NULL) {
        if (arg_tol(s, "sweep", w, &refine) != 0)
            return CMD_ERROR;
        if (refine == 0.0)
            refine = -1.0;   /* explicit 0: no bisection */
    }
    const sweep *old = sweepui_current(s);
    if (sweepui_run(s, &spec, refine, cmd_opt(a, "--out")) == 0)
        return CMD_OK;
    if (sd_interrupted && sweepui_current(s) != old) {
        /* Interrupted, the finished points kept as the current sweep: `save`
         * still replays it (the points are the same whatever the order they
         * are computed in; the replay computes the rest as well). */
        sess_replay_line(s, "# interrupted when saved: the replay computes every point");
        cmd_replay(s, a);
    }
    return CMD_ERROR;
}

static enum cmd_retval
sweep_transitions_cmd(struct session *s, const struct cmd_args *args)
{
    double tol = -1.0;
    const char *w = cmd_opt(args, "--refine");
    int by_orbit = w != NULL && strcmp(w, "orbit") == 0;
    if (w != NULL && !by_orbit && (w[0] >= 'a' && w[0] <= 'z')) {
        /* A word, not a number: the one word --refine takes here. */
        char near[16];
        sess_error(s, "sweep transitions: --refine takes a tolerance in the swept parameter "
                   "or 'orbit', got '%s'%s", w,
                   cmd_nearest("orbit", w, near, sizeof near) == 0 ? "; did you mean 'orbit'?"
                                                                   : "");
        return CMD_ERROR;
    }
    if (w != NULL && !by_orbit && arg_tol(s, "sweep transitions", w, &tol) != 0)
        return CMD_ERROR;
    const sweep_transition *tr;
    size_t n;
    if (sweepui_transitions(s, tol, &tr, &n) != 0)
        return CMD_ERROR;
    const sweep *sw = sweepui_current(s);
    double f = sweepui_unit(sw), used = 0.0;
    char desc[400];
    sweep_describe(sw, desc, sizeof desc);
    for (size_t k = 0; k < n; k++)
        used = fmax(used, tr[k].hi - tr[k].lo);
    fprintf(s->out, "transitions of %s\n", desc);
    if (n == 0) {
        /* Say so when too few points were computed to compare (a shard
         * that holds none of them said the neighbours "share" it all). */
        int have = 0, all = 0;
        for (int d = 0; d < sw->ndir; d++) {
            have += sweep_count(sw, d, SWEEP_PT_OK);
            all += sw->spec.n;
        }
        if (have < 2)
            fprintf(s->out, "none found: only %d of the %d points %s computed here%s\n", have,
                    all, have == 1 ? "is" : "are",
                    s->shard_n > 0 ? " (a shard: `spurdyn merge` joins the shards)" : "");
        else
            fprintf(s->out, "none: neighbouring points share the motion type, the contact "
                    "states and the impact region\n");
        return CMD_OK;
    }
    fprintf(s->out, "%14s %10s %s%-21s %s\n", sw->pd->name, "+-", sw->ndir > 1 ? "dir  " : "",
            "change", "from -> to");
    int chunk_note = 0;
    for (size_t k = 0; k < n; k++) {
        const sweep_transition *t = &tr[k];
        char what[80], a[200], b[200];
        sweep_change_name(t->what, what, sizeof what);
        sweepui_point_words(&t->before, a, sizeof a);
        sweepui_point_words(&t->after, b, sizeof b);
        fprintf(s->out, "%14.10g %10.3g %s%-21s %s -> %s%s\n", t->value / f,
                0.5 * (t->hi - t->lo) / f,
                sw->ndir > 1 ? (t->dir == SWEEP_UP ? "up   " : "down ") : "", what, a, b,
                t->chunk_start ? " *" : "");
        chunk_note |= t->chunk_start;
    }
    int refined = 0, mids = 0;
    for (size_t k = 0; k < n; k++) {
        refined += tr[k].refined;
        mids += tr[k].bisections;
    }
    fprintf(s->out, "%zu transition%s; %d located by bisection (%d midpoints)", n,
            n == 1 ? "" : "s", refined, mids);
    if (refined > 0)
        fprintf(s->out, " to %.4g", used / f);
    fprintf(s->out, "\n");
    if (chunk_note)
        fprintf(s->out, "*: the later point starts a chunk from rest (start continue restarts "
                "every %d points), so the change may be a jump to another attractor\n",
                sw->spec.chunk);
    if (by_orbit && contui_refine(s, sw, tr, n) != 0)
        return CMD_ERROR;
    return CMD_OK;
}

/* The forms of `sweep`, each its own command (sweep_subs). */
static enum cmd_retval
sweep_summary_exec(struct session *s, const struct cmd_args *a)
{
    (void)a;
    return sweepui_summary(s) == 0 ? CMD_OK : CMD_ERROR;
}

static enum cmd_retval
sweep_table_exec(struct session *s, const struct cmd_args *a)
{
    (void)a;
    return sweepui_table(s) == 0 ? CMD_OK : CMD_ERROR;
}

static enum cmd_retval
sweep_cache_exec(struct session *s, const struct cmd_args *a)
{
    if (a->argc == 3 && strcmp(a->argv[2], "clear") != 0) {
        sess_error(s, "sweep cache: unknown word '%s': only 'clear' (usage: sweep cache "
                      "[clear])", a->argv[2]);
        return CMD_ERROR;
    }
    return sweepui_cache(s, a->argc == 3) == 0 ? CMD_OK : CMD_ERROR;
}

static enum cmd_retval
sweep_load_exec(struct session *s, const struct cmd_args *a)
{
    return sweepui_load(s, a->argv[2]) == 0 ? CMD_OK : CMD_ERROR;
}

static enum cmd_retval
sweep_save_exec(struct session *s, const struct cmd_args *a)
{
    return sweepui_save(s, a->argv[2]) == 0 ? CMD_OK : CMD_ERROR;
}

static enum cmd_retval
sweep_compare_exec(struct session *s, const struct cmd_args *a)
{
    return sweepui_compare(s, a->argv[2]) == 0 ? CMD_OK : CMD_ERROR;
}

static const struct cmd_opt sweep_opts[] = {
    {"--up", OPT_FLAG, NULL, "from FROM to TO (the default)", 0, 0, 1},
    {"--down", OPT_FLAG, NULL, "from TO down to FROM", 0, 0, 1},
    {"--both", OPT_FLAG, NULL, "both directions; where they differ, attractors coexist", 0, 0,
     1},
    {"--start", OPT_WORD, "continue|fixed|noimpact", "each point from the previous one's end "
     "state (default), from rest, or from the no-impact attractor at the point", 0, 0, 0},
    {"--lyap", OPT_FLAG, NULL, "the exponent at every point, not only the aperiodic ones", 0, 0,
     0},
    {"--transient", OPT_INT, "P", "periods dropped per point (default `transient`)", 0,
     10000000, 0},
    {"--keep", OPT_INT, "P", "periods kept per point (default `keep`)", 2, 1000000, 0},
    {"--refine", OPT_NUMBER, "TOL", "bisection tolerance of the transitions (default step/32; "
     "0: none)", 0, 0, 0},
    {"--out", OPT_FILE, "FILE", "also write the sweep (with --shard: the shard) to FILE", 0, 0,
     0},
    {"--chunk", OPT_INT, "N", "points per chunk started from rest (default 16)", 1, 10000000,
     0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};
static const struct cmd_opt transitions_opts[] = {
    {"--refine", OPT_TEXT, "TOL|orbit", "bisect each change to TOL (default: the sweep's); "
     "orbit: refine each by continuation of the periodic orbit beside it", 0, 0, 0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};
static const char *const cache_words[] = {"clear", NULL};
static const struct cmd_sub sweep_subs[] = {
    {"", "", "the summary of the current sweep", 0, 0, 0, CMPL_NONE, NULL, NULL,
     sweep_summary_exec},
    {"", "PARAM FROM TO N", "compute N points of PARAM from FROM to TO", 4, 4, CMD_STATE,
     CMPL_PARAM_FIRST, NULL, sweep_opts, sweep_new},
    {"table", "", "a row per point of the current sweep", 0, 0, 0, CMPL_NONE, NULL, NULL,
     sweep_table_exec},
    {"transitions", "", "where the motion, the contacts or the impact region change", 0, 0,
     CMD_STATE, CMPL_NONE, NULL, transitions_opts, sweep_transitions_cmd},
    {"load", "FILE", "read a sweep file as the current sweep", 1, 1, CMD_STATE, CMPL_FILE, NULL,
     NULL, sweep_load_exec},
    {"save", "FILE", "write the current sweep to FILE", 1, 1, CMD_WRITES, CMPL_FILE, NULL, NULL,
     sweep_save_exec},
    {"compare", "FILE", "check the current sweep against FILE bit for bit", 1, 1, 0, CMPL_FILE,
     NULL, NULL, sweep_compare_exec},
    {"cache", "[clear]", "the point cache's size and lookups, or empty it", 0, 1, 0, CMPL_WORDS,
     cache_words, NULL, sweep_cache_exec},
    {NULL, NULL, NULL, 0, 0, 0, 0, NULL, NULL, NULL}
};

const struct cmd_entry cmd_sweep_entry = {
    .name = "sweep",
    .help = "bifurcation sweep over one parameter: motion, exponent, contacts, impact region",
    .longhelp =
        "sweep PARAM FROM TO N computes N points from FROM to TO (units as for\n"
        "`set`): per point `transient` periods (--transient), then `keep`\n"
        "(--keep) whose Poincare points are kept, the period or else the motion\n"
        "type by the top exponent (--lyap: the exponent everywhere), the\n"
        "contact states visited, where boundary impacts begin (side, single or\n"
        "double zone) and the runs of consecutive impacts. Under `mapping\n"
        "operating` a sweep of speed (rpm), torque (N m) or power gives each\n"
        "point its omega, Fm and eps from them (doc/MODEL.md 6.7), and `sweep\n"
        "table` adds the peak force in N (F_max), the dynamic factor Kv, the\n"
        "boundary impacts per second (imp/s) and the dynamic transmission\n"
        "error peak to peak in um (DTE_pp).\n"
        "The points come in\n"
        "chunks of 16 (--chunk) aligned to the grid: the first point of a chunk\n"
        "starts from rest, the others from the state the previous point ended in\n"
        "(--start continue, the default; --start fixed: every point from rest).\n"
        "--up (default), --down or --both (both directions; ranges where they\n"
        "differ are coexisting attractors). Points are cached: the same sweep\n"
        "again computes nothing, a longer range on the same step only the new\n"
        "points. Threads: -j N or OMP_NUM_THREADS; the result is the same for\n"
        "any number. With --shard I/N the sweep computes its share and writes it\n"
        "to --out FILE (default sweep-PARAM-KEY-IofN.sweep); `spurdyn merge`\n"
        "joins the shards. Ctrl-C keeps the finished points.\n"
        "sweep table prints a row per point, with [back impact], [back mesh] or\n"
        "[back impact+mesh] where the back flanks touch (impacts that bounce off\n"
        "and meshing named apart); sweep transitions the values where the motion\n"
        "type, contact states (back-mesh, back-impact named) or impact region\n"
        "change, each bisected to --refine TOL (default: the step/32; 0: none);\n"
        "a midpoint unlike both ends is followed both ways, so every change it\n"
        "sees is listed, several per grid interval if need be; --refine orbit\n"
        "refines each by continuation of the periodic orbit beside it and names\n"
        "the bifurcation with its multiplier, or says it is none (chaos onset,\n"
        "a crisis, a jump between attractors). sweep load|save\n"
        "FILE reads or writes a sweep file; sweep compare FILE checks the current\n"
        "sweep against one bit for bit; sweep cache [clear]. `bifurcation` draws\n"
        "it, `plot bifurcation to FILE.png` too, `export sweep FILE` writes it.",
    .flags = CMD_SLOW,
    .subs = sweep_subs,
    .results = "sweep bifurcation transitions kv",
    .exec = NULL              /* every form has its own exec (sweep_subs) */
};
