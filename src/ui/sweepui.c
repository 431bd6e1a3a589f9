/* sweepui.c - the session's sweeps, tables, progress, files and the merge
 * mode (see sweepui.h). */
#include <config.h>
#include "sweepui.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "core/period.h"
#include "core/pipeline.h"
#include "core/reading.h"
#include "session.h"
#include "table.h"
#include "tplot.h"
#include "util.h"
#include "view.h"

/* The sweeps of the session.  Kept here rather than in struct session
 * (shared with the other commands) and released by an atexit handler, so
 * that a run under LeakSanitizer ends with nothing allocated. */
static struct sweepui_state {
    sweep *cur;               /* the current sweep, owned (NULL: none yet) */
    double refine;            /* its bisection tolerance, storage unit */
    sweep_cache *cache;       /* points of every sweep run or loaded, owned */
    sweep_transition *tr;     /* transitions of cur, owned (NULL: not located) */
    size_t ntr;               /* their number */
    double tr_tol;            /* tolerance they were located with, storage unit */
    sd_pipeline pipe;         /* tables of a sweep whose base is not the session's */
    int ready;                /* 1 after the first use (cache allocated, atexit set) */
} ui;

static double *pane_x, *pane_y;  /* the view's sweep pane buffers, owned */
static size_t pane_cap;

static void
sweepui_cleanup(void)
{
    if (ui.cur != NULL)
        sweep_free(ui.cur);
    free(ui.cur);
    free(ui.tr);
    sweep_cache_free(ui.cache);
    pipe_free(&ui.pipe);
    memset(&ui, 0, sizeof ui);
    free(pane_x);
    free(pane_y);
    pane_x = pane_y = NULL;
    pane_cap = 0;
}

static void
ensure_ready(void)
{
    if (ui.ready)
        return;
    ui.cache = sweep_cache_alloc(0);
    if (ui.cache == NULL) {
        fprintf(stderr, "spurdyn: out of memory for the sweep cache\n");
        exit(1);
    }
    pipe_init(&ui.pipe);
    atexit(sweepui_cleanup);
    ui.ready = 1;
}

const sweep *
sweepui_current(void)
{
    return ui.cur;
}

double
sweepui_unit(const sweep *sw)
{
    double f = 1.0;
    if (sw->pd->dim != SD_DIM_NONE && params_unit_factor(sw->pd->dim, sw->pd->unit, &f) != 0)
        f = 1.0;
    return f;
}

/* Replace the current sweep (the transitions go with the old one). */
static void
set_current(sweep *sw, double refine)
{
    if (ui.cur != NULL)
        sweep_free(ui.cur);
    free(ui.cur);
    ui.cur = sw;
    ui.refine = refine;
    free(ui.tr);
    ui.tr = NULL;
    ui.ntr = 0;
    ui.tr_tol = -1.0;
}

static double
now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ===================== The environment of a sweep ===================== */

/* Geometry and tables for sw: the session's when they were built from the
 * same inputs, else tables built here for the sweep's own base (a sweep
 * loaded from a file of other parameters). */
static int
make_env(struct session *s, const sweep *sw, sweep_env *env, sweep_progress *pg)
{
    memset(env, 0, sizeof *env);
    env->threads = s->jobs;
    env->cache = ui.cache;
    env->cancel = &sd_interrupted;
    env->progress = pg;
    int same = 1;
    for (int i = 0; i < PIPE_NSTAGES; i++) {
        const pipe_stage *st = pipe_stage_get(&s->pipe, i);
        same &= st->held && st->key == pipe_key(&sw->base, i);
    }
    if (same) {
        env->geom = &s->pipe.geom;
        env->tables = &s->pipe.mesh;
        return 0;
    }
    sd_err e;
    if (pipe_update(&ui.pipe, &sw->base, &e) != SD_OK) {
        sess_error(s, "sweep: the sweep's gear pair: %s", e.msg);
        return -1;
    }
    env->geom = &ui.pipe.geom;
    env->tables = &ui.pipe.mesh;
    return 0;
}

/* ===================== Progress on stderr ===================== */

/* A thread that prints "points done, rate, time left" on stderr twice a
 * second while a long sweep runs at the prompt; it only reads counters. */
