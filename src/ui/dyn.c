/* dyn.c - dynamics glue for the commands (see dyn.h). */
#include <config.h>
#include "dyn.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/integrate.h"
#include "core/lyapunov.h"
#include "core/operating.h"
#include "core/trajectory.h"
#include "progress.h"
#include "session.h"
#include "table.h"
#include "util.h"

int
dyn_lyap(struct session *s, int method, int64_t n, lyap_result *out)
{
    if (sess_model(s) != 0)
        return -1;
    if (n <= 0)
        n = s->params.keep;
    /* Benettin is reliable at a fixed step only (lyap_method_for): without
     * impacts the variational method takes its place; with impacts say so. */
    int unreliable = 0;
    method = lyap_method_for(method, s->params.method, s->params.impacts, &unreliable);
    if (unreliable && s->lyap_warned_key != s->mdl_key) {
        /* Once per model, not at every summary that needs the exponent. */
        s->lyap_warned_key = s->mdl_key;
        sess_warn(s, "lyap: Benettin with the adaptive method %s is unreliable (step "
                     "control noise exceeds d0); use `set method rk4` for exponents",
                  model_method_name(s->params.method));
    }
    int64_t at = traj_periods(&s->tr);
    if (s->lyap_method == method && s->lyap_at == at && s->lyap_key == s->mdl_key
        && s->lyap.periods == n && s->tr.started) {
        *out = s->lyap;
        return 0;
    }
    if (!s->tr.started) {
        sess_error(s, "no trajectory yet: use `run` first");
        return -1;
    }
    sd_err err;
    sd_progress *pg = NULL;
    if (s->progress != NULL) {
        /* A stage of the command's progress line (`run` needing the exponent). */
        progress_stage(s->progress, "exponent", "periods", (long)n);
        pg = &s->progress->pg;
    }
    int rc = method == 2
                 ? lyap_variational(&s->mdl, &s->tr.st, n, &sd_interrupted, pg, out, &err)
                 : lyap_benettin(&s->mdl, &s->tr.st, n, 0.0, &sd_interrupted, pg, out, &err);
    if (rc != SD_OK) {
        sess_error(s, "lyap: %s", rc == SD_EINTR ? "interrupted" : err.msg);
        return -1;
    }
    s->lyap = *out;
    s->lyap_method = method;
    s->lyap_at = at;
    s->lyap_key = s->mdl_key;
    return 0;
}

int
dyn_motion_of(struct session *s, dyn_motion *d)
{
    sd_err err;
    memset(d, 0, sizeof *d);
    if (sess_model(s) != 0)
        return -1;
    if (period_analyse(&s->tr, &s->mdl, &d->pi, &err) != SD_OK) {
        sess_error(s, "%s", err.msg);
        return -1;
    }
    if (d->pi.p > 0) {
        d->cls = PERIOD_PERIODIC;
        return 0;
    }
    if (d->pi.fit.converging) {
        /* The points are still approaching their limit: no exponent needed
         * to say so, and no period to claim. */
        d->cls = PERIOD_CONVERGING;
        return 0;
    }
    /* No period among fewer points than the window the analysis asks for
     * (keep, at most twice the longest period sought): a long period or a
     * slow transient is not ruled out, so no aperiodic class is claimed
     * (`run 5` is not "chaos"). */
    size_t need = (size_t)s->params.keep < 2 * PERIOD_PMAX ? (size_t)s->params.keep
                                                           : 2 * PERIOD_PMAX;
    if (d->pi.npts < need) {
        d->cls = PERIOD_NONE;
        d->need = need;
        return 0;
    }
    /* The exponent decides over as many periods as the trajectory has run,
     * at most `keep`: a short run is not followed by a far longer exponent
     * (`set keep 1000000; run 2000` took 98 s for 2000 periods). */
    int64_t n = s->params.keep;
    if (traj_periods(&s->tr) < n)
        n = traj_periods(&s->tr);
    lyap_result lr;
    if (dyn_lyap(s, 1, n, &lr) != 0)
        return -1;
    d->have_lambda = 1;
    d->lambda = lr.lambda;
    d->cls = period_classify(0, 1, lr.lambda, s->params.lyap_tol);
    return 0;
}

