/* cmd-impact.c - impact: a tooth impact by the energy and impulse methods. */
#include <config.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "core/impact.h"
#include "core/meshforce.h"
#include "session.h"
#include "table.h"
#include "tableplot.h"
#include "util.h"

#define IMPACT_MAX_V 10000

enum { M_ENERGY = 1, M_IMPULSE = 2, M_BOTH = 3 };

static int
number(const char *t, double *x)
{
    char *end;
    errno = 0;
    *x = strtod(t, &end);
    return end != t && *end == '\0' && errno != ERANGE && isfinite(*x);
}

/* Impact velocities are at most this (m/s): far above any pitch-line
 * speed, and far below where the contact law's powers overflow (1e300
 * gave a row of inf). */
#define IMPACT_V_TOP 1000.0

/* Append the velocities of one word: V, V,V,... or FROM:TO:STEP. */
static int
add_velocities(struct session *s, const char *word, double *v, int *n)
{
    size_t wlen = strlen(word);
    if (wlen == 0 || word[0] == ',' || word[wlen - 1] == ',' || strstr(word, ",,") != NULL) {
        sess_error(s, "impact: an empty velocity in '%s' (V, V,V,... or FROM:TO:STEP in m/s)",
                   word);
        return -1;
    }
    char *copy = xstrdup(word), *save = NULL;
    int rc = 0;
    for (char *tok = strtok_r(copy, ",", &save); tok != NULL && rc == 0;
         tok = strtok_r(NULL, ",", &save)) {
        double a, b, st;
        char *c1 = strchr(tok, ':');
        if (c1 != NULL) {
            char *c2 = strchr(c1 + 1, ':');
            *c1 = '\0';
            if (c2 != NULL)
                *c2 = '\0';
            if (c2 == NULL || !number(tok, &a) || !number(c1 + 1, &b) || !number(c2 + 1, &st)) {
                sess_error(s, "impact: a range is FROM:TO:STEP in m/s, got '%s'", word);
                rc = -1;
                break;
            }
            if (!(st > 0) || b < a) {
                sess_error(s, "impact: range %s needs STEP > 0 and TO >= FROM", word);
                rc = -1;
                break;
            }
            if (!(a > 0) || b > IMPACT_V_TOP) {
                sess_error(s, "impact: range %s must lie in (0, %g] m/s", word, IMPACT_V_TOP);
                rc = -1;
                break;
            }
            /* Counted in double: a tiny STEP must not overflow the count. */
            double cnt_d = floor((b - a) / st + 1e-9) + 1;
            if (!(cnt_d <= (double)(IMPACT_MAX_V - *n))) {
                sess_error(s, "impact: at most %d velocities, range %s gives %.6g", IMPACT_MAX_V,
                           word, cnt_d);
                rc = -1;
                break;
            }
            long cnt = (long)cnt_d;
            for (long i = 0; i < cnt; i++)
                v[(*n)++] = a + (double)i * st;
        } else {
            if (!number(tok, &a)) {
                sess_error(s, "impact: velocities must be numbers in m/s, got '%s'", tok);
                rc = -1;
                break;
            }
            if (*n >= IMPACT_MAX_V) {
                sess_error(s, "impact: at most %d velocities", IMPACT_MAX_V);
                rc = -1;
                break;
            }
            v[(*n)++] = a;
        }
    }
    free(copy);
    for (int i = 0; rc == 0 && i < *n; i++)
        if (!(v[i] > 0)) {
            sess_error(s, "impact: velocity must be > 0 m/s, got %g", v[i]);
            rc = -1;
        } else if (v[i] > IMPACT_V_TOP) {
            sess_error(s, "impact: velocity must be at most %g m/s, got %g", IMPACT_V_TOP, v[i]);
            rc = -1;
        }
    return rc;
}

