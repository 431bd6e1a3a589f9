/* cmd-orbit.c - orbit: the periodic orbit near the current state, by Newton shooting. */
#include <config.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "contui.h"
#include "core/orbit.h"
#include "dyn.h"
#include "session.h"
#include "table.h"

/* "mesh_d 0-1.23, gap 1.23-4.5, ..." into buf. */
static void
seq_text(const orbit_result *r, char *buf, size_t n)
{
    size_t len = 0;
    buf[0] = '\0';
    for (int i = 0; i < r->nseg && len + 1 < n; i++) {
        int w = snprintf(buf + len, n - len, "%s%s %.6g-%.6g", i ? ", " : "",
                         integ_mode_name(r->seg[i].mode), r->seg[i].t0, r->seg[i].t1);
        if (w < 0)
            break;
        len += (size_t)w;
    }
    if (r->nseg_total > r->nseg && len + 1 < n)
        snprintf(buf + len, n - len, ", ... (%d more)", r->nseg_total - r->nseg);
}

/* "turning point at 0.0123, slowest crossing |x'| 0.45 (2 crossings)". */
static void
margin_text(const orbit_result *r, int j, char *buf, size_t n)
{
    char a[64], b[96];
    if (r->graze_dist[j] < HUGE_VAL)
        snprintf(a, sizeof a, "nearest turning point %.6g", r->graze_dist[j]);
    else
        snprintf(a, sizeof a, "no turning point");
    if (r->ncross[j] > 0)
        snprintf(b, sizeof b, "slowest crossing |x'| %.6g (%d crossings)", r->graze_speed[j],
                 r->ncross[j]);
    else
        snprintf(b, sizeof b, "not crossed");
    snprintf(buf, n, "%s, %s", a, b);
}

static const char *
stability_text(const orbit_result *r)
{
    double m0 = hypot(r->mu_re[0], r->mu_im[0]);
    if (r->stable)
        return "stable";
    if (r->mu_im[0] != 0.0)
        return "unstable (a complex pair outside the unit circle)";
    if (r->mu_re[0] < -1.0)
        return "unstable (a multiplier below -1: flip, past a period doubling)";
    if (m0 > 1.0)
        return "unstable (a multiplier above +1: saddle)";
    return "on the unit circle";
}

/* The orbit over its N periods as the table `export orbit` writes. */
static struct table *
orbit_table(struct session *s, const orbit_result *r, const integ_sample *smp, size_t ns)
{
    char title[160];
    snprintf(title, sizeof title, "orbit P-%d over %d forcing periods (tau from its start)", r->N,
             r->N);
    struct table *t = table_new("orbit", title);
    static const struct table_coldef columns[] = {
        {"tau", "", "%.10g"},
        {"x", "", "%.12g"},
        {"v", "", "%.12g"},
        {"P", "", "%.10g"},
        {"k", "", "%.8g"},
        {NULL, NULL, NULL}};
    table_cols(t, columns);
    table_tagcol(t, "mode");
    double tau0 = integ_tau(&r->st, &s->mdl);
    for (size_t i = 0; i < ns; i++) {
        double v[5] = {smp[i].tau - tau0, smp[i].x, smp[i].v, smp[i].P, smp[i].k};
        table_row(t, v, integ_mode_name(smp[i].mode));
    }
    table_header_line(t, "orbit P-%d: Poincare point x %.17g v %.17g", r->N, r->st.x, r->st.v);
    table_header_line(t, "multipliers %.12g%+.12gi %.12g%+.12gi (%s)", r->mu_re[0], r->mu_im[0],
                      r->mu_re[1], r->mu_im[1], stability_text(r));
    return t;
}

/* The orbit of period N (0: the kept points' period) through the current
 * state, reported by its least period (an N given as a multiple of it
 * finds the same orbit traversed N/d times); -1 after reporting. */
