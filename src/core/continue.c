/* continue.c - pseudo-arclength continuation of periodic orbits (see continue.h):
 * set-up, names, and the branches. */
#include <config.h>
#include "continue-internal.h"
#include "operating.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "lyapunov.h"
/* ===== Set-up ===== */

const param_desc *
cont_find_param(const char *name, sd_err *err)
{
    const param_desc *d = params_lookup(name, err);
    if (d == NULL)
        return NULL;
    /* In this order, so that each parameter gets its own reason: E1 feeds
     * the tables (it was told it "does not change the dynamics"), backlash
     * changes no model (it was told it is no real number), and the
     * numerics and the initial state are no parameters of the orbit (tol,
     * x0, period_tol were continued, giving flat, meaningless branches). */
    if (d->type != SD_PT_REAL && d->type != SD_PT_REALENUM) {
        sd_err_set(err, SD_EINVAL, "%s is not a real number (continuation needs a continuous "
                   "parameter)", d->name);
        return NULL;
    }
    if (d->stages & (SD_ST_GEOM | SD_ST_MESH | SD_ST_CONTACT)) {
        sd_err_set(err, SD_EINVAL, "%s feeds the geometry or the mesh tables, which would be "
                   "rebuilt at every step: continue in a parameter of the dimensionless "
                   "model (omega, Fm, xi, eps, D, ...)", d->name);
        return NULL;
    }
    if (strcmp(d->group, "numerics") == 0) {
        sd_err_set(err, SD_EINVAL, "%s is a numerics setting or an initial state, not a "
                   "parameter of the model: continue in omega, Fm, xi, eps, D, ...", d->name);
        return NULL;
    }
    if ((d->stages & SD_ST_MODEL) == 0) {
        sd_err_set(err, SD_EINVAL, "%s does not change the dynamics", d->name);
        return NULL;
    }
    if (d->type != SD_PT_REAL) {
        sd_err_set(err, SD_EINVAL, "%s is not a real number (continuation needs a continuous "
                   "parameter)", d->name);
        return NULL;
    }
    return d;
}

void
cont_opts_default(cont_opts *o)
{
    memset(o, 0, sizeof *o);
}

int
cont_ctx_init(cont_ctx *c, const sd_params *base, const param_desc *pd, const geom_pair *g,
              const mesh_tables *t, sd_err *err)
{
    memset(c, 0, sizeof *c);
    c->base = *base;
    c->pd = pd;
    c->geom = g;
    c->tables = t;
    for (int i = 0; i < 3; i++) {
        model_init(&c->m[i]);
        c->mp[i] = NAN;
    }
    c->pscale = 1.0;
    c->tol = ORBIT_TOL;
    /* Under mapping operating omega, Fm (eps, xi) follow from the
     * operating point, which a branch in them would leave behind. */
    if (op_follows(base, pd))
        return sd_err_set(err, SD_EINVAL, "%s follows from the operating point under mapping "
                          "operating (%s sets it); continue in it under mapping dimensionless",
                          pd->name, op_input_of(pd));
    return SD_OK;
}

void
cont_ctx_free(cont_ctx *c)
{
    for (int i = 0; i < 3; i++)
        model_free(&c->m[i]);
}

/* The model at p in slot i. */
int
ct_slot_model(cont_ctx *c, int i, double p, sd_err *err)
{
    if (c->mp[i] == p)
        return SD_OK;
    if (!(p >= c->pd->lo && p <= c->pd->hi))
        return sd_err_set(err, SD_EINVAL, "%s %.10g is outside its allowed values",
                          c->pd->name, p);
    sd_params q = c->base;
    param_value v = {p, 0};
    params_store(&q, c->pd, &v);
    c->mp[i] = NAN;
    int rc = model_build(&c->m[i], &q, c->geom, c->tables, err);
    if (rc == SD_OK)
        c->mp[i] = p;
    return rc;
}

