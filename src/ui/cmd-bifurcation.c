/* cmd-bifurcation.c - bifurcation: the current sweep as a density text plot
 * of its Poincare points, with the top exponent in a strip below. */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "contui.h"
#include "core/sweep.h"
#include "session.h"
#include "sweepui.h"
#include "textplot.h"
#include "util.h"

#define BIF_STRIP_ROWS 6      /* rows of the exponent strip */

/* The main plot's rows: plot_height, else a quarter of the width (10..40). */
static int
main_rows(const struct session *s, int width)
{
    int h = s->params.plot_height;
    if (h > 0)
        return h;
    h = width / 4;
    return h < 10 ? 10 : h > 40 ? 40 : h;
}

/* The diagram's points: the Poincare x (or v) of directions d0..d1 over
 * the parameter in its display unit (f), the exponents, and the rules
 * where up and down differ (coexisting attractors). */
struct bif_data {
    double *x, *y, *lx, *ly, *rules;
    size_t k, kl, nr;
};

static void
bif_collect(const sweep *sw, int d0, int d1, int use_v, int want, double f,
            struct bif_data *bd)
{
    size_t npts = 0, nlam = 0;
    for (int d = d0; d <= d1; d++)
        for (int i = 0; i < sw->spec.n; i++) {
            npts += (size_t)sw->pts[d][i].npc;
            nlam += sw->pts[d][i].have_lambda != 0;
        }
    bd->x = xmalloc((npts + 1) * sizeof *bd->x);
    bd->y = xmalloc((npts + 1) * sizeof *bd->y);
    bd->lx = xmalloc((nlam + 1) * sizeof *bd->lx);
    bd->ly = xmalloc((nlam + 1) * sizeof *bd->ly);
    bd->k = bd->kl = bd->nr = 0;
    for (int d = d0; d <= d1; d++)
        for (int i = 0; i < sw->spec.n; i++) {
            const sweep_point *p = &sw->pts[d][i];
            for (int j = 0; j < p->npc; j++) {
                bd->x[bd->k] = p->value / f;
                bd->y[bd->k++] = use_v ? p->v[j] : p->x[j];
            }
            if (p->have_lambda) {
                bd->lx[bd->kl] = p->value / f;
                bd->ly[bd->kl++] = p->lambda;
            }
        }
    bd->rules = xmalloc(2 * (size_t)sw->spec.n * sizeof *bd->rules);
    for (int i = 0; sw->ndir > 1 && want == 0 && i < sw->spec.n; i++)
        if (sweep_dirs_differ(sw, i) && (i == 0 || !sweep_dirs_differ(sw, i - 1)))
            bd->rules[bd->nr++] = sw->pts[0][i].value / f;
        else if (!sweep_dirs_differ(sw, i) && i > 0 && sweep_dirs_differ(sw, i - 1))
            bd->rules[bd->nr++] = sw->pts[0][i - 1].value / f;
}

static void
bif_free(struct bif_data *bd)
{
    free(bd->x);
    free(bd->y);
    free(bd->lx);
    free(bd->ly);
    free(bd->rules);
}

/* After the diagram: the branches drawn over it, and what the rules mean. */
static void
bif_legend(struct session *s, const struct contui_line *bl, size_t nbl, size_t nr)
{
    if (nbl > 0) {
        fprintf(s->out, "branches:");
        int last = -1;
        for (size_t i = 0; i < nbl; i++)
            if (bl[i].id != last) {
                fprintf(s->out, "%s %d (P-%d)", last < 0 ? "" : ",", bl[i].id, bl[i].N);
                last = bl[i].id;
            }
        fprintf(s->out, "; # stable, o unstable, X their bifurcations\n");
    }
    if (nr > 0)
        fprintf(s->out, "rules: up and down differ between them (coexisting attractors)\n");
}

/* The exponent strip, on the diagram's x range and width. */
static int
bif_strip(struct session *s, const tplot_opts *o, const struct bif_data *bd)
{
    if (bd->kl == 0) {
        fprintf(s->out, "(no exponent computed: every point is periodic; `sweep ... --lyap` "
                "computes it everywhere)\n");
        return 0;
    }
    tplot_opts ol = *o;
    ol.title = NULL;
    ol.ylabel = "top Lyapunov exponent (per unit tau)";
    ol.height = BIF_STRIP_ROWS;
    ol.vlines = NULL;
    ol.nv = 0;
    tplot_series sl = {bd->lx, bd->ly, bd->kl, TPLOT_SCATTER, 0, '*'};
    return textplot_print(s, &ol, &sl, 1);
}

