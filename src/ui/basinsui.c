/* basinsui.c - the session's basins of attraction: running, the heat map and
 * attractor list, the "basins" table, files and merging (see basinsui.h). */
#include <config.h>
#include "basinsui.h"
#include "mapui.h"
#include "sweepui.h"
#include "sweepui-int.h"
#include "progress.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/period.h"
#include "session.h"
#include "table.h"
#include "util.h"

static int
cell_label(const basins *b, int i, int j)
{
    return b->label[j * b->spec.nx + i];
}

/* "A P-1" of attractor k. */
static void
attr_tag(const basins *b, int k, char *buf, size_t n)
{
    char name[64];
    basins_attr_name(b, k, name, sizeof name);
    snprintf(buf, n, "%c %s", basins_symbol(b, k), name);
}

static void
print_attractors(struct session *s, const basins *b, int colour)
{
    FILE *o = s->out;
    long have = basins_count(b), total = (long)b->spec.nx * b->spec.nv;
    fprintf(o, "attractors (%ld of %ld cells):\n", have, total);
    for (int k = 0; k < b->nattr; k++) {
        const basins_attr *a = &b->attr[k];
        char name[64];
        basins_attr_name(b, k, name, sizeof name);
        fprintf(o, "  ");
        mapui_print_key(o, k, basins_symbol(b, k), colour);
        fprintf(o, " %-14s %.4f (%ld cell%s", name, have > 0 ? (double)a->cells / have : 0.0,
                a->cells, a->cells == 1 ? "" : "s");
        if (a->early > 0)
            fprintf(o, ", %ld early", a->early);
        fprintf(o, ")");
        if (!a->failed) {
            fprintf(o, "  x %.7g x' %.7g  from x0 %.6g v0 %.6g", a->px, a->pv,
                    basins_x(b, a->rep_i), basins_v(b, a->rep_j));
            if (a->have_lambda && isfinite(a->lambda))
                fprintf(o, "  lambda %.4g", a->lambda);
        }
        fprintf(o, "\n");
    }
    mapui_print_blank(o, have, total, b->mp.shard_n);
}

static double
heat_row(const void *b, int j)
{
    return basins_v(b, j);
}

static int
heat_cell(const void *b, int i, int j, char *sym)
{
    int k = cell_label(b, i, j);
    *sym = basins_symbol(b, k);
    return k;
}

static void
print_heatmap(struct session *s, const basins *b)
{
    int colour = mapui_colour(s);
    char desc[800];
    basins_describe(b, desc, sizeof desc);
    fprintf(s->out, "basins %s\nrows: v0, columns: x0\n", desc);
    struct mapui_grid g = {
        .nx = b->spec.nx, .ny = b->spec.nv, .ctx = b, .row_value = heat_row,
        .cell = heat_cell, .x_first = basins_x(b, 0), .x_last = basins_x(b, b->spec.nx - 1),
        .x_name = "x0"
    };
    mapui_print_grid(s->out, &g, colour);
    print_attractors(s, b, colour);
}

/* ===================== The "basins" table ===================== */

static struct table *
table_basins(const basins *b)
{
    char desc[800], title[900];
    basins_describe(b, desc, sizeof desc);
    snprintf(title, sizeof title, "basins %s", desc);
    struct table *t = table_new("basins", title);
    static const struct table_coldef columns[] = {
        {"x0", "", "%.10g"},
        {"v0", "", "%.10g"},
        {NULL, NULL, NULL}};
    table_cols(t, columns);
    static const char *const cols[] = {"code", "period", "class", "lambda", "early", "periods"};
    for (size_t c = 0; c < sizeof cols / sizeof cols[0]; c++)
        table_col(t, cols[c], "", "%.8g");
    table_tagcol(t, "attractor");
    for (int j = 0; j < b->spec.nv; j++)
        for (int i = 0; i < b->spec.nx; i++) {
            int k = cell_label(b, i, j);
            if (k < 0)
                continue;
            const sweep_point *p = basins_cell(b, i, j);
            double v[] = {
                basins_x(b, i), basins_v(b, j), k, p->period, p->cls,
                p->have_lambda ? p->lambda : NAN, basins_is_early(b, i, j), (double)p->settle
            };
            char tag[80];
            attr_tag(b, k, tag, sizeof tag);
            table_row(t, v, tag);
        }
    table_header_line(t, "code: the cell's attractor (A = 0, B = 1, ...; plot basins colours "
                      "by it); early 1: the cell stopped at the listed period count on "
                      "reaching a first-pass attractor");
    for (int k = 0; k < b->nattr; k++) {
        char tag[80];
        attr_tag(b, k, tag, sizeof tag);
        const basins_attr *a = &b->attr[k];
        if (a->failed)
            table_header_line(t, "%s: %ld cells", tag, a->cells);
        else
            table_header_line(t, "%s: %ld cells, Poincare point x %.10g x' %.10g, from x0 "
                              "%.10g v0 %.10g", tag, a->cells, a->px, a->pv,
                              basins_x(b, a->rep_i), basins_v(b, a->rep_j));
    }
    return t;
}