struct progress {
    sweep_progress pg;        /* counters the core updates */
    pthread_t th;             /* the printing thread */
    volatile int stop;        /* set to end it */
    int running;              /* 1 when the thread was started */
    int printed;              /* 1 when something was printed (to clear) */
    const char *what;         /* "sweep", "sweep transitions" */
    const char *unit;         /* what is counted: "points", "transitions" */
    double t0;                /* start time */
};

static void *
progress_main(void *arg)
{
    struct progress *p = arg;
    struct timespec tick = {0, 100 * 1000 * 1000};
    int n = 0;
    while (!p->stop) {
        nanosleep(&tick, NULL);
        if (p->stop || ++n % 5 != 0 || n < 10)
            continue;
        long done = __atomic_load_n(&p->pg.done, __ATOMIC_RELAXED);
        long total = __atomic_load_n(&p->pg.total, __ATOMIC_RELAXED);
        if (total <= 0)
            continue;
        double dt = now() - p->t0, rate = done / dt;
        char left[40] = "";
        if (done > 0)
            snprintf(left, sizeof left, ", %.0f s left", (double)(total - done) / rate);
        fprintf(stderr, "\r%s: %ld/%ld %s, %.1f %s/s%s   ", p->what, done, total, p->unit,
                rate, p->unit, left);
        fflush(stderr);
        p->printed = 1;
    }
    return NULL;
}

static void
progress_begin(struct session *s, struct progress *p, const char *what, const char *unit)
{
    memset(p, 0, sizeof *p);
    p->what = what;
    p->unit = unit;
    p->t0 = now();
    if (s->interactive && isatty(STDERR_FILENO))
        p->running = pthread_create(&p->th, NULL, progress_main, p) == 0;
}

static void
progress_end(struct progress *p)
{
    if (!p->running)
        return;
    p->stop = 1;
    pthread_join(p->th, NULL);
    if (p->printed) {
        fprintf(stderr, "\r%*s\r", 72, "");
        fflush(stderr);
    }
}

/* ===================== Words ===================== */

/* Display value of x. */
static double
disp(const sweep *sw, double x)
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
                                        disp(sw, sw->pts[0][i].value),
                                        disp(sw, sw->pts[0][j].value));
            else
                len += (size_t)snprintf(buf + len, n - len, "%s%.10g", len ? ", " : "",
                                        disp(sw, sw->pts[0][i].value));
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
                disp(sw, p->value), sw->dir[d] == SWEEP_UP ? 1 : -1, p->status, p->period,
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

/* "bifurcation": one row per Poincare point (what `plot bifurcation`
 * draws); the exponent on the first row of each point. */
static struct table *
table_bifurcation(const sweep *sw)
{
    struct table *t = sweep_table_new(sw, "bifurcation", "bifurcation diagram: ");
    table_col(t, sw->pd->name, unit_of(sw), "%.10g");
    table_col(t, "x", "", "%.10g");
    table_col(t, "v", "", "%.10g");
    table_col(t, "dir", "", "%.0f");
    table_col(t, "lambda", "", "%.6g");
    for (int d = 0; d < sw->ndir; d++)
        for (int i = 0; i < sw->spec.n; i++) {
            const sweep_point *p = &sw->pts[d][i];
            for (int k = 0; k < p->npc; k++) {
                double v[] = {disp(sw, p->value), p->x[k], p->v[k],
                              sw->dir[d] == SWEEP_UP ? 1 : -1,
                              k == 0 && p->have_lambda ? p->lambda : NAN};
                table_row(t, v, NULL);
            }
        }
    return t;
}

/* The sweep pane of `view`: the Poincare x of the kept bifurcation table
 * against the swept parameter, copied into buffers that live until the
 * next draw. */
static int
view_pane(struct session *s, view_sweep *out)
{
    const sweep *sw = sweepui_current();
    struct table *t = sw != NULL ? sess_find_table(s, "bifurcation") : NULL;
    if (t == NULL || t->nrows == 0)
        return 0;
    if (t->nrows > pane_cap) {
        pane_cap = t->nrows;
        pane_x = xrealloc(pane_x, pane_cap * sizeof *pane_x);
        pane_y = xrealloc(pane_y, pane_cap * sizeof *pane_y);
    }
    for (size_t r = 0; r < t->nrows; r++) {
        pane_x[r] = t->v[r * (size_t)t->ncols];
        pane_y[r] = t->v[r * (size_t)t->ncols + 1];
    }
    out->x = pane_x;
    out->y = pane_y;
    out->n = t->nrows;
    out->style = TPLOT_DENSITY;
    snprintf(out->title, sizeof out->title, "Sweep: Poincare x over %s %g..%g",
             sw->pd->name, t->v[0], t->v[(t->nrows - 1) * (size_t)t->ncols]);
    return 1;
}

