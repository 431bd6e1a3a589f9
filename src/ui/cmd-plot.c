/* cmd-plot.c - plot: a figure of a kept result, drawn by gnuplot, or the
 * gnuplot script that draws it. */
#include <config.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "plot-int.h"
#include "util.h"

static const struct plot_spec plot_specs[] = {
    {.what = "stiffness", .table = "stiffness", .command = "stiffness", .x = "phi|phi_k",
     .y = "k k_uncoupled k_coupled", .thin = "k1 k2",
     .xlabel = "mesh-cycle phase " SYM_PHI, .ylabel = "mesh stiffness {/:Italic k}",
     .style = PS_LINES, .flags = PF_BREAK_X,
     .params = "z1 z2 module kappa=coupling hub_ratio"},
    {.what = "loadshare", .table = "loadshare", .command = "loadshare", .x = "phi|phi_k",
     .y = "L1 L2 L1_linear L1_stiffness L1_coupled L2_linear L2_stiffness L2_coupled",
     .xlabel = "mesh-cycle phase " SYM_PHI, .ylabel = "load share {/:Italic L}",
     .style = PS_LINES, .flags = PF_BREAK_X, .params = "z1 z2 lsr kappa=coupling"},
    {.what = "friction", .table = "friction", .command = "friction", .x = "phi|phi_k",
     .y = "mu1 mu2", .xlabel = "mesh-cycle phase " SYM_PHI,
     .ylabel = "friction coefficient {/:Italic \xce\xbc}",
     .style = PS_LINES, .flags = PF_BREAK_X,
     .params = "speed power viscosity roughness"},
    {.what = "impact", .table = "impact", .command = "impact", .x = "v",
     .y = "F_energy F_impulse F_ode", .y2 = "T_imp t_impulse T_ode",
     .xlabel = "approach velocity {/:Italic v}", .ylabel = "peak force {/:Italic F}",
     .y2label = "duration {/:Italic T}",
     .style = PS_LINESPOINTS, .flags = PF_BREAK_X,
     .params = "restitution damping_law contact_index impact_damping"},
    {.what = "meshforce", .table = "meshforce", .command = "meshforce", .x = "speed",
     .y = "duration", .ylabel = "phase duration", .style = PS_BARS, .flags = PF_LOGY,
     .skip_tag = "total", .params = "z1 z2 preload impact_k"},
    {.what = "meshforce-events", .table = "meshforce-events", .command = "meshforce",
     .x = "speed", .y = "F_peak", .xlabel = "pinion speed {/:Italic n}_1",
     .ylabel = "switching-impact peak {/:Italic F}",
     .style = PS_LINESPOINTS, .flags = PF_BY_TAG, .params = "power preload impact_k"},
    {.what = "phase", .table = "trajectory", .command = "run", .x = "x", .y = "v",
     .xlabel = "displacement " SYM_X, .ylabel = "velocity " SYM_V, .style = PS_LINES,
     .flags = PF_HIST | PF_PHASE, .params = DYN_PARAMS},
    {.what = "history", .table = "trajectory", .command = "run", .x = "tau", .y = "x",
     .vars = "x v force k mode", .xlabel = "time " SYM_TAU, .style = PS_LINES,
     .flags = PF_HIST | PF_SWITCHES, .params = DYN_PARAMS},
    {.what = "poincare", .table = "poincare", .command = "run", .x = "x", .y = "v",
     .xlabel = "displacement " SYM_X, .ylabel = "velocity " SYM_V, .style = PS_POINTS,
     .flags = PF_POINCARE, .params = DYN_PARAMS},
    {.what = "bifurcation", .table = "bifurcation", .command = "sweep", .x = NULL, .y = "x",
     .ylabel = "Poincar\xc3\xa9 " SYM_X, .style = PS_DOTS, .flags = PF_LAMBDA,
     .params = DYN_PARAMS},
    {.what = "kv", .table = "kv", .command = "sweep` with a backlash under `mapping operating` "
     "or `units engineering", .x = NULL, .y = "Kv", .ylabel = "dynamic factor {/:Italic K}_v",
     .style = PS_LINESPOINTS, .flags = PF_BY_TAG | PF_TAG_GAPS,
     .params = "torque static_te backlash xi"},
    {.what = "episode", .table = "trajectory", .command = "run", .x = "tau", .y = "force",
     .xlabel = "time " SYM_TAU, .ylabel = "contact force " SYM_F, .style = PS_LINES,
     .flags = PF_HIST | PF_EPISODE, .params = DYN_PARAMS},
    {.what = "map", .table = "map", .command = "map", .x = NULL, .y = "code",
     .style = PS_MAP, .params = DYN_PARAMS},
    {.what = "basins", .table = "basins", .command = "basins", .x = NULL, .y = "code",
     .xlabel = "initial displacement " SYM_X "_0", .ylabel = "initial velocity " SYM_V "_0",
     .style = PS_MAP, .params = DYN_PARAMS},
};
#define NSPECS (sizeof plot_specs / sizeof plot_specs[0])

