/* cmd-map.c - map: two-parameter maps of the motion, exponent, impacts,
 * peak force or contact states, their heat map, files and cache. */
#include <config.h>
#include <stdio.h>
#include <string.h>
#include "cmd.h"
#include "core/map.h"
#include "core/params.h"
#include "mapui.h"
#include "session.h"

/* A parameter and its FROM, TO (values with a unit if it has one). */
static int
arg_axis(struct session *s, char **argv, char *name, size_t n, double *from, double *to)
{
    sd_err e;
    const param_desc *d = params_lookup(argv[0], &e);
    if (d == NULL) {
        sess_error(s, "map: %s", e.msg);
        return -1;
    }
    snprintf(name, n, "%s", d->name);
    /* The core names a parameter that cannot be mapped; parse values only
     * for those that can. */
    if (d->type != SD_PT_INT && d->type != SD_PT_REAL && d->type != SD_PT_REALENUM)
        return 0;
    param_value v;
    for (int k = 0; k < 2; k++) {
        if (params_parse(d, argv[1 + k], &v, &e) != SD_OK) {
            sess_error(s, "map: %s", e.msg);
            return -1;
        }
        if (d->type == SD_PT_REALENUM && v.mode != params_number(d, 0.0).mode) {
            sess_error(s, "map: %s takes numbers here, got '%s'", d->name, argv[1 + k]);
            return -1;
        }
        *(k == 0 ? from : to) = v.x;
    }
    return 0;
}

static enum cmd_retval
map_new(struct session *s, const struct cmd_args *a)
{
    char **argv = a->argv;
    map_spec spec;
    memset(&spec, 0, sizeof spec);
    long n1, n2;
    if (arg_axis(s, argv + 1, spec.row.param, sizeof spec.row.param, &spec.row.from,
                 &spec.row.to) != 0
        || cmd_arg_int(s, argv[4], "map: N1", 2, MAP_MAX_CELLS, &n1) != 0
        || arg_axis(s, argv + 5, spec.param2, sizeof spec.param2, &spec.from2, &spec.to2) != 0
        || cmd_arg_int(s, argv[8], "map: N2", 2, MAP_MAX_CELLS, &n2) != 0)
        return CMD_ERROR;
    spec.row.n = (int)n1;
    spec.n2 = (int)n2;
    spec.row.dirs = cmd_flag(a, "--down") ? SWEEP_DOWN : SWEEP_UP;
    const char *w = cmd_opt(a, "--start");
    spec.row.start = w != NULL ? sweep_start_parse(w) : SWEEP_START_CONTINUE;
    spec.row.lyap = cmd_flag(a, "--lyap");
    spec.row.transient = (int)cmd_opt_long(a, "--transient", s->params.transient);
    spec.row.keep = (int)cmd_opt_long(a, "--keep", s->params.keep);
    spec.row.chunk = (int)cmd_opt_long(a, "--chunk", 0);
    int show = s->sweeps.map_show;
    if ((w = cmd_opt(a, "--show")) != NULL)
        show = mapui_show_parse(w);
    return mapui_run(s, &spec, show, cmd_opt(a, "--out")) == 0 ? CMD_OK : CMD_ERROR;
}

/* The forms of `map`, each its own command (map_subs). */
static enum cmd_retval
map_summary_exec(struct session *s, const struct cmd_args *a)
{
    (void)a;
    return mapui_summary(s) == 0 ? CMD_OK : CMD_ERROR;
}

static enum cmd_retval
map_show_exec(struct session *s, const struct cmd_args *a)
{
    int show = mapui_show_parse(a->argv[2]);
    if (show < 0) {
        char near[64], hint[100] = "";
        if (cmd_nearest("motion|lyap|impacts|force|contacts|kv|dte", a->argv[2], near,
                        sizeof near) == 0)
            snprintf(hint, sizeof hint, "; did you mean '%s'?", near);
        sess_error(s, "map show: unknown word '%s'%s (choose motion, lyap, impacts, force, "
                      "contacts, kv or dte)", a->argv[2], hint);
        return CMD_ERROR;
    }
    return mapui_show(s, show) == 0 ? CMD_OK : CMD_ERROR;
}

static enum cmd_retval
map_load_exec(struct session *s, const struct cmd_args *a)
{
    return mapui_load(s, a->argv[2]) == 0 ? CMD_OK : CMD_ERROR;
}

static enum cmd_retval
map_save_exec(struct session *s, const struct cmd_args *a)
{
    return mapui_save(s, a->argv[2]) == 0 ? CMD_OK : CMD_ERROR;
}

static enum cmd_retval
map_compare_exec(struct session *s, const struct cmd_args *a)
{
    return mapui_compare(s, a->argv[2]) == 0 ? CMD_OK : CMD_ERROR;
}