/* The table's columns of the methods asked (and --check's). */
static void
impact_cols(struct table *t, int method, int check)
{
    static const struct table_coldef v_col[] = {
        {"v", "m/s", "%.4g"},
        {NULL, NULL, NULL}};
    table_cols(t, v_col);
    if (method & M_ENERGY) {
        static const struct table_coldef energy_cols[] = {
            {"F_energy", "N", "%.5g"},
            {"delta_energy", "um", "%.5g"},
            {"T_imp", "us", "%.5g"},
            {"T_el", "us", "%.5g"},
            {NULL, NULL, NULL}};
        table_cols(t, energy_cols);
    }
    if (method & M_IMPULSE) {
        static const struct table_coldef impulse_cols[] = {
            {"F_impulse", "N", "%.5g"},
            {"delta_impulse", "um", "%.5g"},
            {"t_impulse", "us", "%.5g"},
            {NULL, NULL, NULL}};
        table_cols(t, impulse_cols);
    }
    if (method == M_BOTH) {
        static const struct table_coldef ratio_cols[] = {
            {"F_ratio", "", "%.4f"},
            {"t_ratio", "", "%.4f"},
            {NULL, NULL, NULL}};
        table_cols(t, ratio_cols);
    }
    if (check) {
        static const struct table_coldef check_cols[] = {
            {"F_ode", "N", "%.5g"},
            {"T_ode", "us", "%.5g"},
            {"e_real", "", "%.4f"},
            {NULL, NULL, NULL}};
        table_cols(t, check_cols);
    }
}

/* A row per approach velocity; -1 after reporting. */
static int
impact_rows(struct session *s, struct table *t, const imp_spec *spec, double m_e, double k,
            const double *vel, int nv, int method, int check)
{
    sd_err err;
    for (int i = 0; i < nv; i++) {
        imp_result er;
        imp_impulse_result ir;
        imp_ode_result od;
        double v[TABLE_MAX_COLS];
        int c = 0;
        if (((method & M_ENERGY) && imp_energy(spec, vel[i], &er, &err) != SD_OK)
            || ((method & M_IMPULSE) && imp_impulse(m_e, k, vel[i], &ir, &err) != SD_OK)
            || (check && imp_integrate(spec, vel[i], &od, &err) != SD_OK)) {
            sess_error(s, "impact: %s", err.msg);
            return -1;
        }
        v[c++] = vel[i];
        if (method & M_ENERGY) {
            v[c++] = er.F_max;
            v[c++] = er.delta_max * 1e6;
            v[c++] = er.T_imp * 1e6;
            v[c++] = er.T_el * 1e6;
        }
        if (method & M_IMPULSE) {
            v[c++] = ir.F_max;
            v[c++] = ir.delta_max * 1e6;
            v[c++] = ir.t_imp * 1e6;
        }
        if (method == M_BOTH) {
            v[c++] = er.F_max / ir.F_max;
            v[c++] = ir.t_imp / er.T_imp;
        }
        if (check) {
            v[c++] = od.F_max;
            v[c++] = od.duration * 1e6;
            v[c++] = od.e_real;
        }
        table_row(t, v, NULL);
    }
    return 0;
}

/* What each method's columns mean. */
static void
impact_notes(struct table *t, const imp_spec *spec, int method, int check)
{
    if (method & M_ENERGY)
        table_note(t, "energy method (n = %.6g): F ~ v^(2n/(n+1)), T ~ v^(-(n-1)/(n+1)); "
                      "T_imp = 1.5 d/v + 1.5 d/(e v), T_el = 2 I d/v", spec->n);
    if (method & M_IMPULSE)
        table_note(t, "impulse method (Hertz, n = 3/2, undamped): F ~ v^(6/5), t ~ v^(-1/5)");
    if (method == M_BOTH)
        table_note(t, "F_ratio = F_energy/F_impulse, t_ratio = t_impulse/T_imp");
    if (check)
        table_note(t, "F_ode, T_ode, e_real: direct integration of m_e d'' = -(k d^n + "
                      "lambda d^n d')");
}