/* The trajectory figures and the bifurcation diagram in engineering units:
 * drawn from the columns t [ms], dte [um], vel [m/s] and F [N] that their
 * tables carry with results in engineering units and a backlash
 * (dyn_eng_scales, and the bifurcation table's dte), their extras scaled
 * alike (traj_extras).  The key names the operating point under `mapping
 * operating` (ENG_OP_PARAMS), else the dimensionless one and the backlash. */
#define ENG_OP_PARAMS "speed torque backlash static_te xi impacts"
#define ENG_DIM_PARAMS DYN_PARAMS " backlash"
static const struct plot_spec eng_specs[] = {
    {.what = "phase", .table = "trajectory", .command = "run", .x = "dte", .y = "vel",
     .xlabel = "transmission error " SYM_XE, .ylabel = "velocity " SYM_VE, .style = PS_LINES,
     .flags = PF_HIST | PF_PHASE | PF_ENG},
    {.what = "history", .table = "trajectory", .command = "run", .x = "t", .y = "dte",
     .vars = "x v force k mode", .xlabel = "time " SYM_T, .style = PS_LINES,
     .flags = PF_HIST | PF_SWITCHES | PF_ENG},
    {.what = "poincare", .table = "poincare", .command = "run", .x = "dte", .y = "vel",
     .xlabel = "transmission error " SYM_XE, .ylabel = "velocity " SYM_VE, .style = PS_POINTS,
     .flags = PF_POINCARE | PF_ENG},
    {.what = "bifurcation", .table = "bifurcation", .command = "sweep", .x = NULL, .y = "dte",
     .ylabel = "Poincar\xc3\xa9 " SYM_XE, .style = PS_DOTS, .flags = PF_LAMBDA | PF_ENG},
    {.what = "episode", .table = "trajectory", .command = "run", .x = "t", .y = "F",
     .xlabel = "time " SYM_T, .ylabel = "contact force " SYM_FE, .style = PS_LINES,
     .flags = PF_HIST | PF_EPISODE | PF_ENG},
};

/* The engineering twin of sp in *out when table t carries the columns it
 * draws (and the history's VAR, *var, renamed to its column there); else
 * sp itself. */
static const struct plot_spec *
eng_twin(const struct session *s, const struct plot_spec *sp, const struct table *t,
         const char **var, struct plot_spec *out)
{
    for (size_t i = 0; i < sizeof eng_specs / sizeof eng_specs[0]; i++) {
        const struct plot_spec *e = &eng_specs[i];
        if (strcmp(e->what, sp->what) != 0 || col_alt(t, e->y) < 0)
            continue;
        *out = *e;
        out->params = s->params.mapping == SD_MAP_OPERATING ? ENG_OP_PARAMS : ENG_DIM_PARAMS;
        static const char *const ren[][2] = {{"x", "dte"}, {"v", "vel"}, {"force", "F"}};
        for (size_t k = 0; *var != NULL && k < sizeof ren / sizeof ren[0]; k++)
            if (strcmp(*var, ren[k][0]) == 0) {
                *var = ren[k][1];
                break;
            }
        return out;
    }
    return sp;
}

