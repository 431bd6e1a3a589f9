/* sweep.c - bifurcation sweeps: grid, chunks, threads, cache, transitions,
 * files and shards (see sweep.h). */
#include <config.h>
#include "sweep.h"

#include <errno.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include "model.h"
#include "trajectory.h"
#include "period.h"
#include "lyapunov.h"
#include "pipeline.h"
#include "reading.h"

/* Every input that reaches a point's result (its analysis), and every input
 * of the tables (a swept input means own tables), from the registry's tags. */
#define SWEEP_STAGES params_stage_inputs(SD_ST_ANALYSIS)
#define SWEEP_TABLE_STAGES params_stage_inputs(SD_ST_CONTACT)
/* Coexisting periodic orbits: Poincare points further apart than this many
 * period-detection tolerances count as different attractors. */
#define SWEEP_APART 1e3
#define SWEEP_CACHE_DEFAULT ((size_t)256 << 20)

/* ===================== Small helpers ===================== */

/* FNV-1a over n bytes, continuing h. */
static uint64_t
mix(uint64_t h, const void *data, size_t n)
{
    const unsigned char *c = data;
    for (size_t i = 0; i < n; i++) {
        h ^= c[i];
        h *= 1099511628211ull;
    }
    return h;
}

static uint64_t
mix_i(uint64_t h, int64_t v)
{
    return mix(h, &v, sizeof v);
}

static uint64_t
mix_d(uint64_t h, double v)
{
    return mix(h, &v, sizeof v);
}

/* x rounded to 12 significant decimal digits.  snprintf and strtod read
 * and write the same decimal point, so the round trip does not depend on
 * the locale. */
static double
round12(double x)
{
    char buf[48];
    if (x == 0.0 || !isfinite(x))
        return x;
    snprintf(buf, sizeof buf, "%.12g", x);
    return strtod(buf, NULL);
}

static int64_t
floor_div(int64_t a, int64_t b)
{
    int64_t q = a / b;
    return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}

/* A growable string (files and exact comparisons). */
typedef struct sbuf {
    char *s;                  /* text, owned */
    size_t n, cap;            /* length, allocated */
    int bad;                  /* 1 after an allocation failure */
} sbuf;

#ifdef __GNUC__
__attribute__((format(printf, 2, 3)))
#endif
static void
sb_printf(sbuf *b, const char *fmt, ...)
{
    va_list ap;
    if (b->bad)
        return;
    for (;;) {
        size_t room = b->cap - b->n;
        va_start(ap, fmt);
        int k = vsnprintf(b->s != NULL ? b->s + b->n : NULL, room, fmt, ap);
        va_end(ap);
        if (k < 0) {
            b->bad = 1;
            return;
        }
        if ((size_t)k < room) {
            b->n += (size_t)k;
            return;
        }
        size_t cap = 2 * b->cap + (size_t)k + 256;
        char *s = realloc(b->s, cap);
        if (s == NULL) {
            b->bad = 1;
            return;
        }
        b->s = s;
        b->cap = cap;
    }
}

/* ===================== Names ===================== */

const char *
sweep_dir_name(int dirs)
{
    switch (dirs) {
    case SWEEP_UP: return "up";
    case SWEEP_DOWN: return "down";
    case SWEEP_BOTH: return "both";
    default: return "?";
    }
}

const char *
sweep_start_name(int start)
{
    return start == SWEEP_START_FIXED ? "fixed" : "continue";
}

void
sweep_motion_name(const sweep_point *p, char *buf, size_t n)
{
    if (p->status == SWEEP_PT_FAILED)
        snprintf(buf, n, "failed");
    else if (p->status != SWEEP_PT_OK)
        snprintf(buf, n, "-");
    else if (p->period > 0)
        snprintf(buf, n, "P-%d", p->period);
    else
        snprintf(buf, n, "%s", period_class_name(p->cls));
}

void
sweep_modes_name(unsigned modes, char *buf, size_t n)
{
    size_t len = 0;
    buf[0] = '\0';
    for (int i = 0; i < INTEG_NMODES; i++)
        if (modes & (1u << i)) {
            int k = snprintf(buf + len, n - len, "%s%s", len ? "+" : "", integ_mode_name(i));
            if (k < 0 || (size_t)k >= n - len)
                break;
            len += (size_t)k;
        }
    if (len == 0)
        snprintf(buf, n, "-");
}

void
sweep_region_name(unsigned region, char *buf, size_t n)
{
    static const char *const names[4] = {"drive-double", "drive-single", "back-double",
                                         "back-single"};
    size_t len = 0;
    buf[0] = '\0';
    for (int i = 0; i < 4; i++)
        if (region & (1u << i)) {
            int k = snprintf(buf + len, n - len, "%s%s", len ? "+" : "", names[i]);
            if (k < 0 || (size_t)k >= n - len)
                break;
            len += (size_t)k;
        }
    if (len == 0)
        snprintf(buf, n, "-");
}

void
sweep_back_name(unsigned modes, char *buf, size_t n)
{
    int mesh = (modes & (1u << INTEG_MESH_K)) != 0, imp = (modes & (1u << INTEG_IMPACT_K)) != 0;
    snprintf(buf, n, "%s", mesh && imp ? "back impact+mesh" : imp ? "back impact"
                           : mesh ? "back mesh" : "");
}

void
sweep_change_name(unsigned what, char *buf, size_t n)
{
    static const struct { unsigned bit; const char *name; } words[] = {
        {SWEEP_CH_MOTION, "motion"}, {SWEEP_CH_CONTACT, "contact"},
        {SWEEP_CH_BACK_MESH, "back-mesh"}, {SWEEP_CH_BACK_IMPACT, "back-impact"},
        {SWEEP_CH_REGION, "region"}
    };
    size_t len = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < sizeof words / sizeof words[0]; i++)
        if (what & words[i].bit) {
            int k = snprintf(buf + len, n - len, "%s%s", len ? "+" : "", words[i].name);
            if (k < 0 || (size_t)k >= n - len)
                break;
            len += (size_t)k;
        }
    if (len == 0)
        snprintf(buf, n, "-");
}

/* A value in the parameter's display unit, for descriptions. */
static void
fmt_value(const param_desc *d, double x, char *buf, size_t n)
{
    param_value v = {x, 0};
    params_format_value(d, &v, buf, n);
}

void
sweep_describe(const sweep *sw, char *buf, size_t n)
{
    char a[40], b[40], h[40];
    const sweep_spec *s = &sw->spec;
    fmt_value(sw->pd, sweep_value(sw, 0), a, sizeof a);
    fmt_value(sw->pd, sweep_value(sw, sw->grid.n - 1), b, sizeof b);
    fmt_value(sw->pd, sw->grid.h, h, sizeof h);
    const char *u = sw->pd->unit;
    int unit = sw->pd->dim != SD_DIM_NONE && u[0];
    snprintf(buf, n, "%s %s..%s%s%s, %d points (step %s%s%s), %s, start %s, transient %d, "
             "keep %d, %s, %d steps, c_xi %d%s%s", s->param, a, b, unit ? " " : "", unit ? u : "",
             s->n, h, unit ? " " : "", unit ? u : "", sweep_dir_name(s->dirs),
             sweep_start_name(s->start), s->transient, s->keep,
             model_method_name(sw->base.method), sw->base.steps, sw->base.xi_factor,
             s->lyap ? ", exponent everywhere" : "", s->tables ? "" : ", h = 1 (no tables)");
}

/* ===================== Grid, chunks, keys ===================== */

static int
grid_make(sweep_grid *g, const sweep_spec *s, int integer, sd_err *err)
{
    double h = round12((s->to - s->from) / (double)(s->n - 1));
    if (!(h > 0.0) || !isfinite(h))
        return sd_err_set(err, SD_EINVAL, "sweep: the range %g..%g in %d points has no step",
                          s->from, s->to, s->n);
    if (integer) {
        double hr = floor(h + 0.5);
        if (hr < 1.0 || fabs(h - hr) > 1e-9 * hr || s->from != floor(s->from))
            return sd_err_set(err, SD_EINVAL, "sweep: %s is an integer: the step "
                              "(TO - FROM)/(N - 1) must be a whole number, got %.6g",
                              s->param, h);
        h = hr;
    }
    double q = s->from / h, kr = floor(q + 0.5), off = 0.0;
    if (fabs(s->from - kr * h) > 1e-9 * h) {
        kr = floor(q);
        off = integer ? s->from - kr * h : round12(s->from - kr * h);
    }
    if (fabs(kr) > 1e15)
        return sd_err_set(err, SD_EINVAL, "sweep: the step %g is too small for the range", h);
    g->h = h;
    g->off = off;
    g->k0 = (int64_t)kr;
    g->n = s->n;
    return SD_OK;
}

double
sweep_value(const sweep *sw, int i)
{
    double x = sw->grid.off + (double)(sw->grid.k0 + i) * sw->grid.h;
    x = sw->pd->type == SD_PT_INT ? floor(x + 0.5) : round12(x);
    /* The rounded end points may sit a hair outside the parameter's range. */
    if (x < sw->pd->lo)
        x = sw->pd->lo;
    if (x > sw->pd->hi)
        x = sw->pd->hi;
    return x;
}

static int
chunk_of(const sweep *sw, int i)
{
    return (int)floor_div(sw->grid.k0 + i, sw->spec.chunk);
}

static int
nchunks(const sweep *sw)
{
    return chunk_of(sw, sw->grid.n - 1) - chunk_of(sw, 0) + 1;
}

