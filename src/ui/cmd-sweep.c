/* cmd-sweep.c - sweep: bifurcation sweeps over one parameter, their table,
 * transitions, files and cache. */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "core/params.h"
#include "core/sweep.h"
#include "session.h"
#include "sweepui.h"

#define SWEEP_MAX_POINTS 1000000

/* A tolerance in the swept parameter's display unit. */
static int
arg_tol(struct session *s, const char *text, double *tol)
{
    if (cmd_arg_double(s, text, "sweep: --refine", tol) != 0)
        return -1;
    if (*tol < 0.0) {
        sess_error(s, "sweep: --refine must be >= 0 (0: no bisection), got %s", text);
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
    *x = v.x;
    return 0;
}

/* The value of an option that needs one. */
static const char *
opt_value(struct session *s, int argc, char **argv, int *i)
{
    if (*i + 1 >= argc) {
        sess_error(s, "sweep: %s needs a value", argv[*i]);
        return NULL;
    }
    return argv[++*i];
}

static enum cmd_retval
sweep_new(struct session *s, int argc, char **argv)
{
    sd_err e;
    const param_desc *d = params_lookup(argv[1], &e);
    if (d == NULL) {
        sess_error(s, "sweep: %s", e.msg);
        return CMD_ERROR;
    }
    if (argc < 5) {
        sess_error(s, "usage: sweep PARAM FROM TO N [options] (or sweep table|transitions|"
                      "load|save|compare|cache)");
        return CMD_ERROR;
    }
    sweep_spec spec;
    memset(&spec, 0, sizeof spec);
    snprintf(spec.param, sizeof spec.param, "%s", d->name);
    /* The core names a parameter that cannot be swept; parse values only
     * for those that can. */
    if ((d->type == SD_PT_INT || d->type == SD_PT_REAL)
        && (arg_value(s, d, argv[2], &spec.from) != 0 || arg_value(s, d, argv[3], &spec.to) != 0))
        return CMD_ERROR;
    long n, v;
    if (cmd_arg_int(s, argv[4], "sweep: N", 2, SWEEP_MAX_POINTS, &n) != 0)
        return CMD_ERROR;
    spec.n = (int)n;
    spec.dirs = SWEEP_UP;
    spec.start = SWEEP_START_CONTINUE;
    spec.transient = s->params.transient;
    spec.keep = s->params.keep;
    double refine = 0.0;
    const char *out = NULL, *val;
    for (int i = 5; i < argc; i++) {
        const char *o = argv[i];
        if (strcmp(o, "--up") == 0) {
            spec.dirs = SWEEP_UP;
        } else if (strcmp(o, "--down") == 0) {
            spec.dirs = SWEEP_DOWN;
        } else if (strcmp(o, "--both") == 0) {
            spec.dirs = SWEEP_BOTH;
        } else if (strcmp(o, "--lyap") == 0) {
            spec.lyap = 1;
        } else if (strcmp(o, "--start") == 0) {
            if ((val = opt_value(s, argc, argv, &i)) == NULL)
                return CMD_ERROR;
            size_t len = strlen(val);
            if (len > 0 && strncmp(val, "continue", len) == 0) {
                spec.start = SWEEP_START_CONTINUE;
            } else if (len > 0 && strncmp(val, "fixed", len) == 0) {
                spec.start = SWEEP_START_FIXED;
            } else {
                sess_error(s, "sweep: --start must be continue or fixed, got '%s'", val);
                return CMD_ERROR;
            }
        } else if (strcmp(o, "--transient") == 0 || strcmp(o, "--keep") == 0
                   || strcmp(o, "--chunk") == 0) {
            if ((val = opt_value(s, argc, argv, &i)) == NULL)
                return CMD_ERROR;
            int tr = o[2] == 't', kp = o[2] == 'k';
            char what[40];
            snprintf(what, sizeof what, "sweep: %s", o);
            if (cmd_arg_int(s, val, what, kp ? 2 : tr ? 0 : 1, kp ? 1000000 : 10000000, &v) != 0)
                return CMD_ERROR;
            if (tr)
                spec.transient = (int)v;
            else if (kp)
                spec.keep = (int)v;
            else
                spec.chunk = (int)v;
        } else if (strcmp(o, "--refine") == 0) {
            if ((val = opt_value(s, argc, argv, &i)) == NULL || arg_tol(s, val, &refine) != 0)
                return CMD_ERROR;
            if (refine == 0.0)
                refine = -1.0;   /* explicit 0: no bisection */
        } else if (strcmp(o, "--out") == 0) {
            if ((out = opt_value(s, argc, argv, &i)) == NULL)
                return CMD_ERROR;
        } else {
            return cmd_bad_option(s, "sweep", o);
        }
    }
    return sweepui_run(s, &spec, refine, out) == 0 ? CMD_OK : CMD_ERROR;
}

static enum cmd_retval
sweep_transitions_cmd(struct session *s, int argc, char **argv)
{
    double tol = -1.0;
    for (int i = 2; i < argc; i++) {
        if (strcmp(argv[i], "--refine") == 0 && i + 1 < argc) {
            if (arg_tol(s, argv[++i], &tol) != 0)
                return CMD_ERROR;
        } else {
            return cmd_bad_option(s, "sweep", argv[i]);
        }
    }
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
        fprintf(s->out, "none: neighbouring points share the motion type, the contact states "
                "and the impact region\n");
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
    return CMD_OK;
}

static enum cmd_retval
cmd_sweep_exec(struct session *s, int argc, char **argv)
{
    if (argc == 1)
        return sweepui_summary(s) == 0 ? CMD_OK : CMD_ERROR;
    const char *sub = argv[1];
    if (strcmp(sub, "table") == 0) {
        if (argc > 2)
            return cmd_bad_option(s, "sweep", argv[2]);
        return sweepui_table(s) == 0 ? CMD_OK : CMD_ERROR;
    }
    if (strcmp(sub, "transitions") == 0)
        return sweep_transitions_cmd(s, argc, argv);
    if (strcmp(sub, "load") == 0 || strcmp(sub, "save") == 0 || strcmp(sub, "compare") == 0) {
        if (argc != 3) {
            sess_error(s, "usage: sweep %s FILE", sub);
            return CMD_ERROR;
        }
        int rc = sub[0] == 'l'   ? sweepui_load(s, argv[2])
                 : sub[1] == 'a' ? sweepui_save(s, argv[2])
                                 : sweepui_compare(s, argv[2]);
        return rc == 0 ? CMD_OK : CMD_ERROR;
    }
    if (strcmp(sub, "cache") == 0) {
        if (argc > 3 || (argc == 3 && strcmp(argv[2], "clear") != 0)) {
            sess_error(s, "usage: sweep cache [clear]");
            return CMD_ERROR;
        }
        return sweepui_cache(s, argc == 3) == 0 ? CMD_OK : CMD_ERROR;
    }
    return sweep_new(s, argc, argv);
}

static const char *const sweep_words[] = {
    "table", "transitions", "load", "save", "compare", "cache", "--up", "--down", "--both",
    "--start", "continue", "fixed", "--lyap", "--transient", "--keep", "--refine", "--out",
    "--chunk", NULL
};

const struct cmd_entry cmd_sweep_entry = {
    .name = "sweep",
    .usage = "PARAM FROM TO N [--up|--down|--both] [--start continue|fixed] [--lyap] "
             "[--transient P] [--keep P] [--refine TOL] [--out FILE] [--chunk N] | table | "
             "transitions [--refine TOL] | load FILE | save FILE | compare FILE | cache [clear]",
    .help = "bifurcation sweep over one parameter: motion, exponent, contacts, impact region",
    .longhelp =
        "sweep PARAM FROM TO N computes N points from FROM to TO (units as for\n"
        "`set`): per point `transient` periods (--transient), then `keep`\n"
        "(--keep) whose Poincare points are kept, the period or else the motion\n"
        "type by the top exponent (--lyap: the exponent everywhere), the\n"
        "contact states visited, where boundary impacts begin (side, single or\n"
        "double zone) and the runs of consecutive impacts. The points come in\n"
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
        "sees is listed, several per grid interval if need be. sweep load|save\n"
        "FILE reads or writes a sweep file; sweep compare FILE checks the current\n"
        "sweep against one bit for bit; sweep cache [clear]. `bifurcation` draws\n"
        "it, `plot bifurcation to FILE.png` too, `export sweep FILE` writes it.",
    .min_args = 0, .max_args = -1,
    .flags = CMD_SLOW | CMD_STATE,
    .complete = CMPL_WORDS,
    .words = sweep_words,
    .exec = cmd_sweep_exec
};