/* ===================== The command ===================== */

/* The spec named what, exactly or by a unique prefix (like command names);
 * NULL when none or several match (*ambiguous says which). */
static const struct plot_spec *
find_spec(const char *what, int *ambiguous)
{
    const struct plot_spec *hit = NULL;
    size_t len = strlen(what);
    int nhits = 0;
    *ambiguous = 0;
    for (size_t i = 0; i < NSPECS; i++)
        if (strcmp(plot_specs[i].what, what) == 0)
            return &plot_specs[i];
    for (size_t i = 0; len > 0 && i < NSPECS; i++)
        if (strncmp(plot_specs[i].what, what, len) == 0) {
            hit = &plot_specs[i];
            nhits++;
        }
    *ambiguous = nhits > 1;
    return nhits == 1 ? hit : NULL;
}

/* The spec named exactly what, or NULL. */
static const struct plot_spec *
spec_named(const char *what)
{
    for (size_t i = 0; i < NSPECS; i++)
        if (strcmp(plot_specs[i].what, what) == 0)
            return &plot_specs[i];
    return NULL;
}

const char *
cmd_plot_table(const char *what)
{
    const struct plot_spec *sp = spec_named(what);
    return sp != NULL ? sp->table : NULL;
}

const char *
cmd_plot_command(const char *what)
{
    const struct plot_spec *sp = spec_named(what);
    return sp != NULL ? sp->command : NULL;
}

/* The spec names beginning with prefix ("" for all), comma separated. */
static void
spec_names(char *buf, size_t n, const char *prefix)
{
    buf[0] = '\0';
    for (size_t i = 0; i < NSPECS; i++)
        if (strncmp(plot_specs[i].what, prefix, strlen(prefix)) == 0)
            snprintf(buf + strlen(buf), n - strlen(buf), "%s%s", buf[0] ? ", " : "",
                     plot_specs[i].what);
}

/* Choose x and the drawn columns; reports its own errors. */
static int
choose_cols(struct session *s, const struct plot_spec *sp, const struct table *t,
            const char *var, struct plot_cols *pc)
{
    memset(pc, 0, sizeof *pc);
    pc->x = sp->x != NULL ? col_alt(t, sp->x) : 0;
    if (pc->x < 0 || pc->x >= t->ncols) {
        sess_error(s, "plot: the %s table has no column %s", t->name,
                   sp->x != NULL ? sp->x : "at all");
        return -1;
    }
    if (var != NULL) {
        add_cols(pc, t, var, 0);
    } else {
        add_cols(pc, t, sp->y, 0);
        if (pc->n > 0) {
            add_cols(pc, t, sp->thin, 1);
            add_cols(pc, t, sp->y2, 2);
        }
    }
    if (pc->n == 0) {
        sess_error(s, "plot: the %s table has no data in %s%s", t->name,
                   var != NULL ? var : sp->y,
                   (sp->flags & (PF_HIST | PF_POINCARE)) ? " over the window" : "");
        return -1;
    }
    return 0;
}

static int
script_name_ok(const char *path)
{
    if (strcmp(path, "-") == 0)
        return 1;
    const char *dot = strrchr(path, '.');
    return dot != NULL && strchr(dot, '/') == NULL
           && (strcmp(dot, ".gp") == 0 || strcmp(dot, ".gnuplot") == 0
               || strcmp(dot, ".plt") == 0);
}