void
dyn_motion_name(const dyn_motion *d, char *buf, size_t n)
{
    if (d->cls == PERIOD_PERIODIC)
        snprintf(buf, n, "P-%d", d->pi.p);
    else if (d->need > 0)
        snprintf(buf, n, "too few periods");
    else
        snprintf(buf, n, "%s", period_class_name(d->cls));
}

void
dyn_modes(unsigned modes, char *buf, size_t n)
{
    static const char *const names[INTEG_NMODES] = {
        [INTEG_GAP] = "disengaged", [INTEG_MESH_D] = "drive mesh",
        [INTEG_MESH_K] = "back mesh", [INTEG_IMPACT_D] = "drive impact",
        [INTEG_IMPACT_K] = "back impact"
    };
    buf[0] = '\0';
    for (int i = 0; i < INTEG_NMODES; i++)
        if (modes & (1u << i)) {
            if (buf[0])
                strncat(buf, ", ", n - strlen(buf) - 1);
            strncat(buf, names[i], n - strlen(buf) - 1);
        }
    if (!buf[0])
        snprintf(buf, n, "none");
}

static const char *
event_name(int type)
{
    static const char *const names[INTEG_EV_NTYPES] = {
        "contact", "separate", "impact", "bounce", "capture", "switch"
    };
    return type >= 0 && type < INTEG_EV_NTYPES ? names[type] : "?";
}

const char dyn_counts_title[] = "counts of consecutive boundary impacts (MODEL.md 7.1)";

static void
count_text(const traj_count *c, int applicable, char *buf, size_t n)
{
    if (!applicable || !c->valid)
        snprintf(buf, n, "-");
    else
        snprintf(buf, n, "%lld%s", (long long)c->n, c->open ? "+" : "");
}

void
dyn_counts(struct session *s, int64_t m_from, traj_ncounts *nc,
           dyn_count_line out[DYN_NCOUNT_LINES])
{
    static const char *const names[DYN_NCOUNT_LINES][2] = {
        {"episode_startup", "first run of bounces after the start"},
        {"episode_max", "longest run ended in the window"},
        {"periods_startup", "first streak of periods with an impact"},
        {"periods_max", "longest streak of periods in the window"},
        {"entries", "contact entries until the pair stays in mesh"},
        {"entries_rate", "entries per period, if it never stays"},
    };
    const traj *t = &s->tr;
    traj_named_counts(t, m_from, s->params.keep, nc);
    /* Runs of bounces exist only with impacts: with impacts off every
     * contact entry is a mesh entry (MODEL.md 7.1). */
    uint64_t imp = t->cnt.impact[0][0] + t->cnt.impact[0][1] + t->cnt.impact[1][0]
                   + t->cnt.impact[1][1];
    uint64_t con = t->cnt.contact[0] + t->cnt.contact[1];
    int episodes = !(imp == 0 && (con > 0 || s->params.impacts == SD_IMPACTS_OFF));
    for (int i = 0; i < DYN_NCOUNT_LINES; i++) {
        out[i].name = names[i][0];
        out[i].what = names[i][1];
    }
    for (int j = 0; j < 2; j++) {
        count_text(&nc->episode_startup[j], episodes, out[0].val[j], sizeof out[0].val[j]);
        count_text(&nc->episode_max[j], episodes, out[1].val[j], sizeof out[1].val[j]);
        count_text(&nc->periods_startup[j], 1, out[2].val[j], sizeof out[2].val[j]);
        count_text(&nc->periods_max[j], 1, out[3].val[j], sizeof out[3].val[j]);
        count_text(&nc->entries[j], 1, out[4].val[j], sizeof out[4].val[j]);
        if (nc->settled)
            snprintf(out[5].val[j], sizeof out[5].val[j], "-");
        else
            snprintf(out[5].val[j], sizeof out[5].val[j], "%.4g", nc->entry_rate[j]);
    }
}

