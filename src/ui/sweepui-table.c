/* sweepui-table.c - a sweep in words and tables: the point words, the
 * summary, the tables `export` and `plot` read ("sweep", "bifurcation",
 * "transitions"), `sweep table`, and the sweep pane of `view` (see
 * sweepui.h). */
#include <config.h>
#include "sweepui.h"
#include "sweepui-int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/operating.h"
#include "core/period.h"
#include "core/reading.h"
#include "session.h"
#include "table.h"
#include "tplot.h"
#include "util.h"

/* ===================== Words ===================== */

/* Display value of x. */
double
sweepui_disp(const sweep *sw, double x)
{
    return x / sweepui_unit(sw);
}

/* "Fm=0.1 xi=0.15 eps=0.2 D=1 impacts boundary, reading default": the
 * dynamic point without the swept parameter, and the reading of the
 * switches, for titles. */
static void
fixed_params(const sweep *sw, char *buf, size_t n)
{
    static const char *const names[] = {"Fm", "omega", "xi", "eps", "D", "impacts"};
    size_t len = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        if (strcmp(names[i], sw->pd->name) == 0)
            continue;
        const param_desc *d = params_lookup(names[i], NULL);
        char v[48];
        if (d == NULL)
            continue;
        params_format(&sw->base, d, v, sizeof v);
        len += (size_t)snprintf(buf + len, n - len, "%s%s%s%s", len ? " " : "", names[i],
                                d->type == SD_PT_ENUM ? " " : "=", v);
        if (len >= n)
            break;
    }
    if (len < n) {
        char rd[200];
        reading_label(&sw->base, sw->pd->name, rd, sizeof rd);
        /* A title: cut to the buffer if need be (the return is only checked
         * to say so to the compiler). */
        int w = snprintf(buf + len, n - len, "%sreading %s", len ? ", " : "", rd);
        if (w < 0)
            buf[len] = '\0';
    }
}

/* Counts of the motion types of direction slot d: "P-1 120, chaos 4". */
static void
census(const sweep *sw, int d, char *buf, size_t n)
{
    int per[PERIOD_PMAX + 1] = {0}, quasi = 0, chaos = 0, conv = 0, unres = 0, failed = 0;
    for (int i = 0; i < sw->spec.n; i++) {
        const sweep_point *p = &sw->pts[d][i];
        if (p->status == SWEEP_PT_FAILED)
            failed++;
        else if (p->status != SWEEP_PT_OK)
            continue;
        else if (p->period > 0 && p->period <= PERIOD_PMAX)
            per[p->period]++;
        else if (p->cls == PERIOD_QUASI)
            quasi++;
        else if (p->cls == PERIOD_CHAOS)
            chaos++;
        else if (p->cls == PERIOD_CONVERGING)
            conv++;
        else
            unres++;
    }
    size_t len = 0;
    buf[0] = '\0';
#define ADD(...) \
    do { \
        if (len < n) \
            len += (size_t)snprintf(buf + len, n - len, __VA_ARGS__); \
    } while (0)
    for (int k = 1; k <= PERIOD_PMAX; k++)
        if (per[k])
            ADD("%sP-%d %d", len ? ", " : "", k, per[k]);
    if (quasi)
        ADD("%squasi-periodic %d", len ? ", " : "", quasi);
    if (chaos)
        ADD("%schaos %d", len ? ", " : "", chaos);
    if (conv)
        ADD("%sconverging %d", len ? ", " : "", conv);
    if (unres)
        ADD("%sunresolved %d", len ? ", " : "", unres);
    if (failed)
        ADD("%sfailed %d", len ? ", " : "", failed);
    if (len == 0)
        ADD("no points");
#undef ADD
}