/* --xrange A:B or --yrange A:B: two finite numbers, A < B. */
static int
parse_range(struct session *s, const char *opt, const char *text, double r[2])
{
    char *end;
    const char *colon = strchr(text, ':');
    int ok = colon != NULL;
    if (ok) {
        r[0] = strtod(text, &end);
        ok = end == colon && end != text;
    }
    if (ok) {
        r[1] = strtod(colon + 1, &end);
        ok = end != colon + 1 && *end == '\0';
    }
    if (!ok || !isfinite(r[0]) || !isfinite(r[1])) {
        sess_error(s, "plot: %s is A:B, two numbers (e.g. %s 0.8:1.2), got '%s'", opt, opt,
                   text);
        return -1;
    }
    if (!(r[0] < r[1])) {
        sess_error(s, "plot: %s %s: A must be less than B", opt, text);
        return -1;
    }
    return 0;
}

static int
parse_args(struct session *s, const struct plot_spec *sp, const struct cmd_args *ca,
           struct plot_args *a)
{
    memset(a, 0, sizeof *a);
    a->to = cmd_opt(ca, "to");
    a->script = cmd_opt(ca, "script");
    a->size = cmd_opt(ca, "--size");
    a->title = cmd_opt(ca, "--title");
    a->font = cmd_opt(ca, "--font");
    a->periods = cmd_opt_long(ca, "--periods", 0);
    a->from = cmd_opt_long(ca, "--from", 0);
    a->all = cmd_flag(ca, "--all");
    a->branches = cmd_flag(ca, "--branches");
    a->loci = cmd_flag(ca, "--loci");
    const char *xr = cmd_opt(ca, "--xrange"), *yr = cmd_opt(ca, "--yrange");
    if ((xr != NULL || yr != NULL) && sp->style == PS_BARS) {
        sess_error(s, "plot: --xrange and --yrange zoom into a figure of x and y; %s draws "
                      "bars of categories", sp->what);
        return -1;
    }
    if (xr != NULL && parse_range(s, "--xrange", xr, a->xrange) != 0)
        return -1;
    if (yr != NULL && parse_range(s, "--yrange", yr, a->yrange) != 0)
        return -1;
    a->have_xrange = xr != NULL;
    a->have_yrange = yr != NULL;
    if (a->loci && strcmp(sp->what, "map") != 0) {
        sess_error(s, "plot: --loci draws the loci of `continue2` over a map, not over %s",
                   sp->what);
        return -1;
    }
    if (a->branches && !(sp->flags & PF_LAMBDA)) {
        sess_error(s, "plot: --branches draws continuation branches over a bifurcation "
                      "diagram, not over %s", sp->what);
        return -1;
    }
    if (ca->argc > 2) {
        const char *w = ca->argv[2];
        if (sp->flags & PF_EPISODE) {
            if (cmd_arg_int(s, w, "plot episode: the episode's number in the window", 1,
                            1000000, &a->episode) != 0)
                return -1;
        } else if (sp->vars == NULL) {
            sess_error(s, "plot: %s draws no VAR, got '%s'", sp->what, w);
            return -1;
        } else if (!in_list(sp->vars, w)) {
            sess_error(s, "plot: %s draws one of %s, got '%s'", sp->what, sp->vars, w);
            return -1;
        } else {
            a->var = w;
        }
    }
    if (!(sp->flags & (PF_HIST | PF_POINCARE)) && (a->periods || a->from || a->all)) {
        sess_error(s, "plot: --periods, --from and --all choose periods of a trajectory; "
                      "%s has none", sp->what);
        return -1;
    }
    if (a->all && (a->periods || a->from)) {
        sess_error(s, "plot: --all takes every period: give it without --periods and --from");
        return -1;
    }
    if (a->script != NULL && !script_name_ok(a->script)) {
        sess_error(s, "plot: a script file ends in .gp (or .gnuplot, .plt), got '%s'; "
                      "`script -` writes it to standard output", a->script);
        return -1;
    }
    return 0;
}

/* Where the figure goes, and the handle that writes it (NULL after
 * reporting an error). */
