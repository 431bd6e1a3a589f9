/* cmd-spectrum.c - spectrum: amplitude spectrum of a variable (text plot). */
#include <config.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "core/operating.h"
#include "core/spectrum.h"
#include "core/trajectory.h"
#include "dyn.h"
#include "session.h"
#include "table.h"
#include "textplot.h"
#include "util.h"

static const char *const vars[] = {"x", "v", "force", "k", NULL};

/* With results in engineering units (sess_units_eng) and a backlash
 * (MODEL.md 6.7): the mesh frequency f_h in Hz and
 * the factor from VAR's dimensionless amplitude to its real one (x: um,
 * v: m/s, force: N, k: N/m) with that unit; 0 otherwise. */
static int
spec_scales(struct session *s, int var, double *fh, double *amp, const char **unit)
{
    static const char *const units[] = {"um", "m/s", "N", "N/m"};
    double sc[4];
    if (!dyn_eng_scales(s, sc))
        return 0;
    *fh = op_hz(&s->pipe.mesh, s->params.omega);
    *amp = var < 3 ? sc[1 + var] : s->pipe.mesh.k_av;
    *unit = units[var];
    return isfinite(*fh) && isfinite(*amp);
}

static enum cmd_retval
cmd_spectrum_exec(struct session *s, const struct cmd_args *args)
{
    char **argv = args->argv;
    int var = -1;
    for (int k = 0; vars[k] != NULL; k++)
        if (strcmp(argv[1], vars[k]) == 0)
            var = k;
    if (var < 0) {
        char near[64], hint[100] = "";
        if (cmd_nearest("x|v|force|k", argv[1], near, sizeof near) == 0)
            snprintf(hint, sizeof hint, "; did you mean '%s'?", near);
        sess_error(s, "spectrum: VAR must be x, v, force or k, got '%s'%s", argv[1], hint);
        return CMD_ERROR;
    }
    long periods = cmd_opt_long(args, "--periods", 0), harm = cmd_opt_long(args, "--harmonics", 4);
    const traj *t = &s->tr;
    size_t nh = traj_hist_count(t);
    if (!t->started || nh < 4 || sess_model(s) != 0) {
        if (!t->started || nh < 4)
            sess_error(s, "spectrum: no trajectory yet: use `run` first");
        return CMD_ERROR;
    }
    double T = s->mdl.T;
    double tau0 = traj_hist_at(t, 0)->tau, tau1 = traj_hist_at(t, nh - 1)->tau;
    long avail = (long)floor((tau1 - tau0) / T + 1e-9);
    if (periods <= 0 || periods > avail)
        periods = avail;
    /* A whole number of orbit periods avoids leakage between subharmonics. */
    dyn_motion dm;
    if (traj_npoints(t) >= 2 && dyn_motion_of(s, &dm) == 0 && dm.cls == PERIOD_PERIODIC
        && periods >= dm.pi.p)
        periods -= periods % dm.pi.p;
    if (periods < 2) {
        sess_error(s, "spectrum: needs at least 2 kept periods (run more, or raise keep)");
        return CMD_ERROR;
    }
    /* Uniform resampling: `steps` per period, at most 2^18 samples. */
    size_t per = (size_t)s->params.steps;
    while ((size_t)periods * per > (1u << 18) && per > 16)
        per /= 2;
    size_t n = (size_t)periods * per;
    double dt = T / (double)per, start = tau1 - (double)periods * T;
    double *tt = xmalloc(nh * sizeof *tt), *yy = xmalloc(nh * sizeof *yy);
    for (size_t i = 0; i < nh; i++) {
        const integ_sample *sm = traj_hist_at(t, i);
        tt[i] = sm->tau;
        yy[i] = var == 0 ? sm->x : var == 1 ? sm->v : var == 2 ? sm->P : sm->k;
    }
    double *u = xmalloc(n * sizeof *u), *w = xmalloc(n * sizeof *w);
    double *f = xmalloc((n / 2 + 1) * sizeof *f), *a = xmalloc((n / 2 + 1) * sizeof *a);
    sd_err err;
    int bad = spec_resample(tt, yy, nh, start, dt, n, u, &err) != SD_OK
              || spec_amplitude(u, n, dt, f, a, w, &err) != SD_OK;
    free(tt);
    free(yy);
    free(u);
    free(w);
    if (bad) {
        sess_error(s, "spectrum: %s", err.msg);
        free(f);
        free(a);
        return CMD_ERROR;
    }
    /* Frequencies in units of the mesh (forcing) frequency: f T. */
    size_t nb = 0;
    for (size_t k = 0; k <= n / 2; k++) {
        f[k] *= T;
        if (f[k] <= harm + 1e-9)
            nb = k + 1;
    }
    struct table *tb = table_new("spectrum", "amplitude spectrum");
    static const struct table_coldef columns[] = {
        {"f", "w_h", "%.6g"},
        {"amplitude", "", "%.6g"},
        {NULL, NULL, NULL}};
    table_cols(tb, columns);
    /* Both units where both exist: the frequency in Hz and the amplitude
     * in VAR's real unit as further columns. */
    double fh = NAN, amp = NAN;
    const char *unit = "";
    const int eng = spec_scales(s, var, &fh, &amp, &unit);
    if (eng) {
        table_col(tb, "f", "Hz", "%.6g");
        table_col(tb, "amplitude", unit, "%.6g");
    }
    for (size_t k = 0; k < nb; k++) {
        double row[4] = {f[k], a[k], f[k] * fh, a[k] * amp};
        table_row(tb, row, NULL);
    }
    tplot_series sr = {f, a, nb, TPLOT_LINE, 0, '*'};
    char pars[200], title[300];
    textplot_title_params(s, pars, sizeof pars);
    char hz[80] = "";
    if (eng)
        snprintf(hz, sizeof hz, "; mesh frequency w_h %.6g Hz", fh);
    snprintf(title, sizeof title, "amplitude spectrum of %s over %ld periods (resolution %.4g "
             "w_h%s), %s", vars[var], periods, 1.0 / periods, hz, pars);
    tplot_opts o;
    tplot_opts_init(&o);
    textplot_setup(s, &o);
    o.height = s->params.plot_height;
    o.title = title;
    o.xlabel = "frequency / mesh frequency (rules at the mesh harmonics)";
    o.ylabel = "amplitude";
    o.xmin = 0;
    o.xmax = (double)harm;
    double *vl = xmalloc((size_t)harm * sizeof *vl);
    for (long h = 1; h <= harm; h++)
        vl[h - 1] = (double)h;
    o.vlines = vl;
    o.nv = (size_t)harm;
    int rc = textplot_print(s, &o, &sr, 1);
    /* The strongest components, for the record. */
    if (rc == 0) {
        fprintf(s->out, "largest components:");
        for (int pick = 0; pick < 4; pick++) {
            size_t best = 0;
            for (size_t k = 1; k < nb; k++)
                if (a[k] > a[best])
                    best = k;
            if (a[best] <= 0)
                break;
            if (eng)
                fprintf(s->out, "  %.4g w_h = %.6g Hz (%.4g, %.4g %s)", f[best], f[best] * fh,
                        a[best], a[best] * amp, unit);
            else
                fprintf(s->out, "  %.4g w_h (%.4g)", f[best], a[best]);
            a[best] = -a[best];  /* mark as taken */
        }
        fputc('\n', s->out);
    }
    sess_keep_table(s, tb);
    free(vl);
    free(f);
    free(a);
    return rc == 0 ? CMD_OK : CMD_ERROR;
}