static void
keep_tables(struct session *s, const sweep *sw)
{
    view_set_sweep_source(view_pane);
    sess_keep_table(s, table_sweep(sw));
    sess_keep_table(s, table_bifurcation(sw));
}

int
sweepui_table(struct session *s)
{
    const sweep *sw = ui.cur;
    if (sw == NULL) {
        sess_error(s, "sweep table: no sweep yet: run `sweep PARAM FROM TO N` first");
        return -1;
    }
    struct table *t = sweep_table_new(sw, "sweep-view", "sweep ");
    table_col(t, sw->pd->name, unit_of(sw), "%.10g");
    table_col(t, "lambda", "", "%.4g");
    table_col(t, "x_min", "", "%.6g");
    table_col(t, "x_max", "", "%.6g");
    table_col(t, "imp_d/T", "", "%.4g");
    table_col(t, "imp_k/T", "", "%.4g");
    table_col(t, "run_d", "", "%.4g");
    table_col(t, "pmax", "", "%.5g");
    table_tagcol(t, sw->ndir > 1 ? "dir  motion  contact  region  [back]  [differs]"
                                 : "motion  contact  region  [back]");
    for (int d = 0; d < sw->ndir; d++)
        for (int i = 0; i < sw->spec.n; i++) {
            const sweep_point *p = &sw->pts[d][i];
            if (p->status == SWEEP_PT_MISSING)
                continue;
            double xmin, xmax, vmin, vmax;
            xv_range(p, &xmin, &xmax, &vmin, &vmax);
            double v[] = {disp(sw, p->value), p->have_lambda ? p->lambda : NAN, xmin, xmax,
                          p->per_period[0], p->per_period[1],
                          p->run_mean[0] > 0 ? p->run_mean[0] : NAN, p->pmax};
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
    table_print(s->out, t);
    table_free(t);
    return 0;
}

/* ===================== Running ===================== */

static void
print_summary(struct session *s, const sweep *sw)
{
    char desc[400], line[2000];
    sweep_describe(sw, desc, sizeof desc);
    fprintf(s->out, "sweep %s\n", desc);
    if (sw->spec.start == SWEEP_START_FIXED && sw->spec.dirs != SWEEP_UP)
        fprintf(s->out, "start fixed: every point starts from rest, so up and down are the "
                "same points (computed once)\n");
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

static char *
shard_name(const sweep *sw, int i, int n)
{
    return xasprintf("sweep-%s-%08llx-%dof%d.sweep", sw->pd->name,
                     (unsigned long long)(sw->key >> 32), i, n);
}

static int
write_file(struct session *s, const sweep *sw, const char *path)
{
    afile a;
    char msg[400];
    sd_err e;
    if (afile_open(&a, path, msg, sizeof msg) != 0) {
        sess_error(s, "sweep: %s", msg);
        return -1;
    }
    if (sweep_write(a.f, sw, &e) != SD_OK) {
        afile_abort(&a);
        sess_error(s, "sweep: %s: %s", path, e.msg);
        return -1;
    }
    if (afile_commit(&a, msg, sizeof msg) != 0) {
        sess_error(s, "sweep: %s", msg);
        return -1;
    }
    return 0;
}

int
sweepui_run(struct session *s, const sweep_spec *spec, double refine, const char *out)
{
    ensure_ready();
    sweep *sw = xcalloc(1, sizeof *sw);
    sd_err e;
    sweep_spec sp = *spec;
    sp.tables = 1;            /* the session's models always read the contact tables */
    if (sweep_init(sw, &sp, &s->params, &e) != SD_OK) {
        sess_error(s, "%s", e.msg);
        free(sw);
        return -1;
    }
    sweep_env env;
    struct progress pr;
    if (make_env(s, sw, &env, &pr.pg) != 0) {
        sweep_free(sw);
        free(sw);
        return -1;
    }
    env.shard_i = s->shard_i;
    env.shard_n = s->shard_n;
    progress_begin(s, &pr, "sweep", "points");
    env.progress = &pr.pg;
    double t0 = now();
    int rc = sweep_run(sw, &env, &e);
    double dt = now() - t0;
    progress_end(&pr);
    /* refine: > 0 a tolerance in the display unit, < 0 none, 0 the default. */
    set_current(sw, refine > 0.0 ? refine * sweepui_unit(sw)
                    : refine < 0.0 ? 0.0 : sw->grid.h / 32.0);
    keep_tables(s, sw);
    int total = sw->spec.n * sw->ndir;
    if (rc == SD_EINTR) {
        int have = 0;
        for (int d = 0; d < sw->ndir; d++)
            have += sweep_count(sw, d, SWEEP_PT_OK) + sweep_count(sw, d, SWEEP_PT_FAILED);
        sess_error(s, "sweep: interrupted: kept %d of %d points, %ld of them computed now "
                   "(cached: the same sweep again computes only the rest)", have, total,
                   sw->computed);
        return -1;
    }
    if (rc != SD_OK) {
        sess_error(s, "sweep: %s", e.msg);
        return -1;
    }
    print_summary(s, sw);
    fprintf(s->out, "computed %ld point%s, reused %ld from the cache", sw->computed,
            sw->computed == 1 ? "" : "s", sw->reused);
    if (sw->lyap_added > 0)
        fprintf(s->out, ", exponents added at %ld", sw->lyap_added);
    if (s->interactive)
        fprintf(s->out, " (%d thread%s, %.3g s)", sw->threads, sw->threads == 1 ? "" : "s", dt);
    fprintf(s->out, "\n");
    if (s->shard_n > 0) {
        char *name = out != NULL ? xstrdup(out) : shard_name(sw, s->shard_i, s->shard_n);
        int have = 0;
        for (int d = 0; d < sw->ndir; d++)
            have += sweep_count(sw, d, SWEEP_PT_OK) + sweep_count(sw, d, SWEEP_PT_FAILED);
        int w = write_file(s, sw, name);
        if (w == 0)
            fprintf(s->out, "shard %d/%d: %d of %d points, written to %s\n", s->shard_i,
                    s->shard_n, have, total, name);
        free(name);
        return w;
    }
    if (out != NULL)
        return write_file(s, sw, out);
    return 0;
}

int
sweepui_summary(struct session *s)
{
    if (ui.cur == NULL) {
        sess_error(s, "sweep: no sweep yet: run `sweep PARAM FROM TO N` first");
        return -1;
    }
    print_summary(s, ui.cur);
    if (ui.cur->shard_n > 0)
        fprintf(s->out, "shard %d/%d of the sweep\n", ui.cur->shard_i, ui.cur->shard_n);
    return 0;
}

/* ===================== Transitions ===================== */

static struct table *
table_transitions(const sweep *sw, const sweep_transition *tr, size_t n, double tol)
{
    char desc[400], title[600];
    sweep_describe(sw, desc, sizeof desc);
    snprintf(title, sizeof title, "transitions of %s (bisected to %.4g%s%s)", desc,
             disp(sw, tol), unit_of(sw)[0] ? " " : "", unit_of(sw));
    struct table *t = table_new("transitions", title);
    table_col(t, sw->pd->name, unit_of(sw), "%.10g");
    table_col(t, "half_width", unit_of(sw), "%.3g");
    table_col(t, "dir", "", "%.0f");
    table_col(t, "what", "", "%.0f");
    table_col(t, "refined", "", "%.0f");
    table_col(t, "midpoints", "", "%.0f");
    table_col(t, "chunk_start", "", "%.0f");
    table_tagcol(t, "change");
    for (size_t k = 0; k < n; k++) {
        char a[200], b[200], what[80], tag[600];
        sweepui_point_words(&tr[k].before, a, sizeof a);
        sweepui_point_words(&tr[k].after, b, sizeof b);
        sweep_change_name(tr[k].what, what, sizeof what);
        snprintf(tag, sizeof tag, "%s: %s -> %s%s", what, a, b,
                 tr[k].chunk_start ? " (a chunk starts from rest here)" : "");
        double v[] = {disp(sw, tr[k].value), disp(sw, 0.5 * (tr[k].hi - tr[k].lo)),
                      tr[k].dir == SWEEP_UP ? 1 : -1, tr[k].what, tr[k].refined,
                      tr[k].bisections, tr[k].chunk_start};
        table_row(t, v, tag);
    }
    return t;
}

int
sweepui_transitions(struct session *s, double tol, const sweep_transition **list, size_t *n)
{
    sweep *sw = ui.cur;
    if (sw == NULL) {
        sess_error(s, "sweep transitions: no sweep yet: run `sweep PARAM FROM TO N` first");
        return -1;
    }
    double t = tol >= 0.0 ? tol * sweepui_unit(sw) : ui.refine;
    if (ui.tr == NULL || ui.tr_tol != t) {
        sweep_env env;
        struct progress pr;
        sd_err e;
        if (make_env(s, sw, &env, &pr.pg) != 0)
            return -1;
        progress_begin(s, &pr, "sweep transitions", "transitions");
        env.progress = &pr.pg;
        sweep_transition *tr;
        size_t nt;
        int rc = sweep_transitions(sw, &env, t, &tr, &nt, &e);
        progress_end(&pr);
        if (rc != SD_OK) {
            free(tr);
            sess_error(s, "sweep transitions: %s",
                       rc == SD_EINTR ? "interrupted (the midpoints found are cached)" : e.msg);
            return -1;
        }
        free(ui.tr);
        ui.tr = tr;
        ui.ntr = nt;
        ui.tr_tol = t;
        sess_keep_table(s, table_transitions(sw, tr, nt, t));
    }
    *list = ui.tr;
    *n = ui.ntr;
    return 0;
}

/* ===================== Files ===================== */

static sweep *
read_file(const char *path, char *msg, size_t n)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        snprintf(msg, n, "cannot read %s: %s", path, strerror(errno));
        return NULL;
    }
    sweep *sw = xcalloc(1, sizeof *sw);
    sd_err e;
    int rc = sweep_read(f, sw, &e);
    fclose(f);
    if (rc != SD_OK) {
        snprintf(msg, n, "%s: %s", path, e.msg);
        free(sw);
        return NULL;
    }
    return sw;
}