/* ===================== The session's grid ===================== */

static const struct sweepui_result basins_result;

static void
set_current(struct session *s, basins *b)
{
    struct sess_sweeps *w = &s->sweeps;
    if (w->basins != NULL)
        basins_free(w->basins);
    free(w->basins);
    w->basins = b;
    sess_keep_table(s, table_basins(b));
}

static int
no_basins(struct session *s, const char *what)
{
    return sweepui_no_result(s, &basins_result, what);
}

int
basinsui_run(struct session *s, const basins_spec *spec, const char *out)
{
    if (sweepui_ready(s) != 0)
        return -1;
    if (sweepui_mem_check(s, "basins", (double)spec->nx * (double)spec->nv, spec->transient,
                          spec->keep) != 0
        || sweepui_out_check(s, "basins", out) != 0)
        return -1;
    /* At most this: a cell ends early when its motion is settled. */
    double ncells = (double)spec->nx * (double)spec->nv;
    char desc[120];
    snprintf(desc, sizeof desc, "%.0f cells of at most %d periods", ncells,
             spec->transient + spec->keep);
    progress_estimate(s, "basins", desc, ncells * (spec->transient + spec->keep),
                      sweep_threads(s->jobs, (long)ncells));
    sd_err e;
    basins_spec sp = *spec;
    sp.tables = 1;            /* the session's models always read the contact tables */
    int rc;
    double dt;
    basins *b = sweepui_run_kind(s, &sd_study_basins, &sp, "cells", &rc, &dt, &e);
    if (b == NULL)
        return -1;
    set_current(s, b);
    long total = (long)b->spec.nx * b->spec.nv, have = basins_count(b);
    if (sweepui_run_status(s, &basins_result, rc, &e, have, total, b->computed) != 0)
        return -1;
    print_heatmap(s, b);
    fprintf(s->out, "computed %ld cell%s, reused %ld from the cache; %ld of the cells exited "
            "early", b->computed, b->computed == 1 ? "" : "s", b->reused, b->exited);
    if (s->interactive)
        fprintf(s->out, " (%d thread%s)", b->threads, b->threads == 1 ? "" : "s");
    fprintf(s->out, "\n");
    char *name = s->shard_n > 0 && out == NULL
                 ? xasprintf("basins-%08llx-%dof%d.basins", (unsigned long long)(b->key >> 32),
                             s->shard_i, s->shard_n)
                 : NULL;
    return sweepui_write_run(s, &sd_study_basins, b, out, name, have, total);
}

int
basinsui_summary(struct session *s)
{
    if (no_basins(s, "basins") != 0)
        return -1;
    print_heatmap(s, s->sweeps.basins);
    if (s->sweeps.basins->mp.shard_n > 0)
        fprintf(s->out, "shard %d/%d of the grid\n", s->sweeps.basins->mp.shard_i,
                s->sweeps.basins->mp.shard_n);
    return 0;
}

/* The next number of a 64-bit linear congruential generator (Knuth's
 * MMIX constants), as a double in [0, 1): reproducible on every platform. */
static double
lcg_next(unsigned long long *st)
{
    *st = *st * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(*st >> 11) * (1.0 / 9007199254740992.0);
}

