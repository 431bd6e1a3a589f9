/* contui-refine.c - `sweep transitions --refine orbit`: each transition of
 * the current sweep refined by continuation of the periodic orbit beside it
 * (contui.h). */
#include <config.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include "contui.h"
#include "progress.h"
#include "core/continue.h"
#include "sweepui.h"
#include "sweepui-int.h"

/* ===================== Refining a sweep's transitions ===================== */

/* One transition refined: its line (head included) into line; *kind 1 for
 * a bifurcation, 0 for not one.  SD_EINTR when interrupted (no line). */
/* A line of the report being written (snprintf's way: len may pass cap,
 * the text is cut). */
struct rline {
    char *s;
    size_t len, cap;
};

static void
rl_printf(struct rline *l, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void
rl_printf(struct rline *l, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(l->s + (l->len < l->cap ? l->len : l->cap),
                      l->len < l->cap ? l->cap - l->len : 0, fmt, ap);
    va_end(ap);
    if (n > 0)
        l->len += (size_t)n;
}

/* A context of the sweep's base at pd = p (cancelled by Ctrl-C). */
static void
refine_ctx(cont_ctx *c, const sweep *sw, const sweep_env *env, const param_desc *pd, double p,
           sd_err *e)
{
    sd_params base = sw->base;
    param_value v = {p, 0};
    params_store(&base, pd, &v);
    cont_ctx_init(c, &base, pd, env->geom, sw->spec.tables ? env->tables : NULL, e);
    c->cancel = &sd_interrupted;
}

/* The P-N orbit of `side` (at ps) continued past the far side po by a few
 * brackets and a grid step, within pd's range, into b. */
static int
refine_follow(cont_ctx *ctx, const sweep *sw, const param_desc *pd, const sweep_transition *t,
              const sweep_point *side, double po, cont_branch *b, sd_err *e)
{
    double ps = side->value;
    double reach = fmax(4.0 * (t->hi - t->lo), sw->grid.h);
    double target = po + (po > ps ? reach : -reach);
    target = fmin(fmax(target, pd->lo), pd->hi);
    const model *m;
    orbit_result orb;
    int rc = cont_model(ctx, ps, &m, e);
    if (rc == SD_OK)
        rc = orbit_shoot(m, &side->end, side->period, NULL, &sd_interrupted, &orb, e);
    cont_opts o;
    cont_opts_default(&o);
    o.h0 = fabs(target - ps) / 16.0;
    if (rc == SD_OK)
        rc = cont_start(ctx, &orb, target, &o, b, e);
    if (rc == SD_OK)
        rc = cont_run(ctx, b, &o, NULL, e);
    return rc;
}

/* A P-2N that merged into the P-N it doubled from (its points repeat
 * after N periods) met that P-N's period doubling, where a multiplier of
 * its own only touches +1: the P-N continued from the merged orbit back
 * towards ps, into bh, locates it.  1 when bh holds that branch. */
static int
refine_halved(cont_ctx *ctx, const sweep *sw, const sweep_env *env, const param_desc *pd,
              double ps, const cont_branch *b, cont_branch *bh, sd_err *e)
{
    double pm = b->pt[b->n - 1].p;
    for (size_t j = 0; j < b->nev; j++)
        if (b->ev[j].type == CONT_EV_HALVE)
            pm = b->ev[j].p;
    orbit_result om, oh;
    cont_ctx ch;
    refine_ctx(&ch, sw, env, pd, pm, e);
    const model *mh;
    cont_opts o;
    cont_opts_default(&o);
    o.h0 = fabs(ps - pm) / 16.0;
    int rh = cont_orbit_at(ctx, b, pm, &om, e);
    if (rh == SD_OK)
        rh = cont_model(&ch, pm, &mh, e);
    if (rh == SD_OK)
        rh = orbit_shoot(mh, &om.st, b->N / 2, NULL, &sd_interrupted, &oh, e);
    if (rh == SD_OK && ps != pm)
        rh = cont_start(&ch, &oh, ps, &o, bh, e);
    if (rh == SD_OK)
        rh = cont_run(&ch, bh, &o, NULL, e);
    cont_ctx_free(&ch);
    return rh == SD_OK;
}

/* The bifurcation nearest the transition within a grid step of its
 * bracket: of b, or a period doubling of the halved branch bh (halved);
 * *from_half says which. */
static const cont_event *
refine_best(const sweep *sw, const sweep_transition *t, const cont_branch *b,
            const cont_branch *bh, int halved, int *from_half)
{
    const cont_event *best = NULL;
    *from_half = 0;
    for (int pass = 0; pass < 2; pass++) {
        const cont_branch *bb = pass == 0 ? b : bh;
        if (pass == 1 && !halved)
            break;
        for (size_t j = 0; j < bb->nev; j++) {
            const cont_event *ev = &bb->ev[j];
            if (ev->p < t->lo - sw->grid.h || ev->p > t->hi + sw->grid.h)
                continue;
            if (pass == 1 && ev->type != CONT_EV_PD)
                continue;
            if (best == NULL || fabs(ev->p - t->value) < fabs(best->p - t->value)) {
                best = ev;
                *from_half = pass;
            }
        }
    }
    return best;
}

/* The line of a transition where the orbit has the bifurcation best. */
static void
refine_write_event(struct rline *l, const char *head, const sweep *sw, double uf,
                   const sweep_point *side, const cont_event *best, int from_half)
{
    char mu[96], what[64];
    contui_mu_text(best->mu_re, best->mu_im, mu, sizeof mu);
    if (best->type == CONT_EV_GRAZE)
        snprintf(what, sizeof what, "grazing (%s)", best->side == MODEL_BACK ? "back" : "drive");
    else
        snprintf(what, sizeof what, "%s", cont_event_name(best->type));
    if (best->type == CONT_EV_HALVE) {
        from_half = 1;
        snprintf(what, sizeof what, "%s", cont_event_name(CONT_EV_PD));
    }
    if (from_half)
        rl_printf(l, "%s %s of the P-%d at %s %.12g (%s; the P-%d beside the transition "
                  "merges into it there), multiplier %s", head, what, side->period / 2,
                  sw->pd->name, best->p / uf, best->located ? "located to 1e-8" : "not located",
                  side->period, mu);
    else
        rl_printf(l, "%s %s of the P-%d at %s %.12g (%s), multiplier %s", head, what,
                  side->period, sw->pd->name, best->p / uf,
                  best->located ? "located to 1e-8" : "not located", mu);
    if (best->type == CONT_EV_GRAZE || best->type == CONT_EV_SEQ)
        rl_printf(l, ", contacts %s -> %s", best->seq_before, best->seq_after);
    rl_printf(l, "\n");
}

/* The line of a transition through which the orbit continues: not a
 * bifurcation of it (chaos onset, a crisis, or a jump between attractors). */
static void
refine_write_none(struct rline *l, const char *head, const sweep_transition *t, double uf,
                  const sweep_point *side, const sweep_point *other, const cont_branch *b)
{
    char a[200], bw[200];
    sweepui_point_words(side, a, sizeof a);
    sweepui_point_words(other, bw, sizeof bw);
    const cont_point *last = &b->pt[b->n - 1];
    int still = 1;
    for (size_t k = 0; k < b->n; k++)
        if ((b->pt[k].p - t->lo) * (b->pt[k].p - t->hi) <= 0.0)
            still &= b->pt[k].stable;
    const char *why = other->period == 0 || other->status != SWEEP_PT_OK
                          ? "chaos onset or a crisis (the orbit is still there, the "
                            "attractor changes)"
                          : "a jump to a coexisting attractor";
    rl_printf(l, "%s not a bifurcation of the P-%d orbit (%s -> %s): it continues %s "
              "through the bracket to %.10g (%s): %s\n", head, side->period, a, bw,
              still ? "stable" : "with a change of stability elsewhere", last->p / uf, b->msg,
              why);
}

static int
refine_one(const sweep *sw, const sweep_env *env, const param_desc *pd, double uf,
           const sweep_transition *t, char *line, size_t cap, int *kind)
{
    struct rline l = {line, 0, cap};
    *kind = 0;
    line[0] = '\0';
    /* The periodic side (the one swept first when both are). */
    const sweep_point *side = NULL, *other = NULL;
    if (t->before.status == SWEEP_PT_OK && t->before.period > 0) {
        side = &t->before;
        other = &t->after;
    } else if (t->after.status == SWEEP_PT_OK && t->after.period > 0) {
        side = &t->after;
        other = &t->before;
    }
    char head[80];
    snprintf(head, sizeof head, "  %s %.10g +- %.3g%s:", sw->pd->name, t->value / uf,
             0.5 * (t->hi - t->lo) / uf,
             sw->ndir > 1 ? (t->dir == SWEEP_UP ? " (up)" : " (down)") : "");
    if (side == NULL) {
        char a[200], b[200];
        sweepui_point_words(&t->before, a, sizeof a);
        sweepui_point_words(&t->after, b, sizeof b);
        rl_printf(&l, "%s no periodic orbit on either side (%s -> %s): not a bifurcation of "
                  "a periodic orbit (a change between aperiodic motions)\n", head, a, b);
        return SD_OK;
    }
    sd_err e;
    cont_ctx ctx;
    cont_branch b, bh;
    cont_branch_init(&b);
    cont_branch_init(&bh);
    refine_ctx(&ctx, sw, env, pd, side->value, &e);
    int rc = refine_follow(&ctx, sw, pd, t, side, other->value, &b, &e);
    int halved = rc == SD_OK && b.stop == CONT_STOP_MERGE && b.N % 2 == 0
                 && refine_halved(&ctx, sw, env, pd, side->value, &b, &bh, &e);
    cont_ctx_free(&ctx);
    if (rc == SD_OK) {
        int from_half;
        const cont_event *best = refine_best(sw, t, &b, &bh, halved, &from_half);
        if (best != NULL) {
            refine_write_event(&l, head, sw, uf, side, best, from_half);
            *kind = 1;
        } else {
            refine_write_none(&l, head, t, uf, side, other, &b);
        }
    } else if (rc != SD_EINTR) {
        rl_printf(&l, "%s the P-%d orbit at %.10g could not be followed: %s\n", head,
                  side->period, side->value / uf, e.msg);
    }
    cont_branch_free(&b);
    cont_branch_free(&bh);
    return rc == SD_EINTR ? SD_EINTR : SD_OK;
}

int
contui_refine(struct session *s, const sweep *sw, const sweep_transition *tr, size_t n)
{
    FILE *f = s->out;
    double uf = sweepui_unit(sw);
    const param_desc *pd;
    sd_err e;
    if ((pd = cont_find_param(sw->pd->name, &e)) == NULL) {
        sess_error(s, "sweep transitions --refine orbit: %s", e.msg);
        return -1;
    }
    sweep_env env;
    if (sweepui_make_env(s, sw, &env, NULL) != 0)
        return -1;
    fprintf(f, "refined by continuation of the periodic orbit beside each transition:\n");
    fflush(f);
    /* The transitions are independent: each continues its own orbit in its
     * own context, so they run on the sweep's threads, and each line is
     * printed, in order, as soon as it and every line before it are done
     * (a long refinement shows its results as it goes, in batch too). */
    struct progress pr;
    progress_begin(s, &pr, "sweep transitions --refine orbit", "transitions");
    progress_stage(&pr, NULL, "transitions", (long)n);
    int nbif = 0, nnot = 0;
    int stop = 0;             /* set by the first interrupted transition */
    int nt = 1;
#ifdef _OPENMP
    nt = env.threads > 0 ? env.threads : omp_get_max_threads();
#endif
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) ordered num_threads(nt)
#endif
    for (long i = 0; i < (long)n; i++) {
        char line[1600];
        int kind = 0, rc = SD_EINTR, stopped;
#ifdef _OPENMP
#pragma omp atomic read
#endif
        stopped = stop;
        if (!stopped && !SD_CANCELLED(&sd_interrupted))
            rc = refine_one(sw, &env, pd, uf, &tr[i], line, sizeof line, &kind);
        if (rc == SD_EINTR) {
#ifdef _OPENMP
#pragma omp atomic write
#endif
            stop = 1;
        }
        sd_progress_add(&pr.pg, 1);
#ifdef _OPENMP
#pragma omp ordered
#endif
        {
#ifdef _OPENMP
#pragma omp atomic read
#endif
            stopped = stop;
            if (!stopped) {
                fputs(line, f);
                fflush(f);
                if (kind)
                    nbif++;
                else
                    nnot++;
            }
        }
    }
    (void)nt;
    progress_end(&pr);
    if (stop) {
        sess_error(s, "sweep transitions --refine orbit: interrupted");
        return -1;
    }
    fprintf(f, "%d of %zu transition%s refined to a bifurcation of a periodic orbit, %d not "
            "one\n", nbif, n, n == 1 ? "" : "s", nnot);
    return 0;
}