int
sweep_ntasks(const sweep *sw)
{
    return sw->ndir * nchunks(sw);
}

int
sweep_task_in_shard(int j, int shard_i, int shard_n)
{
    return shard_n <= 0 || j % shard_n == shard_i - 1;
}

int
sweep_task_of(const sweep *sw, int d, int i)
{
    return d * nchunks(sw) + chunk_of(sw, i) - chunk_of(sw, 0);
}

/* The grid indices [*lo, *hi] of task j, and its direction slot. */
static void
task_range(const sweep *sw, int j, int *d, int *lo, int *hi)
{
    int nc = nchunks(sw), c = chunk_of(sw, 0) + j % nc;
    int64_t a = (int64_t)c * sw->spec.chunk - sw->grid.k0;
    int64_t b = a + sw->spec.chunk - 1;
    *d = j / nc;
    *lo = a < 0 ? 0 : (int)a;
    *hi = b > sw->grid.n - 1 ? sw->grid.n - 1 : (int)b;
}

/* Key of a point at value x whose chain predecessor has key pred (0 at a
 * chunk start or with start fixed). */
static uint64_t
point_key(const sweep *sw, double x, int dir, uint64_t pred)
{
    uint64_t h = mix_d(sw->base_key, x);
    h = mix_i(h, sw->spec.start);
    h = mix_i(h, sw->spec.start == SWEEP_START_FIXED ? 0 : dir);
    h = mix(h, &pred, sizeof pred);
    return h != 0 ? h : 1;
}

/* The chain keys of every point, chunk by chunk in sweep order. */
static void
make_keys(sweep *sw)
{
    int nt = sweep_ntasks(sw);
    for (int j = 0; j < nt; j++) {
        int d, lo, hi;
        task_range(sw, j, &d, &lo, &hi);
        int up = sw->dir[d] == SWEEP_UP, step = up ? 1 : -1;
        uint64_t pred = 0;
        for (int i = up ? lo : hi; i >= lo && i <= hi; i += step) {
            sweep_point *p = &sw->pts[d][i];
            p->key = point_key(sw, p->value, sw->dir[d], pred);
            if (sw->spec.start == SWEEP_START_CONTINUE)
                pred = p->key;
        }
    }
}

static const param_desc *
find_param(const char *name, sd_err *err)
{
    for (size_t i = 0; i < params_count; i++)
        if (strcmp(params_table[i].name, name) == 0)
            return &params_table[i];
    sd_err_set(err, SD_ENOTFOUND, "sweep: unknown parameter '%s'", name);
    return NULL;
}

static void
point_clear(sweep_point *p)
{
    free(p->x);
    double value = p->value;
    uint64_t key = p->key;
    memset(p, 0, sizeof *p);
    p->value = value;
    p->key = key;
    p->lambda = NAN;
    p->settle = -1;
}

int
sweep_init(sweep *sw, const sweep_spec *spec, const sd_params *base, sd_err *err)
{
    memset(sw, 0, sizeof *sw);
    sweep_spec s = *spec;
    s.param[sizeof s.param - 1] = '\0';
    const param_desc *d = find_param(s.param, err);
    if (d == NULL)
        return SD_ENOTFOUND;
    if (d->type != SD_PT_INT && d->type != SD_PT_REAL)
        return sd_err_set(err, SD_EINVAL, "sweep: %s is not a number (a sweep needs a scalar "
                          "parameter)", d->name);
    if (strcmp(d->name, "transient") == 0 || strcmp(d->name, "keep") == 0)
        return sd_err_set(err, SD_EINVAL, "sweep: %s is part of the sweep's protocol (use "
                          "--%s), not a swept parameter", d->name, d->name);
    if ((d->stages & SWEEP_STAGES) == 0)
        return sd_err_set(err, SD_EINVAL, "sweep: %s does not change the dynamics (it feeds "
                          "the dimensional studies or the display only)", d->name);
    if (s.n < 2)
        return sd_err_set(err, SD_EINVAL, "sweep: N must be at least 2, got %d", s.n);
    if (!(s.from < s.to))
        return sd_err_set(err, SD_EINVAL, "sweep: FROM must be below TO (use --down to sweep "
                          "downwards)");
    if (s.from < d->lo || s.to > d->hi)
        return sd_err_set(err, SD_EINVAL, "sweep: the range leaves the allowed values of %s",
                          d->name);
    if (s.dirs != SWEEP_UP && s.dirs != SWEEP_DOWN && s.dirs != SWEEP_BOTH)
        return sd_err_set(err, SD_EINVAL, "sweep: unknown direction %d", s.dirs);
    if (s.start != SWEEP_START_CONTINUE && s.start != SWEEP_START_FIXED)
        return sd_err_set(err, SD_EINVAL, "sweep: unknown start policy %d", s.start);
    if (s.transient < 0 || s.keep < 2)
        return sd_err_set(err, SD_EINVAL, "sweep: transient must be >= 0 and keep >= 2 "
                          "periods (got %d and %d)", s.transient, s.keep);
    if (s.chunk <= 0)
        s.chunk = s.start == SWEEP_START_FIXED ? SWEEP_CHUNK_FIXED : SWEEP_CHUNK;
    s.lyap = s.lyap != 0;
    s.tables = s.tables != 0;
    int rc = grid_make(&sw->grid, &s, d->type == SD_PT_INT, err);
    if (rc != SD_OK)
        return rc;
    sw->spec = s;
    sw->pd = d;
    sw->base = *base;
    sw->own_tables = (d->stages & SWEEP_TABLE_STAGES) != 0;

    /* The base key: every dynamic input but the swept value; transient and
     * keep as the sweep has them. */
    sd_params q = *base;
    param_value zero = {0.0, 0};
    params_store(&q, d, &zero);
    q.transient = s.transient;
    q.keep = s.keep;
    uint64_t h = mix_i(params_hash(&q, SWEEP_STAGES), SWEEP_FORMAT);
    h = mix_i(h, s.tables);
    sw->base_key = mix(h, d->name, strlen(d->name));
    h = mix_d(sw->base_key, sw->grid.h);
    h = mix_d(h, sw->grid.off);
    h = mix_i(h, sw->grid.k0);
    h = mix_i(h, s.n);
    h = mix_i(h, s.dirs);
    h = mix_i(h, s.start);
    h = mix_i(h, s.chunk);
    sw->key = mix_i(h, s.lyap);

    /* With start fixed every point starts from rest: up, down and both
     * are the same points (their keys do not name a direction), computed
     * once in the up slot. */
    int fixed = s.start == SWEEP_START_FIXED;
    sw->ndir = s.dirs == SWEEP_BOTH && !fixed ? 2 : 1;
    sw->dir[0] = s.dirs == SWEEP_DOWN && !fixed ? SWEEP_DOWN : SWEEP_UP;
    sw->dir[1] = SWEEP_DOWN;
    for (int k = 0; k < sw->ndir; k++) {
        sw->pts[k] = calloc((size_t)s.n, sizeof *sw->pts[k]);
        if (sw->pts[k] == NULL) {
            sweep_free(sw);
            return sd_err_set(err, SD_ENOMEM, "sweep: out of memory for %d points", s.n);
        }
        for (int i = 0; i < s.n; i++) {
            sw->pts[k][i].value = sweep_value(sw, i);
            point_clear(&sw->pts[k][i]);
        }
    }
    make_keys(sw);
    return SD_OK;
}

void
sweep_free(sweep *sw)
{
    if (sw == NULL)
        return;
    for (int k = 0; k < 2; k++) {
        if (sw->pts[k] != NULL)
            for (int i = 0; i < sw->spec.n; i++)
                free(sw->pts[k][i].x);
        free(sw->pts[k]);
        sw->pts[k] = NULL;
    }
}

int
sweep_count(const sweep *sw, int d, int status)
{
    int c = 0;
    if (d < 0 || d >= sw->ndir)
        return 0;
    for (int i = 0; i < sw->spec.n; i++)
        c += sw->pts[d][i].status == status;
    return c;
}

/* ===================== Points ===================== */

/* Deep copy of src into dst (dst's own arrays are not freed). */
static int
point_copy(sweep_point *dst, const sweep_point *src)
{
    *dst = *src;
    dst->x = dst->v = NULL;
    if (src->npc > 0 && src->x != NULL) {
        dst->x = malloc(2 * (size_t)src->npc * sizeof *dst->x);
        if (dst->x == NULL) {
            dst->npc = 0;
            return SD_ENOMEM;
        }
        dst->v = dst->x + src->npc;
        memcpy(dst->x, src->x, (size_t)src->npc * sizeof *dst->x);
        memcpy(dst->v, src->v, (size_t)src->npc * sizeof *dst->v);
    } else {
        dst->npc = 0;
    }
    return SD_OK;
}

/* The same point without its Poincare points. */
static void
point_summary(sweep_point *dst, const sweep_point *src)
{
    *dst = *src;
    dst->x = dst->v = NULL;
    dst->npc = 0;
}

static int
point_fail(sweep_point *p, int code, const char *msg)
{
    point_clear(p);
    p->status = SWEEP_PT_FAILED;
    p->err = code;
    /* The reason, cut to fit (sd_err messages are longer than this field). */
    size_t len = strlen(msg);
    if (len >= sizeof p->msg)
        len = sizeof p->msg - 1;
    memcpy(p->msg, msg, len);
    p->msg[len] = '\0';
    return SD_OK;
}

/* ===================== Workspaces ===================== */

