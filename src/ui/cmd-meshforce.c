/* cmd-meshforce.c - meshforce: the dimensional meshing cycle and its
 * switching impacts at given speeds and power. */
#include <config.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "core/meshforce.h"
#include "session.h"
#include "table.h"
#include "tableplot.h"
#include "util.h"

#define MF_MAX_SPEEDS 64

/* Parse a value with the units and range of parameter name. */
static int
param_arg(struct session *s, const char *name, const char *text, double *x)
{
    sd_err err;
    param_value v;
    if (params_parse(params_lookup(name, NULL), text, &v, &err) != SD_OK) {
        sess_error(s, "meshforce: %s", err.msg);
        return -1;
    }
    *x = v.x;
    return 0;
}

static enum cmd_retval
cmd_meshforce_exec(struct session *s, const struct cmd_args *a)
{
    double speeds[MF_MAX_SPEEDS];
    int ns = 0;
    double power = s->params.power;
    int plot = cmd_flag(a, "--plot");
    const char *list = cmd_opt(a, "--speeds"), *pw = cmd_opt(a, "--power");
    if (list != NULL) {
        char *copy = xstrdup(list), *save = NULL;
        ns = 0;
        for (char *tok = strtok_r(copy, ",", &save); tok != NULL;
             tok = strtok_r(NULL, ",", &save)) {
            if (ns >= MF_MAX_SPEEDS) {
                sess_error(s, "meshforce: at most %d speeds", MF_MAX_SPEEDS);
                free(copy);
                return CMD_ERROR;
            }
            if (param_arg(s, "speed", tok, &speeds[ns++]) != 0) {
                free(copy);
                return CMD_ERROR;
            }
        }
        free(copy);
        if (ns == 0) {
            sess_error(s, "meshforce: --speeds needs a comma-separated list (rpm)");
            return CMD_ERROR;
        }
    }
    if (pw != NULL && param_arg(s, "power", pw, &power) != 0)
        return CMD_ERROR;
    if (ns == 0)
        speeds[ns++] = s->params.speed;

    sd_err err;
    mforce_setup su;
    if (mforce_prepare(&su, &s->params, &s->pipe.stiff, &err) != SD_OK) {
        sess_error(s, "meshforce: %s", err.msg);
        return CMD_ERROR;
    }
    char title[200];
    snprintf(title, sizeof title,
             "meshing cycle at %g W: seven phases (eps_m = %.6f, preload %s, impact_k %s)",
             power, sess_geom(s)->eps_m, su.preload == SD_ON ? "on" : "off",
             s->params.impact_k_mode == SD_IMPK_EVENT ? "event"
             : s->params.impact_k_mode == SD_IMPK_MI  ? "mi" : "value");
    struct table *ph = table_new("meshforce", title);
    static const struct table_coldef phase_cols[] = {
        {"speed", "rpm", "%.6g"},
        {"duration", "us", "%.4f"},
        {"share", "%", "%.4f"},
        {NULL, NULL, NULL}};
    table_cols(ph, phase_cols);
    table_tagcol(ph, "phase");
    struct table *ev = table_new("meshforce-events",
                                 "switching impacts (force mutation rule): one pair's cycle");
    static const struct table_coldef event_cols[] = {
        {"speed", "rpm", "%.6g"},
        {"s", "mm", "%.4f"},
        {"L-", "", "%.4f"},
        {"L+", "", "%.4f"},
        {"k", "N/m", "%.5g"},
        {"dF", "N", "%.5g"},
        {"F_pre", "N", "%.5g"},
        {"v-", "m/s", "%.5g"},
        {"F_peak", "N", "%.5g"},
        {"F_inc", "N", "%.5g"},
        {"T_imp", "us", "%.5g"},
        {"T_el", "us", "%.5g"},
        {NULL, NULL, NULL}};
    table_cols(ev, event_cols);
    table_tagcol(ev, "event");

    for (int i = 0; i < ns; i++) {
        mforce_cycle cy;
        if (mforce_cycle_at(&su, speeds[i], power, &cy, &err) != SD_OK) {
            sess_error(s, "meshforce: %s", err.msg);
            table_free(ph);
            table_free(ev);
            return CMD_ERROR;
        }
        for (int k = 0; k < MF_NPHASES; k++) {
            double v[] = {speeds[i], cy.dur[k] * 1e6, cy.share[k]};
            table_row(ph, v, mforce_phase_names[k]);
        }
        double row_total[] = {speeds[i], cy.total * 1e6, 100.0};
        table_row(ph, row_total, "total (eps_m T + 4 T_imp)");
        for (int k = 0; k < MF_NEVENTS; k++) {
            const mforce_event *e = &cy.ev[k];
            double v[] = {speeds[i], e->s * 1e3, e->L_minus, e->L_plus, e->k, e->dF,
                          e->F_pre, e->v_minus, e->F_peak, e->F_inc, e->T_imp * 1e6,
                          e->T_el * 1e6};
            table_row(ev, v, mforce_event_names[k]);
        }
        table_note(ev, "%g rpm: T = %.4f us, F = W/(Omega_p rb_p) = %.6g N, F/3 = %.6g N",
                   speeds[i], cy.T * 1e6, cy.F, cy.F / 3);
    }
    int rc = 0;
    if (plot) {
        /* One row per speed, one column per event: the peaks against speed. */
        struct table *pk = table_new("meshforce-peaks", "switching-impact peaks against speed");
        static const char *const cols[] = {"F_in", "F_ds", "F_sd", "F_out"};
        static const struct table_coldef speed_col[] = {
            {"speed", "rpm", "%.6g"},
            {NULL, NULL, NULL}};
        table_cols(pk, speed_col);
        for (int k = 0; k < 4; k++)
            table_col(pk, cols[k], "N", "%.5g");
        for (int i = 0; i < ns; i++) {
            double row[5] = {speeds[i]};
            for (int k = 0; k < 4; k++)
                row[1 + k] = ev->v[((size_t)i * MF_NEVENTS + (size_t)k) * (size_t)ev->ncols + 8];
            table_row(pk, row, NULL);
        }
        rc = tableplot(s, pk, "speed", cols, 4, NULL);
        fprintf(s->out, "F_in meshing-in, F_ds double-to-single, F_sd single-to-double, "
                        "F_out meshing-out\n");
        sess_keep_table(s, pk);
    } else {
        table_print(s->out, ph);
        fputc('\n', s->out);
        table_print(s->out, ev);
    }
    sess_keep_table(s, ph);
    sess_keep_table(s, ev);
    return rc == 0 ? CMD_OK : CMD_ERROR;
}

