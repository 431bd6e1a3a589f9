/* mapui.c - the session's two-parameter maps: running, the heat map, the
 * "map" table, files and merging (see mapui.h). */
#include <config.h>
#include "mapui.h"
#include "progress.h"
#include "sweepui.h"
#include "sweepui-int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "contui.h"
#include "core/operating.h"
#include "core/period.h"
#include "session.h"
#include "table.h"
#include "util.h"

#define MAPUI_MAX_CLASSES 160 /* more than the classes of any view */
#define MAPUI_FORCE_BINS 8

static const char *const show_names[MAPUI_NSHOW] = {
    "motion", "lyap", "impacts", "force", "contacts", "kv", "dte"
};

const char *
mapui_show_name(int show)
{
    return show >= 0 && show < MAPUI_NSHOW ? show_names[show] : "?";
}

int
mapui_show_parse(const char *word)
{
    for (int k = 0; k < MAPUI_NSHOW; k++)
        if (strcmp(word, show_names[k]) == 0)
            return k;
    return -1;
}

/* ===================== Classes ===================== */

struct mclass {
    long key;                 /* sort key (the order of the legend) */
    char sym;                 /* symbol in the heat map */
    char label[64];           /* what it is */
    long count;               /* cells */
};

struct mclasses {
    int show;                 /* MAPUI_SHOW_* */
    struct mclass c[MAPUI_MAX_CLASSES];
    int n;
    double fmin, fmax;        /* force (or kv): the range binned */
    const double *val;        /* kv, dte: each cell's value, row after row (NaN: none) */
};

#define KEY_FAILED 1000000L

/* The class of cell p (key, symbol, label); 0, or -1 for a missing cell. */
static int
cell_class(const struct mclasses *mc, const map *mp, int i, int j, struct mclass *out)
{
    const sweep_point *p = map_cell(mp, i, j);
    memset(out, 0, sizeof *out);
    if (p->status == SWEEP_PT_MISSING)
        return -1;
    if (p->status == SWEEP_PT_FAILED) {
        out->key = KEY_FAILED;
        out->sym = 'X';
        snprintf(out->label, sizeof out->label, "failed");
        return 0;
    }
    switch (mc->show) {
    case MAPUI_SHOW_MOTION:
        sweep_motion_name(p, out->label, sizeof out->label);
        if (p->period > 0) {
            out->key = p->period;
            out->sym = p->period <= 9 ? (char)('0' + p->period)
                       : p->period <= 35 ? (char)('a' + p->period - 10) : '&';
        } else {
            static const char syms[] = "UUQCV";   /* by PERIOD_* */
            int c = p->cls >= 0 && p->cls <= PERIOD_CONVERGING ? p->cls : PERIOD_NONE;
            out->key = 100 + (c == PERIOD_NONE ? 9 : c);
            out->sym = syms[c];
        }
        break;
    case MAPUI_SHOW_LYAP: {
        double tol = mp->rows[j].base.lyap_tol;
        if (!p->have_lambda || !isfinite(p->lambda)) {
            out->key = 3;
            out->sym = '?';
            snprintf(out->label, sizeof out->label, "no exponent (periodic; --lyap computes it)");
        } else if (p->lambda > tol) {
            out->key = 2;
            out->sym = '+';
            snprintf(out->label, sizeof out->label, "lambda > %g", tol);
        } else if (p->lambda >= -tol) {
            out->key = 1;
            out->sym = '0';
            snprintf(out->label, sizeof out->label, "|lambda| <= %g", tol);
        } else {
            out->key = 0;
            out->sym = '-';
            snprintf(out->label, sizeof out->label, "lambda < -%g", tol);
        }
        break;
    }
    case MAPUI_SHOW_IMPACTS: {
        static const char *const words[4] = {"no impacts", "drive-side impacts",
                                             "back-side impacts", "impacts on both sides"};
        int d = p->impacts[0][0] + p->impacts[0][1] > 0;
        int k = p->impacts[1][0] + p->impacts[1][1] > 0;
        out->key = d + 2 * k;
        out->sym = "-dkb"[out->key];
        snprintf(out->label, sizeof out->label, "%s", words[out->key]);
        break;
    }
    case MAPUI_SHOW_FORCE:
    case MAPUI_SHOW_KV:
    case MAPUI_SHOW_DTE: {
        const int eng = mc->show != MAPUI_SHOW_FORCE;
        const double f = eng ? mc->val[(size_t)j * (size_t)mp->spec.row.n + (size_t)i] : p->pmax;
        const char *what = mc->show == MAPUI_SHOW_KV ? "K_v" : eng ? "DTE (um)" : "peak force";
        if (!isfinite(f)) {
            out->key = MAPUI_FORCE_BINS;
            out->sym = '?';
            snprintf(out->label, sizeof out->label, "no %s (the cell does not resolve)", what);
            break;
        }
        double w = (mc->fmax - mc->fmin) / MAPUI_FORCE_BINS;
        int b = w > 0.0 ? (int)floor((f - mc->fmin) / w) : 0;
        if (b >= MAPUI_FORCE_BINS)
            b = MAPUI_FORCE_BINS - 1;
        if (b < 0)
            b = 0;
        out->key = b;
        out->sym = (char)('0' + b);
        if (w > 0.0)
            snprintf(out->label, sizeof out->label, "%s %.4g..%.4g", what,
                     mc->fmin + b * w, mc->fmin + (b + 1) * w);
        else
            snprintf(out->label, sizeof out->label, "%s %.4g", what, mc->fmin);
        break;
    }
    default: /* contacts */
        out->key = (long)p->modes;
        out->sym = '?';       /* assigned in the legend's order */
        sweep_modes_name(p->modes, out->label, sizeof out->label);
        break;
    }
    return 0;
}