int
sweepui_load(struct session *s, const char *path)
{
    ensure_ready();
    char msg[400];
    sweep *sw = read_file(path, msg, sizeof msg);
    if (sw == NULL) {
        sess_error(s, "sweep load: %s", msg);
        return -1;
    }
    sd_err e;
    if (sweep_cache_put_all(ui.cache, sw, &e) != SD_OK) {
        sweep_free(sw);
        free(sw);
        sess_error(s, "sweep load: %s", e.msg);
        return -1;
    }
    set_current(sw, sw->grid.h / 32.0);
    keep_tables(s, sw);
    int have = 0;
    for (int d = 0; d < sw->ndir; d++)
        have += sweep_count(sw, d, SWEEP_PT_OK) + sweep_count(sw, d, SWEEP_PT_FAILED);
    fprintf(s->out, "loaded %s: %d of %d points%s\n", path, have, sw->spec.n * sw->ndir,
            sw->shard_n > 0 ? " (a shard)" : "");
    print_summary(s, sw);
    return 0;
}

int
sweepui_save(struct session *s, const char *path)
{
    if (ui.cur == NULL) {
        sess_error(s, "sweep save: no sweep yet: run `sweep PARAM FROM TO N` first");
        return -1;
    }
    return write_file(s, ui.cur, path);
}