static int
orbit_find(struct session *s, long N, const orbit_opts *o, orbit_result *out)
{
    if (N == 0) {
        period_info pi;
        sd_err e;
        if (period_analyse(&s->tr, &s->mdl, &pi, &e) != SD_OK) {
            sess_error(s, "orbit: %s", e.msg);
            return -1;
        }
        if (pi.p <= 0) {
            sess_error(s, "orbit: no period in the kept Poincare points (see `period`); give "
                          "the period: orbit N");
            return -1;
        }
        N = pi.p;
    }
    orbit_result r;
    sd_err e;
    int rc = orbit_shoot(&s->mdl, &s->tr.st, (int)N, o, &sd_interrupted, &r, &e);
    if (rc != SD_OK) {
        sess_error(s, "orbit: %s", e.msg);
        return -1;
    }
    int least = orbit_least_period(&r, period_tol_abs(&s->mdl));
    if (least < r.N) {
        fprintf(s->out, "orbit: the orbit found for N = %d repeats every %d period%s: it is "
                "a P-%d, shot again as one\n", r.N, least, least == 1 ? "" : "s", least);
        integ_state st = r.st;
        rc = orbit_shoot(&s->mdl, &st, least, o, &sd_interrupted, &r, &e);
        if (rc != SD_OK) {
            sess_error(s, "orbit: the P-%d: %s", least, e.msg);
            return -1;
        }
    }
    *out = r;
    return 0;
}

/* --check-fd: central differences of the map at the same section against
 * the variational monodromy; -1 after reporting. */
static int
orbit_check_fd(struct session *s, const orbit_result *r, const orbit_opts *o, FILE *f)
{
    sd_err e;
    /* The check: central differences of the map at the same section. */
    double Mf[2][2], d = 0.0, sc = 0.0;
    if (orbit_monodromy(&s->mdl, &r->sec_st, r->sec, r->N, ORBIT_JAC_FD, o->fd_h, Mf, &e)
        != SD_OK) {
        sess_error(s, "orbit: --check-fd: %s", e.msg);
        return -1;
    }
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            d = fmax(d, fabs(Mf[i][j] - r->M[i][j]));
            sc = fmax(sc, fabs(r->M[i][j]));
        }
    fprintf(f, "monodromy (central differences of the map, step %.3g): [%.10g %.10g; "
            "%.10g %.10g]\n", o->fd_h, Mf[0][0], Mf[0][1], Mf[1][0], Mf[1][1]);
    fprintf(f, "difference: max %.3g (%.3g of the monodromy's largest entry)%s\n", d,
            sc > 0.0 ? d / sc : d,
            d > 1e-4 * fmax(1.0, sc)
                ? "; the differences straddle a change of the map (a grazing nearby) or "
                  "see its noise: the variational monodromy stands"
                : "");
    return 0;
}

/* The report of the orbit: its points, monodromy, multipliers, exponent,
 * contact sequence, grazing margins and peak force. */
static void
orbit_report(const struct session *s, const orbit_result *r, FILE *f)
{
    if (r->mu_im[0] != 0.0)
        fprintf(f, "multipliers: %.10g +- %.10gi (|mu| %.10g): %s\n", r->mu_re[0], r->mu_im[0],
                hypot(r->mu_re[0], r->mu_im[0]), stability_text(r));
    else
        fprintf(f, "multipliers: %.10g, %.10g: %s\n", r->mu_re[0], r->mu_re[1],
                stability_text(r));
    fprintf(f, "exponent: lambda1 = %.6g per unit tau (ln max |mu| / %d T)\n", r->lambda, r->N);
    char seq[2048];
    seq_text(r, seq, sizeof seq);
    fprintf(f, "contact sequence (%d segments over %d T = %.6g): %s\n", r->nseg_total, r->N,
            r->N * s->mdl.T, seq);
    char mt[200];
    margin_text(r, MODEL_DRIVE, mt, sizeof mt);
    fprintf(f, "grazing margin, drive boundary x = +D: %s\n", mt);
    margin_text(r, MODEL_BACK, mt, sizeof mt);
    fprintf(f, "grazing margin, back boundary x = -D: %s\n", mt);
    double pk = fabs(r->pmax) > fabs(r->pmin) ? r->pmax : r->pmin;
    fprintf(f, "peak force: P max %.8g, min %.8g (peak |P| %.8g)\n", r->pmax, r->pmin, fabs(pk));
}