/* The ranges where up and down differ: "1.21..1.35, 2.05". */
static int
differ_ranges(const sweep *sw, char *buf, size_t n)
{
    size_t len = 0;
    int count = 0;
    buf[0] = '\0';
    for (int i = 0; i < sw->spec.n; i++) {
        if (!sweep_dirs_differ(sw, i))
            continue;
        int j = i;
        while (j + 1 < sw->spec.n && sweep_dirs_differ(sw, j + 1))
            j++;
        count += j - i + 1;
        if (len + 40 < n) {
            if (j > i)
                len += (size_t)snprintf(buf + len, n - len, "%s%.10g..%.10g", len ? ", " : "",
                                        sweepui_disp(sw, sw->pts[0][i].value),
                                        sweepui_disp(sw, sw->pts[0][j].value));
            else
                len += (size_t)snprintf(buf + len, n - len, "%s%.10g", len ? ", " : "",
                                        sweepui_disp(sw, sw->pts[0][i].value));
        } else if (len + 5 < n && len > 0 && buf[len - 1] != '.') {
            len += (size_t)snprintf(buf + len, n - len, ", ...");
        }
        i = j;
    }
    return count;
}

void
sweepui_point_words(const sweep_point *p, char *buf, size_t n)
{
    char m[32], c[80], r[80], k[40];
    sweep_motion_name(p, m, sizeof m);
    if (p->status != SWEEP_PT_OK) {
        snprintf(buf, n, "%s%s%s", m, p->msg[0] ? ": " : "", p->msg);
        return;
    }
    sweep_modes_name(p->modes, c, sizeof c);
    sweep_region_name(p->region, r, sizeof r);
    sweep_back_name(p->modes, k, sizeof k);
    snprintf(buf, n, "%s %s %s%s%s%s", m, c, r, k[0] ? " [" : "", k, k[0] ? "]" : "");
}

/* ===================== Tables ===================== */

static void
xv_range(const sweep_point *p, double *xmin, double *xmax, double *vmin, double *vmax)
{
    *xmin = *vmin = INFINITY;
    *xmax = *vmax = -INFINITY;
    for (int k = 0; k < p->npc; k++) {
        *xmin = fmin(*xmin, p->x[k]);
        *xmax = fmax(*xmax, p->x[k]);
        *vmin = fmin(*vmin, p->v[k]);
        *vmax = fmax(*vmax, p->v[k]);
    }
    if (p->npc == 0)
        *xmin = *xmax = *vmin = *vmax = NAN;
}

static const char *
unit_of(const sweep *sw)
{
    return sw->pd->dim != SD_DIM_NONE ? sw->pd->unit : "";
}

/* "sweep": one row per point and direction, every number (for export). */

/* A new table named name, titled "PREFIX DESCRIPTION (FIXED PARAMETERS)". */
static struct table *
sweep_table_new(const sweep *sw, const char *name, const char *prefix)
{
    char desc[400], title[640], fixed[200];
    sweep_describe(sw, desc, sizeof desc);
    fixed_params(sw, fixed, sizeof fixed);
    snprintf(title, sizeof title, "%s%s (%s)", prefix, desc, fixed);
    return table_new(name, title);
}

