/* cmd-basins.c - basins: basins of attraction over the initial state, their
 * heat map and attractors, files and cache. */
#include <config.h>
#include <stdio.h>
#include <string.h>
#include "cmd.h"
#include "basinsui.h"
#include "core/params.h"
#include "session.h"

/* The axis word (x or x0, v or v0) and FROM TO of argv[0..2]. */
static int
arg_axis(struct session *s, char **argv, const char *name, double *from, double *to)
{
    size_t n = strlen(name);
    if (strcmp(argv[0], name) != 0 && !(strncmp(argv[0], name, 1) == 0 && argv[0][1] == '\0')) {
        sess_error(s, "basins: expected %s (or %.1s) for the %s axis, got '%s'", name, name,
                   n && name[0] == 'x' ? "first" : "second", argv[0]);
        return -1;
    }
    sd_err e;
    const param_desc *d = params_lookup(name, &e);
    param_value v;
    for (int k = 0; k < 2; k++) {
        if (d == NULL || params_parse(d, argv[1 + k], &v, &e) != SD_OK) {
            sess_error(s, "basins: %s", e.msg);
            return -1;
        }
        *(k == 0 ? from : to) = v.x;
    }
    return 0;
}

static enum cmd_retval
basins_new(struct session *s, const struct cmd_args *a)
{
    char **argv = a->argv;
    basins_spec spec;
    memset(&spec, 0, sizeof spec);
    long nx, nv;
    if (arg_axis(s, argv + 1, "x0", &spec.x_from, &spec.x_to) != 0
        || cmd_arg_int(s, argv[4], "basins: NX", 2, MAP_MAX_CELLS, &nx) != 0
        || arg_axis(s, argv + 5, "v0", &spec.v_from, &spec.v_to) != 0
        || cmd_arg_int(s, argv[8], "basins: NV", 2, MAP_MAX_CELLS, &nv) != 0)
        return CMD_ERROR;
    spec.nx = (int)nx;
    spec.nv = (int)nv;
    spec.transient = (int)cmd_opt_long(a, "--transient", s->params.transient);
    spec.keep = (int)cmd_opt_long(a, "--keep", s->params.keep);
    spec.chunk = (int)cmd_opt_long(a, "--chunk", 0);
    spec.stride = (int)cmd_opt_long(a, "--stride", BASINS_STRIDE);
    spec.early = !cmd_flag(a, "--no-early");
    return basinsui_run(s, &spec, cmd_opt(a, "--out")) == 0 ? CMD_OK : CMD_ERROR;
}

/* The forms of `basins`, each its own command (basins_subs). */
static enum cmd_retval
basins_summary_exec(struct session *s, const struct cmd_args *a)
{
    (void)a;
    return basinsui_summary(s) == 0 ? CMD_OK : CMD_ERROR;
}

static enum cmd_retval
basins_sample_exec(struct session *s, const struct cmd_args *a)
{
    long n, seed = 1;
    if (cmd_arg_int(s, a->argv[2], "basins sample: N", 1, 1000000, &n) != 0
        || (a->argc > 3 && cmd_arg_int(s, a->argv[3], "basins sample: SEED", 0, 2147483647L,
                                       &seed) != 0))
        return CMD_ERROR;
    return basinsui_sample(s, n, seed) == 0 ? CMD_OK : CMD_ERROR;
}

static enum cmd_retval
basins_load_exec(struct session *s, const struct cmd_args *a)
{
    return basinsui_load(s, a->argv[2]) == 0 ? CMD_OK : CMD_ERROR;
}

static enum cmd_retval
basins_save_exec(struct session *s, const struct cmd_args *a)
{
    return basinsui_save(s, a->argv[2]) == 0 ? CMD_OK : CMD_ERROR;
}

static enum cmd_retval
basins_compare_exec(struct session *s, const struct cmd_args *a)
{
    return basinsui_compare(s, a->argv[2]) == 0 ? CMD_OK : CMD_ERROR;
}

