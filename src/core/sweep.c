/* sweep.c - sweeps: the request, its grid, chunks, tasks and keys; naming and comparing points. */
#include <config.h>
#include "sweep-internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "model.h"
#include "operating.h"
#include "period.h"

/* Coexisting periodic orbits: Poincare points further apart than this many
 * period-detection tolerances count as different attractors. */
#define SWEEP_APART 1e3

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
    return start == SWEEP_START_FIXED ? "fixed" : start == SWEEP_START_NOIMPACT ? "noimpact"
                                                                        : "continue";
}

int
sweep_start_parse(const char *word)
{
    static const int all[] = {SWEEP_START_CONTINUE, SWEEP_START_FIXED, SWEEP_START_NOIMPACT};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
        if (strcmp(word, sweep_start_name(all[i])) == 0)
            return all[i];
    return -1;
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
    param_value v = params_number(d, x);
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
        return sd_err_set(err, SD_EINVAL, "the range %g..%g in %d points has no step",
                          s->from, s->to, s->n);
    if (integer) {
        double hr = floor(h + 0.5);
        if (hr < 1.0 || fabs(h - hr) > 1e-9 * hr || s->from != floor(s->from))
            return sd_err_set(err, SD_EINVAL, "%s is an integer: the step "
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
        return sd_err_set(err, SD_EINVAL, "the step %g is too small for the range", h);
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

double
sweep_mem_estimate(double npoints, int keep, int64_t periods, double inflight)
{
    double per = (double)sizeof(sweep_point) + 2.0 * (double)(keep > 0 ? keep : 0) * sizeof(double);
    double fly = inflight < npoints ? inflight : npoints;
    return 2.0 * npoints * per + (fly > 0 ? fly : 0) * traj_point_mem_bound(keep, periods);
}

/* Chunk numbers are absolute (k0 may pass 2^31): int64 throughout; only
 * differences, which are at most n, are ints. */
int64_t
sw_chunk_of(const sweep *sw, int i)
{
    return floor_div(sw->grid.k0 + i, sw->spec.chunk);
}

static int
nchunks(const sweep *sw)
{
    return (int)(sw_chunk_of(sw, sw->grid.n - 1) - sw_chunk_of(sw, 0) + 1);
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
    return d * nchunks(sw) + (int)(sw_chunk_of(sw, i) - sw_chunk_of(sw, 0));
}

/* The grid indices [*lo, *hi] of task j, and its direction slot. */
void
sw_task_range(const sweep *sw, int j, int *d, int *lo, int *hi)
{
    int nc = nchunks(sw);
    int64_t c = sw_chunk_of(sw, 0) + j % nc;
    int64_t a = c * sw->spec.chunk - sw->grid.k0;
    int64_t b = a + sw->spec.chunk - 1;
    *d = j / nc;
    *lo = a < 0 ? 0 : (int)a;
    *hi = b > sw->grid.n - 1 ? sw->grid.n - 1 : (int)b;
}

/* Key of a point at value x whose chain predecessor has key pred (0 at a
 * chunk start or with start fixed). */
uint64_t
sw_point_key(const sweep *sw, double x, int dir, uint64_t pred)
{
    uint64_t h = sw_hash_d(sw->base_key, x);
    h = sw_hash_i(h, sw->spec.start);
    h = sw_hash_i(h, sweep_start_indep(sw->spec.start) ? 0 : dir);
    h = sd_hash_bytes(h, &pred, sizeof pred);
    return h != 0 ? h : 1;
}

/* The chain keys of every point, chunk by chunk in sweep order. */
static void
make_keys(sweep *sw)
{
    int nt = sweep_ntasks(sw);
    for (int j = 0; j < nt; j++) {
        int d, lo, hi;
        sw_task_range(sw, j, &d, &lo, &hi);
        int up = sw->dir[d] == SWEEP_UP, step = up ? 1 : -1;
        uint64_t pred = 0;
        for (int i = up ? lo : hi; i >= lo && i <= hi; i += step) {
            sweep_point *p = &sw->pts[d][i];
            p->key = sw_point_key(sw, p->value, sw->dir[d], pred);
            if (sw->spec.start == SWEEP_START_CONTINUE)
                pred = p->key;
        }
    }
}

const param_desc *
sw_find_param(const char *name, sd_err *err)
{
    for (size_t i = 0; i < params_count; i++)
        if (strcmp(params_table[i].name, name) == 0)
            return &params_table[i];
    sd_err_set(err, SD_ENOTFOUND, "unknown parameter '%s'", name);
    return NULL;
}

void
sw_point_clear(sweep_point *p)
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
    const param_desc *d = sw_find_param(s.param, err);
    if (d == NULL)
        return SD_ENOTFOUND;
    if (d->type != SD_PT_INT && d->type != SD_PT_REAL && d->type != SD_PT_REALENUM)
        return sd_err_set(err, SD_EINVAL, "%s is not a number (a sweep needs a scalar "
                          "parameter)", d->name);
    if (strcmp(d->name, "transient") == 0 || strcmp(d->name, "keep") == 0)
        return sd_err_set(err, SD_EINVAL, "%s is part of the sweep's protocol (use "
                          "--%s), not a swept parameter", d->name, d->name);
    /* static_te and mesh_damping act through the operating point only. */
    const int via_point = op_sets_model(d);
    if ((d->stages & SWEEP_STAGES) == 0 && !(via_point && base->mapping == SD_MAP_OPERATING))
        return sd_err_set(err, SD_EINVAL, "%s does not change the dynamics (it feeds "
                          "the dimensional studies or the display only%s)", d->name,
                          via_point ? "; under mapping operating it sets the model's value"
                                    : "");
    if (op_follows(base, d))
        return sd_err_set(err, SD_EINVAL, "%s follows from the operating point under mapping "
                          "operating: sweep %s instead (or set mapping dimensionless)", d->name,
                          op_input_of(d));
    if (s.n < 2 || s.n > SWEEP_MAX_POINTS)
        return sd_err_set(err, SD_EINVAL, "N must be in [2, %d], got %d",
                          SWEEP_MAX_POINTS, s.n);
    if (!(s.from < s.to))
        return sd_err_set(err, SD_EINVAL, "%s: FROM must be below TO, got %.10g and %.10g",
                          d->name, s.from, s.to);
    if (s.from < d->lo || s.to > d->hi)
        return sd_err_set(err, SD_EINVAL, "the range leaves the allowed values of %s",
                          d->name);
    if (s.dirs != SWEEP_UP && s.dirs != SWEEP_DOWN && s.dirs != SWEEP_BOTH)
        return sd_err_set(err, SD_EINVAL, "unknown direction %d", s.dirs);
    if (s.start != SWEEP_START_CONTINUE && s.start != SWEEP_START_FIXED
        && s.start != SWEEP_START_NOIMPACT)
        return sd_err_set(err, SD_EINVAL, "unknown start policy %d", s.start);
    if (s.transient < 0 || s.keep < 2)
        return sd_err_set(err, SD_EINVAL, "transient must be >= 0 and keep >= 2 "
                          "periods (got %d and %d)", s.transient, s.keep);
    if (s.chunk <= 0)
        s.chunk = sweep_start_indep(s.start) ? SWEEP_CHUNK_FIXED : SWEEP_CHUNK;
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
    uint64_t h = sw_hash_i(params_hash(&q, SWEEP_STAGES), SWEEP_FORMAT);
    /* Under mapping operating the backlash is an input of every point (the
     * length unit of Fm and eps), not only of what they mean. */
    if (q.mapping == SD_MAP_OPERATING)
        h = sw_hash_d(sw_hash_i(h, q.backlash_mode), q.backlash);
    h = sw_hash_i(h, s.tables);
    sw->base_key = sd_hash_bytes(h, d->name, strlen(d->name));
    h = sw_hash_d(sw->base_key, sw->grid.h);
    h = sw_hash_d(h, sw->grid.off);
    h = sw_hash_i(h, sw->grid.k0);
    h = sw_hash_i(h, s.n);
    h = sw_hash_i(h, s.dirs);
    h = sw_hash_i(h, s.start);
    h = sw_hash_i(h, s.chunk);
    sw->key = sw_hash_i(h, s.lyap);

    /* With start fixed (or noimpact) every point starts from its own state:
     * up, down and both are the same points (their keys do not name a
     * direction), computed once in the up slot. */
    int fixed = sweep_start_indep(s.start);
    sw->ndir = s.dirs == SWEEP_BOTH && !fixed ? 2 : 1;
    sw->dir[0] = s.dirs == SWEEP_DOWN && !fixed ? SWEEP_DOWN : SWEEP_UP;
    sw->dir[1] = SWEEP_DOWN;
    for (int k = 0; k < sw->ndir; k++) {
        sw->pts[k] = calloc((size_t)s.n, sizeof *sw->pts[k]);
        if (sw->pts[k] == NULL) {
            sweep_free(sw);
            return sd_err_set(err, SD_ENOMEM, "out of memory for %d points", s.n);
        }
        for (int i = 0; i < s.n; i++) {
            sw->pts[k][i].value = sweep_value(sw, i);
            sw_point_clear(&sw->pts[k][i]);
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
    param_value v = params_number(sw->pd, x);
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