int
cont_model(cont_ctx *c, double p, const model **m, sd_err *err)
{
    int rc = ct_slot_model(c, 0, p, err);
    *m = &c->m[0];
    return rc;
}

void
cont_branch_init(cont_branch *b)
{
    memset(b, 0, sizeof *b);
}

void
cont_branch_free(cont_branch *b)
{
    free(b->pt);
    free(b->px);
    free(b->pv);
    free(b->ev);
    cont_branch_init(b);
}

const char *
cont_event_name(int type)
{
    static const char *const n[CONT_EV_NTYPES] = {
        "period doubling", "fold", "branch point", "Neimark-Sacker", "grazing",
        "contact sequence", "period halving"};
    return type >= 0 && type < CONT_EV_NTYPES ? n[type] : "?";
}

const char *
cont_event_word(int type)
{
    static const char *const n[CONT_EV_NTYPES] = {"pd", "fold", "bp", "ns", "graze", "seq", "halve"};
    return type >= 0 && type < CONT_EV_NTYPES ? n[type] : "?";
}

const char *
cont_stop_name(int stop)
{
    switch (stop) {
    case CONT_STOP_END: return "reached the target";
    case CONT_STOP_RANGE: return "left the range";
    case CONT_STOP_MAXPTS: return "point limit";
    case CONT_STOP_HMIN: return "step too small";
    case CONT_STOP_MERGE: return "fell back onto half the period";
    case CONT_STOP_INTR: return "interrupted";
    case CONT_STOP_ERROR: return "error";
    default: return "running";
    }
}

void
cont_seq(const orbit_result *r, char *buf, size_t n, int *nseq, unsigned long *hash)
{
    int modes[ORBIT_SEG_MAX], k = 0;
    for (int i = 0; i < r->nseg; i++)
        if (k == 0 || modes[k - 1] != r->seg[i].mode)
            modes[k++] = r->seg[i].mode;
    if (k > 1 && modes[k - 1] == modes[0])
        k--;                  /* the cycle closes in the segment it began with */
    /* The hash of the rotation that is smallest in lexicographic order. */
    int best = 0;
    for (int s = 1; s < k; s++)
        for (int j = 0; j < k; j++) {
            int a = modes[(s + j) % k], b = modes[(best + j) % k];
            if (a != b) {
                if (a < b)
                    best = s;
                break;
            }
        }
    unsigned long h = 1469598103UL;
    for (int j = 0; j < k; j++)
        h = (h ^ (unsigned long)(modes[(best + j) % k] + 1)) * 16777619UL;
    if (r->nseg_total > r->nseg)
        h ^= (unsigned long)r->nseg_total * 2654435761UL;
    *hash = h;
    *nseq = r->nseg_total > r->nseg ? r->nseg_total : k;
    size_t len = 0;
    buf[0] = '\0';
    for (int j = 0; j < k && len + 1 < n; j++) {
        int w = snprintf(buf + len, n - len, "%s%s", j ? " " : "",
                         integ_mode_name(modes[(best + j) % k]));
        if (w < 0)
            break;
        len += (size_t)w;
    }
    if (len >= n)
        buf[n - 1] = '\0';
}

/* ===== Branches ===== */

static void
resolve_opts(const cont_ctx *c, const cont_branch *b, const cont_opts *o, cont_opts *d)
{
    *d = *o;
    double range = fabs(b->target - b->p0);
    if (!(d->h0 > 0.0))
        d->h0 = range / 100.0;
    if (!(d->hmax > 0.0))
        d->hmax = 4.0 * d->h0;
    if (!(d->hmin > 0.0))
        d->hmin = d->h0 / 4096.0;
    if (d->maxpts <= 0 || d->maxpts > CONT_MAXPTS)
        d->maxpts = CONT_MAXPTS;
    if (!(d->tolp > 0.0))
        d->tolp = CONT_TOLP;
    /* In q units. */
    d->h0 /= c->pscale;
    d->hmax /= c->pscale;
    d->hmin /= c->pscale;
}