static enum cmd_retval
cmd_orbit_exec(struct session *s, const struct cmd_args *a)
{
    long N = 0;
    orbit_opts o;
    orbit_opts_default(&o);
    const char *tol = cmd_opt(a, "--tol");
    if (tol != NULL) {
        if (cmd_arg_double(s, tol, "orbit: --tol", &o.tol) != 0)
            return CMD_ERROR;
        if (!(o.tol > 0.0) || !(o.tol < 1.0)) {
            sess_error(s, "orbit: --tol needs a value in (0, 1) (got %g)", o.tol);
            return CMD_ERROR;
        }
    }
    if (cmd_flag(a, "--fd"))
        o.jac = ORBIT_JAC_FD;
    int check_fd = cmd_flag(a, "--check-fd");
    if (a->argc > 1 && cmd_arg_int(s, a->argv[1], "orbit: N", 1, ORBIT_NMAX, &N) != 0)
        return CMD_ERROR;
    if (sess_model(s) != 0)
        return CMD_ERROR;
    if (!s->tr.started || s->tr_dirty) {
        sess_error(s, "orbit: no state yet: `run` (or `ic X V`) first");
        return CMD_ERROR;
    }
    orbit_result r;
    if (orbit_find(s, N, &o, &r) != 0)
        return CMD_ERROR;
    integ_sample *smp;
    size_t ns;
    sd_err e;
    if (orbit_trace(&s->mdl, &r.st, r.N, &r, &smp, &ns, &e) != SD_OK) {
        sess_error(s, "orbit: %s", e.msg);
        return CMD_ERROR;
    }
    sess_keep_table(s, orbit_table(s, &r, smp, ns));
    free(smp);
    contui_set_orbit(s, &r);

    FILE *f = s->out;
    fprintf(f, "orbit: P-%d (Newton on P^%d: %d steps, residual %.3g; %.3g from the state)\n",
            r.N, r.N, r.iters, r.resid, r.dz);
    for (int k = 0; k < r.N; k++)
        fprintf(f, "  point %d: x %.12g, v %.12g\n", k + 1, r.x[k], r.v[k]);
    fprintf(f, "monodromy (%s): [%.10g %.10g; %.10g %.10g]\n",
            r.jac == ORBIT_JAC_VAR ? "variational, saltation matrices"
                                   : "central differences of the map",
            r.M[0][0], r.M[0][1], r.M[1][0], r.M[1][1]);
    if (check_fd && r.jac != ORBIT_JAC_VAR)
        fprintf(f, "--check-fd: the monodromy above is the central differences already (%s)\n",
                s->mdl.impacts == SD_IMPACTS_FULL ? "impacts full: the pulses carry no tangent"
                                                  : "--fd");
    if (check_fd && r.jac == ORBIT_JAC_VAR && orbit_check_fd(s, &r, &o, f) != 0)
        return CMD_ERROR;
    orbit_report(s, &r, f);
    return CMD_OK;
}

static const struct cmd_opt orbit_opts_decl[] = {
    {"--tol", OPT_NUMBER, "TOL", "Newton tolerance on max |P^N(z) - z| (default 1e-10)", 0, 0,
     0},
    {"--fd", OPT_FLAG, NULL, "monodromy from central differences of the map instead", 0, 0,
     0},
    {"--check-fd", OPT_FLAG, NULL, "the differences beside the variational monodromy", 0, 0,
     0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_orbit_entry = {
    .name = "orbit",
    .args = "[N]",
    .help = "the periodic orbit near the state: Newton shooting, Floquet multipliers",
    .longhelp =
        "Finds the fixed point of the N-th iterate of the Poincare map (one\n"
        "forcing period; N from `period` when omitted) by Newton's method from\n"
        "the current state, without moving the trajectory, and works on\n"
        "unstable orbits. Prints the orbit's Poincare points, its monodromy\n"
        "matrix and Floquet multipliers and their verdict, the contact sequence\n"
        "over the N periods (times from the orbit's start), the grazing margin\n"
        "of each boundary x = +D and x = -D (the nearest turning point of x and\n"
        "the slowest crossing: either at 0 is a grazing) and the peak contact\n"
        "force. The monodromy comes from the variational equation with the\n"
        "saltation matrices at every event (as `lyap --variational`), through\n"
        "impact episodes too (the contact law's Jacobian); with `impacts full`\n"
        "(switching-impact pulses) from central differences of the map.\n"
        "--fd takes the differences instead; --check-fd prints them beside the\n"
        "variational monodromy with the difference (well conditioned away from\n"
        "a grazing: near one the differences straddle the change of the map).\n"
        "`export orbit FILE` writes the orbit over its N periods (tau, x, v, P,\n"
        "k, mode at every step and event).",
    .min_args = 0, .max_args = 1,
    .flags = CMD_SLOW,
    .opts = orbit_opts_decl,
    .results = "orbit",
    .exec = cmd_orbit_exec
};