/* What one thread owns while it computes points. */
typedef struct sweep_ws {
    model m;                  /* the model of the point in hand */
    traj t;                   /* its trajectory */
    sd_pipeline pipe;         /* own tables (swept table input) */
    uint64_t steps;           /* integration intervals done by this workspace */
} sweep_ws;

static void
ws_init(sweep_ws *w)
{
    w->steps = 0;
    model_init(&w->m);
    traj_init(&w->t);
    pipe_init(&w->pipe);
}

static void
ws_free(sweep_ws *w)
{
    traj_free(&w->t);
    model_free(&w->m);
    pipe_free(&w->pipe);
}

/* Build the model of value x in w.  A refused value (bad gear pair, a
 * model that cannot be built) returns its code with the reason in err. */
static int
ws_model(sweep_ws *w, const sweep *sw, const sweep_env *env, double x, sd_err *err)
{
    sd_params p = sw->base;
    param_value v = {x, 0};
    params_store(&p, sw->pd, &v);
    p.transient = sw->spec.transient;
    p.keep = sw->spec.keep;
    const geom_pair *g = env->geom;
    const mesh_tables *tab = sw->spec.tables ? env->tables : NULL;
    if (sw->own_tables) {
        int need = sw->spec.tables || p.mesh_stiffness == SD_KW_TABLE;
        int rc = pipe_update_to(&w->pipe, &p, need ? PIPE_CONTACT : PIPE_GEOM, err);
        if (rc != SD_OK)
            return rc;
        g = &w->pipe.geom;
        tab = need ? &w->pipe.mesh : NULL;
    }
    return model_build(&w->m, &p, g, tab, err);
}

/* The boundary-contact region and the contact entries of the window from
 * the event log. */
static void
window_events(const traj *t, int64_t m_from, sweep_point *out)
{
    for (size_t i = 0; i < traj_nevents(t); i++) {
        const integ_event *e = traj_event_at(t, i);
        if (e->m < m_from)
            continue;
        if (e->type == INTEG_EV_IMPACT || e->type == INTEG_EV_CONTACT) {
            int bit = 2 * (e->side == MODEL_BACK) + (e->zone == PC_SINGLE);
            out->region |= 1u << bit;
        }
        if (e->type == INTEG_EV_CONTACT)
            out->contacts[e->side == MODEL_BACK]++;
    }
}

/*
 * The top exponent of p from its end state with the model in w: Benettin
 * (MODEL.md 7), except with an adaptive method and impacts off, where the
 * variational method is used.  The two Benettin copies each run their own
 * step-size control, whose error (of the order of tol per step) enters a
 * separation of only d0 = 1e-8 and biases the estimate upward: at rk8pd,
 * tol 1e-9, omega 0.78, Benettin gave +0.95 where the variational method
 * (and Benettin at rk4) give -0.0012 per unit tau.
 */
static int
point_lyap(sweep_ws *w, const sweep *sw, sweep_point *p, const sd_cancel *cancel, sd_err *err)
{
    lyap_result lr;
    sd_err e;
    int rc;
    if (w->m.method != SD_METHOD_RK4 && w->m.impacts == SD_IMPACTS_OFF)
        rc = lyap_variational(&w->m, &p->end, sw->spec.keep, cancel, &lr, &e);
    else
        rc = lyap_benettin(&w->m, &p->end, sw->spec.keep, 0.0, cancel, &lr, &e);
    if (rc == SD_EINTR || rc == SD_ENOMEM) {
        if (err != NULL)
            *err = e;
        return rc;
    }
    p->have_lambda = rc == SD_OK;
    p->lambda = rc == SD_OK ? lr.lambda : NAN;
    /* Benettin integrates two copies over every interval, the variational
     * method one (with its tangent). */
    int copies = w->m.method != SD_METHOD_RK4 && w->m.impacts == SD_IMPACTS_OFF ? 1 : 2;
    w->steps += (uint64_t)lr.periods * (uint64_t)w->m.nivl * (uint64_t)copies;
    /* Converging points keep their class: the exponent is stored with them,
     * the Poincare points say the motion has not settled. */
    if (p->cls != PERIOD_CONVERGING)
        p->cls = period_classify(p->period, p->have_lambda, p->lambda, w->m.lyap_tol);
    return SD_OK;
}

/*
 * Compute the point at value x into out (out->key already set) from start
 * (NULL: the fixed initial state).  A point that fails is stored as failed
 * and SD_OK returned; SD_EINTR and SD_ENOMEM leave out missing.
 */
static int
point_compute(sweep_ws *w, const sweep *sw, const sweep_env *env, double x,
              const integ_state *start, int want_lambda, sweep_point *out, sd_err *err)
{
    sd_err e;
    int rc;
    uint64_t key = out->key;
    out->value = x;
    point_clear(out);
    if ((rc = ws_model(w, sw, env, x, &e)) != SD_OK) {
        if (rc == SD_ENOMEM)
            goto hard;
        return point_fail(out, rc, e.msg);
    }
    traj *t = &w->t;
    if ((rc = traj_reset(t, &w->m, &e)) != SD_OK)
        return point_fail(out, rc, e.msg);
    /* integrate.c resets GSL's evolve at every interval start, so a point
     * never inherits the last derivative of the thread's previous point. */
    if (start != NULL) {
        /* Natural continuation: the whole state of the predecessor (mode,
         * impact episode, pulses), with this point's logs. */
        t->st = *start;
        t->cnt.modes = 1u << t->st.mode;
    }
    int64_t m0 = t->st.m;
    /* The point keeps the extremes of the kept periods only (t->last after
     * the second run): the transient needs no in-step peaks. */
    t->ws.no_peaks = 1;
    rc = traj_run(t, &w->m, sw->spec.transient, env->cancel, &e);
    t->ws.no_peaks = 0;
    w->steps += t->last.steps;
    if (rc == SD_OK) {
        rc = traj_run(t, &w->m, sw->spec.keep, env->cancel, &e);
        w->steps += t->last.steps;
    }
    if (rc == SD_EINTR || rc == SD_ENOMEM)
        goto hard;
    if (rc != SD_OK)
        return point_fail(out, rc, e.msg);

    size_t n = traj_npoints(t), keep = (size_t)sw->spec.keep;
    const traj_point *pts = traj_points(t), *win = pts + (n - keep);
    double tol = period_tol_abs(&w->m);
    period_fit fit;
    period_fit_points(win, keep, PERIOD_PMAX, tol, &fit);
    out->period = fit.p;
    out->resid = fit.resid;
    if (out->period > 0) {
        int64_t i = period_transient(pts, n, out->period, tol, PERIOD_WINDOW);
        out->settle = i >= 0 ? pts[i].m - m0 : -1;
    }
    out->modes = t->last.modes;
    out->pmax = t->last.pmax;
    int64_t m_from = t->st.m - (int64_t)keep;
    traj_istats st;
    traj_impact_stats(t, m_from, &st);
    for (int j = 0; j < 2; j++) {
        for (int z = 0; z < 2; z++)
            out->impacts[j][z] = st.impact[j][z];
        out->run_max[j] = st.run_max[j];
        out->run_mean[j] = st.run_mean[j];
        out->no_capture[j] = st.no_capture[j];
        out->per_period[j] = st.per_period[j];
    }
    window_events(t, m_from, out);
    out->end = t->st;
    out->x = malloc(2 * keep * sizeof *out->x);
    if (out->x == NULL) {
        rc = sd_err_set(&e, SD_ENOMEM, "out of memory for the Poincare points");
        goto hard;
    }
    out->v = out->x + keep;
    for (size_t i = 0; i < keep; i++) {
        out->x[i] = win[i].x;
        out->v[i] = win[i].v;
    }
    out->npc = (int)keep;
    out->status = SWEEP_PT_OK;
    out->cls = fit.converging ? PERIOD_CONVERGING
                              : period_classify(out->period, 0, NAN, w->m.lyap_tol);
    if (want_lambda || out->period == 0) {
        rc = point_lyap(w, sw, out, env->cancel, &e);
        if (rc != SD_OK)
            goto hard;
    }
    out->key = key;
    return SD_OK;

hard:
    point_clear(out);
    out->key = key;
    if (err != NULL)
        *err = e;
    return rc;
}

/* ===================== The cache ===================== */

typedef struct cache_ent {
    struct cache_ent *next;   /* bucket chain */
    uint64_t stamp;           /* last use (eviction order) */
    size_t bytes;             /* size of this block */
    sweep_point pt;           /* the point; pt.x points into this block */
} cache_ent;

struct sweep_cache {
    cache_ent **bucket;       /* nbucket chains, owned */
    size_t nbucket;           /* a power of two */
    size_t count;             /* points held */
    size_t bytes, max_bytes;  /* held, budget */
    uint64_t clock;           /* use counter */
    unsigned long hits;       /* lookups that found their point (serial lookups only) */
    unsigned long misses;     /* lookups that did not */
};

sweep_cache *
sweep_cache_alloc(size_t max_bytes)
{
    sweep_cache *c = calloc(1, sizeof *c);
    if (c == NULL)
        return NULL;
    c->nbucket = 1024;
    c->bucket = calloc(c->nbucket, sizeof *c->bucket);
    if (c->bucket == NULL) {
        free(c);
        return NULL;
    }
    c->max_bytes = max_bytes > 0 ? max_bytes : SWEEP_CACHE_DEFAULT;
    return c;
}

void
sweep_cache_clear(sweep_cache *c)
{
    if (c == NULL)
        return;
    for (size_t b = 0; b < c->nbucket; b++) {
        cache_ent *e = c->bucket[b];
        while (e != NULL) {
            cache_ent *nx = e->next;
            free(e);
            e = nx;
        }
        c->bucket[b] = NULL;
    }
    c->count = c->bytes = 0;
}