static struct table *
table_sweep(const sweep *sw)
{
    struct table *t = sweep_table_new(sw, "sweep", "sweep ");
    static const char *const cols[] = {
        "dir", "status", "period", "class", "lambda", "resid", "x_min", "x_max", "v_min",
        "v_max", "modes", "region", "imp_dd", "imp_ds", "imp_kd", "imp_ks", "contacts_d",
        "contacts_k", "per_period_d", "per_period_k", "run_max_d", "run_mean_d", "run_max_k",
        "run_mean_k", "no_capture_d", "no_capture_k", "pmax", "settle", "differs",
        "back_impact", "back_mesh"
    };
    table_col(t, sw->pd->name, unit_of(sw), "%.10g");
    for (size_t c = 0; c < sizeof cols / sizeof cols[0]; c++)
        table_col(t, cols[c], c == 27 ? "periods" : "", "%.8g");
    table_tagcol(t, "motion");
    for (int d = 0; d < sw->ndir; d++)
        for (int i = 0; i < sw->spec.n; i++) {
            const sweep_point *p = &sw->pts[d][i];
            if (p->status == SWEEP_PT_MISSING)
                continue;
            double xmin, xmax, vmin, vmax;
            xv_range(p, &xmin, &xmax, &vmin, &vmax);
            double v[] = {
                sweepui_disp(sw, p->value), sw->dir[d] == SWEEP_UP ? 1 : -1, p->status, p->period,
                p->cls, p->have_lambda ? p->lambda : NAN, p->resid, xmin, xmax, vmin, vmax,
                p->modes, p->region, (double)p->impacts[0][0], (double)p->impacts[0][1],
                (double)p->impacts[1][0], (double)p->impacts[1][1], (double)p->contacts[0],
                (double)p->contacts[1], p->per_period[0], p->per_period[1], p->run_max[0],
                p->run_mean[0], p->run_max[1], p->run_mean[1], p->no_capture[0],
                p->no_capture[1], p->pmax, p->settle >= 0 ? (double)p->settle : NAN,
                sweep_dirs_differ(sw, i), (p->modes >> INTEG_IMPACT_K) & 1u,
                (p->modes >> INTEG_MESH_K) & 1u
            };
            char words[200];
            sweepui_point_words(p, words, sizeof words);
            table_row(t, v, words);
        }
    return t;
}


/* Under mapping operating or units engineering, with a backlash, for a
 * sweep of a parameter that leaves k_av and the geometry as the sweep's
 * base has them: 1 (the engineering columns and the kv table). */
static int
eng_sweep(const struct session *s, const sweep *sw)
{
    return (sw->base.mapping == SD_MAP_OPERATING || s->params.units == SD_UNITS_ENGINEERING)
           && sw->base.backlash_mode == SD_BACKLASH_VALUE
           && (sw->pd->stages & (SD_ST_GEOM | SD_ST_MESH)) == 0;
}

/* "bifurcation": one row per Poincare point (what `plot bifurcation`
 * draws); the exponent on the first row of each point; in engineering
 * units (eng_sweep) also x-bar D_c in um, D_c of the point's own backlash. */
static struct table *
table_bifurcation(const struct session *s, const sweep *sw)
{
    struct table *t = sweep_table_new(sw, "bifurcation", "bifurcation diagram: ");
    table_col(t, sw->pd->name, unit_of(sw), "%.10g");
    static const struct table_coldef bif_cols[] = {
        {"x", "", "%.10g"},
        {"v", "", "%.10g"},
        {"dir", "", "%.0f"},
        {"lambda", "", "%.6g"},
        {NULL, NULL, NULL}};
    table_cols(t, bif_cols);
    const int eng = eng_sweep(s, sw);
    if (eng)
        table_col(t, "dte", "um", "%.10g");
    for (int d = 0; d < sw->ndir; d++)
        for (int i = 0; i < sw->spec.n; i++) {
            const sweep_point *p = &sw->pts[d][i];
            double Dc = NAN;
            if (eng && p->npc > 0) {
                sd_params q = sw->base;
                param_value pv = params_number(sw->pd, p->value);
                params_store(&q, sw->pd, &pv);
                Dc = op_length_m(&q, 1.0) * 1e6;
            }
            for (int k = 0; k < p->npc; k++) {
                double v[] = {sweepui_disp(sw, p->value), p->x[k], p->v[k],
                              sw->dir[d] == SWEEP_UP ? 1 : -1,
                              k == 0 && p->have_lambda ? p->lambda : NAN, p->x[k] * Dc};
                table_row(t, v, NULL);
            }
        }
    return t;
}

double
sweepui_eng_factor(struct session *s, const sweep *sw, int use_v)
{
    sweep_env env;
    if (!eng_sweep(s, sw) || sweepui_make_env(s, sw, &env, NULL) != 0)
        return 0.0;
    const mesh_tables *t = env.tables != NULL ? env.tables : &s->pipe.mesh;
    const double f = use_v ? op_length_m(&sw->base, 1.0) * t->omega_n
                           : op_length_m(&sw->base, 1.0) * 1e6;
    return isfinite(f) && f > 0.0 ? f : 0.0;
}

