/* continue2.c - two-parameter loci of the bifurcations located by one-parameter
 * continuation (see continue.h, "Two-parameter loci", and MODEL.md 7.4).
 *
 * A locus point at p2 is the bifurcation of the same kind located on a
 * short one-parameter branch in p1 at that fixed p2: the orbit shot at the
 * predicted p1 minus a window, continued across the window, and the
 * located event of the kind nearest the prediction taken.  The locator of
 * cont_run is the augmented system's solver (the corrector of every trial
 * solves G = 0, the regula falsi the test function), so the locus inherits
 * its tolerances: 1e-8 in p1 for a period doubling or a fold, the margin
 * below 1e-10 for a grazing.  p2 advances by natural steps, the next p1
 * predicted by the secant through the last two points; the step halves when
 * no event of the kind is found, and grows after an easy point. */
#include <config.h>
#include "continue.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void
cont_locus_init(cont_locus *L)
{
    memset(L, 0, sizeof *L);
}

void
cont_locus_free(cont_locus *L)
{
    free(L->pt);
    cont_locus_init(L);
}

static int
push(cont_locus *L, const cont_locus_pt *q, sd_err *err)
{
    if (L->n == L->cap) {
        size_t nc = L->cap ? 2 * L->cap : 32;
        cont_locus_pt *np = realloc(L->pt, nc * sizeof *np);
        if (np == NULL)
            return sd_err_set(err, SD_ENOMEM, "out of memory for the locus's points");
        L->pt = np;
        L->cap = nc;
    }
    L->pt[L->n++] = *q;
    return SD_OK;
}

/* The event of kind type (GRAZE: on side) on b nearest p1, located. */
static const cont_event *
nearest_event(const cont_branch *b, int type, int side, double p1)
{
    const cont_event *best = NULL;
    for (size_t i = 0; i < b->nev; i++) {
        const cont_event *e = &b->ev[i];
        if (e->type != type || !e->located || (type == CONT_EV_GRAZE && e->side != side))
            continue;
        if (best == NULL || fabs(e->p - p1) < fabs(best->p - p1))
            best = e;
    }
    return best;
}

/* One locus point at p2: the event of L's kind on a branch in p1 across
 * [p1 - w, p1 + w] (or from p1 + dir w across the window for a fold, which
 * the branch must reach from the side where the orbit exists), the orbit
 * shot from st (a period start).  *q filled, *found 1 when it was there. */
static int
point_at(const cont_locus *L, const sd_params *base, const geom_pair *g, const mesh_tables *t,
         const integ_state *st, double p2, double p1, double w, const sd_cancel *cancel,
         cont_locus_pt *q, integ_state *st_out, int *found, long *orbits, sd_err *err)
{
    sd_params bp = *base;
    param_value v2 = {p2, 0};
    params_store(&bp, L->pd2, &v2);
    double start = p1 - L->side1 * w, target = p1 + L->side1 * w;
    start = fmin(fmax(start, L->pd1->lo), L->pd1->hi);
    target = fmin(fmax(target, L->pd1->lo), L->pd1->hi);
    param_value v1 = {start, 0};
    params_store(&bp, L->pd1, &v1);
    *found = 0;
    cont_ctx c;
    cont_branch b;
    int rc = cont_ctx_init(&c, &bp, L->pd1, g, t, err);
    if (rc != SD_OK)
        return rc;
    c.cancel = cancel;
    cont_branch_init(&b);
    const model *m;
    orbit_result r;
    orbit_opts oo;
    orbit_opts_default(&oo);
    if ((rc = cont_model(&c, start, &m, err)) == SD_OK)
        rc = orbit_shoot(m, st, L->N, &oo, cancel, &r, err);
    (*orbits)++;
    if (rc == SD_OK && start != target) {
        cont_opts o;
        cont_opts_default(&o);
        o.h0 = fabs(target - start) / 16.0;
        rc = cont_start(&c, &r, target, &o, &b, err);
        if (rc == SD_OK)
            rc = cont_run(&c, &b, &o, NULL, err);
        *orbits += b.orbits;
        const cont_event *e = rc == SD_OK ? nearest_event(&b, L->type, L->side, p1) : NULL;
        if (e != NULL) {
            *found = 1;
            q->p1 = e->p;
            q->p2 = p2;
            q->z[0] = e->z[0];
            q->z[1] = e->z[1];
            q->sec = e->sec;
            q->resid = e->resid;
            q->mu_re = e->mu_re;
            q->mu_im = e->mu_im;
            q->width = e->width;
            *st_out = r.st;   /* the next start: the orbit at this window's start */
        }
    }
    /* Any failure here (no orbit at the window's start, a branch that
     * cannot start) is "not found" to the caller, which halves the step;
     * SD_EINTR and SD_ENOMEM it passes on. */
    cont_branch_free(&b);
    cont_ctx_free(&c);
    return rc;
}