int
sweepui_compare(struct session *s, const char *path)
{
    if (ui.cur == NULL) {
        sess_error(s, "sweep compare: no sweep yet: run or load one first");
        return -1;
    }
    char msg[400];
    sweep *other = read_file(path, msg, sizeof msg);
    if (other == NULL) {
        sess_error(s, "sweep compare: %s", msg);
        return -1;
    }
    int nd, nm, rc = 0;
    if (other->key != ui.cur->key) {
        char a[400], b[400];
        sweep_describe(ui.cur, a, sizeof a);
        sweep_describe(other, b, sizeof b);
        sess_error(s, "sweep compare: %s is another sweep: %s%s (the current one: %s)", path, b,
                   strcmp(a, b) == 0 ? ", with other parameters" : "", a);
        rc = -1;
    } else if (sweep_equal(ui.cur, other, &nd, &nm)) {
        int have = 0;
        for (int d = 0; d < other->ndir; d++)
            have += sweep_count(other, d, SWEEP_PT_OK) + sweep_count(other, d, SWEEP_PT_FAILED);
        fprintf(s->out, "sweep compare: %s is identical to the current sweep, bit for bit "
                "(%d points)\n", path, have);
    } else {
        sess_error(s, "sweep compare: %s differs from the current sweep at %d point%s (%d in "
                   "the motion type)", path, nd, nd == 1 ? "" : "s", nm);
        rc = -1;
    }
    sweep_free(other);
    free(other);
    return rc;
}