/* Point i of direction d in engineering units, from its own resolved
 * parameters q: the peak force in N, the dynamic factor, the boundary
 * impacts (both sides) per second and, with env, the dynamic transmission
 * error peak to peak and RMS in um (the core integrates the point's orbit
 * again: sweep_point_xstats); NaN where they do not resolve. */
typedef struct eng_vals {
    double fN, kv, rate, dte_pp, dte_rms;
} eng_vals;

/* The x statistics of every point of sw (sweep_points_xstats, on the
 * session's threads), kept by the session for that sweep so that the kv
 * table and `sweep table` integrate them once; NULL when cancelled. */
static const sweep_xstats *
sweep_dte(struct session *s, const sweep *sw, const sweep_env *env)
{
    struct sess_sweeps *w = &s->sweeps;
    long ok = 0;
    for (int d = 0; d < sw->ndir; d++)
        ok += sweep_count(sw, d, SWEEP_PT_OK);
    if (w->xs != NULL && w->xs_key == sw->key && w->xs_ok == ok)
        return w->xs;
    free(w->xs);
    w->xs = xmalloc((size_t)sw->ndir * (size_t)sw->spec.n * sizeof *w->xs);
    if (sweep_points_xstats(sw, env, w->xs) != SD_OK) {
        free(w->xs);
        w->xs = NULL;
        return NULL;
    }
    w->xs_key = sw->key;
    w->xs_ok = ok;
    return w->xs;
}

static eng_vals
eng_point(struct session *s, const sweep *sw, int d, int i, const sweep_env *env,
          const sweep_xstats *all, sd_params *q)
{
    const sweep_point *p = &sw->pts[d][i];
    eng_vals e = {NAN, NAN, NAN, NAN, NAN};
    *q = sw->base;
    param_value pv = params_number(sw->pd, p->value);
    sd_err err;
    params_store(q, sw->pd, &pv);
    /* The sweep's own gear (a loaded sweep may not be the session's). */
    const geom_pair *g = env != NULL ? env->geom : sess_geom(s);
    const mesh_tables *t = env != NULL && env->tables != NULL ? env->tables : &s->pipe.mesh;
    if (op_resolve(q, g, t, &err) == SD_OK) {
        e.fN = op_force_N(q, t, p->pmax);
        e.kv = op_kv(q, p->pmax);
        e.rate = op_rate_per_s(q, t, p->per_period[0] + p->per_period[1]);
        const sweep_xstats *xs = all != NULL ? &all[(size_t)d * (size_t)sw->spec.n + (size_t)i]
                                              : NULL;
        if (xs != NULL && xs->periods > 0) {
            e.dte_pp = op_length_m(q, xs->xmax - xs->xmin) * 1e6;
            e.dte_rms = op_length_m(q, xs->rms) * 1e6;
        }
    } else {
        q->omega = q->Fm = NAN;
    }
    return e;
}

/* How a point's teeth met in its window, the kv table's tag: on the back
 * flanks too (back-side mesh or impacts), separated (the gap visited), or
 * in mesh throughout. */
static const char *
contact_tag(const sweep_point *p)
{
    const unsigned back = (1u << INTEG_MESH_K) | (1u << INTEG_IMPACT_K);
    if (p->modes & back)
        return "back-side contact";
    return (p->modes >> INTEG_GAP) & 1u ? "teeth separate" : "in mesh";
}

/* The onsets along direction d: the first point (in the direction's own
 * order) whose teeth separate, and the first with back-side contact, as
 * a note ("none" where no point has it). */