void
dyn_counts_settle(struct session *s, const traj_ncounts *nc, char *buf, size_t n)
{
    if (nc->settled && nc->settled_m < 0)
        snprintf(buf, n, "entries: the pair stays in %s mesh from the start",
                 nc->settled_side == MODEL_BACK ? "back-side" : "drive-side");
    else if (nc->settled)
        snprintf(buf, n, "entries: the pair stays in %s contact from its entry in period %lld "
                 "(in contact without a gap for at least the last %d periods)",
                 nc->settled_side == MODEL_BACK ? "back-side" : "drive-side",
                 (long long)nc->settled_m, s->params.keep);
    else
        snprintf(buf, n, "entries: unsettled: the pair was not in contact without a gap over "
                 "the last %d whole periods; counts so far (%lld periods)", s->params.keep,
                 (long long)nc->m_to);
}

/* The named counts in an export header: "# count NAME drive back". */
static void
counts_header(struct session *s, struct table *tb)
{
    int64_t m_to = traj_periods(&s->tr);
    int64_t m_from = m_to - s->params.keep > 0 ? m_to - s->params.keep : 0;
    traj_ncounts nc;
    dyn_count_line cl[DYN_NCOUNT_LINES];
    char settle[200];
    dyn_counts(s, m_from, &nc, cl);
    dyn_counts_settle(s, &nc, settle, sizeof settle);
    table_header_line(tb, "%s; window: periods %lld..%lld%s; columns: drive back", dyn_counts_title,
                      (long long)nc.m_from, (long long)nc.m_to,
                      nc.complete ? "" : " (event log shorter than the window)");
    for (int i = 0; i < DYN_NCOUNT_LINES; i++)
        table_header_line(tb, "count %s %s %s", cl[i].name, cl[i].val[0], cl[i].val[1]);
    table_header_line(tb, "%s", settle);
    table_header_line(tb, "back side: impacts %llu, meshing %s (%llu entries into back-side "
                      "mesh)", (unsigned long long)nc.back_impacts,
                      nc.back_meshing ? "yes" : "no", (unsigned long long)nc.back_mesh_entries);
}

void
dyn_hist_periods(struct session *s, struct dyn_window *w)
{
    const traj *t = &s->tr;
    size_t nh = traj_hist_count(t);
    w->to = traj_periods(t);
    w->from = w->to + 1;
    if (nh < 2 || sess_model(s) != 0)
        return;
    /* The ring ends at the last period boundary and begins at one too
     * (it is trimmed by whole periods): count the periods between. */
    double span = traj_hist_at(t, nh - 1)->tau - traj_hist_at(t, 0)->tau;
    int64_t np = (int64_t)floor(span / s->mdl.T + 0.5);
    w->from = w->to - np + 1;
}

int
dyn_window_choose(struct session *s, int hist, int all, int64_t from, int64_t periods,
                  struct dyn_window *w, char *msg, size_t n)
{
    struct dyn_window have;
    int64_t m = traj_periods(&s->tr);
    if (hist)
        dyn_hist_periods(s, &have);
    else {
        have.from = 1;
        have.to = m;
    }
    if (all) {
        *w = have;
        return 0;
    }
    if (from > 0) {
        w->from = from;
        w->to = periods > 0 ? from + periods - 1 : have.to;
    } else {
        int64_t k = periods > 0 ? periods : s->params.keep;
        w->to = have.to;
        w->from = w->to - k + 1;
        if (w->from < have.from) {
            if (periods > 0 && hist)
                goto outside;
            w->from = have.from;
        }
        return 0;
    }
    if (w->from >= have.from && w->to <= have.to && w->from <= w->to)
        return 0;
outside:
    /* In the user's terms: a window past the start ("periods -849..150"
     * for --periods 1000) is the count asked; one past the end (--from
     * 1000 with 60 run: "periods 1000..60") is the period asked. */
    if (hist && from <= 0)
        snprintf(msg, n, "--periods %lld: the kept history holds %lld periods (%lld..%lld; "
                 "`set keep N` keeps more)", (long long)periods,
                 (long long)(have.to - have.from + 1), (long long)have.from, (long long)have.to);
    else if (w->from > have.to)
        snprintf(msg, n, "--from %lld: the %s ends at period %lld", (long long)from,
                 hist ? "kept history" : "trajectory", (long long)have.to);
    else if (hist)
        snprintf(msg, n, "periods %lld..%lld are not in the kept history, which holds periods "
                 "%lld..%lld (`set keep N` keeps more)", (long long)w->from, (long long)w->to,
                 (long long)have.from, (long long)have.to);
    else
        snprintf(msg, n, "periods %lld..%lld are not in the trajectory, which has periods "
                 "1..%lld", (long long)w->from, (long long)w->to, (long long)have.to);
    return -1;
}