static void
set_scale(cont_ctx *c, double p0, double target, const cont_opts *o)
{
    c->pscale = fabs(target - p0);
    if (!(c->pscale > 0.0))
        c->pscale = 1.0;
    c->tol = o->tol > 0.0 ? o->tol : ORBIT_TOL;
}

/* The first point of b: the orbit r at p with the tangent t; b's section
 * state from it. */
static int
first_point(const cont_ctx *c, cont_branch *b, const orbit_result *r, double p,
            const double t[3], sd_err *err)
{
    cont_point q;
    ct_make_point(c, r, p, t, 0, &q);
    b->tmpl = r->sec_st;
    b->orbits = 1;
    return ct_push_point(b, &q, r, err);
}

int
cont_start(cont_ctx *c, const orbit_result *orb, double target, const cont_opts *o,
           cont_branch *b, sd_err *err)
{
    param_value v;
    params_load(&c->base, c->pd, &v);
    double p0 = v.x;
    cont_branch_free(b);
    if (!(target != p0))
        return sd_err_set(err, SD_EINVAL, "the target equals the start value %.10g", p0);
    if (!(target >= c->pd->lo && target <= c->pd->hi))
        return sd_err_set(err, SD_EINVAL, "%s %.10g is outside its allowed values", c->pd->name,
                          target);
    set_scale(c, p0, target, o);
    b->pd = c->pd;
    b->N = orb->N;
    b->p0 = p0;
    b->target = target;
    b->plo = fmin(p0, target);
    b->phi = fmax(p0, target);
    cont_opts d;
    resolve_opts(c, b, o, &d);
    b->h = d.h0;
    int rc;
    if ((rc = ct_slot_model(c, 0, p0, err)) != SD_OK)
        return rc;
    orbit_result r0 = *orb;
    int moved;
    if ((rc = ct_reseat(c, &r0, p0, 1, &moved, err)) != SD_OK)
        return rc;
    double t[3];
    if ((rc = ct_tangent(c, &r0, p0, t, err)) != SD_OK)
        return rc;
    if ((t[2] > 0) != (target > p0))
        for (int i = 0; i < 3; i++)
            t[i] = -t[i];
    return first_point(c, b, &r0, p0, t, err);
}