static void
onset_note(struct table *t, const sweep *sw, int d)
{
    char sep[40] = "none", back[40] = "none";
    const int up = sw->dir[d] == SWEEP_UP;
    for (int k = 0; k < sw->spec.n; k++) {
        const sweep_point *p = &sw->pts[d][up ? k : sw->spec.n - 1 - k];
        if (p->status != SWEEP_PT_OK)
            continue;
        const char *tag = contact_tag(p);
        if (strcmp(sep, "none") == 0 && strcmp(tag, "in mesh") != 0)
            snprintf(sep, sizeof sep, "%g%s%s", sweepui_disp(sw, p->value),
                     unit_of(sw)[0] ? " " : "", unit_of(sw));
        if (strcmp(back, "none") == 0 && strcmp(tag, "back-side contact") == 0)
            snprintf(back, sizeof back, "%g%s%s", sweepui_disp(sw, p->value),
                     unit_of(sw)[0] ? " " : "", unit_of(sw));
    }
    char note[160];
    snprintf(note, sizeof note, "onsets (%s): teeth separate from %s, back-side contact from %s",
             up ? "up" : "down", sep, back);
    table_note(t, "%s", note);
}

/* "kv" (what `plot kv` draws): the dynamic factor and the peak force along
 * the swept operating variable (with the omega and Fm it means), each
 * point tagged by whether the teeth
 * stayed in mesh or separated (the gap visited: contact loss, impacts), so
 * that the figure marks the separation onset. */
static struct table *
table_kv(struct session *s, const sweep *sw)
{
    struct table *t = sweep_table_new(sw, "kv", "dynamic factor: ");
    table_col(t, sw->pd->name, unit_of(sw), "%.10g");
    static const struct table_coldef kv_cols[] = {
        {"Kv", "", "%.10g"},
        {"F_max", "N", "%.10g"},
        {"pmax", "", "%.17g"},
        {"omega", "", "%.17g"},
        {"Fm", "", "%.17g"},
        {"impacts", "1/s", "%.10g"},
        {"DTE_pp", "um", "%.10g"},
        {"DTE_rms", "um", "%.10g"},
        {NULL, NULL, NULL}};
    table_cols(t, kv_cols);
    table_tagcol(t, "contact");
    sweep_env env;
    const int have_env = sweepui_make_env(s, sw, &env, NULL) == 0;
    const sweep_xstats *xs = have_env ? sweep_dte(s, sw, &env) : NULL;
    for (int d = 0; d < sw->ndir; d++)
        for (int i = 0; i < sw->spec.n; i++) {
            const sweep_point *p = &sw->pts[d][i];
            if (p->status != SWEEP_PT_OK)
                continue;
            sd_params q;
            eng_vals e = eng_point(s, sw, d, i, have_env ? &env : NULL, xs, &q);
            double v[9] = {sweepui_disp(sw, p->value), e.kv, e.fN, p->pmax, q.omega, q.Fm, e.rate,
                           e.dte_pp, e.dte_rms};
            table_row(t, v, contact_tag(p));
        }
    for (int d = 0; d < sw->ndir; d++)
        onset_note(t, sw, d);
    return t;
}

int
sweepui_pane_get(struct session *s, sweepui_pane *out)
{
    struct sess_sweeps *w = &s->sweeps;
    const sweep *sw = w->cur;
    struct table *t = sw != NULL ? sess_find_table(s, "bifurcation") : NULL;
    if (t == NULL || t->nrows == 0)
        return 0;
    if (t->nrows > w->pane_cap) {
        w->pane_cap = t->nrows;
        w->pane_x = xrealloc(w->pane_x, w->pane_cap * sizeof *w->pane_x);
        w->pane_y = xrealloc(w->pane_y, w->pane_cap * sizeof *w->pane_y);
    }
    /* In engineering units the table's dte column (x D_c in um), as plot
     * bifurcation draws it. */
    const int cd = table_column(t, "dte"), cy = cd >= 0 ? cd : 1;
    for (size_t r = 0; r < t->nrows; r++) {
        w->pane_x[r] = t->v[r * (size_t)t->ncols];
        w->pane_y[r] = t->v[r * (size_t)t->ncols + (size_t)cy];
    }
    out->x = w->pane_x;
    out->y = w->pane_y;
    out->n = t->nrows;
    out->style = TPLOT_DENSITY;
    snprintf(out->title, sizeof out->title, "Sweep: Poincare x%s over %s %g..%g",
             cd >= 0 ? " [um]" : "", sw->pd->name, t->v[0],
             t->v[(t->nrows - 1) * (size_t)t->ncols]);
    return 1;
}