static struct gp *
open_target(struct session *s, const struct plot_args *a, struct gp_target *tg)
{
    char msg[600];
    if (gp_target_init(tg, a->to, a->size, msg, sizeof msg) != 0
        || gp_target_style(tg, s->params.figure_style == SD_FIGSTYLE_SCREEN ? GP_STYLE_SCREEN
                                                                             : GP_STYLE_PAPER,
                           a->font, msg, sizeof msg) != 0) {
        sess_error(s, "plot: %s", msg);
        return NULL;
    }
    if (a->script == NULL && a->to == NULL && !gp_have_display()) {
        sess_error(s, "plot: no display to draw on (DISPLAY is not set): give `to FILE.png`, "
                      "`to FILE.svg` or `to FILE.pdf`, or `script FILE.gp`");
        return NULL;
    }
    struct gp *g;
    if (a->script != NULL && a->to == NULL)
        tg->term = GP_TERM_NONE;
    if (a->script != NULL && strcmp(a->script, "-") == 0)
        g = gp_open_stream(s->out, tg);
    else if (a->script != NULL)
        g = gp_open_script(a->script, tg, msg, sizeof msg);
    else
        g = gp_open_pipe(tg, msg, sizeof msg);
    if (g == NULL)
        sess_error(s, "plot: %s", msg);
    return g;
}

/* "3 curves", "1 curve, 200 points", "no data". */
static void
drawn_text(char *buf, size_t n, const struct figure *f)
{
    buf[0] = '\0';
    if (f->curves > 0)
        snprintf(buf, n, "%d curve%s", f->curves, f->curves == 1 ? "" : "s");
    if (f->points > 0)
        snprintf(buf + strlen(buf), n - strlen(buf), "%s%zu point%s", buf[0] ? ", " : "",
                 f->points, f->points == 1 ? "" : "s");
    if (buf[0] == '\0')
        snprintf(buf, n, "no data");
}

/* The line that says what was written: the figure with its size, or the
 * script (nothing for a script on standard output, nor for a window). */
static void
report_written(struct session *s, const struct plot_args *a, const struct gp_target *tg,
               const struct figure *f)
{
    char what[80];
    drawn_text(what, sizeof what, f);
    if (a->script != NULL) {
        if (strcmp(a->script, "-") != 0)
            fprintf(s->out, "wrote %s (gnuplot script%s%s, %s)\n", a->script,
                    a->to != NULL ? " for " : "", a->to != NULL ? a->to : "", what);
        return;
    }
    if (a->to != NULL)
        fprintf(s->out, "wrote %s (%.0fx%.0f%s, %s)\n", a->to, tg->width, tg->height,
                tg->term == GP_TERM_PDF ? " pt" : "", what);
}