static const struct cmd_opt meshforce_opts[] = {
    {"--speeds", OPT_LIST, "LIST", "comma-separated speeds (rpm; units allowed) instead of "
     "`speed`", 0, 0, 0},
    {"--power", OPT_TEXT, "W", "the power (a unit allowed) instead of `power`", 0, 0, 0},
    {"--plot", OPT_FLAG, NULL, "draw the four peaks against speed", 0, 0, 0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_meshforce_entry = {
    .name = "meshforce",
    .args = "",
    .help = "the meshing cycle: phase durations and shares, switching-impact peaks",
    .longhelp =
        "For each pinion speed of LIST (comma-separated, rpm or with a unit;\n"
        "default `speed`) at power W (default `power`) prints the seven phases\n"
        "of one pair's meshing cycle (meshing-in impact, first double zone,\n"
        "double-to-single impact, single zone, single-to-double impact,\n"
        "second double zone, meshing-out impact) with durations and shares,\n"
        "then the four switching impacts from the force mutation: load shares\n"
        "before and after, stiffness (`impact_k`), force jump dF, preload\n"
        "(`preload`), equivalent velocity, peak and increment, durations.\n"
        "`export meshforce` and `export meshforce-events` write the tables;\n"
        "--plot draws the four peaks against speed.",
    .min_args = 0, .max_args = 0,
    .opts = meshforce_opts,
    .flags = CMD_STATE,
    .results = "meshforce meshforce-events meshforce-peaks",
    .exec = cmd_meshforce_exec
};