void
sweep_cache_free(sweep_cache *c)
{
    if (c == NULL)
        return;
    sweep_cache_clear(c);
    free(c->bucket);
    free(c);
}

void
sweep_cache_stats(const sweep_cache *c, size_t *points, size_t *bytes, unsigned long *hits,
                  unsigned long *misses)
{
    *points = c != NULL ? c->count : 0;
    *bytes = c != NULL ? c->bytes : 0;
    *hits = c != NULL ? c->hits : 0;
    *misses = c != NULL ? c->misses : 0;
}

/* The entry of key, or NULL; touch (stamp and count) only when asked:
 * lookups from inside a parallel region must not write. */
static const sweep_point *
cache_get(sweep_cache *c, uint64_t key, int touch)
{
    if (c == NULL)
        return NULL;
    for (cache_ent *e = c->bucket[key & (c->nbucket - 1)]; e != NULL; e = e->next)
        if (e->pt.key == key) {
            if (touch) {
                e->stamp = ++c->clock;
                c->hits++;
            }
            return &e->pt;
        }
    if (touch)
        c->misses++;
    return NULL;
}

static int
cmp_stamp(const void *a, const void *b)
{
    uint64_t x = (*(cache_ent *const *)a)->stamp, y = (*(cache_ent *const *)b)->stamp;
    return x < y ? -1 : x > y;
}

/* Drop the least recently used points until a quarter of the budget is free. */
static void
cache_evict(sweep_cache *c)
{
    cache_ent **all = malloc(c->count * sizeof *all);
    size_t n = 0;
    if (all == NULL) {
        sweep_cache_clear(c);
        return;
    }
    for (size_t b = 0; b < c->nbucket; b++)
        for (cache_ent *e = c->bucket[b]; e != NULL; e = e->next)
            all[n++] = e;
    qsort(all, n, sizeof *all, cmp_stamp);
    size_t target = c->max_bytes / 4 * 3;
    for (size_t i = 0; i < n && c->bytes > target; i++) {
        cache_ent *e = all[i];
        cache_ent **pp = &c->bucket[e->pt.key & (c->nbucket - 1)];
        while (*pp != e)
            pp = &(*pp)->next;
        *pp = e->next;
        c->bytes -= e->bytes;
        c->count--;
        free(e);
    }
    free(all);
}

static void
cache_grow(sweep_cache *c)
{
    size_t nb = 2 * c->nbucket;
    cache_ent **b = calloc(nb, sizeof *b);
    if (b == NULL)
        return;               /* longer chains, still correct */
    for (size_t i = 0; i < c->nbucket; i++) {
        cache_ent *e = c->bucket[i];
        while (e != NULL) {
            cache_ent *nx = e->next;
            size_t k = e->pt.key & (nb - 1);
            e->next = b[k];
            b[k] = e;
            e = nx;
        }
    }
    free(c->bucket);
    c->bucket = b;
    c->nbucket = nb;
}

/* Put a copy of p (a result: OK or failed) in the cache, replacing an older
 * entry of the same key. */
static int
cache_put(sweep_cache *c, const sweep_point *p)
{
    if (c == NULL || (p->status != SWEEP_PT_OK && p->status != SWEEP_PT_FAILED))
        return SD_OK;
    size_t npc = p->x != NULL ? (size_t)p->npc : 0;
    size_t bytes = sizeof(cache_ent) + 2 * npc * sizeof(double);
    cache_ent *e = malloc(bytes);
    if (e == NULL)
        return SD_ENOMEM;
    e->bytes = bytes;
    e->stamp = ++c->clock;
    e->pt = *p;
    e->pt.npc = (int)npc;
    e->pt.x = npc ? (double *)(e + 1) : NULL;
    e->pt.v = npc ? e->pt.x + npc : NULL;
    if (npc) {
        memcpy(e->pt.x, p->x, npc * sizeof(double));
        memcpy(e->pt.v, p->v, npc * sizeof(double));
    }
    cache_ent **pp = &c->bucket[p->key & (c->nbucket - 1)];
    for (; *pp != NULL; pp = &(*pp)->next)
        if ((*pp)->pt.key == p->key) {
            cache_ent *old = *pp;
            e->next = old->next;
            *pp = e;
            c->bytes += bytes - old->bytes;
            free(old);
            goto done;
        }
    e->next = c->bucket[p->key & (c->nbucket - 1)];
    c->bucket[p->key & (c->nbucket - 1)] = e;
    c->count++;
    c->bytes += bytes;
    if (c->count > 2 * c->nbucket)
        cache_grow(c);
done:
    if (c->bytes > c->max_bytes)
        cache_evict(c);
    return SD_OK;
}

int
sweep_cache_put_all(sweep_cache *c, const sweep *sw, sd_err *err)
{
    for (int d = 0; d < sw->ndir; d++)
        for (int i = 0; i < sw->spec.n; i++)
            if (cache_put(c, &sw->pts[d][i]) != SD_OK)
                return sd_err_set(err, SD_ENOMEM, "sweep cache: out of memory");
    return SD_OK;
}

/* ===================== Running ===================== */

static int
nthreads(const sweep_env *env, int ntasks)
{
    int nt = env->threads;
#ifdef _OPENMP
    if (nt <= 0)
        nt = omp_get_max_threads();
#else
    nt = 1;
#endif
    if (nt > ntasks)
        nt = ntasks;
    return nt > 0 ? nt : 1;
}

static void
progress_add(const sweep_env *env, long k)
{
    if (env->progress != NULL)
        __atomic_fetch_add(&env->progress->done, k, __ATOMIC_RELAXED);
}

/* The environment gives what the sweep reads. */
static int
env_check(const sweep *sw, const sweep_env *env, sd_err *err)
{
    if (!sw->own_tables && (env->geom == NULL || (sw->spec.tables && env->tables == NULL)))
        return sd_err_set(err, SD_EINVAL, "sweep: the geometry%s of the base parameters "
                          "must be given", sw->spec.tables ? " and the tables" : "");
    return SD_OK;
}

/* Does the point need work?  1: compute it; 2: only its exponent. */
static int
point_need(const sweep *sw, const sweep_point *p)
{
    if (p->status == SWEEP_PT_MISSING)
        return 1;
    if (p->status == SWEEP_PT_OK && sw->spec.lyap && !p->have_lambda)
        return 2;
    return 0;
}

/* One task: the points of a chunk in sweep order, the first from the
 * fixed state, each further one from its predecessor's end state
 * (start continue).  fresh[i] is set for the points computed here. */
static int
run_task(sweep_ws *w, sweep *sw, const sweep_env *env, int j, unsigned char *fresh,
         long *computed, long *added, sd_err *err)
{
    int d, lo, hi;
    task_range(sw, j, &d, &lo, &hi);
    int up = sw->dir[d] == SWEEP_UP, step = up ? 1 : -1;
    const integ_state *prev = NULL;
    for (int i = up ? lo : hi; i >= lo && i <= hi; i += step) {
        sweep_point *p = &sw->pts[d][i];
        int need = point_need(sw, p);
        int rc = SD_OK;
        if (need && SD_CANCELLED(env->cancel))
            return sd_err_set(err, SD_EINTR, "interrupted");
        if (need == 1) {
            rc = point_compute(w, sw, env, p->value, prev, sw->spec.lyap, p, err);
            if (rc == SD_OK) {
                fresh[i] = 1;
                (*computed)++;
            }
        } else if (need == 2) {
            /* A cached point without its exponent: the model again (it was
             * built once for this value, so it builds), then Benettin from
             * the stored end state. */
            sd_err e;
            int mrc = ws_model(w, sw, env, p->value, &e);
            if (mrc == SD_ENOMEM) {
                rc = mrc;
                if (err != NULL)
                    *err = e;
            } else if (mrc == SD_OK && (rc = point_lyap(w, sw, p, env->cancel, err)) == SD_OK) {
                fresh[i] = 1;
                (*added)++;
            }
        }
        if (rc != SD_OK)
            return rc;
        if (need)
            progress_add(env, 1);
        prev = sw->spec.start == SWEEP_START_CONTINUE && p->status == SWEEP_PT_OK ? &p->end
                                                                                  : NULL;
    }
    return SD_OK;
}