int
cont_start_pd(cont_ctx *c, const cont_branch *parent, const cont_event *ev, double target,
              const cont_opts *o, cont_branch *b, sd_err *err)
{
    cont_branch_free(b);
    if (ev->type != CONT_EV_PD || !ev->located)
        return sd_err_set(err, SD_EINVAL, "branch switching needs a located period doubling");
    int N2 = 2 * parent->N;
    if (N2 > ORBIT_NMAX)
        return sd_err_set(err, SD_EINVAL, "the doubled period %d is past %d", N2, ORBIT_NMAX);
    double p0 = ev->p;
    if (!(target != p0))
        return sd_err_set(err, SD_EINVAL, "the target equals the period doubling's value");
    set_scale(c, parent->p0, parent->target, o);
    b->pd = c->pd;
    b->N = N2;
    b->p0 = p0;
    b->target = target;
    b->plo = fmin(fmin(parent->plo, target), p0);
    b->phi = fmax(fmax(parent->phi, target), p0);
    cont_opts d;
    resolve_opts(c, b, o, &d);
    b->h = d.h0;
    /* The displacement: small against the state, large against the
     * corrector's tolerance; the period-2N orbit is O(delta) from the PD
     * point in z and O(delta^2) in p, the period-N one O(delta) in p on the
     * same hyperplane, so the corrector lands on the former. */
    double scale = fmax(1e-2, fmax(fabs(ev->z[0]), fabs(ev->z[1])));
    double delta = 1e-2 * scale;
    double y0[3] = {ev->z[0], ev->z[1], p0 / c->pscale};
    int rc = SD_EFAILED;
    orbit_result r;
    double y[3];
    for (int sgn = 1; sgn >= -1; sgn -= 2) {
        double t0[3] = {sgn * ev->evec[0], sgn * ev->evec[1], 0.0};
        for (int i = 0; i < 3; i++)
            y[i] = y0[i] + delta * t0[i];
        int it;
        rc = ct_correct(c, &ev->tmpl, ev->sec, N2, y, t0, ct_dot3(t0, y), &it, err);
        if (rc == SD_EINTR)
            return rc;
        if (rc != SD_OK)
            continue;
        rc = ct_analyse(c, &ev->tmpl, ev->sec, N2, y, y[2] * c->pscale, &r, err);
        if (rc == SD_EINTR)
            return rc;
        if (rc != SD_OK)
            continue;
        /* A genuine period 2N: P^N moves the point. */
        double sep = fmax(fabs(r.x[0] - r.x[parent->N]), fabs(r.v[0] - r.v[parent->N]));
        if (sep > 0.1 * delta)
            break;
        rc = sd_err_set(err, SD_EFAILED, "the corrector fell back onto the period-%d orbit "
                        "(P^%d moves the point by %.3g only)", parent->N, parent->N, sep);
    }
    if (rc != SD_OK)
        return rc;
    double p1 = y[2] * c->pscale, t[3];
    int moved;
    if ((rc = ct_reseat(c, &r, p1, 1, &moved, err)) != SD_OK)
        return rc;
    if ((rc = ct_tangent(c, &r, p1, t, err)) != SD_OK)
        return rc;
    double dy[3] = {r.sec_st.x - y0[0], r.sec_st.v - y0[1], p1 / c->pscale - y0[2]};
    if (r.sec != ev->sec || moved)
        dy[0] = dy[1] = 0.0;
    if (ct_dot3(t, dy) < 0 || (dy[0] == 0.0 && (t[2] > 0) != (target > p0)))
        for (int i = 0; i < 3; i++)
            t[i] = -t[i];
    return first_point(c, b, &r, p1, t, err);
}

/* 1 when the 2N orbit's points repeat after N (it is the N orbit again). */
static int
merged(const orbit_result *r)
{
    if (r->N % 2)
        return 0;
    int h = r->N / 2;
    double d = 0.0, s = 1e-3;
    for (int j = 0; j < h; j++) {
        d = fmax(d, fmax(fabs(r->x[j] - r->x[j + h]), fabs(r->v[j] - r->v[j + h])));
        s = fmax(s, fmax(fabs(r->x[j]), fabs(r->v[j])));
    }
    return d < 1e-6 * s;
}

/* ===================== The run: a loop over steps =====================
 *
 * cont_run is a short loop over ct_step, CVODE's cvStep shape: each step
 * either adds a point, or is refused and shortens the step, or ends the
 * branch (b->stop with its message), and says which by one of a few
 * outcomes; what a refused part means is decided once (ct_refused). */

/* The run's state between its steps. */
typedef struct ct_run {
    cont_opts d;              /* the options, resolved */
    double h;                 /* the next step's length */
    int jumps;                /* natural steps tried at a small h */
    char seq_a[CONT_SEQ_MAX]; /* the last point's contact sequence */
    sd_err e;                 /* the last refusal's reason (a stop message quotes it) */
    sd_progress *progress;    /* one count a point */
    int rc;                   /* CT_FAIL's status (err holds its message) */
} ct_run;

/* What a step did.  The loop goes on after CT_NEXT and CT_INTR (the loop
 * head then finds the cancel flag and ends the branch: interrupted), and
 * returns after CT_FAIL; CT_NONE: ct_step_jump did not jump, the normal
 * step follows. */
enum { CT_NEXT, CT_INTR, CT_FAIL, CT_NONE };

/* A part of a step that failed with rc: interrupted, out of memory (the
 * run fails), or anything else: the step was too long. */