int
basinsui_sample(struct session *s, long n, long seed)
{
    if (no_basins(s, "basins sample") != 0)
        return -1;
    basins *b = s->sweeps.basins;
    if (b->nattr == 0) {
        sess_error(s, "basins sample: the grid has no cells to compare with");
        return -1;
    }
    sweep_env env;
    if (sweepui_make_env(s, &b->mp.rows[0], &env, NULL) != 0)
        return -1;
    long *count = xcalloc((size_t)b->nattr + 1, sizeof *count);
    double *xs = xcalloc((size_t)n, sizeof *xs), *vs = xcalloc((size_t)n, sizeof *vs);
    int *lab = xcalloc((size_t)n, sizeof *lab);
    unsigned long long st = (unsigned long long)seed;
    double x0 = basins_x(b, 0), x1 = basins_x(b, b->spec.nx - 1);
    double v0 = basins_v(b, 0), v1 = basins_v(b, b->spec.nv - 1);
    for (long q = 0; q < n; q++) {
        xs[q] = x0 + (x1 - x0) * lcg_next(&st);
        vs[q] = v0 + (v1 - v0) * lcg_next(&st);
    }
    struct progress pr;
    progress_begin(s, &pr, "basins sample", "states");
    env.progress = &pr.pg;
    __atomic_store_n(&pr.pg.total, n, __ATOMIC_RELAXED);
    __atomic_store_n(&pr.pg.active, 1, __ATOMIC_RELAXED);
    sd_err e;
    int rc = basins_classify(b, &env, (int)n, xs, vs, lab, &e);
    __atomic_store_n(&pr.pg.active, 0, __ATOMIC_RELAXED);
    progress_end(&pr);
    free(xs);
    free(vs);
    if (rc != SD_OK) {
        free(lab);
        free(count);
        sess_error(s, "basins sample: %s", rc == SD_EINTR ? "interrupted" : e.msg);
        return -1;
    }
    for (long q = 0; q < n; q++)
        count[lab[q] >= 0 ? lab[q] : b->nattr]++;
    free(lab);
    long have = basins_count(b);
    fprintf(s->out, "basins sample: %ld random initial states over x0 %.6g..%.6g, v0 %.6g..%.6g "
            "(seed %ld)\n", n, x0, x1, v0, v1, seed);
    for (int k = 0; k < b->nattr; k++) {
        double f = have > 0 ? (double)b->attr[k].cells / have : 0.0;
        /* The standard deviation of the difference of the two fractions:
         * binomial for the sample, and the grid taken as a sample of its
         * cells (doc/MODEL.md 7.3). */
        double sd = sqrt(f * (1.0 - f) * (1.0 / (double)n + 1.0 / (double)have));
        char tag[80];
        attr_tag(b, k, tag, sizeof tag);
        fprintf(s->out, "  %-16s sample %.4f (%ld)  grid %.4f  (%.2f sd)\n", tag,
                (double)count[k] / (double)n, count[k], f,
                sd > 0.0 ? fabs((double)count[k] / (double)n - f) / sd : 0.0);
    }
    if (count[b->nattr] > 0)
        fprintf(s->out, "  %-16s sample %.4f (%ld)\n", "none of these",
                (double)count[b->nattr] / (double)n, count[b->nattr]);
    free(count);
    return 0;
}

/* ===================== Files ===================== */

static void *
current_basins(struct session *s)
{
    return s->sweeps.basins;
}

/* A grid loaded: the current one. */
static void
keep_basins(struct session *s, void *b)
{
    set_current(s, b);
    print_heatmap(s, b);
}

static const struct sweepui_result basins_result = {
    .kind = &sd_study_basins, .noun = "grid",
    .none = "no basins yet: run `basins x FROM TO NX v FROM TO NV` first",
    .current = current_basins, .keep = keep_basins
};

int
basinsui_load(struct session *s, const char *path)
{
    return sweepui_load_result(s, &basins_result, path);
}

int
basinsui_save(struct session *s, const char *path)
{
    return sweepui_save_result(s, &basins_result, path);
}

int
basinsui_compare(struct session *s, const char *path)
{
    return sweepui_compare_result(s, &basins_result, path);
}