int
sweep_run(sweep *sw, const sweep_env *env, sd_err *err)
{
    int nt = sweep_ntasks(sw), n = sw->spec.n, rc = SD_OK;
    sw->computed = sw->reused = sw->lyap_added = sw->missing = 0;
    sw->steps = 0;
    sw->shard_i = env->shard_n > 0 ? env->shard_i : 0;
    sw->shard_n = env->shard_n > 0 ? env->shard_n : 0;
    if (env->shard_n > 0 && (env->shard_i < 1 || env->shard_i > env->shard_n))
        return sd_err_set(err, SD_EINVAL, "sweep: shard %d/%d does not exist", env->shard_i,
                          env->shard_n);
    if (env_check(sw, env, err) != SD_OK)
        return SD_EINVAL;
    unsigned char *fresh = calloc((size_t)(2 * n), 1);
    int *todo = malloc((size_t)nt * sizeof *todo);
    if (fresh == NULL || todo == NULL) {
        free(fresh);
        free(todo);
        return sd_err_set(err, SD_ENOMEM, "sweep: out of memory");
    }

    /* Take what the cache holds; list the tasks with work left. */
    int ntodo = 0;
    long total = 0;
    for (int j = 0; j < nt; j++) {
        if (!sweep_task_in_shard(j, env->shard_i, env->shard_n))
            continue;
        int d, lo, hi, work = 0;
        task_range(sw, j, &d, &lo, &hi);
        for (int i = lo; i <= hi; i++) {
            sweep_point *p = &sw->pts[d][i];
            if (p->status == SWEEP_PT_MISSING) {
                const sweep_point *c = cache_get(env->cache, p->key, 1);
                if (c != NULL && c->value == p->value) {
                    if (point_copy(p, c) != SD_OK) {
                        rc = sd_err_set(err, SD_ENOMEM, "sweep: out of memory");
                        goto out;
                    }
                    sw->reused++;
                }
            }
            if (point_need(sw, p)) {
                work = 1;
                total++;
            }
        }
        if (work)
            todo[ntodo++] = j;
    }
    if (env->progress != NULL) {
        __atomic_store_n(&env->progress->done, 0, __ATOMIC_RELAXED);
        __atomic_store_n(&env->progress->total, total, __ATOMIC_RELAXED);
        __atomic_store_n(&env->progress->active, 1, __ATOMIC_RELAXED);
    }
    sw->threads = nthreads(env, ntodo);

    /* The tasks, dynamically scheduled; the first failure in task order wins,
     * so the error reported does not depend on the threads either. */
    int first = INT_MAX;
    long computed = 0, added = 0;
    uint64_t steps = 0;
    sd_err first_err;
    sd_err_clear(&first_err);
#pragma omp parallel num_threads(sw->threads) reduction(+ : computed, added, steps)
    {
        sweep_ws w;
        ws_init(&w);
#pragma omp for schedule(dynamic, 1)
        for (int q = 0; q < ntodo; q++) {
            sd_err e;
            int d, lo, hi;
            task_range(sw, todo[q], &d, &lo, &hi);
            int trc = run_task(&w, sw, env, todo[q], fresh + (size_t)d * (size_t)n, &computed,
                               &added, &e);
            if (trc != SD_OK) {
#pragma omp critical(sweep_first_error)
                {
                    if (q < first) {
                        first = q;
                        first_err = e;
                        first_err.code = trc;
                    }
                }
            }
        }
        steps += w.steps;
        ws_free(&w);
    }
    sw->computed = computed;
    sw->lyap_added = added;
    sw->steps = steps;
    if (first != INT_MAX) {
        rc = first_err.code;
        if (err != NULL)
            *err = first_err;
        /* An interruption takes precedence in the message. */
        if (SD_CANCELLED(env->cancel) && rc != SD_ENOMEM)
            rc = sd_err_set(err, SD_EINTR, "interrupted");
    }

    /* Put the new results in the cache (serially: the cache has no lock). */
    for (int d = 0; d < sw->ndir; d++)
        for (int i = 0; i < n; i++)
            if (fresh[(size_t)d * (size_t)n + (size_t)i]
                && cache_put(env->cache, &sw->pts[d][i]) != SD_OK && rc == SD_OK)
                rc = sd_err_set(err, SD_ENOMEM, "sweep cache: out of memory");
    for (int j = 0; j < nt; j++) {
        if (!sweep_task_in_shard(j, env->shard_i, env->shard_n))
            continue;
        int d, lo, hi;
        task_range(sw, j, &d, &lo, &hi);
        for (int i = lo; i <= hi; i++)
            sw->missing += sw->pts[d][i].status == SWEEP_PT_MISSING;
    }
out:
    if (env->progress != NULL)
        __atomic_store_n(&env->progress->active, 0, __ATOMIC_RELAXED);
    free(fresh);
    free(todo);
    return rc;
}

/* ===================== Reading results ===================== */

unsigned
sweep_compare_points(const sweep_point *a, const sweep_point *b)
{
    if (a->status == SWEEP_PT_MISSING || b->status == SWEEP_PT_MISSING)
        return 0;
    if (a->status != b->status)
        return SWEEP_CH_MOTION;
    if (a->status == SWEEP_PT_FAILED)
        return 0;
    unsigned what = 0;
    if (a->cls != b->cls || a->period != b->period)
        what |= SWEEP_CH_MOTION;
    if (a->modes != b->modes)
        what |= SWEEP_CH_CONTACT;
    if ((a->modes ^ b->modes) & (1u << INTEG_MESH_K))
        what |= SWEEP_CH_BACK_MESH;
    if ((a->modes ^ b->modes) & (1u << INTEG_IMPACT_K))
        what |= SWEEP_CH_BACK_IMPACT;
    if (a->region != b->region)
        what |= SWEEP_CH_REGION;
    return what;
}

/* The period-detection tolerance at point value x. */
static double
tol_at(const sweep *sw, double x)
{
    sd_params p = sw->base;
    param_value v = {x, 0};
    params_store(&p, sw->pd, &v);
    return p.period_tol * (p.D > 0.0 ? p.D : 1.0);
}

int
sweep_dirs_differ(const sweep *sw, int i)
{
    if (sw->ndir < 2 || i < 0 || i >= sw->spec.n)
        return 0;
    const sweep_point *a = &sw->pts[0][i], *b = &sw->pts[1][i];
    if (a->status != SWEEP_PT_OK || b->status != SWEEP_PT_OK)
        return a->status != b->status && a->status != SWEEP_PT_MISSING
               && b->status != SWEEP_PT_MISSING;
    if (sweep_compare_points(a, b) != 0)
        return 1;
    if (a->period == 0 || a->npc < a->period || b->npc < b->period)
        return 0;
    /* The same kind of periodic orbit: are the orbits the same? */
    double thr = SWEEP_APART * tol_at(sw, a->value), worst = 0.0;
    for (int u = 0; u < a->period; u++) {
        double best = HUGE_VAL;
        for (int k = 0; k < b->period; k++) {
            double dd = fmax(fabs(a->x[u] - b->x[k]), fabs(a->v[u] - b->v[k]));
            best = fmin(best, dd);
        }
        worst = fmax(worst, best);
    }
    return worst > thr;
}

/* ===================== Transitions ===================== */

/* A growable list of points computed during bisections. */
typedef struct plist {
    sweep_point *p;           /* n points, owned (with their arrays) */
    size_t n, cap;            /* points held, allocated */
} plist;

/* Room for one more element of size `size` in *buf (n held, *cap
 * allocated; the first allocation holds `first`). */
static int
grow_one(void **buf, size_t *cap, size_t n, size_t size, size_t first)
{
    if (n < *cap)
        return SD_OK;
    size_t c = *cap ? 2 * *cap : first;
    void *q = realloc(*buf, c * size);
    if (q == NULL)
        return SD_ENOMEM;
    *buf = q;
    *cap = c;
    return SD_OK;
}

static int
plist_push(plist *l, sweep_point *p)
{
    void *buf = l->p;
    int rc = grow_one(&buf, &l->cap, l->n, sizeof *l->p, 16);
    l->p = buf;
    if (rc != SD_OK)
        return rc;
    l->p[l->n++] = *p;       /* takes over the arrays */
    return SD_OK;
}

/* A growable list of located transitions (those of one grid interval). */
typedef struct tlist {
    sweep_transition *t;      /* n transitions, owned */
    size_t n, cap;            /* held, allocated */
} tlist;

static int
tlist_push(tlist *l, const sweep_transition *t)
{
    void *buf = l->t;
    int rc = grow_one(&buf, &l->cap, l->n, sizeof *l->t, 4);
    l->t = buf;
    if (rc != SD_OK)
        return rc;
    l->t[l->n++] = *t;
    return SD_OK;
}

/* Nested splits (a midpoint unlike both ends) followed at most; past that
 * the bracket narrows on the side swept first only.  Each split halves
 * the bracket, so 64 is reached only with a tolerance below 2^-64 of the
 * step: never with a sane --refine. */
#define SWEEP_SPLIT_MAX 64

/* What the bisection of one grid interval works with. */
typedef struct bis_ctx {
    sweep_ws *w;              /* the thread's workspace */
    const sweep *sw;
    const sweep_env *env;
    double tol;               /* bracket width sought (storage unit) */
    const sweep_transition *grid; /* the grid interval: dir, i, chunk_start */
    plist *fresh;             /* midpoints computed here (for the cache) */
    tlist *out;               /* transitions located, in order of value */
    int pending;              /* midpoints not yet counted in a transition */
} bis_ctx;

/* The transition between a (swept first) and b, as bracketed now. */
static int
emit(bis_ctx *c, const sweep_point *a, const sweep_point *b)
{
    sweep_transition t = *c->grid;
    int integer = c->sw->pd->type == SD_PT_INT;
    point_summary(&t.before, a);
    point_summary(&t.after, b);
    t.lo = fmin(a->value, b->value);
    t.hi = fmax(a->value, b->value);
    t.value = 0.5 * (t.lo + t.hi);
    t.refined = c->tol > 0.0 && (t.hi - t.lo <= c->tol || (integer && t.hi - t.lo <= 1.0));
    t.what = sweep_compare_points(a, b);
    if (t.what == 0)
        t.what = SWEEP_CH_MOTION;   /* only a failure status differed */
    t.chunk_start = 0;        /* set on one of the interval's (sweep_transitions) */
    t.bisections = c->pending;
    c->pending = 0;
    return tlist_push(c->out, &t);
}

/* The midpoint vm of a bracket whose side swept first is a: from the cache,
 * or computed (continuing from a with start continue) and kept in
 * c->fresh.  *m is a summary (no Poincare points). */