void
sweepui_keep_tables(struct session *s, const sweep *sw)
{
    sess_keep_table(s, table_sweep(sw));
    sess_keep_table(s, table_bifurcation(s, sw));
    if (eng_sweep(s, sw))
        sess_keep_table(s, table_kv(s, sw));
}

int
sweepui_table(struct session *s)
{
    const sweep *sw = s->sweeps.cur;
    if (sw == NULL) {
        sess_error(s, "sweep table: no sweep yet: run `sweep PARAM FROM TO N` first");
        return -1;
    }
    struct table *t = sweep_table_new(sw, "sweep-view", "sweep ");
    table_col(t, sw->pd->name, unit_of(sw), "%.10g");
    static const struct table_coldef view_cols[] = {
        {"lambda", "", "%.4g"},
        {"x_min", "", "%.6g"},
        {"x_max", "", "%.6g"},
        {"imp_d/T", "", "%.4g"},
        {"imp_k/T", "", "%.4g"},
        {"run_d", "", "%.4g"},
        {"pmax", "", "%.5g"},
        {NULL, NULL, NULL}};
    table_cols(t, view_cols);
    /* In engineering units (eng_sweep): the peak force in newtons and the dynamic
     * factor, from each point's own resolved parameters (with the
     * session's k_av and geometry: not for sweeps of a parameter they
     * depend on). */
    const int eng = eng_sweep(s, sw);
    if (eng) {
        table_col(t, "F_max", "N", "%.5g");
        table_col(t, "Kv", "", "%.4g");
        table_col(t, "imp/s", "", "%.5g");
        table_col(t, "DTE_pp", "um", "%.5g");
    }
    sweep_env env;
    const int have_env = eng && sweepui_make_env(s, sw, &env, NULL) == 0;
    const sweep_xstats *xs = have_env ? sweep_dte(s, sw, &env) : NULL;
    table_tagcol(t, sw->ndir > 1 ? "dir  motion  contact  region  [back]  [differs]"
                                 : "motion  contact  region  [back]");
    for (int d = 0; d < sw->ndir; d++)
        for (int i = 0; i < sw->spec.n; i++) {
            const sweep_point *p = &sw->pts[d][i];
            if (p->status == SWEEP_PT_MISSING)
                continue;
            double xmin, xmax, vmin, vmax;
            xv_range(p, &xmin, &xmax, &vmin, &vmax);
            double v[] = {sweepui_disp(sw, p->value), p->have_lambda ? p->lambda : NAN, xmin, xmax,
                          p->per_period[0], p->per_period[1],
                          p->run_mean[0] > 0 ? p->run_mean[0] : NAN, p->pmax, NAN, NAN, NAN,
                          NAN};
            sd_params q;
            if (eng) {
                eng_vals e = eng_point(s, sw, d, i, have_env ? &env : NULL, xs, &q);
                v[8] = e.fN;
                v[9] = e.kv;
                v[10] = e.rate;
                v[11] = e.dte_pp;
            }
            char words[200], tag[240];
            sweepui_point_words(p, words, sizeof words);
            if (sw->ndir > 1)
                snprintf(tag, sizeof tag, "%-4s %s%s", sw->dir[d] == SWEEP_UP ? "up" : "down",
                         words, sweep_dirs_differ(sw, i) ? " [differs]" : "");
            else
                snprintf(tag, sizeof tag, "%s", words);
            table_row(t, v, tag);
        }
    table_note(t, "lambda: top exponent per unit tau (- not computed: periodic points without "
               "--lyap); imp_d/T, imp_k/T: boundary impacts per forcing period, drive and "
               "back; run_d: mean run of consecutive drive impacts; pmax: peak contact force; "
               "[back]: the back flanks touch: by impacts (impact_k), by meshing (mesh_k), "
               "or both");
    if (eng)
        table_note(t, "F_max: pmax in newtons (pmax k_av D_c); Kv: dynamic factor pmax/Fm, "
                   "the peak over the static mesh force; imp/s: boundary impacts per second, both "
                   "sides; DTE_pp: dynamic transmission error peak to peak, x D_c over one "
                   "period of the orbit (else the keep periods after the window), integrated "
                   "again from the point's end (mapping operating or units engineering)");
    if (eng)
        for (int d = 0; d < sw->ndir; d++)
            onset_note(t, sw, d);
    table_print(s->out, t);
    table_free(t);
    return 0;
}