static enum cmd_retval
cmd_plot_exec(struct session *s, const struct cmd_args *a)
{
    char **argv = a->argv;
    char msg[2400];
    int ambiguous;
    const struct plot_spec *sp = find_spec(argv[1], &ambiguous);
    if (sp == NULL) {
        spec_names(msg, sizeof msg, ambiguous ? argv[1] : "");
        if (ambiguous)
            sess_error(s, "plot: ambiguous '%s', could be: %s", argv[1], msg);
        else {
            char alts[400] = "", near[64], hint[100] = "";
            for (size_t i = 0; i < NSPECS; i++)
                snprintf(alts + strlen(alts), sizeof alts - strlen(alts), "%s%s",
                         i ? "|" : "", plot_specs[i].what);
            if (cmd_nearest(alts, argv[1], near, sizeof near) == 0)
                snprintf(hint, sizeof hint, "; did you mean '%s'?", near);
            sess_error(s, "plot: cannot plot '%s'%s (choose %s)", argv[1], hint, msg);
        }
        return CMD_ERROR;
    }
    struct plot_args pa;
    if (parse_args(s, sp, a, &pa) != 0)
        return CMD_ERROR;
    struct table *t = NULL;
    struct dyn_window w = {0, -1};
    if ((sp->flags & (PF_HIST | PF_POINCARE)) && s->tr.started) {
        if (dyn_window_choose(s, (sp->flags & PF_HIST) != 0, pa.all, pa.from, pa.periods, &w,
                              msg, sizeof msg) != 0) {
            sess_error(s, "plot: %s", msg);
            return CMD_ERROR;
        }
        t = dyn_table_window(s, sp->table, &w);
        if (t != NULL)
            sess_keep_table(s, t);
    } else {
        t = dyn_find_table(s, sp->table);
    }
    if (t == NULL) {
        sess_error(s, "plot: no %s result yet: run `%s` first", sp->table, sp->command);
        return CMD_ERROR;
    }
    if ((sp->flags & PF_HIST) && sess_model(s) != 0)
        return CMD_ERROR;
    struct plot_spec twin;
    sp = eng_twin(s, sp, t, &pa.var, &twin);
    struct plot_cols pc;
    struct gp_target tg;
    struct gp *g;
    if (choose_cols(s, sp, t, pa.var, &pc) != 0 || (g = open_target(s, &pa, &tg)) == NULL)
        return CMD_ERROR;

    /* The same text goes to gnuplot and into scripts: provenance first
     * (the full metadata; the figure shows only the compact key). */
    table_header(gp_file(g), &s->params, t->title[0] ? t->title : t->name);
    if (tg.term == GP_TERM_NONE)
        gp_printf(g, "# No terminal is set: run `gnuplot -persist FILE` for a window, or\n"
                     "# gnuplot -e \"set terminal pngcairo; set output 'x.png'\" FILE\n");
    gp_output(g);
    struct figure *f = xcalloc(1, sizeof *f);
    if (write_figure(s, g, &tg, sp, t, &pc, &pa, &w, f) != 0) {
        gp_abort(g);
        figure_free(f);
        free(f);
        return CMD_ERROR;
    }
    if (gp_close(g, msg, sizeof msg) != 0) {
        sess_error(s, "plot: %s", msg);
        figure_free(f);
        free(f);
        return CMD_ERROR;
    }
    if (msg[0])
        sess_warn(s, "plot: gnuplot said: %s", msg);
    report_written(s, &pa, &tg, f);
    figure_free(f);
    free(f);
    return CMD_OK;
}