static int
midpoint(bis_ctx *c, const sweep_point *a, double vm, sweep_point *m, sd_err *err)
{
    const sweep *sw = c->sw;
    int cont = sw->spec.start == SWEEP_START_CONTINUE && a->status == SWEEP_PT_OK;
    memset(m, 0, sizeof *m);
    m->key = point_key(sw, vm, c->grid->dir, cont ? a->key : 0);
    const sweep_point *hit = cache_get(c->env->cache, m->key, 0);
    c->pending++;
    if (hit != NULL && hit->value == vm) {
        point_summary(m, hit);
        return SD_OK;
    }
    int rc = point_compute(c->w, sw, c->env, vm, cont ? &a->end : NULL, sw->spec.lyap, m, err);
    if (rc != SD_OK) {
        c->pending--;
        return rc;
    }
    sweep_point keep = *m;
    if (plist_push(c->fresh, &keep) != SD_OK) {
        free(m->x);
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    }
    m->x = m->v = NULL;
    m->npc = 0;
    return SD_OK;
}

/*
 * Locate every change between a (the side swept first) and b that a
 * midpoint sees.  A midpoint like one end moves that end; a midpoint
 * unlike both ends holds a change on each side, and both halves are
 * followed, the one of lower values first, so that the list stays in
 * order of value.  A change that reverts inside a bracket (A -> B -> A
 * with both ends A) is not seen.  On an error the brackets reached are
 * still listed (unrefined).
 */
static int
locate(bis_ctx *c, sweep_point a, sweep_point b, int depth, sd_err *err)
{
    int integer = c->sw->pd->type == SD_PT_INT, rc;
    while (c->tol > 0.0 && fabs(b.value - a.value) > c->tol) {
        double vm = 0.5 * (a.value + b.value);
        if (integer)
            vm = floor(vm);
        if (vm == a.value || vm == b.value || !isfinite(vm))
            break;
        sweep_point m;
        if (SD_CANCELLED(c->env->cancel))
            rc = sd_err_set(err, SD_EINTR, "interrupted");
        else
            rc = midpoint(c, &a, vm, &m, err);
        if (rc != SD_OK) {
            emit(c, &a, &b);
            return rc;
        }
        if (sweep_compare_points(&m, &a) == 0) {
            a = m;
        } else if (sweep_compare_points(&m, &b) == 0 || depth >= SWEEP_SPLIT_MAX) {
            b = m;
        } else {
            /* A change on each side of m.  The lower half first. */
            int up = a.value < b.value;
            rc = up ? locate(c, a, m, depth + 1, err) : locate(c, m, b, depth + 1, err);
            if (rc != SD_OK) {
                if (up)
                    emit(c, &m, &b);
                else
                    emit(c, &a, &m);
                return rc;
            }
            return up ? locate(c, m, b, depth + 1, err) : locate(c, a, m, depth + 1, err);
        }
    }
    if (emit(c, &a, &b) != SD_OK)
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    return SD_OK;
}

int
sweep_transitions(const sweep *sw, const sweep_env *env, double tol, sweep_transition **list,
                  size_t *nlist, sd_err *err)
{
    size_t cap = 16, n = 0;
    *list = NULL;
    *nlist = 0;
    if (env_check(sw, env, err) != SD_OK)
        return SD_EINVAL;
    /* The grid intervals whose ends differ. */
    sweep_transition *tr = malloc(cap * sizeof *tr);
    if (tr == NULL)
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    for (int d = 0; d < sw->ndir; d++) {
        int up = sw->dir[d] == SWEEP_UP;
        for (int i = 0; i + 1 < sw->spec.n; i++) {
            const sweep_point *lo = &sw->pts[d][i], *hi = &sw->pts[d][i + 1];
            if (lo->status == SWEEP_PT_MISSING || hi->status == SWEEP_PT_MISSING)
                continue;
            if (sweep_compare_points(lo, hi) == 0 && lo->status == hi->status)
                continue;
            if (n == cap) {
                sweep_transition *t2 = realloc(tr, 2 * cap * sizeof *tr);
                if (t2 == NULL) {
                    free(tr);
                    return sd_err_set(err, SD_ENOMEM, "out of memory");
                }
                tr = t2;
                cap *= 2;
            }
            sweep_transition *t = &tr[n++];
            memset(t, 0, sizeof *t);
            t->dir = sw->dir[d];
            t->i = i;
            point_summary(&t->before, up ? lo : hi);
            point_summary(&t->after, up ? hi : lo);
            t->lo = lo->value;
            t->hi = hi->value;
            t->value = 0.5 * (t->lo + t->hi);
            t->what = sweep_compare_points(lo, hi);
            t->chunk_start = sw->spec.start == SWEEP_START_CONTINUE
                             && chunk_of(sw, i) != chunk_of(sw, i + 1);
        }
    }
    /* One task per grid interval; each lists its changes, which are joined
     * in interval order afterwards, so the list does not depend on the
     * threads.  Lookups in the cache do not write; the new midpoints go in
     * after the parallel region. */
    plist *fresh = calloc(n > 0 ? n : 1, sizeof *fresh);
    tlist *found = calloc(n > 0 ? n : 1, sizeof *found);
    if (fresh == NULL || found == NULL) {
        free(fresh);
        free(found);
        free(tr);
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    }
    int rc = SD_OK, first = INT_MAX;
    sd_err first_err;
    sd_err_clear(&first_err);
    if (env->progress != NULL) {
        __atomic_store_n(&env->progress->done, 0, __ATOMIC_RELAXED);
        __atomic_store_n(&env->progress->total, (long)n, __ATOMIC_RELAXED);
        __atomic_store_n(&env->progress->active, 1, __ATOMIC_RELAXED);
    }
    int nn = (int)n;
#pragma omp parallel num_threads(nthreads(env, nn))
    {
        sweep_ws w;
        ws_init(&w);
#pragma omp for schedule(dynamic, 1)
        for (int q = 0; q < nn; q++) {
            sd_err e;
            bis_ctx c = {&w, sw, env, tol, &tr[q], &fresh[q], &found[q], 0};
            int trc = locate(&c, tr[q].before, tr[q].after, 0, &e);
            /* The midpoints continue from the side swept first, so where the
             * later grid point starts a chunk from rest, the last change in
             * sweep order is the one that may be a jump to another
             * attractor (up: the highest; down: the lowest). */
            if (tr[q].chunk_start && found[q].n > 0)
                found[q].t[tr[q].dir == SWEEP_UP ? found[q].n - 1 : 0].chunk_start = 1;
            progress_add(env, 1);
            if (trc != SD_OK) {
#pragma omp critical(sweep_first_error)
                {
                    if (q < first) {
                        first = q;
                        first_err = e;
                        first_err.code = trc;
                    }
                }
            }
        }
        ws_free(&w);
    }
    if (first != INT_MAX) {
        rc = first_err.code;
        if (err != NULL)
            *err = first_err;
    }
    for (size_t q = 0; q < n; q++) {
        for (size_t k = 0; k < fresh[q].n; k++) {
            if (cache_put(env->cache, &fresh[q].p[k]) != SD_OK && rc == SD_OK)
                rc = sd_err_set(err, SD_ENOMEM, "sweep cache: out of memory");
            free(fresh[q].p[k].x);
        }
        free(fresh[q].p);
    }
    free(fresh);
    /* Join the lists; an interval whose list could not be made (out of
     * memory before its first entry) keeps its grid bracket. */
    size_t total = 0;
    for (size_t q = 0; q < n; q++)
        total += found[q].n > 0 ? found[q].n : 1;
    sweep_transition *all = malloc((total > 0 ? total : 1) * sizeof *all);
    if (all == NULL) {
        if (rc == SD_OK)
            rc = sd_err_set(err, SD_ENOMEM, "out of memory");
        all = tr;             /* the grid brackets */
        total = n;
        tr = NULL;
    } else {
        size_t k = 0;
        for (size_t q = 0; q < n; q++) {
            if (found[q].n == 0)
                all[k++] = tr[q];
            for (size_t j = 0; j < found[q].n; j++)
                all[k++] = found[q].t[j];
        }
    }
    for (size_t q = 0; q < n; q++)
        free(found[q].t);
    free(found);
    free(tr);
    if (env->progress != NULL)
        __atomic_store_n(&env->progress->active, 0, __ATOMIC_RELAXED);
    *list = all;
    *nlist = total;
    return rc;
}

/* ===================== Files ===================== */

/* The text of one point (without the "pt" line's slot and index). */
static void
point_text(sbuf *b, const sweep_point *p)
{
    const integ_state *s = &p->end;
    sb_printf(b, "%d %d %d %d %.17g %d %.17g %u %u %" PRIu64 " %" PRIu64 " %" PRIu64 " %"
              PRIu64 " %" PRIu64 " %" PRIu64 " %d %d %.17g %.17g %d %d %.17g %.17g %.17g %"
              PRId64 " %d %016" PRIx64 "\n",
              p->status, p->err, p->cls, p->period, p->resid, p->have_lambda, p->lambda,
              p->modes, p->region, p->impacts[0][0], p->impacts[0][1], p->impacts[1][0],
              p->impacts[1][1], p->contacts[0], p->contacts[1], p->run_max[0], p->run_max[1],
              p->run_mean[0], p->run_mean[1], p->no_capture[0], p->no_capture[1],
              p->per_period[0], p->per_period[1], p->pmax, p->settle, p->npc, p->key);
    sb_printf(b, "msg %s\n", p->msg[0] ? p->msg : "-");
    sb_printf(b, "end %" PRId64 " %" PRId64 " %d %d %d %d %d %.17g %.17g %.17g %.17g %.17g "
              "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %" PRId64 "\n",
              s->m, s->m_org, s->mode, s->clamped, s->no_capture, s->zone_in, s->npulse,
              s->tau_org, s->T_org, s->x, s->v, s->lam, s->v_in, s->tau_in, s->phi_in,
              s->f_peak, s->d_max, s->h_ad, s->u_in, s->m_in);
    for (int k = 0; k < s->npulse && k < INTEG_MAX_PULSE; k++)
        sb_printf(b, "pulse %.17g %.17g %.17g %.17g %.17g %d\n", s->pulse[k].d, s->pulse[k].dv,
                  s->pulse[k].k, s->pulse[k].lam, s->pulse[k].g, s->pulse[k].side);
    for (int k = 0; k < p->npc && p->x != NULL; k++)
        sb_printf(b, "pc %.17g %.17g\n", p->x[k], p->v[k]);
}