static int
ct_refused(ct_run *r, int rc, sd_err *err)
{
    if (rc == SD_EINTR)
        return CT_INTR;
    if (rc == SD_ENOMEM) {
        if (err != NULL)
            *err = r->e;
        r->rc = rc;
        return CT_FAIL;
    }
    r->h *= 0.5;
    return CT_NEXT;
}

/* The first point's contact sequence text, from a fresh analysis ("?" when
 * that fails). */
static void
ct_first_sequence(cont_ctx *c, cont_branch *b, ct_run *r)
{
    orbit_result r0;
    const cont_point *a = &b->pt[b->n - 1];
    int rc = ct_analyse_at(c, &b->tmpl, a->sec, b->N, a->z, a->p, &r0, &r->e);
    if (rc == CONT_ESECTION)
        rc = ct_analyse(c, &b->tmpl, a->sec, b->N, a->z, a->p, &r0, &r->e);
    if (rc == SD_OK) {
        cont_point q;
        ct_point_tests(&r0, &q, r->seq_a, sizeof r->seq_a);
    } else {
        snprintf(r->seq_a, sizeof r->seq_a, "?");
    }
}

/* The stops checked before every step: interrupted, or --max points. */
static int
ct_limits(const cont_ctx *c, cont_branch *b, const ct_run *r)
{
    if (SD_CANCELLED(c->cancel)) {
        b->stop = CONT_STOP_INTR;
        snprintf(b->msg, sizeof b->msg, "interrupted at %s %.10g, the %zu points kept",
                 c->pd->name, b->pt[b->n - 1].p, b->n);
        return 1;
    }
    if (b->n >= (size_t)r->d.maxpts) {
        b->stop = CONT_STOP_MAXPTS;
        snprintf(b->msg, sizeof b->msg, "%d points reached at %s %.10g (--max)", r->d.maxpts,
                 c->pd->name, b->pt[b->n - 1].p);
        return 1;
    }
    return 0;
}

/* At a step below hmin: a natural step across a grazing or a fold
 * (ct_jump).  CT_NEXT when it jumped (h starts again small) or found that
 * the branch ends there (b->stop), CT_NONE when it did not jump. */
static int
ct_step_jump(cont_ctx *c, cont_branch *b, ct_run *r, sd_err *err)
{
    int jumped;
    r->jumps++;
    int rc = ct_jump(c, b, r->d.tolp, &jumped, &r->e);
    if (rc == SD_EINTR || rc == SD_ENOMEM)
        return ct_refused(r, rc, err);
    if (jumped < 0) {
        const cont_event *ee = &b->ev[b->nev - 1];
        b->stop = CONT_STOP_HMIN;
        if (ee->type == CONT_EV_GRAZE && isfinite(ee->jump) && ee->jump > 1e-6)
            snprintf(b->msg, sizeof b->msg, "the branch ends at %s %.10g, a grazing "
                     "where the map jumps by %.2g (the contact sequence changes past "
                     "it): no orbit of it past that value", c->pd->name, ee->p, ee->jump);
        else
            snprintf(b->msg, sizeof b->msg, "the branch ends at %s %.10g, %s: no orbit "
                     "of it past that value (Newton at fixed %s fails beyond; the "
                     "branch folds there without a smooth turn)", c->pd->name, ee->p,
                     ee->type == CONT_EV_GRAZE ? "a grazing" : "where its derivative "
                     "is singular", c->pd->name);
        return CT_NEXT;
    }
    if (!jumped)
        return CT_NONE;
    r->h = r->d.h0 / 16.0;
    /* The last sequence text is the new orbit's. */
    orbit_result rj;
    const cont_point *qj = &b->pt[b->n - 1];
    if (ct_analyse_at(c, &b->tmpl, qj->sec, b->N, qj->z, qj->p, &rj, &r->e) == SD_OK) {
        cont_point tmp;
        ct_point_tests(&rj, &tmp, r->seq_a, sizeof r->seq_a);
    }
    sd_progress_add(r->progress, 1);
    return CT_NEXT;
}

