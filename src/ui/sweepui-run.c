/* sweepui-run.c - running the session's sweeps and their transitions:
 * the progress line, the summary, shards and the file a run writes (see
 * sweepui.h).  The top of the sweep commands' files: it uses the state
 * (sweepui.c), the tables (sweepui-table.c) and the files
 * (sweepui-file.c), and none of them uses it. */
#include <config.h>
#include "sweepui.h"
#include "sweepui-int.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "progress.h"
#include "session.h"
#include "util.h"

/* ===================== Running ===================== */

void *
sweepui_run_kind(struct session *s, const sd_study_kind *k, const void *spec, const char *unit,
                 int *rc, double *dt, sd_err *err)
{
    void *obj = xcalloc(1, k->size);
    if (k->init(obj, spec, &s->params, err) != SD_OK) {
        sess_error(s, "%s: %s", k->name, err->msg);
        free(obj);
        return NULL;
    }
    sweep_env env;
    struct progress pr;
    if (sweepui_make_env(s, k->row0(obj), &env, &pr.pg) != 0) {
        sweepui_free_kind(k, obj);
        return NULL;
    }
    env.shard_i = s->shard_i;
    env.shard_n = s->shard_n;
    progress_begin(s, &pr, k->name, unit);
    env.progress = &pr.pg;
    double t0 = progress_now();
    *rc = k->run(obj, &env, err);
    *dt = progress_now() - t0;
    progress_end(&pr);
    return obj;
}

static char *
shard_name(const sweep *sw, int i, int n)
{
    return xasprintf("sweep-%s-%08llx-%dof%d.sweep", sw->pd->name,
                     (unsigned long long)(sw->key >> 32), i, n);
}


static int
op_var(const param_desc *d)
{
    return d != NULL
           && (strcmp(d->name, "speed") == 0 || strcmp(d->name, "torque") == 0
               || strcmp(d->name, "power") == 0);
}

/* An operating variable swept in the paper's variables (d, and a map's
 * other axis d2, or NULL) reaches the model only through the friction law,
 * or not at all with friction off: say so, what stays as set (not a
 * parameter the study sweeps itself), and how the model follows. */
void
sweepui_op_note(struct session *s, const sd_params *base, const param_desc *d,
                const param_desc *d2)
{
    if (base->mapping == SD_MAP_OPERATING || !(op_var(d) || op_var(d2)))
        return;
    char what[40], held[80] = "";
    if (op_var(d) && op_var(d2))
        snprintf(what, sizeof what, "%s and %s", d->name, d2->name);
    else
        snprintf(what, sizeof what, "%s", op_var(d) ? d->name : d2->name);
    const param_desc *other = op_var(d) ? d2 : d;
    const int om = other == NULL || strcmp(other->name, "omega") != 0;
    const int fm = other == NULL || strcmp(other->name, "Fm") != 0;
    if (om && fm)
        snprintf(held, sizeof held, " (omega %.6g and Fm %.6g held)", base->omega, base->Fm);
    else if (om)
        snprintf(held, sizeof held, " (omega %.6g held)", base->omega);
    else if (fm)
        snprintf(held, sizeof held, " (Fm %.6g held)", base->Fm);
    if (base->friction == SD_OFF)
        fprintf(s->out, "note: under mapping dimensionless and friction off %s change%s nothing "
                "in the model%s; `set mapping operating` makes each point's omega and Fm "
                "follow %s (MODEL.md 6.7)\n", what, op_var(d) && op_var(d2) ? "" : "s", held,
                op_var(d) && op_var(d2) ? "them" : "it");
    else
        fprintf(s->out, "note: under mapping dimensionless %s reach%s the model only through "
                "the friction law%s; `set mapping operating` makes each point's omega and Fm "
                "follow %s (MODEL.md 6.7)\n", what, op_var(d) && op_var(d2) ? "" : "es", held,
                op_var(d) && op_var(d2) ? "them" : "it");
}