void
cont_locus_range(const cont_locus *L, double *lo1, double *hi1, double *lo2, double *hi2)
{
    *lo1 = *lo2 = HUGE_VAL;
    *hi1 = *hi2 = -HUGE_VAL;
    for (size_t k = 0; k < L->n; k++) {
        *lo1 = fmin(*lo1, L->pt[k].p1);
        *hi1 = fmax(*hi1, L->pt[k].p1);
        *lo2 = fmin(*lo2, L->pt[k].p2);
        *hi2 = fmax(*hi2, L->pt[k].p2);
    }
}

/* The checks of cont_locus_run's arguments; the second parameter's start
 * value in *p20. */
static int
locus_check(const sd_params *base, const param_desc *pd1, const param_desc *pd2,
            const cont_event *ev, double target, double *p20, sd_err *err)
{
    if (ev->type != CONT_EV_PD && ev->type != CONT_EV_FOLD && ev->type != CONT_EV_GRAZE)
        return sd_err_set(err, SD_EINVAL, "a locus follows a period doubling, a fold or a "
                          "grazing (not a %s)", cont_event_name(ev->type));
    if (!ev->located)
        return sd_err_set(err, SD_EINVAL, "the %s at %s %.10g was not located",
                          cont_event_name(ev->type), pd1->name, ev->p);
    if (pd1 == pd2)
        return sd_err_set(err, SD_EINVAL, "the second parameter must differ from the branch's "
                          "(%s)", pd1->name);
    param_value v;
    params_load(base, pd2, &v);
    *p20 = v.x;
    if (!(target != *p20))
        return sd_err_set(err, SD_EINVAL, "the target equals the start value %.10g of %s", *p20,
                          pd2->name);
    if (!(target >= pd2->lo && target <= pd2->hi))
        return sd_err_set(err, SD_EINVAL, "%s %.10g is outside its allowed values", pd2->name,
                          target);
    return SD_OK;
}

/* The locus's first point, the event itself, and a period-start state on
 * its orbit in *st. */
static int
locus_begin(cont_locus *L, const sd_params *base, const param_desc *pd1, const param_desc *pd2,
            const geom_pair *g, const mesh_tables *t, const cont_branch *from,
            const cont_event *ev, double target, double p20, integ_state *st, sd_err *err)
{
    L->type = ev->type;
    L->side = ev->side;
    L->pd1 = pd1;
    L->pd2 = pd2;
    L->N = from->N;
    L->p2_0 = p20;
    L->target = target;
    /* A fold is reached from the side where the orbit exists: the branch's
     * points next to it. */
    L->side1 = 1.0;
    if (ev->type == CONT_EV_FOLD && ev->k < from->n && from->pt[ev->k].p > ev->p)
        L->side1 = -1.0;
    if (ev->type == CONT_EV_GRAZE && ev->k < from->n && from->pt[ev->k].p > ev->p)
        L->side1 = -1.0;
    cont_locus_pt q0;
    memset(&q0, 0, sizeof q0);
    q0.p1 = ev->p;
    q0.p2 = p20;
    q0.z[0] = ev->z[0];
    q0.z[1] = ev->z[1];
    q0.sec = ev->sec;
    q0.resid = ev->resid;
    q0.mu_re = ev->mu_re;
    q0.mu_im = ev->mu_im;
    q0.width = ev->width;
    int rc = push(L, &q0, err);
    if (rc != SD_OK)
        return rc;
    *st = ev->tmpl;
    sd_params bp = *base;
    param_value v1 = {ev->p, 0};
    params_store(&bp, pd1, &v1);
    model m;
    model_init(&m);
    rc = model_build(&m, &bp, g, t, err);
    if (rc == SD_OK)
        rc = orbit_to_start(&m, st, ev->sec, 0, err);
    model_free(&m);
    return rc;
}

/* A locus on its way: the step in p2 and its bounds, where it is, the
 * orbit's period-start state there. */
typedef struct locus_walk {
    double h, hmin, hmax;     /* the step in p2 */
    double p2, dir, target;   /* where it is, the direction, where it ends */
    double w0;                /* the narrowest window in p1 */
    size_t maxpts;
    integ_state st;
} locus_walk;

/* The walk stopped by Ctrl-C where it is. */
static int
locus_interrupted(cont_locus *L, const locus_walk *w)
{
    L->stop = CONT_STOP_INTR;
    snprintf(L->msg, sizeof L->msg, "interrupted at %s %.10g, the %zu points kept",
             L->pd2->name, w->p2, L->n);
    return SD_EINTR;
}