static const struct cmd_opt basins_opts[] = {
    {"--transient", OPT_INT, "P", "periods a cell may run before its kept ones (default "
     "`transient`)", 0, 10000000, 0},
    {"--keep", OPT_INT, "P", "periods kept per cell run in full (default `keep`)", 2, 1000000,
     0},
    {"--chunk", OPT_INT, "N", "cells per task along x0 (default 4)", 1, 10000000, 0},
    {"--stride", OPT_INT, "S", "the first pass takes every S-th cell each way (default 4)", 1,
     1000, 0},
    {"--no-early", OPT_FLAG, NULL, "every cell in full (no early exit)", 0, 0, 0},
    {"--out", OPT_FILE, "FILE", "also write the grid (with --shard: the shard) to FILE", 0, 0,
     0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};
static const struct cmd_sub basins_subs[] = {
    {"", "", "the heat map and attractors of the current grid", 0, 0, 0, CMPL_NONE, NULL,
     NULL, basins_summary_exec},
    {"", "x FROM TO NX v FROM TO NV", "the attractors reached from NX x NV initial states", 8,
     8, CMD_STATE, CMPL_NONE, NULL, basins_opts, basins_new},
    {"sample", "N [SEED]", "N random initial states in full, counted by attractor", 1, 2, 0,
     CMPL_NONE, NULL, NULL, basins_sample_exec},
    {"load", "FILE", "read a basins file as the current grid", 1, 1, CMD_STATE, CMPL_FILE, NULL,
     NULL, basins_load_exec},
    {"save", "FILE", "write the current grid to FILE", 1, 1, CMD_WRITES, CMPL_FILE, NULL, NULL,
     basins_save_exec},
    {"compare", "FILE", "check the current grid against FILE bit for bit", 1, 1, 0, CMPL_FILE,
     NULL, NULL, basins_compare_exec},
    {NULL, NULL, NULL, 0, 0, 0, 0, NULL, NULL, NULL}
};

const struct cmd_entry cmd_basins_entry = {
    .name = "basins",
    .help = "basins of attraction: which attractor each initial state (x0, v0) reaches",
    .longhelp =
        "basins x FROM TO NX v FROM TO NV integrates NX x NV initial states\n"
        "(x0, v0) at the current parameters, each one as a sweep point with\n"
        "start fixed (`transient` periods, --transient, then `keep`, --keep),\n"
        "and groups them by the attractor reached: periodic orbits of one period\n"
        "whose Poincare points agree up to a cyclic shift (within 1000\n"
        "period_tol D), aperiodic ones of one class within each other's box. A\n"
        "first pass computes every 4th cell each way (--stride) in full; the\n"
        "other cells stop as soon as their last 2p Poincare points lie within\n"
        "10 period_tol D of a periodic attractor of that pass (--no-early: all\n"
        "in full; doc/MODEL.md 7.3). The heat map has a row per v0 (the largest\n"
        "on top), a letter per attractor (X failed) and a list: the motion, the\n"
        "fraction of the cells, a Poincare point and the initial state of the\n"
        "attractor's first cell. Cells are cached as map cells are: the same grid\n"
        "again computes nothing, a larger one on the same steps only the new\n"
        "cells (when its first pass finds the same attractors). -j N threads\n"
        "give the same result; --shard I/N computes a share\n"
        "(and the whole first pass) into --out FILE (default\n"
        "basins-KEY-IofN.basins), `spurdyn merge` joins the shards. Ctrl-C keeps\n"
        "the finished cells. basins sample N [SEED] integrates N random initial\n"
        "states over the grid's box and counts them by attractor beside the\n"
        "grid's fractions. basins load|save|compare FILE reads, writes or checks\n"
        "a basins file. `export basins FILE` writes a row per cell, `plot basins\n"
        "to FILE.png` draws it.",
    .flags = CMD_SLOW,
    .results = "basins",
    .subs = basins_subs,
    .exec = NULL              /* every form has its own exec (basins_subs) */
};