static const char *const spectrum_words[] = {"x", "v", "force", "k", NULL};
static const struct cmd_opt spectrum_opts[] = {
    {"--periods", OPT_INT, "N", "the last N kept periods (default: all)", 2, 1000000, 0},
    {"--harmonics", OPT_INT, "H", "up to mesh harmonic H (default 4)", 1, 1000, 0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_spectrum_entry = {
    .name = "spectrum",
    .args = "x|v|force|k",
    .help = "amplitude spectrum of a variable (GSL FFT), mesh harmonics marked",
    .longhelp =
        "Resamples the kept time history of VAR uniformly (`steps` per period)\n"
        "over the last N periods (default all kept), removes the mean and\n"
        "draws the one-sided amplitude spectrum against frequency in units of\n"
        "the mesh frequency, up to harmonic H (default 4), with rules at the\n"
        "mesh harmonics; subharmonics (1/n) reveal P-n motion. Prints the\n"
        "largest components; `export spectrum FILE` writes the bins. With a\n"
        "backlash under `mapping operating` or `units engineering` the\n"
        "frequencies are also in Hz (the mesh\n"
        "frequency w_h = z1 n/60) and the amplitudes in real units (x in um,\n"
        "v in m/s, force in N, k in N/m; MODEL.md 6.7), in the table and the\n"
        "largest components.",
    .min_args = 1, .max_args = 1,
    .opts = spectrum_opts,
    .complete = CMPL_WORDS,
    .words = spectrum_words,
    .results = "spectrum",
    .exec = cmd_spectrum_exec
};