int
sweepui_cache(struct session *s, int clear)
{
    ensure_ready();
    size_t np, nb;
    unsigned long hits, misses;
    if (clear) {
        sweep_cache_clear(ui.cache);
        fprintf(s->out, "sweep cache cleared\n");
        return 0;
    }
    sweep_cache_stats(ui.cache, &np, &nb, &hits, &misses);
    fprintf(s->out, "sweep cache: %zu points, %.3g MB; lookups: %lu hits, %lu misses\n", np,
            (double)nb / 1048576.0, hits, misses);
    return 0;
}

/* ===================== spurdyn merge ===================== */

static void
merge_usage(FILE *f)
{
    fprintf(f, "Usage: spurdyn merge [-o FILE] SHARD...\n"
               "Join the shard files of one sweep (written by `spurdyn --shard I/N`) into\n"
               "one sweep file, which `sweep load FILE` reads.  Shards of different sweeps,\n"
               "a repeated shard or a missing one are refused.\n"
               "\n"
               "  -o, --output=FILE    write the merged sweep to FILE (default: stdout)\n"
               "  -h, --help           display this help and exit\n"
               "\n"
               "Exit status: 0 merged, 1 refused or an I/O error, 2 bad usage.\n");
}

int
sweepui_merge_main(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"output", required_argument, NULL, 'o'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}
    };
    const char *out = NULL;
    int c;
    optind = 1;
    while ((c = getopt_long(argc, argv, "o:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'o': out = optarg; break;
        case 'h': merge_usage(stdout); return 0;
        default:
            fprintf(stderr, "Try 'spurdyn merge --help' for more information.\n");
            return 2;
        }
    }
    int n = argc - optind;
    if (n < 1) {
        fprintf(stderr, "spurdyn merge: no shard files given\n"
                        "Try 'spurdyn merge --help' for more information.\n");
        return 2;
    }
    sweep **parts = xcalloc((size_t)n, sizeof *parts);
    int status = 0;
    char msg[600];
    for (int k = 0; k < n && status == 0; k++) {
        parts[k] = read_file(argv[optind + k], msg, sizeof msg);
        if (parts[k] == NULL) {
            fprintf(stderr, "spurdyn merge: %s\n", msg);
            status = 1;
        }
    }
    sweep merged;
    sd_err e;
    if (status == 0 && sweep_merge(&merged, (const sweep *const *)parts, (size_t)n, &e) != SD_OK) {
        size_t k = 0;
        fprintf(stderr, "spurdyn merge: refused: %s", e.msg);
        if (sscanf(e.msg, "file %zu", &k) == 1 && k >= 1 && k <= (size_t)n)
            fprintf(stderr, " (file %zu is %s)", k, argv[optind + (int)k - 1]);
        fprintf(stderr, "\n");
        status = 1;
    } else if (status == 0) {
        if (out != NULL) {
            afile a;
            if (afile_open(&a, out, msg, sizeof msg) != 0) {
                fprintf(stderr, "spurdyn merge: %s\n", msg);
                status = 1;
            } else if (sweep_write(a.f, &merged, &e) != SD_OK) {
                afile_abort(&a);
                fprintf(stderr, "spurdyn merge: %s: %s\n", out, e.msg);
                status = 1;
            } else if (afile_commit(&a, msg, sizeof msg) != 0) {
                fprintf(stderr, "spurdyn merge: %s\n", msg);
                status = 1;
            }
        } else if (sweep_write(stdout, &merged, &e) != SD_OK || fflush(stdout) != 0) {
            fprintf(stderr, "spurdyn merge: standard output: %s\n", e.msg);
            status = 1;
        }
        sweep_free(&merged);
    }
    for (int k = 0; k < n; k++)
        if (parts[k] != NULL) {
            sweep_free(parts[k]);
            free(parts[k]);
        }
    free(parts);
    return status;
}