int
sweepui_run(struct session *s, const sweep_spec *spec, double refine, const char *out)
{
    if (sweepui_ready(s) != 0)
        return -1;
    double npts = (double)spec->n * (spec->dirs == SWEEP_BOTH && !sweep_start_indep(spec->start)
                                     ? 2.0 : 1.0);
    if (sweepui_mem_check(s, "sweep", npts, spec->transient, spec->keep) != 0
        || sweepui_out_check(s, "sweep", out) != 0)
        return -1;
    char desc[120];
    snprintf(desc, sizeof desc, "%.0f points of %d periods", npts, spec->transient + spec->keep);
    progress_estimate(s, "sweep", desc, npts * (spec->transient + spec->keep),
                      sweep_threads(s->jobs, (long)npts));
    sd_err e;
    sweep_spec sp = *spec;
    sp.tables = 1;            /* the session's models always read the contact tables */
    int rc;
    double dt;
    sweep *sw = sweepui_run_kind(s, &sd_study_sweep, &sp, "points", &rc, &dt, &e);
    if (sw == NULL)
        return -1;
    /* refine: > 0 a tolerance in the display unit, < 0 none, 0 the default. */
    sweepui_set_current(s, sw, refine > 0.0 ? refine * sweepui_unit(sw)
                    : refine < 0.0 ? 0.0 : sw->grid.h / 32.0);
    sweepui_keep_tables(s, sw);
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
    sweepui_print_summary(s, sw);
    fprintf(s->out, "computed %ld point%s, reused %ld from the cache", sw->computed,
            sw->computed == 1 ? "" : "s", sw->reused);
    if (sw->lyap_added > 0)
        fprintf(s->out, ", exponents added at %ld", sw->lyap_added);
    if (s->interactive)
        fprintf(s->out, " (%d thread%s, %.3g s)", sw->threads, sw->threads == 1 ? "" : "s", dt);
    fprintf(s->out, "\n");
    sweepui_op_note(s, &sw->base, sw->pd, NULL);
    if (s->shard_n > 0) {
        char *name = out != NULL ? xstrdup(out) : shard_name(sw, s->shard_i, s->shard_n);
        int have = 0;
        for (int d = 0; d < sw->ndir; d++)
            have += sweep_count(sw, d, SWEEP_PT_OK) + sweep_count(sw, d, SWEEP_PT_FAILED);
        int w = sweepui_write_file(s, sw, name);
        if (w == 0)
            fprintf(s->out, "shard %d/%d: %d of %d points, written to %s\n", s->shard_i,
                    s->shard_n, have, total, name);
        free(name);
        return w;
    }
    if (out != NULL)
        return sweepui_write_file(s, sw, out);
    return 0;
}

int
sweepui_summary(struct session *s)
{
    if (s->sweeps.cur == NULL) {
        sess_error(s, "sweep: no sweep yet: run `sweep PARAM FROM TO N` first");
        return -1;
    }
    sweepui_print_summary(s, s->sweeps.cur);
    if (s->sweeps.cur->shard_n > 0)
        fprintf(s->out, "shard %d/%d of the sweep\n", s->sweeps.cur->shard_i, s->sweeps.cur->shard_n);
    return 0;
}


/* ===================== Transitions ===================== */

int
sweepui_transitions(struct session *s, double tol, const sweep_transition **list, size_t *n)
{
    struct sess_sweeps *w = &s->sweeps;
    sweep *sw = w->cur;
    if (sw == NULL) {
        sess_error(s, "sweep transitions: no sweep yet: run `sweep PARAM FROM TO N` first");
        return -1;
    }
    double t = tol >= 0.0 ? tol * sweepui_unit(sw) : w->refine;
    /* The midpoints go into the cache (bounded on its own); the points
     * computed at a time hold their logs as a sweep's do. */
    if ((w->tr == NULL || w->tr_tol != t)
        && sweepui_mem_check(s, "sweep transitions", (double)sw->spec.n, sw->spec.transient,
                             sw->spec.keep) != 0)
        return -1;
    if (w->tr == NULL || w->tr_tol != t) {
        sweep_env env;
        struct progress pr;
        sd_err e;
        if (sweepui_make_env(s, sw, &env, &pr.pg) != 0)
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
        free(w->tr);
        w->tr = tr;
        w->ntr = nt;
        w->tr_tol = t;
        sess_keep_table(s, sweepui_table_transitions(sw, tr, nt, t));
    }
    *list = w->tr;
    *n = w->ntr;
    return 0;
}