/* After the point p was added: the branch ends there when it reached the
 * target or left the range (at_end 1 or 2), or when the orbit merged into
 * the one it doubled from (a halving located in this interval, halved its
 * event, or its points repeat: then ct_halve locates it). */
static int
ct_step_ends(cont_ctx *c, cont_branch *b, ct_run *r, const orbit_result *res, double p,
             int at_end, int halved, const integ_state *tmpl_a, sd_err *err)
{
    if (at_end) {
        b->stop = at_end == 1 ? CONT_STOP_END : CONT_STOP_RANGE;
        snprintf(b->msg, sizeof b->msg, "%s %s %.10g", at_end == 1 ? "reached" :
                 "turned back and left the range at", c->pd->name, p);
    } else if (halved >= 0) {
        b->stop = CONT_STOP_MERGE;
        snprintf(b->msg, sizeof b->msg, "the P-%d merges at %s %.10g into the P-%d it "
                 "doubled from (beyond, its points swap: the same orbit again)", b->N,
                 c->pd->name, b->ev[halved].p, b->N / 2);
    } else if (merged(res)) {
        size_t nev1 = b->nev;
        int rc = ct_halve(c, b, b->n - 2, r->d.tolp, tmpl_a, &r->e);
        if (rc == SD_EINTR || rc == SD_ENOMEM)
            return ct_refused(r, rc, err);
        b->stop = CONT_STOP_MERGE;
        if (b->nev > nev1)
            snprintf(b->msg, sizeof b->msg, "the P-%d merges at %s %.10g into the P-%d it "
                     "doubled from (its points repeat after %d periods at %.10g)", b->N,
                     c->pd->name, b->ev[b->nev - 1].p, b->N / 2, b->N / 2, p);
        else
            snprintf(b->msg, sizeof b->msg, "the orbit's points repeat after %d periods at "
                     "%s %.10g: it has merged into the P-%d it doubled from", b->N / 2,
                     c->pd->name, p, b->N / 2);
    }
    return CT_NEXT;
}

/* The section of the point just kept (res at p, tangent t) near a
 * boundary: the point again at a better one (the next interval then has
 * both ends there); SD_EINTR, or SD_OK (a reseat that fails keeps the
 * point as it is). */
static int
ct_reseat_point(cont_ctx *c, cont_branch *b, ct_run *r, const orbit_result *res, double p,
                const double t[3])
{
    int moved;
    orbit_result r2 = *res;
    int rc = ct_reseat(c, &r2, p, 0, &moved, &r->e);
    if (rc == SD_EINTR)
        return rc;
    double t2[3];
    if (rc == SD_OK && moved && ct_tangent(c, &r2, p, t2, &r->e) == SD_OK) {
        if ((t2[2] > 0) != (t[2] > 0))
            for (int i = 0; i < 3; i++)
                t2[i] = -t2[i];
        cont_point *qn = &b->pt[b->n - 1];
        qn->z[0] = r2.sec_st.x;
        qn->z[1] = r2.sec_st.v;
        qn->sec = r2.sec;
        memcpy(qn->t, t2, sizeof qn->t);
        b->tmpl = r2.sec_st;
    }
    return SD_OK;
}

/* One pseudo-arclength step of length r->h from the last point: predict
 * along its tangent, correct in the hyperplane, clip at the range's end,
 * analyse, orient the new tangent, refuse a step that left the branch,
 * keep the point, locate what changed since the last one (ct_detect),
 * reseat the section, and control the next step's length. */