static int
class_cmp(const void *a, const void *b)
{
    const struct mclass *x = a, *y = b;
    return (x->key > y->key) - (x->key < y->key);
}

/* The classes present in mp for show, counted and in legend order. */
static void
classes_make(const map *mp, int show, const double *val, struct mclasses *mc)
{
    memset(mc, 0, sizeof *mc);
    mc->show = show;
    mc->val = val;
    mc->fmin = HUGE_VAL;
    mc->fmax = -HUGE_VAL;
    for (int j = 0; j < mp->nrows; j++)
        for (int i = 0; i < mp->spec.row.n; i++) {
            const sweep_point *p = map_cell(mp, i, j);
            double f = val != NULL ? val[(size_t)j * (size_t)mp->spec.row.n + (size_t)i]
                                   : p->pmax;
            if (p->status == SWEEP_PT_OK && isfinite(f)) {
                mc->fmin = fmin(mc->fmin, f);
                mc->fmax = fmax(mc->fmax, f);
            }
        }
    for (int j = 0; j < mp->nrows; j++)
        for (int i = 0; i < mp->spec.row.n; i++) {
            struct mclass c;
            if (cell_class(mc, mp, i, j, &c) != 0)
                continue;
            int k = 0;
            while (k < mc->n && mc->c[k].key != c.key)
                k++;
            if (k == mc->n) {
                if (mc->n == MAPUI_MAX_CLASSES)
                    continue;
                mc->c[mc->n++] = c;
            }
            mc->c[k].count++;
        }
    qsort(mc->c, (size_t)mc->n, sizeof mc->c[0], class_cmp);
    if (show == MAPUI_SHOW_CONTACTS) {
        static const char syms[] = "ABCDEFGHIJKLMNOPQRSTUVWYZabcdefghijklmnopqrstuvwxyz";
        int k = 0;
        for (int q = 0; q < mc->n; q++)
            if (mc->c[q].key != KEY_FAILED) {
                mc->c[q].sym = k < (int)sizeof syms - 1 ? syms[k] : '&';
                k++;
            }
    }
}