/* One step of the walk: the next point found and pushed (the step grows),
 * or not found (the step halves), or the walk stopped (L->stop and L->msg
 * set): SD_OK, or SD_EINTR (stopped), SD_ENOMEM. */
static int
locus_step(cont_locus *L, locus_walk *w, const sd_params *base, const geom_pair *g,
           const mesh_tables *t, const sd_cancel *cancel, sd_progress *progress, sd_err *err)
{
    const param_desc *pd1 = L->pd1, *pd2 = L->pd2;
    if (SD_CANCELLED(cancel))
        return locus_interrupted(L, w);
    if (L->n >= w->maxpts) {
        L->stop = CONT_STOP_MAXPTS;
        snprintf(L->msg, sizeof L->msg, "%zu points reached at %s %.10g (--max)", w->maxpts,
                 pd2->name, w->p2);
        return SD_OK;
    }
    if (w->h < w->hmin) {
        L->stop = CONT_STOP_HMIN;
        snprintf(L->msg, sizeof L->msg, "the %s is lost past %s %.10g (no %s of the P-%d "
                 "near the predicted %s at a step of %.3g)", cont_event_name(L->type),
                 pd2->name, w->p2, cont_event_name(L->type), L->N, pd1->name, w->h);
        return SD_OK;
    }
    double p2n = w->p2 + w->dir * w->h;
    int at_end = 0;
    if ((p2n - w->target) * w->dir >= 0.0) {
        p2n = w->target;
        at_end = 1;
    }
    /* The predicted p1: the secant through the last two points. */
    const cont_locus_pt *a = &L->pt[L->n - 1];
    double p1p = a->p1, slope = 0.0;
    if (L->n >= 2) {
        const cont_locus_pt *a0 = &L->pt[L->n - 2];
        slope = (a->p1 - a0->p1) / (a->p2 - a0->p2);
        p1p = a->p1 + slope * (p2n - a->p2);
    }
    double win = fmax(w->w0, 2.0 * fabs(p1p - a->p1));
    cont_locus_pt q;
    memset(&q, 0, sizeof q);
    integ_state stn = w->st;
    int found = 0;
    int rc = point_at(L, base, g, t, &w->st, p2n, p1p, win, cancel, &q, &stn, &found,
                      &L->orbits, err);
    if (rc == SD_EINTR)       /* point_at stops only for cancel */
        return locus_interrupted(L, w);
    if (rc == SD_ENOMEM)
        return rc;
    if (rc != SD_OK || !found) {
        w->h *= 0.5;
        return SD_OK;
    }
    if ((rc = push(L, &q, err)) != SD_OK)
        return rc;
    w->st = stn;
    w->p2 = p2n;
    sd_progress_add(progress, 1);
    if (at_end) {
        L->stop = CONT_STOP_END;
        snprintf(L->msg, sizeof L->msg, "reached %s %.10g", pd2->name, w->p2);
    }
    w->h = fmin(1.5 * w->h, w->hmax);
    return SD_OK;
}

int
cont_locus_run(const sd_params *base, const param_desc *pd1, const param_desc *pd2,
               const geom_pair *g, const mesh_tables *t, const cont_branch *from,
               const cont_event *ev, double target, const cont_opts *o,
               const sd_cancel *cancel, sd_progress *progress, cont_locus *L, sd_err *err)
{
    cont_locus_free(L);
    double p20 = 0.0;
    int rc = locus_check(base, pd1, pd2, ev, target, &p20, err);
    if (rc != SD_OK)
        return rc;
    locus_walk w;
    if ((rc = locus_begin(L, base, pd1, pd2, g, t, from, ev, target, p20, &w.st, err)) != SD_OK)
        return rc;
    const double span = fabs(target - p20);
    w.dir = target > p20 ? 1.0 : -1.0;
    w.h = o != NULL && o->h0 > 0.0 ? o->h0 : span / 20.0;
    w.hmin = w.h / 256.0;
    w.hmax = 4.0 * w.h;
    w.maxpts = o != NULL && o->maxpts > 0 ? (size_t)o->maxpts : 200;
    /* The window in p1: a fraction of the p1 scale, widened with the
     * predicted change. */
    w.w0 = 1e-3 * fmax(1.0, fabs(ev->p));
    w.p2 = p20;
    w.target = target;
    L->stop = CONT_STOP_NONE;
    while (L->stop == CONT_STOP_NONE && rc == SD_OK)
        rc = locus_step(L, &w, base, g, t, cancel, progress, err);
    if (rc == SD_EINTR && err != NULL)
        sd_err_set(err, SD_EINTR, "%s", L->msg);
    return rc;
}