static int
ct_step(cont_ctx *c, cont_branch *b, ct_run *r, sd_err *err)
{
    const cont_opts *d = &r->d;
    double h = r->h;
    const cont_point a = b->pt[b->n - 1];
    double ya[3] = {a.z[0], a.z[1], a.p / c->pscale}, y[3];
    for (int i = 0; i < 3; i++)
        y[i] = ya[i] + h * a.t[i];
    int it, rc;
    b->orbits++;
    rc = ct_correct(c, &b->tmpl, a.sec, b->N, y, a.t, ct_dot3(a.t, y), &it, &r->e);
    if (rc != SD_OK)
        return ct_refused(r, rc, err);
    /* The corrector moves the point inside the hyperplane t . (y - ya) = h;
     * moved farther than the step itself, it has left the branch (across a
     * discontinuity of the map at a grazing, Newton can land on another
     * family far away): take the step shorter. */
    double dmax = 0.0;
    for (int i = 0; i < 3; i++)
        dmax = fmax(dmax, fabs(y[i] - (ya[i] + h * a.t[i])));
    if (!(dmax <= h)) {
        r->h = h * 0.5;
        snprintf(r->e.msg, sizeof r->e.msg, "the corrector left the branch (it moved %.3g "
                 "for a step of %.3g)", dmax, h);
        return CT_NEXT;
    }
    /* Past an end of the range: the point at the end value itself. */
    double p = y[2] * c->pscale;
    int at_end = 0;
    if (p > b->phi || p < b->plo) {
        double pend = p > b->phi ? b->phi : b->plo;
        double f = (pend - a.p) / (p - a.p);
        for (int i = 0; i < 3; i++)
            y[i] = ya[i] + f * (y[i] - ya[i]);
        y[2] = pend / c->pscale;
        double nrm[3] = {0.0, 0.0, 1.0};
        rc = ct_correct(c, &b->tmpl, a.sec, b->N, y, nrm, y[2], &it, &r->e);
        if (rc != SD_OK)
            return ct_refused(r, rc, err);
        p = pend;
        at_end = pend == b->target ? 1 : 2;
    }
    orbit_result res;
    rc = ct_analyse_at(c, &b->tmpl, a.sec, b->N, y, p, &res, &r->e);
    if (rc == CONT_ESECTION)
        rc = ct_analyse(c, &b->tmpl, a.sec, b->N, y, p, &res, &r->e);
    if (rc != SD_OK)
        return ct_refused(r, rc, err);
    double t[3];
    if ((rc = ct_tangent(c, &res, p, t, &r->e)) != SD_OK)
        return ct_refused(r, rc, err);
    double sec_d[3] = {res.sec_st.x - ya[0], res.sec_st.v - ya[1], p / c->pscale - ya[2]};
    if (res.sec != a.sec)
        sec_d[0] = sec_d[1] = 0.0;
    if (ct_dot3(t, sec_d) < 0.0)
        for (int i = 0; i < 3; i++)
            t[i] = -t[i];
    /* A tangent turning by more than about 70 degrees in one step: the
     * step may have jumped to another branch; take it shorter (a fold
     * and a grazing turn it fast but smoothly at small steps). */
    if (ct_dot3(t, a.t) < 0.35 && h > 8.0 * d->hmin && !at_end) {
        r->h = h * 0.5;
        return CT_NEXT;
    }
    cont_point q;
    char seq_b[CONT_SEQ_MAX];
    ct_make_point(c, &res, p, t, it, &q);
    ct_point_tests(&res, &q, seq_b, sizeof seq_b);
    memcpy(q.t, t, sizeof q.t);
    q.iters = it;
    integ_state tmpl_a = b->tmpl;
    if ((rc = ct_push_point(b, &q, &res, err)) != SD_OK) {
        r->rc = rc;
        return CT_FAIL;
    }
    b->tmpl = res.sec_st;
    sd_progress_add(r->progress, 1);
    size_t nev0 = b->nev;
    rc = ct_detect(c, b, b->n - 2, &tmpl_a, d->tolp, h > 16.0 * d->hmin && !at_end, r->seq_a,
                   seq_b, &r->e);
    if (rc == SD_EINTR || rc == SD_ENOMEM)
        return ct_refused(r, rc, err);
    if (rc == CONT_EREJECT) {
        b->n--;
        b->nev = nev0;
        b->tmpl = tmpl_a;
        r->h = h * 0.5;
        snprintf(r->e.msg, sizeof r->e.msg, "a change between the points could not be "
                 "followed (a grazing, where the orbit's derivative is singular, or a fold)");
        return CT_NEXT;
    }
    memcpy(r->seq_a, seq_b, sizeof r->seq_a);
    int halved = -1;
    for (size_t j = nev0; j < b->nev; j++)
        if (b->ev[j].type == CONT_EV_HALVE)
            halved = (int)j;
    if (ct_reseat_point(c, b, r, &res, p, t) == SD_EINTR)
        return CT_INTR;
    /* Step control. */
    if (it <= 3)
        r->h = fmin(1.5 * h, d->hmax);
    else if (it >= 7)
        r->h = fmax(0.7 * h, d->hmin);
    return ct_step_ends(c, b, r, &res, p, at_end, halved, &tmpl_a, err);
}