/* Each cell's K_v = pmax/Fm with the cell's own resolved Fm (show kv), or
 * its dynamic transmission error peak to peak in um (show dte: the core
 * integrates the cell's orbit again, sweep_point_xstats), row after row
 * (MODEL.md 6.7), for a map with a backlash under mapping operating or
 * units engineering, of parameters that leave the geometry and the tables
 * as the map's base has them; NULL (err says why) otherwise.  Owned by
 * the caller. */
static double *
map_eng(struct session *s, const map *mp, int show, sd_err *err)
{
    const sweep *r0 = &mp->rows[0];
    const char *what = show == MAPUI_SHOW_KV ? "K_v" : "the DTE";
    if ((r0->base.mapping != SD_MAP_OPERATING && s->params.units != SD_UNITS_ENGINEERING)
        || r0->base.backlash_mode != SD_BACKLASH_VALUE) {
        sd_err_set(err, SD_EINVAL, "%s needs a map with a backlash under mapping operating or "
                   "units engineering", what);
        return NULL;
    }
    if (((mp->pd1->stages | mp->pd2->stages) & (SD_ST_GEOM | SD_ST_MESH)) != 0) {
        sd_err_set(err, SD_EINVAL, "%s of a map over a gear parameter is not drawn (k_av "
                   "changes from cell to cell)", what);
        return NULL;
    }
    sweep_env env;
    if (sweepui_make_env(s, r0, &env, NULL) != 0) {
        sd_err_set(err, SD_EINVAL, "the map's gear pair does not build");
        return NULL;
    }
    const int n1 = mp->spec.row.n;
    double *val = xmalloc((size_t)n1 * (size_t)mp->nrows * sizeof *val);
    sweep_xstats *xs = show == MAPUI_SHOW_DTE ? xmalloc((size_t)n1 * sizeof *xs) : NULL;
    for (int j = 0; j < mp->nrows; j++) {
        /* A row's points on the session's threads (a row is a sweep). */
        if (xs != NULL && sweep_points_xstats(&mp->rows[j], &env, xs) != SD_OK) {
            sd_err_set(err, SD_EINTR, "interrupted");
            free(xs);
            free(val);
            return NULL;
        }
        for (int i = 0; i < n1; i++) {
            const sweep_point *p = map_cell(mp, i, j);
            sd_params q = mp->rows[j].base;
            param_value pv = params_number(mp->pd1, p->value);
            params_store(&q, mp->pd1, &pv);
            sd_err e;
            double *out = &val[(size_t)j * (size_t)n1 + (size_t)i];
            *out = NAN;
            if (p->status != SWEEP_PT_OK || op_resolve(&q, env.geom, env.tables, &e) != SD_OK)
                continue;
            if (show == MAPUI_SHOW_KV)
                *out = op_kv(&q, p->pmax);
            else if (xs[i].periods > 0)
                *out = op_length_m(&q, xs[i].xmax - xs[i].xmin) * 1e6;
        }
    }
    free(xs);
    return val;
}

/* The legend index of cell p, or -1 (missing). */
static int
class_index(const struct mclasses *mc, const map *mp, int i, int j)
{
    struct mclass c;
    if (cell_class(mc, mp, i, j, &c) != 0)
        return -1;
    for (int k = 0; k < mc->n; k++)
        if (mc->c[k].key == c.key)
            return k;
    return -1;
}

/* ===================== The heat map ===================== */

/* Backgrounds (xterm 256 colours, light enough for black symbols), one per
 * legend entry in turn. */
static const int palette[] = {117, 215, 114, 210, 183, 180, 218, 250, 186, 123, 229, 153};
#define NPALETTE ((int)(sizeof palette / sizeof palette[0]))

int
mapui_colour(const struct session *s)
{
    const char *term = getenv("TERM");
    return !s->batch && isatty(fileno(s->out)) && getenv("NO_COLOR") == NULL && term != NULL
           && term[0] != '\0' && strcmp(term, "dumb") != 0;
}