/* ===================== Summary ===================== */

void
sweepui_print_summary(struct session *s, const sweep *sw)
{
    char desc[400], line[2000];
    sweep_describe(sw, desc, sizeof desc);
    fprintf(s->out, "sweep %s\n", desc);
    if (sweep_start_indep(sw->spec.start) && sw->spec.dirs != SWEEP_UP)
        fprintf(s->out, "start %s: every point starts from %s, so up and down are the "
                "same points (computed once)\n", sweep_start_name(sw->spec.start),
                sw->spec.start == SWEEP_START_FIXED ? "rest" : "the no-impact attractor");
    for (int d = 0; d < sw->ndir; d++) {
        census(sw, d, line, sizeof line);
        fprintf(s->out, "%s: %s\n", sw->dir[d] == SWEEP_UP ? "up" : "down", line);
    }
    if (sw->ndir > 1) {
        int k = differ_ranges(sw, line, sizeof line);
        if (k > 0)
            fprintf(s->out, "up and down differ at %d point%s (coexisting attractors): %s\n", k,
                    k > 1 ? "s" : "", line);
        else
            fprintf(s->out, "up and down agree at every point\n");
    }
}


/* ===================== Transitions ===================== */

struct table *
sweepui_table_transitions(const sweep *sw, const sweep_transition *tr, size_t n, double tol)
{
    char desc[400], title[600];
    sweep_describe(sw, desc, sizeof desc);
    snprintf(title, sizeof title, "transitions of %s (bisected to %.4g%s%s)", desc,
             sweepui_disp(sw, tol), unit_of(sw)[0] ? " " : "", unit_of(sw));
    struct table *t = table_new("transitions", title);
    table_col(t, sw->pd->name, unit_of(sw), "%.10g");
    table_col(t, "half_width", unit_of(sw), "%.3g");
    static const struct table_coldef transition_cols[] = {
        {"dir", "", "%.0f"},
        {"what", "", "%.0f"},
        {"refined", "", "%.0f"},
        {"midpoints", "", "%.0f"},
        {"chunk_start", "", "%.0f"},
        {NULL, NULL, NULL}};
    table_cols(t, transition_cols);
    table_tagcol(t, "change");
    for (size_t k = 0; k < n; k++) {
        char a[200], b[200], what[80], tag[600];
        sweepui_point_words(&tr[k].before, a, sizeof a);
        sweepui_point_words(&tr[k].after, b, sizeof b);
        sweep_change_name(tr[k].what, what, sizeof what);
        snprintf(tag, sizeof tag, "%s: %s -> %s%s", what, a, b,
                 tr[k].chunk_start ? " (a chunk starts from rest here)" : "");
        double v[] = {sweepui_disp(sw, tr[k].value), sweepui_disp(sw, 0.5 * (tr[k].hi - tr[k].lo)),
                      tr[k].dir == SWEEP_UP ? 1 : -1, tr[k].what, tr[k].refined,
                      tr[k].bisections, tr[k].chunk_start};
        table_row(t, v, tag);
    }
    return t;
}