static enum cmd_retval
cmd_bifurcation_exec(struct session *s, const struct cmd_args *a)
{
    /* want: 0 all directions, else SWEEP_UP / SWEEP_DOWN */
    int use_v = 0, want = cmd_flag(a, "--up") ? SWEEP_UP : cmd_flag(a, "--down") ? SWEEP_DOWN : 0;
    if (a->argc > 1 && strcmp(a->argv[1], "v") == 0)
        use_v = 1;
    else if (a->argc > 1 && strcmp(a->argv[1], "x") != 0) {
        char near[64], hint[100] = "";
        if (cmd_nearest("x|v", a->argv[1], near, sizeof near) == 0)
            snprintf(hint, sizeof hint, "; did you mean '%s'?", near);
        sess_error(s, "bifurcation: draws x or v, got '%s'%s", a->argv[1], hint);
        return CMD_ERROR;
    }
    const sweep *sw = sweepui_current(s);
    if (sw == NULL) {
        sess_error(s, "bifurcation: no sweep yet: run `sweep PARAM FROM TO N` first");
        return CMD_ERROR;
    }
    int d0 = 0, d1 = sw->ndir - 1;
    if (want != 0) {
        d0 = d1 = sw->dir[0] == want ? 0 : sw->ndir > 1 && sw->dir[1] == want ? 1 : -1;
        if (d0 < 0) {
            sess_error(s, "bifurcation: the sweep has no %s direction (it ran %s)",
                       want == SWEEP_UP ? "up" : "down", sweep_dir_name(sw->spec.dirs));
            return CMD_ERROR;
        }
    }
    double f = sweepui_unit(sw);
    struct bif_data bd;
    bif_collect(sw, d0, d1, use_v, want, f, &bd);
    /* In engineering units x in um or x' in m/s, as plot bifurcation. */
    const double ke = sweepui_eng_factor(s, sw, use_v);
    for (size_t i = 0; ke > 0.0 && i < bd.k; i++)
        bd.y[i] *= ke;
    char desc[400], title[600];
    sweep_describe(sw, desc, sizeof desc);
    snprintf(title, sizeof title, "bifurcation diagram: Poincare %s over %s", use_v ? "v" : "x",
             desc);
    char xlabel[64];
    snprintf(xlabel, sizeof xlabel, "%s%s%s%s", sw->pd->name,
             sw->pd->dim != SD_DIM_NONE ? " (" : "", sw->pd->dim != SD_DIM_NONE ? sw->pd->unit
                                                                                 : "",
             sw->pd->dim != SD_DIM_NONE ? ")" : "");
    tplot_opts o;
    tplot_opts_init(&o);
    textplot_setup(s, &o);
    o.height = main_rows(s, o.width);
    o.title = title;
    o.ylabel = ke > 0.0 ? (use_v ? "x' (m/s) at t = m/f_h" : "x (um) at t = m/f_h")
               : use_v ? "v = x' at tau = m 2pi/omega" : "x at tau = m 2pi/omega";
    o.xlabel = xlabel;
    o.xmin = sw->pts[0][0].value / f;
    o.xmax = sw->pts[0][sw->spec.n - 1].value / f;
    o.vlines = bd.rules;
    o.nv = bd.nr;
    /* The continuation branches over it: '#' stable, 'o' unstable, 'X'
     * their bifurcations. */
    struct contui_line *bl = NULL;
    size_t nbl = cmd_flag(a, "--branches") ? contui_lines(s, sw->pd, f, use_v, &bl) : 0;
    for (size_t i = 0; ke > 0.0 && i < nbl; i++)
        for (size_t j = 0; j < bl[i].n; j++)
            bl[i].y[j] *= ke;
    tplot_series *sr = xmalloc((nbl + 1) * sizeof *sr);
    sr[0] = (tplot_series){bd.x, bd.y, bd.k, TPLOT_DENSITY, 0, 0};
    for (size_t i = 0; i < nbl; i++)
        sr[i + 1] = (tplot_series){bl[i].x, bl[i].y, bl[i].n,
                                   bl[i].stable == 1 ? TPLOT_LINE : TPLOT_SCATTER, 0,
                                   bl[i].stable == 1 ? '#' : bl[i].stable == 0 ? 'o' : 'X'};
    if (cmd_flag(a, "--branches") && nbl == 0) {
        sess_error(s, "bifurcation --branches: no branch in %s yet (`orbit`, then `continue "
                      "%s TO`)", sw->pd->name, sw->pd->name);
        free(sr);
        bif_free(&bd);
        return CMD_ERROR;
    }
    int rc = textplot_print(s, &o, sr, nbl + 1);
    free(sr);
    if (rc == 0)
        bif_legend(s, bl, nbl, bd.nr);
    contui_lines_free(bl, nbl);
    if (rc == 0)
        rc = bif_strip(s, &o, &bd);
    bif_free(&bd);
    return rc == 0 ? CMD_OK : CMD_ERROR;
}

static const char *const bifurcation_words[] = {"x", "v", NULL};
static const struct cmd_opt bifurcation_opts[] = {
    {"--up", OPT_FLAG, NULL, "only the upward direction of a --both sweep", 0, 0, 1},
    {"--down", OPT_FLAG, NULL, "only the downward direction", 0, 0, 1},
    {"--branches", OPT_FLAG, NULL, "the continuation branches over it (# stable, o "
     "unstable)", 0, 0, 0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_bifurcation_entry = {
    .name = "bifurcation",
    .alias = "bif",
    .args = "[x|v]",
    .help = "the current sweep as a bifurcation diagram, the exponent below",
    .longhelp =
        "Draws the Poincare x (or v) of every point of the current sweep against\n"
        "the swept parameter as a density text plot (the shade grows with the\n"
        "points per cell), and under it, on the same axis, the top Lyapunov\n"
        "exponent where it was computed (every point with `sweep ... --lyap`,\n"
        "else the aperiodic ones). A sweep run --both draws both directions,\n"
        "with rules around the ranges where they differ; --up or --down draws\n"
        "one. --branches draws the continuation branches in the swept\n"
        "parameter over it (`continue`): # stable, o unstable, X the\n"
        "bifurcations located on them. In engineering units (a backlash under\n"
        "`mapping operating` or `units engineering`) x in um and v in m/s.\n"
        "`plot bifurcation to FILE.png` draws it with gnuplot (--branches:\n"
        "solid stable, dashed unstable).",
    .min_args = 0, .max_args = 1,
    .complete = CMPL_WORDS,
    .words = bifurcation_words,
    .opts = bifurcation_opts,
    .exec = cmd_bifurcation_exec
};