int
cont_run(cont_ctx *c, cont_branch *b, const cont_opts *o, sd_progress *progress, sd_err *err)
{
    if (b->n == 0)
        return sd_err_set(err, SD_EINVAL, "continuation: no start point");
    ct_run r;
    memset(&r, 0, sizeof r);
    resolve_opts(c, b, o, &r.d);
    r.h = b->h > 0.0 ? b->h : r.d.h0;
    r.progress = progress;
    b->stop = CONT_STOP_NONE;
    b->msg[0] = '\0';
    ct_first_sequence(c, b, &r);
    while (b->stop == CONT_STOP_NONE && !ct_limits(c, b, &r)) {
        int out = CT_NONE;
        if (r.h < r.d.hmin && r.jumps < 20)
            out = ct_step_jump(c, b, &r, err);
        if (out == CT_NONE && r.h < r.d.hmin) {
            b->stop = CONT_STOP_HMIN;
            snprintf(b->msg, sizeof b->msg, "the step fell below %.3g at %s %.10g: %.120s",
                     r.d.hmin * c->pscale, c->pd->name, b->pt[b->n - 1].p, r.e.msg);
            break;
        }
        if (out == CT_NONE)
            out = ct_step(c, b, &r, err);
        if (out == CT_FAIL)
            return r.rc;
    }
    b->h = r.h;
    if (b->stop == CONT_STOP_INTR) {
        if (err != NULL)
            sd_err_set(err, SD_EINTR, "%s", b->msg);
        return SD_EINTR;
    }
    return SD_OK;
}

int
cont_orbit_at(cont_ctx *c, const cont_branch *b, double p, orbit_result *res, sd_err *err)
{
    for (size_t k = 0; k + 1 < b->n; k++) {
        const cont_point *a = &b->pt[k], *bb = &b->pt[k + 1];
        if (!((p - a->p) * (p - bb->p) <= 0.0) || a->sec != bb->sec)
            continue;
        double f = bb->p != a->p ? (p - a->p) / (bb->p - a->p) : 0.0;
        double y[3] = {a->z[0] + f * (bb->z[0] - a->z[0]), a->z[1] + f * (bb->z[1] - a->z[1]),
                       p / c->pscale};
        double nrm[3] = {0.0, 0.0, 1.0};
        int it, rc;
        /* The template of the later point holds the mode at this section. */
        integ_state tmpl;
        const model *m;
        if ((rc = cont_model(c, p, &m, err)) != SD_OK)
            return rc;
        (void)m;
        tmpl = b->tmpl;
        if ((rc = ct_correct(c, &tmpl, a->sec, b->N, y, nrm, y[2], &it, err)) != SD_OK)
            return rc;
        rc = ct_analyse_at(c, &tmpl, a->sec, b->N, y, p, res, err);
        return rc == CONT_ESECTION ? ct_analyse(c, &tmpl, a->sec, b->N, y, p, res, err) : rc;
    }
    return sd_err_set(err, SD_EINVAL, "%s %.10g is not on the branch's range", c->pd->name, p);
}