void
mapui_print_key(FILE *o, int k, char sym, int colour)
{
    if (colour && k >= 0)
        fprintf(o, "\033[48;5;%dm\033[38;5;16m%c\033[0m", palette[k % NPALETTE], sym);
    else
        fputc(sym, o);
}

void
mapui_print_grid(FILE *o, const struct mapui_grid *g, int colour)
{
    /* A cell is its symbol after a blank (w 2) or the symbol alone (w 1,
     * wide maps). */
    int n1 = g->nx, w = n1 <= 60 ? 2 : 1;
    for (int j = g->ny - 1; j >= 0; j--) {
        fprintf(o, "%12.6g |", g->row_value(g->ctx, j));
        for (int i = 0; i < n1; i++) {
            char sym;
            int k = g->cell(g->ctx, i, j, &sym);
            if (w == 2)
                fputc(' ', o);
            mapui_print_key(o, k, sym, colour);
        }
        fprintf(o, "%s|\n", w == 2 ? " " : "");
    }
    fprintf(o, "%12s +", "");
    for (int i = 0; i < w * n1 + (w == 2); i++)
        fputc('-', o);
    fprintf(o, "+\n");
    /* The first and last column values under the first and last cells. */
    char a[32], b[32];
    snprintf(a, sizeof a, "%.6g", g->x_first);
    snprintf(b, sizeof b, "%.6g", g->x_last);
    int lead = w == 2 ? 1 : 0, span = w * n1 - lead - (int)strlen(a);
    if (span < (int)strlen(b) + 1)
        span = (int)strlen(b) + 1;
    fprintf(o, "%12s  %*s%s%*s  %s\n", "", lead, "", a, span, b, g->x_name);
}

void
mapui_print_blank(FILE *o, long have, long total, int shard_n)
{
    if (have < total)
        fprintf(o, "  (blank: not computed%s)\n", shard_n > 0 ? ", another shard's" : "");
}

static double
disp1(const map *mp, double x)
{
    return x / sweepui_unit(&mp->rows[0]);
}

static double
disp2(const map *mp, double x)
{
    return x / sweepui_unit(&mp->axis);
}

/* A map with its classes, for mapui_print_grid, and the cells the loci of
 * continue2 in its two parameters pass through (NULL: none). */
struct heat {
    const map *mp;
    const struct mclasses *mc;
    const unsigned char *mark;
};

/* The cells of mp the loci in its parameters pass through: each segment
 * between two points sampled finely and taken to the nearest cell.  The
 * loci drawn are listed in *nl; NULL when there are none. */
static unsigned char *
loci_marks(struct session *s, const map *mp, int *nl)
{
    const cont_locus *const *L;
    size_t n = contui_loci(s, &L);
    int nx = mp->spec.row.n, ny = mp->nrows;
    unsigned char *mark = NULL;
    *nl = 0;
    double x0 = map_value1(mp, 0), x1 = map_value1(mp, nx - 1);
    double y0 = map_value2(mp, 0), y1 = map_value2(mp, ny - 1);
    for (size_t i = 0; i < n; i++) {
        int swap = L[i]->pd1 == mp->pd2 && L[i]->pd2 == mp->pd1;
        if (!swap && !(L[i]->pd1 == mp->pd1 && L[i]->pd2 == mp->pd2))
            continue;
        if (mark == NULL)
            mark = xcalloc((size_t)nx * (size_t)ny, 1);
        (*nl)++;
        for (size_t k = 0; k + 1 < L[i]->n || (k == 0 && L[i]->n == 1); k++) {
            const cont_locus_pt *a = &L[i]->pt[k], *b = &L[i]->pt[k + 1 < L[i]->n ? k + 1 : k];
            for (int q = 0; q <= 64; q++) {
                double t = q / 64.0;
                double u = a->p1 + t * (b->p1 - a->p1), w = a->p2 + t * (b->p2 - a->p2);
                double px = swap ? w : u, py = swap ? u : w;
                double fi = x1 != x0 ? (px - x0) / (x1 - x0) * (nx - 1) : 0.0;
                double fj = y1 != y0 ? (py - y0) / (y1 - y0) * (ny - 1) : 0.0;
                long ii = lround(fi), jj = lround(fj);
                if (ii >= 0 && ii < nx && jj >= 0 && jj < ny && fabs(fi - ii) <= 0.5
                    && fabs(fj - jj) <= 0.5)
                    mark[(size_t)jj * (size_t)nx + (size_t)ii] = 1;
            }
        }
    }
    return mark;
}