int
sweep_write(FILE *f, const sweep *sw, sd_err *err)
{
    sbuf b = {0};
    const sweep_spec *s = &sw->spec;
    int count = 0;
    for (int d = 0; d < sw->ndir; d++)
        for (int i = 0; i < s->n; i++)
            count += sw->pts[d][i].status != SWEEP_PT_MISSING;
    char desc[400];
    sweep_describe(sw, desc, sizeof desc);
    char rd[200];
    reading_label(&sw->base, s->param, rd, sizeof rd);
    sb_printf(&b, "spurdyn-sweep %d\n# %s\n", SWEEP_FORMAT, desc);
    /* For the reader only: the reading follows from the par lines below
     * (and the key hashes those), so sweep_read skips this line and reads
     * files without it. */
    sb_printf(&b, "reading %s\n", rd);
    sb_printf(&b, "key %016" PRIx64 "\nbase-key %016" PRIx64 "\nparam %s\n", sw->key,
              sw->base_key, s->param);
    sb_printf(&b, "range %.17g %.17g %d\ngrid %.17g %.17g %" PRId64 "\n", s->from, s->to, s->n,
              sw->grid.h, sw->grid.off, sw->grid.k0);
    sb_printf(&b, "dirs %s\nstart %s\ntransient %d\nkeep %d\nlyap %d\nchunk %d\ntables %d\n"
              "shard %d %d\n", sweep_dir_name(s->dirs), sweep_start_name(s->start),
              s->transient, s->keep, s->lyap, s->chunk, s->tables, sw->shard_i, sw->shard_n);
    for (size_t k = 0; k < params_count; k++) {
        param_value v;
        params_load(&sw->base, &params_table[k], &v);
        sb_printf(&b, "par %s %d %.17g\n", params_table[k].name, v.mode, v.x);
    }
    sb_printf(&b, "points %d\n", count);
    for (int d = 0; d < sw->ndir; d++)
        for (int i = 0; i < s->n; i++) {
            const sweep_point *p = &sw->pts[d][i];
            if (p->status == SWEEP_PT_MISSING)
                continue;
            sb_printf(&b, "pt %d %d ", d, i);
            point_text(&b, p);
            if (b.bad)
                break;
        }
    sb_printf(&b, "eof\n");
    if (b.bad) {
        free(b.s);
        return sd_err_set(err, SD_ENOMEM, "out of memory writing the sweep");
    }
    size_t w = fwrite(b.s, 1, b.n, f);
    free(b.s);
    if (w != b.n || ferror(f))
        return sd_err_set(err, SD_EIO, "write error: %s", strerror(errno));
    return SD_OK;
}

/* Line reader with the line number for messages. */
typedef struct lreader {
    FILE *f;                  /* the file, borrowed */
    char *line;               /* current line, owned (getline) */
    size_t cap;               /* allocated for it */
    long no;                  /* its number */
} lreader;

static int
next_line(lreader *r)
{
    for (;;) {
        ssize_t k = getline(&r->line, &r->cap, r->f);
        if (k < 0)
            return -1;
        r->no++;
        while (k > 0 && (r->line[k - 1] == '\n' || r->line[k - 1] == '\r'))
            r->line[--k] = '\0';
        if (r->line[0] != '#' && r->line[0] != '\0')
            return 0;
    }
}

/* The value after "word " on the current line, or NULL. */
static const char *
field(const lreader *r, const char *word)
{
    size_t n = strlen(word);
    if (strncmp(r->line, word, n) != 0 || r->line[n] != ' ')
        return NULL;
    return r->line + n + 1;
}

static int
bad_line(lreader *r, sd_err *err, const char *what)
{
    return sd_err_set(err, SD_EINVAL, "line %ld: %s", r->no, what);
}

static int
read_header(lreader *r, sweep_spec *s, sd_params *base, char *key, int *shard_i, int *shard_n,
            sd_err *err)
{
    const char *v;
    char word[40];
    int ver = 0;
    memset(s, 0, sizeof *s);
    params_default(base);
    if (next_line(r) != 0 || sscanf(r->line, "spurdyn-sweep %d", &ver) != 1)
        return sd_err_set(err, SD_EINVAL, "not a spurdyn sweep file");
    if (ver != SWEEP_FORMAT)
        return sd_err_set(err, SD_EINVAL, "sweep file format %d (this program reads %d)", ver,
                          SWEEP_FORMAT);
    for (;;) {
        if (next_line(r) != 0)
            return sd_err_set(err, SD_EINVAL, "unexpected end of file in the header");
        if ((v = field(r, "key")) != NULL) {
            snprintf(key, 17, "%s", v);
        } else if (field(r, "base-key") != NULL || field(r, "grid") != NULL
                   || field(r, "reading") != NULL) {
            continue;         /* recomputed from the rest */
        } else if ((v = field(r, "param")) != NULL) {
            snprintf(s->param, sizeof s->param, "%s", v);
        } else if ((v = field(r, "range")) != NULL) {
            if (sscanf(v, "%lf %lf %d", &s->from, &s->to, &s->n) != 3)
                return bad_line(r, err, "bad range");
        } else if ((v = field(r, "dirs")) != NULL) {
            s->dirs = strcmp(v, "up") == 0 ? SWEEP_UP : strcmp(v, "down") == 0 ? SWEEP_DOWN
                      : strcmp(v, "both") == 0 ? SWEEP_BOTH : 0;
        } else if ((v = field(r, "start")) != NULL) {
            s->start = strcmp(v, "fixed") == 0 ? SWEEP_START_FIXED : SWEEP_START_CONTINUE;
        } else if ((v = field(r, "transient")) != NULL) {
            s->transient = atoi(v);
        } else if ((v = field(r, "keep")) != NULL) {
            s->keep = atoi(v);
        } else if ((v = field(r, "lyap")) != NULL) {
            s->lyap = atoi(v);
        } else if ((v = field(r, "chunk")) != NULL) {
            s->chunk = atoi(v);
        } else if ((v = field(r, "tables")) != NULL) {
            s->tables = atoi(v);
        } else if ((v = field(r, "shard")) != NULL) {
            if (sscanf(v, "%d %d", shard_i, shard_n) != 2)
                return bad_line(r, err, "bad shard");
        } else if ((v = field(r, "par")) != NULL) {
            int mode;
            double x;
            if (sscanf(v, "%39s %d %lf", word, &mode, &x) != 3)
                return bad_line(r, err, "bad parameter line");
            const param_desc *d = find_param(word, NULL);
            if (d == NULL)
                return bad_line(r, err, "unknown parameter (written by another version?)");
            param_value pv = {x, mode};
            params_store(base, d, &pv);
        } else if (field(r, "points") != NULL) {
            return SD_OK;
        } else {
            return bad_line(r, err, "unknown header line");
        }
    }
}