static const struct cmd_opt map_opts[] = {
    {"--up", OPT_FLAG, NULL, "each row from FROM to TO of P1 (the default)", 0, 0, 1},
    {"--down", OPT_FLAG, NULL, "each row from TO down to FROM of P1", 0, 0, 1},
    {"--start", OPT_WORD, "continue|fixed|noimpact", "each cell from the previous one's end "
     "state along its row (default), from rest, or from the no-impact attractor", 0, 0, 0},
    {"--lyap", OPT_FLAG, NULL, "the exponent in every cell, not only the aperiodic ones", 0, 0,
     0},
    {"--transient", OPT_INT, "P", "periods dropped per cell (default `transient`)", 0,
     10000000, 0},
    {"--keep", OPT_INT, "P", "periods kept per cell (default `keep`)", 2, 1000000, 0},
    {"--chunk", OPT_INT, "N", "cells per chunk of a row started from rest (default 16)", 1,
     10000000, 0},
    {"--show", OPT_WORD, "motion|lyap|impacts|force|contacts|kv|dte", "what the cells show "
     "(default: as last time, motion at first)", 0, 0, 0},
    {"--out", OPT_FILE, "FILE", "also write the map (with --shard: the shard) to FILE", 0, 0,
     0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};
static const char *const show_words[] = {"motion", "lyap", "impacts", "force", "contacts",
                                         "kv", "dte", NULL};
static const struct cmd_sub map_subs[] = {
    {"", "", "the heat map of the current map", 0, 0, 0, CMPL_NONE, NULL, NULL, map_summary_exec},
    {"", "P1 FROM TO N1 P2 FROM TO N2", "compute N1 x N2 cells of P1 and P2", 8, 8, CMD_STATE,
     CMPL_PARAM_FIRST, NULL, map_opts, map_new},
    {"show", "motion|lyap|impacts|force|contacts|kv|dte", "what the cells of the heat map show", 1, 1,
     CMD_STATE, CMPL_WORDS, show_words, NULL, map_show_exec},
    {"load", "FILE", "read a map file as the current map", 1, 1, CMD_STATE, CMPL_FILE, NULL,
     NULL, map_load_exec},
    {"save", "FILE", "write the current map to FILE", 1, 1, CMD_WRITES, CMPL_FILE, NULL, NULL,
     map_save_exec},
    {"compare", "FILE", "check the current map against FILE bit for bit", 1, 1, 0, CMPL_FILE,
     NULL, NULL, map_compare_exec},
    {NULL, NULL, NULL, 0, 0, 0, 0, NULL, NULL, NULL}
};

const struct cmd_entry cmd_map_entry = {
    .name = "map",
    .help = "two-parameter map: a heat map of the motion, exponent, impacts, force, contacts",
    .longhelp =
        "map P1 FROM TO N1 P2 FROM TO N2 computes a grid of N1 x N2 cells (units\n"
        "as for `set`), each one a sweep point: `transient` periods (--transient),\n"
        "then `keep` (--keep) kept, its period or motion type, exponent (--lyap:\n"
        "in every cell), contact states, impact sides and regions, peak force and\n"
        "impacts per period. Each P2 value is a row: a sweep of P1 in chunks of\n"
        "16 (--chunk) whose first cell starts from rest and the others from the\n"
        "end state of the cell before (--start continue, the default; --start\n"
        "fixed: every cell from rest), --up (default) or --down along P1. Cells\n"
        "are cached with the sweeps' points: the same map again computes nothing,\n"
        "a larger one on the same steps only the new cells. Threads: -j N; the\n"
        "result is the same for any number. With --shard I/N the map computes\n"
        "its share and writes it to --out FILE (default map-P1-P2-KEY-IofN.map);\n"
        "`spurdyn merge` joins the shards. Ctrl-C keeps the finished cells.\n"
        "The heat map has a row per P2 value (the largest on top), a symbol per\n"
        "class and a legend, in colour on a terminal. map show WHAT picks the\n"
        "classes: motion (1-9 P-n, Q quasi-periodic, C chaos, V converging, U\n"
        "unresolved), lyap (- 0 + against lyap_tol, ? not computed), impacts\n"
        "(- none, d drive, k back, b both sides), force (peak force in 8 bins,\n"
        "0-7), contacts (A, B, ...: the contact states visited) or kv (under\n"
        "`mapping operating` or `units engineering`, with a backlash: the\n"
        "dynamic factor pmax/Fm of each cell's own torque, in 8 bins, 0-7) or\n"
        "dte (the same: the dynamic transmission error peak to peak in um,\n"
        "each cell's orbit integrated again from its end); X a failed\n"
        "cell. map load|save|compare FILE reads, writes or checks a map file.\n"
        "`export map FILE` writes a row per cell, `plot map to FILE.png` draws it.",
    .flags = CMD_SLOW,
    .results = "map",
    .subs = map_subs,
    .exec = NULL              /* every form has its own exec (map_subs) */
};