static double
heat_row(const void *ctx, int j)
{
    const struct heat *h = ctx;
    return disp2(h->mp, map_value2(h->mp, j));
}

static int
heat_cell(const void *ctx, int i, int j, char *sym)
{
    const struct heat *h = ctx;
    int k = class_index(h->mc, h->mp, i, j);
    *sym = k >= 0 ? h->mc->c[k].sym : ' ';
    if (h->mark != NULL && h->mark[(size_t)j * (size_t)h->mp->spec.row.n + (size_t)i])
        *sym = '*';   /* a locus passes here; the class keeps its colour */
    return k;
}

/* The view to draw for show of the session's current map and, for kv and
 * dte, the cells' values into *val (borrowed: the session keeps them until
 * the map changes, so a view is integrated once); a map that has none is
 * drawn by motion, and err (NULL allowed) says why. */
static int
view_of(struct session *s, int show, double **val, sd_err *err)
{
    struct sess_sweeps *w = &s->sweeps;
    *val = NULL;
    if (show != MAPUI_SHOW_KV && show != MAPUI_SHOW_DTE)
        return show;
    if (w->map_val == NULL || w->map_val_show != show) {
        sd_err e;
        free(w->map_val);
        w->map_val = map_eng(s, w->map, show, err != NULL ? err : &e);
        w->map_val_show = show;
    }
    *val = w->map_val;
    return *val != NULL ? show : MAPUI_SHOW_MOTION;
}

static void
print_heatmap(struct session *s, const map *mp, int want)
{
    double *kv;
    const int show = view_of(s, want, &kv, NULL);
    struct mclasses *mc = xcalloc(1, sizeof *mc);
    classes_make(mp, show, kv, mc);
    int n1 = mp->spec.row.n, colour = mapui_colour(s);
    FILE *o = s->out;
    char desc[600];
    map_describe(mp, desc, sizeof desc);
    fprintf(o, "map %s\ncells show %s; rows: %s, columns: %s\n", desc, mapui_show_name(show),
            mp->pd2->name, mp->pd1->name);
    int nl;
    unsigned char *mark = loci_marks(s, mp, &nl);
    struct heat h = {mp, mc, mark};
    struct mapui_grid g = {
        .nx = n1, .ny = mp->nrows, .ctx = &h, .row_value = heat_row, .cell = heat_cell,
        .x_first = disp1(mp, map_value1(mp, 0)), .x_last = disp1(mp, map_value1(mp, n1 - 1)),
        .x_name = mp->pd1->name
    };
    mapui_print_grid(o, &g, colour);
    long have = 0;
    for (int k = 0; k < mc->n; k++)
        have += mc->c[k].count;
    fprintf(o, "legend (%ld of %d cells):\n", have, n1 * mp->nrows);
    for (int k = 0; k < mc->n; k++) {
        fprintf(o, "  ");
        mapui_print_key(o, k, mc->c[k].sym, colour);
        fprintf(o, " %s (%ld)\n", mc->c[k].label, mc->c[k].count);
    }
    mapui_print_blank(o, have, (long)n1 * mp->nrows, mp->shard_n);
    if (mark != NULL) {
        const cont_locus *const *L;
        size_t nloc = contui_loci(s, &L);
        for (size_t i = 0; i < nloc; i++)
            if ((L[i]->pd1 == mp->pd1 && L[i]->pd2 == mp->pd2)
                || (L[i]->pd1 == mp->pd2 && L[i]->pd2 == mp->pd1))
                fprintf(o, "  * locus %d: the %s of the P-%d (continue2; the cells it passes, "
                        "their class's colour kept)\n", L[i]->id, cont_event_name(L[i]->type),
                        L[i]->N);
    }
    free(mark);
    free(mc);
}