/* With results in engineering units and a backlash (sess_units_eng), the
 * factors from tau, x-bar, x-bar' and a force P-bar to ms, um, m/s and N:
 * tau = w_n t, x = x-bar D_c, x' = x-bar' D_c w_n, F = P-bar k_av D_c
 * (MODEL.md 6.7); 1, else 0 (the factors NaN). */
int
dyn_eng_scales(const struct session *s, double sc[4])
{
    const mesh_tables *mt = &s->pipe.mesh;
    sc[0] = sc[1] = sc[2] = sc[3] = 1.0;
    if (!sess_units_eng(s) || s->params.backlash_mode != SD_BACKLASH_VALUE
        || !(mt->omega_n > 0.0) || !(mt->k_av > 0.0))
        return 0;
    const double Dc = op_length_m(&s->params, 1.0);
    sc[0] = 1e3 / mt->omega_n;
    sc[1] = Dc * 1e6;
    sc[2] = Dc * mt->omega_n;
    sc[3] = op_force_N(&s->params, mt, 1.0);
    return 1;
}

struct table *
dyn_table(struct session *s, const char *name)
{
    return dyn_table_window(s, name, NULL);
}

struct table *
dyn_table_window(struct session *s, const char *name, const struct dyn_window *win)
{
    const traj *t = &s->tr;
    if (!t->started)
        return NULL;
    char title[200], msg[200];
    struct dyn_window w;
    if (strcmp(name, "trajectory") == 0 || strcmp(name, "history") == 0) {
        if (win != NULL)
            w = *win;
        else if (dyn_window_choose(s, 1, 0, 0, 0, &w, msg, sizeof msg) != 0)
            dyn_hist_periods(s, &w);
        /* Samples from the start of period from to the end of period to. */
        double T = sess_model(s) == 0 ? s->mdl.T : 0.0;
        double lo = (double)(w.from - 1) * T, hi = (double)w.to * T, eps = 1e-9 * T;
        struct table *tb = table_new(name, "");
        static const struct table_coldef sample_cols[] = {
            {"tau", "", "%.6f"},
            {"x", "", "%.8g"},
            {"v", "", "%.8g"},
            {"force", "", "%.8g"},
            {"k", "", "%.6g"},
            {"mode", "", "%.0f"},
            {NULL, NULL, NULL}};
        table_cols(tb, sample_cols);
        double sc[4];
        const int eng = dyn_eng_scales(s, sc);
        if (eng) {
            static const struct table_coldef eng_cols[] = {
                {"t", "ms", "%.9g"},
                {"dte", "um", "%.8g"},
                {"vel", "m/s", "%.8g"},
                {"F", "N", "%.8g"},
                {NULL, NULL, NULL}};
            table_cols(tb, eng_cols);
        }
        table_tagcol(tb, "state");
        for (size_t i = 0; i < traj_hist_count(t); i++) {
            const integ_sample *sm = traj_hist_at(t, i);
            if (T > 0 && (sm->tau < lo - eps || sm->tau > hi + eps))
                continue;
            double v[] = {sm->tau, sm->x, sm->v, sm->P, sm->k, sm->mode, sm->tau * sc[0],
                          sm->x * sc[1], sm->v * sc[2], sm->P * sc[3]};
            table_row(tb, v, integ_mode_name(sm->mode));
        }
        snprintf(title, sizeof title, "trajectory: periods %lld..%lld (%zu samples)",
                 (long long)w.from, (long long)w.to, tb->nrows);
        free(tb->title);
        tb->title = xstrdup(title);
        return tb;
    }
    if (strcmp(name, "poincare") == 0) {
        if (win != NULL)
            w = *win;
        else
            dyn_window_choose(s, 0, 0, 0, 0, &w, msg, sizeof msg);
        struct table *tb = table_new(name, "");
        static const struct table_coldef poincare_cols[] = {
            {"m", "", "%.0f"},
            {"x", "", "%.10g"},
            {"v", "", "%.10g"},
            {NULL, NULL, NULL}};
        table_cols(tb, poincare_cols);
        double sc[4];
        if (dyn_eng_scales(s, sc)) {
            static const struct table_coldef eng_cols[] = {
                {"dte", "um", "%.10g"},
                {"vel", "m/s", "%.10g"},
                {NULL, NULL, NULL}};
            table_cols(tb, eng_cols);
        }
        table_tagcol(tb, "mode");
        const traj_point *pt = traj_points(t);
        for (size_t i = 0; i < traj_npoints(t); i++) {
            if (pt[i].m < w.from || pt[i].m > w.to)
                continue;
            double v[] = {(double)pt[i].m, pt[i].x, pt[i].v, pt[i].x * sc[1], pt[i].v * sc[2]};
            table_row(tb, v, integ_mode_name(pt[i].mode));
        }
        snprintf(title, sizeof title, "Poincare points at tau = m 2 pi/omega, periods "
                 "%lld..%lld (%zu of %zu points)", (long long)w.from, (long long)w.to,
                 tb->nrows, traj_npoints(t));
        free(tb->title);
        tb->title = xstrdup(title);
        return tb;
    }
    if (strcmp(name, "impacts") == 0 || strcmp(name, "events") == 0) {
        struct table *tb = table_new(name, "event log: boundary impacts, contacts, switching "
                                           "diagnostics (dimensionless)");
        static const struct table_coldef event_cols[] = {
            {"tau", "", "%.6f"},
            {"m", "", "%.0f"},
            {"phi", "", "%.5f"},
            {"zone", "", "%.0f"},
            {"side", "", "%.0f"},
            {"v_in", "", "%.6g"},
            {"f_peak", "", "%.6g"},
            {"duration", "", "%.6g"},
            {"v_out", "", "%.6g"},
            {NULL, NULL, NULL}};
        table_cols(tb, event_cols);
        table_tagcol(tb, "event");
        for (size_t i = 0; i < traj_nevents(t); i++) {
            const integ_event *e = traj_event_at(t, i);
            int episode = e->type == INTEG_EV_BOUNCE || e->type == INTEG_EV_CAPTURE;
            int sw = e->type == INTEG_EV_SWITCH;
            double v[] = {
                e->tau, (double)e->m, e->phi, e->zone, e->side,
                e->type == INTEG_EV_IMPACT || episode || sw ? e->v_in : NAN,
                episode ? e->f_peak : sw ? e->f_sw : NAN,
                episode ? e->dur : sw ? e->t_imp : NAN,
                e->type == INTEG_EV_BOUNCE ? e->v_out : NAN
            };
            char tag[48];
            snprintf(tag, sizeof tag, "%s %s %s", event_name(e->type),
                     e->side == MODEL_DRIVE ? "drive" : "back",
                     e->zone == PC_DOUBLE ? "double" : "single");
            table_row(tb, v, tag);
        }
        counts_header(s, tb);
        return tb;
    }
    return NULL;
}

struct table *
dyn_find_table(struct session *s, const char *name)
{
    return dyn_find_table_all(s, name, 0);
}

struct table *
dyn_find_table_all(struct session *s, const char *name, int all)
{
    /* Trajectory tables are built on demand from the current trajectory
     * (they can be large, and every run changes them). */
    struct dyn_window w;
    char msg[200];
    struct table *t = NULL;
    if (all && dyn_window_choose(s, strcmp(name, "poincare") != 0, 1, 0, 0, &w, msg,
                                 sizeof msg) == 0)
        t = dyn_table_window(s, name, &w);
    else
        t = dyn_table(s, name);
    if (t != NULL) {
        sess_keep_table(s, t);
        return t;
    }
    return sess_find_table(s, name);
}
