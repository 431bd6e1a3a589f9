/* contui-refine.c - `sweep transitions --refine orbit`: each transition of
 * the current sweep refined by continuation of the periodic orbit beside it
 * (contui.h). */
#include <config.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include <math.h>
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
static int
refine_one(const sweep *sw, const sweep_env *env, const param_desc *pd, double uf,
           const sweep_transition *t, char *line, size_t cap, int *kind)
{
    sd_err e;
    size_t len = 0;
#define OUT(...) (len += (size_t)snprintf(line + len, len < cap ? cap - len : 0, __VA_ARGS__))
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
        OUT("%s no periodic orbit on either side (%s -> %s): not a bifurcation of "
                "a periodic orbit (a change between aperiodic motions)\n", head, a, b);
        return SD_OK;
    }
    double ps = side->value, po = other->value;
    /* Past the far side by a few brackets (and a grid step), within range. */
    double reach = fmax(4.0 * (t->hi - t->lo), sw->grid.h);
    double target = po + (po > ps ? reach : -reach);
    target = fmin(fmax(target, pd->lo), pd->hi);
    sd_params base = sw->base;
    param_value v = {ps, 0};
    params_store(&base, pd, &v);
    cont_ctx ctx;
    cont_ctx_init(&ctx, &base, pd, env->geom, sw->spec.tables ? env->tables : NULL, &e);
    ctx.cancel = &sd_interrupted;
    const model *m;
    orbit_result orb;
    cont_branch b;
    cont_branch_init(&b);
    int rc = cont_model(&ctx, ps, &m, &e);
    if (rc == SD_OK)
        rc = orbit_shoot(m, &side->end, side->period, NULL, &sd_interrupted, &orb, &e);
    cont_opts o;
    cont_opts_default(&o);
    o.h0 = fabs(target - ps) / 16.0;
    if (rc == SD_OK)
        rc = cont_start(&ctx, &orb, target, &o, &b, &e);
    if (rc == SD_OK)
        rc = cont_run(&ctx, &b, &o, NULL, &e);
    /* A P-2N that merges into the P-N it doubled from (its points
     * repeat after N periods) met that P-N's period doubling, where a
     * multiplier of its own only touches +1: continue the P-N from the
     * merged orbit back towards the transition to locate it. */
    cont_branch bh;
    cont_branch_init(&bh);
    int halved = 0;
    if (rc == SD_OK && b.stop == CONT_STOP_MERGE && b.N % 2 == 0) {
        double pm = b.pt[b.n - 1].p;
        for (size_t j = 0; j < b.nev; j++)
            if (b.ev[j].type == CONT_EV_HALVE)
                pm = b.ev[j].p;
        orbit_result om, oh;
        cont_ctx ch;
        sd_params bm = sw->base;
        param_value vm = {pm, 0};
        params_store(&bm, pd, &vm);
        cont_ctx_init(&ch, &bm, pd, env->geom, sw->spec.tables ? env->tables : NULL, &e);
        ch.cancel = &sd_interrupted;
        const model *mh;
        cont_opts oh_opts;
        cont_opts_default(&oh_opts);
        oh_opts.h0 = fabs(ps - pm) / 16.0;
        int rh = cont_orbit_at(&ctx, &b, pm, &om, &e);
        if (rh == SD_OK)
            rh = cont_model(&ch, pm, &mh, &e);
        if (rh == SD_OK)
            rh = orbit_shoot(mh, &om.st, b.N / 2, NULL, &sd_interrupted, &oh, &e);
        if (rh == SD_OK && ps != pm)
            rh = cont_start(&ch, &oh, ps, &oh_opts, &bh, &e);
        if (rh == SD_OK)
            rh = cont_run(&ch, &bh, &oh_opts, NULL, &e);
        halved = rh == SD_OK;
        cont_ctx_free(&ch);
    }
    cont_ctx_free(&ctx);
    if (rc == SD_EINTR) {
        cont_branch_free(&b);
        cont_branch_free(&bh);
        return SD_EINTR;
    }
    if (rc != SD_OK) {
        OUT("%s the P-%d orbit at %.10g could not be followed: %s\n", head,
                side->period, ps / uf, e.msg);
        cont_branch_free(&b);
        cont_branch_free(&bh);
        return SD_OK;
    }
    /* The bifurcation of that orbit nearest the transition, within a
     * grid step of its bracket. */
    const cont_event *best = NULL;
    int from_half = 0;
    for (int pass = 0; pass < 2; pass++) {
        const cont_branch *bb = pass == 0 ? &b : &bh;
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
                from_half = pass;
            }
        }
    }
    char a[200], bw[200];
    sweepui_point_words(side, a, sizeof a);
    sweepui_point_words(other, bw, sizeof bw);
    if (best != NULL) {
        char mu[96], what[64];
        contui_mu_text(best->mu_re, best->mu_im, mu, sizeof mu);
        if (best->type == CONT_EV_GRAZE)
            snprintf(what, sizeof what, "grazing (%s)",
                     best->side == MODEL_BACK ? "back" : "drive");
        else
            snprintf(what, sizeof what, "%s", cont_event_name(best->type));
        if (best->type == CONT_EV_HALVE) {
            from_half = 1;
            snprintf(what, sizeof what, "%s", cont_event_name(CONT_EV_PD));
        }
        if (from_half)
            OUT("%s %s of the P-%d at %s %.12g (%s; the P-%d beside the transition "
                    "merges into it there), multiplier %s", head, what, side->period / 2,
                    sw->pd->name, best->p / uf,
                    best->located ? "located to 1e-8" : "not located", side->period, mu);
        else
            OUT("%s %s of the P-%d at %s %.12g (%s), multiplier %s", head, what,
                    side->period, sw->pd->name, best->p / uf,
                    best->located ? "located to 1e-8" : "not located", mu);
        if (best->type == CONT_EV_GRAZE || best->type == CONT_EV_SEQ)
            OUT(", contacts %s -> %s", best->seq_before, best->seq_after);
        OUT("\n");
        *kind = 1;
    } else {
        const cont_point *last = &b.pt[b.n - 1];
        int still = 1;
        for (size_t k = 0; k < b.n; k++)
            if ((b.pt[k].p - t->lo) * (b.pt[k].p - t->hi) <= 0.0)
                still &= b.pt[k].stable;
        const char *why = other->period == 0 || other->status != SWEEP_PT_OK
                              ? "chaos onset or a crisis (the orbit is still there, the "
                                "attractor changes)"
                              : "a jump to a coexisting attractor";
        OUT("%s not a bifurcation of the P-%d orbit (%s -> %s): it continues %s "
                "through the bracket to %.10g (%s): %s\n", head, side->period, a, bw,
                still ? "stable" : "with a change of stability elsewhere",
                last->p / uf, b.msg, why);
    }
    cont_branch_free(&b);
    cont_branch_free(&bh);
    return SD_OK;
#undef OUT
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