static int
read_point(lreader *r, sweep_point *p, sd_err *err)
{
    integ_state *s = &p->end;
    const char *v;
    uint64_t key;
    int k = sscanf(r->line + 3, "%*d %*d %d %d %d %d %lf %d %lf %u %u %" SCNu64 " %" SCNu64
                   " %" SCNu64 " %" SCNu64 " %" SCNu64 " %" SCNu64 " %d %d %lf %lf %d %d %lf %lf "
                   "%lf %" SCNd64 " %d %" SCNx64,
                   &p->status, &p->err, &p->cls, &p->period, &p->resid, &p->have_lambda,
                   &p->lambda, &p->modes, &p->region, &p->impacts[0][0], &p->impacts[0][1],
                   &p->impacts[1][0], &p->impacts[1][1], &p->contacts[0], &p->contacts[1],
                   &p->run_max[0], &p->run_max[1], &p->run_mean[0], &p->run_mean[1],
                   &p->no_capture[0], &p->no_capture[1], &p->per_period[0], &p->per_period[1],
                   &p->pmax, &p->settle, &p->npc, &key);
    if (k != 27 || (p->status != SWEEP_PT_OK && p->status != SWEEP_PT_FAILED) || p->npc < 0
        || p->npc > 100000000)
        return bad_line(r, err, "bad point line");
    if (key != p->key)
        return bad_line(r, err, "the point's key does not match the sweep (edited file?)");
    if (next_line(r) != 0 || (v = field(r, "msg")) == NULL)
        return bad_line(r, err, "missing msg line");
    snprintf(p->msg, sizeof p->msg, "%s", strcmp(v, "-") == 0 ? "" : v);
    if (next_line(r) != 0 || (v = field(r, "end")) == NULL
        || (k = sscanf(v, "%" SCNd64 " %" SCNd64 " %d %d %d %d %d %lf %lf %lf %lf %lf %lf %lf "
                       "%lf %lf %lf %lf %lf %" SCNd64, &s->m, &s->m_org, &s->mode, &s->clamped,
                       &s->no_capture, &s->zone_in, &s->npulse, &s->tau_org, &s->T_org, &s->x,
                       &s->v, &s->lam, &s->v_in, &s->tau_in, &s->phi_in, &s->f_peak,
                       &s->d_max, &s->h_ad, &s->u_in, &s->m_in)) < 18
        || k == 19
        || s->npulse < 0 || s->npulse > INTEG_MAX_PULSE || s->mode < 0
        || s->mode >= INTEG_NMODES)
        return bad_line(r, err, "bad end state");
    if (k == 18) {
        /* A file from before the episode's local entry time was kept: the
         * entry relative to the state's period, from the labels. */
        s->m_in = s->m;
        s->u_in = s->tau_in - integ_tau(s, NULL);
    }
    for (int j = 0; j < s->npulse; j++) {
        integ_pulse *q = &s->pulse[j];
        if (next_line(r) != 0 || (v = field(r, "pulse")) == NULL
            || sscanf(v, "%lf %lf %lf %lf %lf %d", &q->d, &q->dv, &q->k, &q->lam, &q->g,
                      &q->side) != 6)
            return bad_line(r, err, "bad pulse line");
    }
    if (p->npc > 0) {
        p->x = malloc(2 * (size_t)p->npc * sizeof *p->x);
        if (p->x == NULL)
            return sd_err_set(err, SD_ENOMEM, "out of memory");
        p->v = p->x + p->npc;
        for (int j = 0; j < p->npc; j++)
            if (next_line(r) != 0 || (v = field(r, "pc")) == NULL
                || sscanf(v, "%lf %lf", &p->x[j], &p->v[j]) != 2)
                return bad_line(r, err, "bad Poincare point");
    }
    return SD_OK;
}

int
sweep_read(FILE *f, sweep *sw, sd_err *err)
{
    lreader r = {f, NULL, 0, 0};
    sweep_spec s;
    sd_params base;
    char key[17] = "";
    int shard_i = 0, shard_n = 0, rc;
    memset(sw, 0, sizeof *sw);
    rc = read_header(&r, &s, &base, key, &shard_i, &shard_n, err);
    if (rc == SD_OK)
        rc = sweep_init(sw, &s, &base, err);
    if (rc != SD_OK) {
        free(r.line);
        return rc;
    }
    char mine[17];
    snprintf(mine, sizeof mine, "%016" PRIx64, sw->key);
    if (strcmp(mine, key) != 0) {
        sweep_free(sw);
        free(r.line);
        return sd_err_set(err, SD_EINVAL, "the sweep key %s does not match its contents (%s): "
                          "edited, or written by another version", key, mine);
    }
    sw->shard_i = shard_i;
    sw->shard_n = shard_n;
    for (;;) {
        if (next_line(&r) != 0) {
            rc = sd_err_set(err, SD_EINVAL, "unexpected end of file (no 'eof' line): "
                            "truncated?");
            break;
        }
        if (strcmp(r.line, "eof") == 0)
            break;
        int d, i;
        if (sscanf(r.line, "pt %d %d", &d, &i) != 2 || d < 0 || d >= sw->ndir || i < 0
            || i >= s.n) {
            rc = bad_line(&r, err, "expected a point");
            break;
        }
        sweep_point *p = &sw->pts[d][i];
        if (p->status != SWEEP_PT_MISSING) {
            rc = bad_line(&r, err, "a point given twice");
            break;
        }
        if ((rc = read_point(&r, p, err)) != SD_OK) {
            point_clear(p);
            break;
        }
    }
    free(r.line);
    if (rc != SD_OK)
        sweep_free(sw);
    return rc;
}

/* "xi 0.15 vs 0.2, eps 0.2 vs 0.1" for the dynamic parameters that differ. */
static void
param_diff(const sd_params *a, const sd_params *b, char *buf, size_t n)
{
    size_t len = 0;
    buf[0] = '\0';
    for (size_t k = 0; k < params_count && len + 1 < n; k++) {
        const param_desc *d = &params_table[k];
        if ((d->stages & SWEEP_STAGES) == 0)
            continue;
        char x[40], y[40];
        params_format(a, d, x, sizeof x);
        params_format(b, d, y, sizeof y);
        param_value va, vb;
        params_load(a, d, &va);
        params_load(b, d, &vb);
        if (va.x == vb.x && va.mode == vb.mode)
            continue;
        int k2 = snprintf(buf + len, n - len, "%s%s %s vs %s", len ? ", " : "", d->name, x, y);
        if (k2 < 0 || (size_t)k2 >= n - len)
            break;
        len += (size_t)k2;
    }
}

int
sweep_merge(sweep *out, const sweep *const *parts, size_t n, sd_err *err)
{
    memset(out, 0, sizeof *out);
    if (n == 0)
        return sd_err_set(err, SD_EINVAL, "nothing to merge");
    const sweep *p0 = parts[0];
    int N = p0->shard_n;
    for (size_t k = 0; k < n; k++) {
        const sweep *p = parts[k];
        if (p->key != p0->key) {
            char a[400], b[400], diff[400];
            sweep_describe(p0, a, sizeof a);
            sweep_describe(p, b, sizeof b);
            if (strcmp(a, b) == 0) {
                param_diff(&p0->base, &p->base, diff, sizeof diff);
                return sd_err_set(err, SD_EINVAL, "file %zu is another sweep: the same "
                                  "protocol with other parameters (%s)", k + 1,
                                  diff[0] ? diff : "the swept value of the base");
            }
            return sd_err_set(err, SD_EINVAL, "file %zu is another sweep: %s, not %s", k + 1,
                              b, a);
        }
        if (p->shard_n <= 0)
            return sd_err_set(err, SD_EINVAL, "file %zu is a whole sweep, not a shard: "
                              "nothing to merge", k + 1);
        if (p->shard_n != N)
            return sd_err_set(err, SD_EINVAL, "file %zu is a shard of %d, file 1 of %d",
                              k + 1, p->shard_n, N);
        for (size_t q = 0; q < k; q++)
            if (parts[q]->shard_i == p->shard_i)
                return sd_err_set(err, SD_EINVAL, "file %zu repeats shard %d/%d of file %zu",
                                  k + 1, p->shard_i, N, q + 1);
    }
    char missing[200] = "";
    size_t len = 0;
    int nmiss = 0;
    for (int i = 1; i <= N; i++) {
        size_t k = 0;
        while (k < n && parts[k]->shard_i != i)
            k++;
        if (k == n && nmiss++ < 10)
            len += (size_t)snprintf(missing + len, sizeof missing - len, "%s%d/%d",
                                    len ? ", " : "", i, N);
    }
    if (nmiss > 0)
        return sd_err_set(err, SD_EINVAL, "%d shard%s missing: %s%s", nmiss,
                          nmiss > 1 ? "s" : "", missing, nmiss > 10 ? ", ..." : "");
    int rc = sweep_init(out, &p0->spec, &p0->base, err);
    if (rc != SD_OK)
        return rc;
    for (size_t k = 0; k < n; k++) {
        const sweep *p = parts[k];
        for (int d = 0; d < p->ndir; d++)
            for (int i = 0; i < p->spec.n; i++) {
                const sweep_point *src = &p->pts[d][i];
                if (src->status == SWEEP_PT_MISSING)
                    continue;
                if (!sweep_task_in_shard(sweep_task_of(p, d, i), p->shard_i, N)) {
                    sweep_free(out);
                    return sd_err_set(err, SD_EINVAL, "file %zu holds a point outside its "
                                      "shard %d/%d", k + 1, p->shard_i, N);
                }
                if (point_copy(&out->pts[d][i], src) != SD_OK) {
                    sweep_free(out);
                    return sd_err_set(err, SD_ENOMEM, "out of memory");
                }
            }
    }
    out->shard_i = out->shard_n = 0;
    return SD_OK;
}

/* Exact comparison through the text form: %.17g round-trips every double. */
static int
point_same(const sweep_point *a, const sweep_point *b)
{
    sbuf x = {0}, y = {0};
    point_text(&x, a);
    point_text(&y, b);
    int same = !x.bad && !y.bad && x.n == y.n && memcmp(x.s, y.s, x.n) == 0;
    free(x.s);
    free(y.s);
    return same;
}

int
sweep_equal(const sweep *a, const sweep *b, int *ndiff, int *nmotion)
{
    int nd = 0, nm = 0;
    if (a->key != b->key || a->ndir != b->ndir || a->spec.n != b->spec.n) {
        if (ndiff != NULL)
            *ndiff = -1;
        if (nmotion != NULL)
            *nmotion = -1;
        return 0;
    }
    for (int d = 0; d < a->ndir; d++)
        for (int i = 0; i < a->spec.n; i++) {
            const sweep_point *p = &a->pts[d][i], *q = &b->pts[d][i];
            if (p->status == SWEEP_PT_MISSING && q->status == SWEEP_PT_MISSING)
                continue;
            if (!point_same(p, q)) {
                nd++;
                if (p->status != q->status || (sweep_compare_points(p, q) & SWEEP_CH_MOTION))
                    nm++;
            }
        }
    if (ndiff != NULL)
        *ndiff = nd;
    if (nmotion != NULL)
        *nmotion = nm;
    return nd == 0;
}