static enum cmd_retval
cmd_impact_exec(struct session *s, const struct cmd_args *a)
{
    int argc = a->argc;
    char **argv = a->argv;
    double *vel = xmalloc(IMPACT_MAX_V * sizeof *vel);
    int nv = 0, method = M_ENERGY, check = 0, plot = 0;
    double kuser = NAN;
    enum cmd_retval rc = CMD_ERROR;
    struct table *t = NULL;

    const char *w = cmd_opt(a, "--method");   /* a whole word of the declaration */
    if (w != NULL)
        method = strcmp(w, "energy") == 0 ? M_ENERGY : strcmp(w, "impulse") == 0 ? M_IMPULSE
                                                                                : M_BOTH;
    check = cmd_flag(a, "--check");
    plot = cmd_flag(a, "--plot");
    if ((w = cmd_opt(a, "--k")) != NULL) {
        sd_err err;
        param_value pv;
        const param_desc *d = params_lookup("impact_k", NULL);
        if (params_parse(d, w, &pv, &err) != SD_OK || pv.mode != SD_IMPK_VALUE) {
            sess_error(s, "impact: --k must be a stiffness in [1000, 1e14] N/m, got '%s'", w);
            goto out;
        }
        kuser = pv.x;
    }
    for (int i = 1; i < argc; i++)
        if (add_velocities(s, argv[i], vel, &nv) != 0)
            goto out;
    if (nv == 0)
        for (int i = 1; i <= 4; i++)
            vel[nv++] = i;

    sd_err err;
    double k = kuser;
    const char *ksrc = "--k";
    if (isnan(k)) {
        if (mforce_study_k(&s->params, &s->pipe.stiff, GEOM_MI, &k, &err) != SD_OK) {
            sess_error(s, "impact: %s", err.msg);
            goto out;
        }
        ksrc = s->params.impact_k_mode == SD_IMPK_VALUE ? "impact_k" : "k_pair(s_Mi)";
    }
    double m_e = s->pipe.mesh.m_e;
    imp_spec spec;
    imp_spec_from_params(&spec, &s->params, m_e, k);

    char title[240];
    snprintf(title, sizeof title,
             "tooth impact: m_e = %.6g kg, k = %.6g N/m (%s), n = %.6g, e = %g, %s law",
             m_e, k, ksrc, spec.n, spec.e, imp_law_name(spec.law));
    t = table_new("impact", title);
    impact_cols(t, method, check);
    if (impact_rows(s, t, &spec, m_e, k, vel, nv, method, check) != 0)
        goto out;
    impact_notes(t, &spec, method, check);
    if (plot) {
        static const char *const both[] = {"F_energy", "F_impulse"};
        static const char *const en[] = {"F_energy"}, *const im[] = {"F_impulse"};
        rc = tableplot(s, t, "v", method == M_BOTH ? both : method == M_ENERGY ? en : im,
                       method == M_BOTH ? 2 : 1, NULL) == 0 ? CMD_OK : CMD_ERROR;
    } else {
        table_print(s->out, t);
        rc = CMD_OK;
    }
    sess_keep_table(s, t);
    t = NULL;
out:
    table_free(t);
    free(vel);
    return rc;
}

static const struct cmd_opt impact_opts[] = {
    {"--method", OPT_WORD, "energy|impulse|both", "the energy method (default), the impulse "
     "method (undamped Hertz), or both", 0, 0, 0},
    {"--k", OPT_TEXT, "N/m", "the contact stiffness (a unit allowed) instead of `impact_k`",
     0, 0, 0},
    {"--check", OPT_FLAG, NULL, "add a direct integration of the contact ODE", 0, 0, 0},
    {"--plot", OPT_FLAG, NULL, "draw the peak forces against the velocity", 0, 0, 0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_impact_entry = {
    .name = "impact",
    .args = "[V...|FROM:TO:STEP]",
    .help = "peak force, deformation and duration of a tooth impact per velocity",
    .longhelp =
        "For each relative approach velocity V (m/s; default 1 2 3 4; a list\n"
        "may be comma-separated or a FROM:TO:STEP range; at most 1000 m/s)\n"
        "prints the peak\n"
        "force, maximum deformation and duration of one tooth impact by the\n"
        "energy method (contact law k d^n with n = `contact_index`, damping\n"
        "law `damping_law`, restitution `restitution`) and/or the impulse\n"
        "method (undamped Hertz, n = 3/2). m_e comes from the inertias; k is\n"
        "the single-pair stiffness at meshing-in unless `impact_k` or --k\n"
        "gives a value. --check adds a direct integration of the contact\n"
        "ODE (peak, duration, realised restitution). --plot draws the peak\n"
        "forces against the velocity.",
    .min_args = 0, .max_args = -1,
    .opts = impact_opts,
    .flags = CMD_STATE,
    .results = "impact",
    .exec = cmd_impact_exec
};