const char *const cmd_plot_words[] = {
    "stiffness", "loadshare", "friction", "impact", "meshforce", "meshforce-events",
    "phase", "history", "poincare", "bifurcation", "kv", "episode", "map", "basins", NULL
};
static const struct cmd_opt plot_opts[] = {
    {"to", OPT_FILE, "FILE.png|FILE.svg|FILE.pdf", "write a figure (the extension picks the "
     "terminal)", 0, 0, 0},
    {"--size", OPT_TEXT, "WxH", "figure size: pixels (png, svg) or points (pdf)", 0, 0, 0},
    {"--title", OPT_TEXT, "TEXT", "the title line instead of the parameters (enhanced text; "
     "'' for none)", 0, 0, 0},
    {"--font", OPT_TEXT, "NAME[,SIZE]", "font family and size in points (default: DejaVu Sans "
     "sized by figure_style)", 0, 0, 0},
    {"--periods", OPT_INT, "N", "trajectory figures: N periods (the last N, or from --from)",
     1, 100000000, 0},
    {"--from", OPT_INT, "M", "trajectory figures: from period M (1 is the first)", 1,
     1000000000, 0},
    {"--all", OPT_FLAG, NULL, "trajectory figures: every period held, not the kept window", 0,
     0, 0},
    {"--branches", OPT_FLAG, NULL, "bifurcation: the branches of `continue` in colour over "
     "the grey sweep", 0, 0, 0},
    {"--loci", OPT_FLAG, NULL, "map: the loci of continue2 in the map's two parameters", 0, 0,
     0},
    {"--xrange", OPT_TEXT, "A:B", "zoom: the x axis from A to B (not on meshforce's bars)", 0,
     0, 0},
    {"--yrange", OPT_TEXT, "A:B", "zoom: the y axis from A to B, in the axis's units", 0, 0, 0},
    {"script", OPT_FILE, "FILE.gp|-", "write the gnuplot commands with the data instead", 0, 0,
     0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_plot_entry = {
    .name = "plot",
    .args = "WHAT [VAR]",
    .help = "draw the last result of a command (WHAT) with gnuplot",
    .longhelp =
        "Draws the latest result of the command WHAT (stiffness, loadshare,\n"
        "friction, impact, meshforce, meshforce-events) or of `run` (phase:\n"
        "the phase portrait with its Poincare points and the backlash lines\n"
        "x = -D, x = D that the orbit comes near;\n"
        "history [x|v|force|k|mode]: a variable over tau, force with the\n"
        "switching-impact peaks; poincare: the Poincare points; episode [N]:\n"
        "the contact force of one boundary-impact episode, the Nth of the\n"
        "window or else the one of the largest peak) or of `sweep`\n"
        "(bifurcation: the Poincare x over the swept parameter, the top\n"
        "exponent in a panel beneath; --branches overlays the branches of\n"
        "`continue` in colour over the grey sweep, stable solid and unstable\n"
        "dashed, the key outside, and where the loci of `continue2` cross the\n"
        "sweep; refused with no branch: `orbit`, then `continue`, make one; kv:\n"
        "under `mapping operating` for a sweep of speed, torque or power (or\n"
        "any sweep with a backlash under `units engineering`), the\n"
        "dynamic factor Kv, the points in mesh, those where the teeth\n"
        "separate and those with back-side contact as three series, `export\n"
        "kv` its numbers) or\n"
        "of `map` (map: the cells coloured by class, twelve distinct colours\n"
        "and past twelve a symbol in a light cell, the key in the order of the\n"
        "period; --loci draws the loci of `continue2` in its two parameters\n"
        "over it) or of `basins` (basins: the initial states x0, x0' coloured\n"
        "by attractor) with gnuplot, in the house style of\n"
        "`set figure_style` (paper: text and lines for a figure printed one\n"
        "85 mm journal column wide; screen): the paper's symbols, units, a\n"
        "colour-blind-safe palette, the key inside, a compact parameter line\n"
        "(--title replaces it; the full metadata is in the script's comments).\n"
        "Trajectory figures show the kept window, the last `keep` periods;\n"
        "--periods N and --from M choose others, --all every period held.\n"
        "With a backlash under `mapping operating` or `units engineering`\n"
        "phase, history, poincare, episode and bifurcation are drawn in\n"
        "engineering units: x in um, x' in m/s, force in N, time in ms, the\n"
        "backlash lines at +-b/2, the key naming the operating point\n"
        "(history x|v|force name the same variables).\n"
        "--xrange A:B and --yrange A:B zoom (a bifurcation's y range is the\n"
        "diagram's). A figure gnuplot reports as broken (canvas too small,\n"
        "no data) fails the command with gnuplot's message; nothing is written.\n"
        "`to FILE` writes a figure whose extension picks the terminal: .png\n"
        "(pngcairo), .svg or .pdf (pdfcairo), and says `wrote FILE (WxH, N\n"
        "curves)`; --size WxH is in pixels for png and svg (default 800x600)\n"
        "and in points, 1/72 inch, for pdf (default 504x360). Without `to`\n"
        "the plot opens in a window when DISPLAY is set. `script FILE.gp`\n"
        "writes the gnuplot commands with the data inline instead of running\n"
        "gnuplot (`script -`: to standard output); with `to` as well, the\n"
        "script sets that terminal and output. Figures and scripts are\n"
        "written to a temporary name and renamed, so a failing gnuplot never\n"
        "leaves half a file. The program is $GNUPLOT, else the gnuplot found\n"
        "by configure.",
    .min_args = 1, .max_args = 2,
    .complete = CMPL_WORDS,
    .words = cmd_plot_words,
    .opts = plot_opts,
    .exec = cmd_plot_exec
};