/* ===================== The "map" table ===================== */

static struct table *
table_map(struct session *s, const map *mp, int want)
{
    double *kv;
    const int show = view_of(s, want, &kv, NULL);
    struct mclasses *mc = xcalloc(1, sizeof *mc);
    classes_make(mp, show, kv, mc);
    char desc[600], title[700];
    map_describe(mp, desc, sizeof desc);
    snprintf(title, sizeof title, "map %s; cells show %s", desc, mapui_show_name(show));
    struct table *t = table_new("map", title);
    const sweep *r0 = &mp->rows[0];
    table_col(t, mp->pd1->name, r0->pd->dim != SD_DIM_NONE ? r0->pd->unit : "", "%.10g");
    table_col(t, mp->pd2->name, mp->pd2->dim != SD_DIM_NONE ? mp->pd2->unit : "", "%.10g");
    static const char *const cols[] = {
        "status", "period", "class", "lambda", "modes", "region", "imp_d", "imp_k",
        "per_period_d", "per_period_k", "contacts_d", "contacts_k", "pmax", "code"
    };
    for (size_t c = 0; c < sizeof cols / sizeof cols[0]; c++)
        table_col(t, cols[c], "", "%.8g");
    /* The kv and dte views add the value they bin. */
    if (kv != NULL)
        table_col(t, show == MAPUI_SHOW_KV ? "Kv" : "DTE_pp", show == MAPUI_SHOW_KV ? "" : "um",
                  "%.10g");
    table_tagcol(t, "cell");
    for (int j = 0; j < mp->nrows; j++)
        for (int i = 0; i < mp->spec.row.n; i++) {
            const sweep_point *p = map_cell(mp, i, j);
            int k = class_index(mc, mp, i, j);
            if (k < 0)
                continue;
            double v[] = {
                disp1(mp, p->value), disp2(mp, map_value2(mp, j)), p->status, p->period,
                p->cls, p->have_lambda ? p->lambda : NAN, p->modes, p->region,
                (double)(p->impacts[0][0] + p->impacts[0][1]),
                (double)(p->impacts[1][0] + p->impacts[1][1]), p->per_period[0],
                p->per_period[1], (double)p->contacts[0], (double)p->contacts[1], p->pmax, k,
                kv != NULL ? kv[(size_t)j * (size_t)mp->spec.row.n + (size_t)i] : NAN
            };
            table_row(t, v, mc->c[k].label);
        }
    table_header_line(t, "code: the legend index of the cell's %s class (plot map colours "
                      "by it)", mapui_show_name(show));
    free(mc);
    return t;
}

/* ===================== The session's map ===================== */

static const struct sweepui_result map_result;

static void
set_current(struct session *s, map *mp, int show)
{
    struct sess_sweeps *w = &s->sweeps;
    if (w->map != NULL)
        map_free(w->map);
    free(w->map);
    w->map = mp;
    w->map_show = show;
    free(w->map_val);          /* the kv or dte values were the old map's */
    w->map_val = NULL;
    double *val;
    sd_err e;
    if (view_of(s, show, &val, &e) != show)
        sess_warn(s, "map: cells show motion: %s", e.msg);
    sess_keep_table(s, table_map(s, mp, show));
}

static int
no_map(struct session *s, const char *what)
{
    return sweepui_no_result(s, &map_result, what);
}

int
mapui_run(struct session *s, const map_spec *spec, int show, const char *out)
{
    if (sweepui_ready(s) != 0)
        return -1;
    if (sweepui_mem_check(s, "map", (double)spec->row.n * (double)spec->n2, spec->row.transient,
                          spec->row.keep) != 0
        || sweepui_out_check(s, "map", out) != 0)
        return -1;
    double ncells = (double)spec->row.n * (double)spec->n2;
    int per = spec->row.transient + spec->row.keep;
    char desc[120];
    snprintf(desc, sizeof desc, "%.0f cells of %d periods", ncells, per);
    progress_estimate(s, "map", desc, ncells * per, sweep_threads(s->jobs, (long)ncells));
    sd_err e;
    map_spec sp = *spec;
    sp.row.tables = 1;        /* the session's models always read the contact tables */
    int rc;
    double dt;
    map *mp = sweepui_run_kind(s, &sd_study_map, &sp, "cells", &rc, &dt, &e);
    if (mp == NULL)
        return -1;
    set_current(s, mp, show);
    long total = (long)mp->spec.row.n * mp->nrows;
    long have = map_count(mp, SWEEP_PT_OK) + map_count(mp, SWEEP_PT_FAILED);
    if (sweepui_run_status(s, &map_result, rc, &e, have, total, mp->computed) != 0)
        return -1;
    print_heatmap(s, mp, show);
    fprintf(s->out, "computed %ld cell%s, reused %ld from the cache", mp->computed,
            mp->computed == 1 ? "" : "s", mp->reused);
    if (mp->lyap_added > 0)
        fprintf(s->out, ", exponents added at %ld", mp->lyap_added);
    if (s->interactive)
        fprintf(s->out, " (%d thread%s)", mp->threads, mp->threads == 1 ? "" : "s");
    fprintf(s->out, "\n");
    sweepui_op_note(s, &mp->rows[0].base, mp->pd1, mp->pd2);
    char *name = s->shard_n > 0 && out == NULL
                 ? xasprintf("map-%s-%s-%08llx-%dof%d.map", mp->pd1->name, mp->pd2->name,
                             (unsigned long long)(mp->key >> 32), s->shard_i, s->shard_n)
                 : NULL;
    return sweepui_write_run(s, &sd_study_map, mp, out, name, have, total);
}

int
mapui_summary(struct session *s)
{
    if (no_map(s, "map") != 0)
        return -1;
    print_heatmap(s, s->sweeps.map, s->sweeps.map_show);
    if (s->sweeps.map->shard_n > 0)
        fprintf(s->out, "shard %d/%d of the map\n", s->sweeps.map->shard_i,
                s->sweeps.map->shard_n);
    return 0;
}

int
mapui_show(struct session *s, int show)
{
    if (no_map(s, "map show") != 0)
        return -1;
    sd_err e;
    double *val;
    if (view_of(s, show, &val, &e) != show) {
        sess_error(s, "map show %s: %s", mapui_show_name(show), e.msg);
        return -1;
    }
    s->sweeps.map_show = show;
    sess_keep_table(s, table_map(s, s->sweeps.map, show));
    print_heatmap(s, s->sweeps.map, show);
    return 0;
}

/* ===================== Files ===================== */

static void *
current_map(struct session *s)
{
    return s->sweeps.map;
}

/* A map loaded: the current one, shown as the last was. */
static void
keep_map(struct session *s, void *mp)
{
    set_current(s, mp, s->sweeps.map_show);
    print_heatmap(s, mp, s->sweeps.map_show);
}

static const struct sweepui_result map_result = {
    .kind = &sd_study_map, .noun = "map",
    .none = "no map yet: run `map P1 FROM TO N1 P2 FROM TO N2` first",
    .current = current_map, .keep = keep_map
};

int
mapui_load(struct session *s, const char *path)
{
    return sweepui_load_result(s, &map_result, path);
}

int
mapui_save(struct session *s, const char *path)
{
    return sweepui_save_result(s, &map_result, path);
}

int
mapui_compare(struct session *s, const char *path)
{
    return sweepui_compare_result(s, &map_result, path);
}
