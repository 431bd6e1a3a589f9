/* model.c - the dimensionless model and its period grid (see model.h). */
#include <config.h>
#include "model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_sf_gamma.h>

/* Two breakpoints of the period grid closer than this fraction of a step
 * are merged, so no interval is shorter than about 1e-9 of a step.  A time
 * event snapped to a grid point moves by at most 1e-9 h, far below the 1e-10
 * absolute event tolerance at the default step (h ~ 1e-2). */
#define MODEL_MERGE_FRAC 1e-9

void
model_init(model *m)
{
    memset(m, 0, sizeof *m);
}

void
model_free(model *m)
{
    if (m != NULL) {
        free(m->ivl);
        m->ivl = NULL;
        m->nivl = m->cap_ivl = 0;
    }
}

const char *
model_method_name(int method)
{
    switch (method) {
    case SD_METHOD_RK4: return "rk4";
    case SD_METHOD_RKF45: return "rkf45";
    case SD_METHOD_RK8PD: return "rk8pd";
    default: return "?";
    }
}

/* ===== Waveforms and per-pair data ===== */

/* phi clamped into the closed interval of a zone. */
static double
zone_clamp(const model *m, int zone, double phi)
{
    if (zone == PC_DOUBLE) {
        if (phi < 0.0)
            return 0.0;
        if (phi > m->phi_s)
            return m->phi_s;
    } else {
        if (phi < m->phi_s)
            return m->phi_s;
        if (phi > 1.0)
            return 1.0;
    }
    return phi;
}

static const mesh_side *
tab_side(const model *m, int side)
{
    return side == MODEL_DRIVE ? &m->tab->drive : &m->tab->back;
}

double
model_k(const model *m, int side, int zone, double phi)
{
    switch (m->kwave) {
    case SD_KW_TABLE:
        return pcurve_eval_zone(&tab_side(m, side)->k, zone, phi) * m->inv_kav;
    case SD_KW_SINE:
        return 1.0 + m->kamp * cos(2.0 * M_PI * zone_clamp(m, zone, phi));
    case SD_KW_SQUARE:
        return zone == PC_DOUBLE ? m->k_hi : m->k_lo;
    default:
        return 1.0;
    }
}

double
model_h(const model *m, int side, int zone, double phi)
{
    if (m->tab_c)
        return pcurve_eval_zone(&tab_side(m, side)->h, zone, phi);
    return 1.0;
}

void
model_pairs_at(const model *m, int side, int zone, double phi, model_pairs *out)
{
    if (m->tab_c) {
        const mesh_side *t = tab_side(m, side);
        out->L[0] = pcurve_eval_zone(&t->L1, zone, phi);
        out->L[1] = pcurve_eval_zone(&t->L2, zone, phi);
        out->f[0] = pcurve_eval_zone(&t->f1, zone, phi);
        out->f[1] = pcurve_eval_zone(&t->f2, zone, phi);
    } else {
        /* The linear load-sharing law of MODEL.md 3, written in phase. */
        if (zone == PC_DOUBLE) {
            double r = zone_clamp(m, zone, phi) / m->phi_s;
            out->L[0] = (1.0 + r) / 3.0;
            out->L[1] = (2.0 - r) / 3.0;
        } else {
            out->L[0] = 1.0;
            out->L[1] = 0.0;
        }
        out->f[0] = out->f[1] = 1.0;
    }
    if (m->tab_k) {
        const mesh_side *t = tab_side(m, side);
        out->kp[0] = pcurve_eval_zone(&t->kp1, zone, phi) * m->inv_kav;
        out->kp[1] = pcurve_eval_zone(&t->kp2, zone, phi) * m->inv_kav;
    } else {
        double k = model_k(m, side, zone, phi);
        out->kp[0] = out->L[0] * k;
        out->kp[1] = out->L[1] * k;
    }
}

double
model_lambda(const model *m, double k, double v)
{
    return m->lam_coef * k / (v > 1e-9 ? v : 1e-9);
}

/* lambda v/k of a damping law (the table of MODEL.md 5.3). */
static double
lam_coef(int law, double e)
{
    switch (law) {
    case SD_DL_HC: return 1.5 * (1.0 - e);
    case SD_DL_LN: return 0.75 * (1.0 - e * e);
    case SD_DL_FLORES: return 1.6 * (1.0 - e) / e;
    case SD_DL_HUGUO: return 1.5 * (1.0 - e) / e;
    default: return 1.5 * (1.0 - e * e) / e;   /* paper */
    }
}

double
model_lambda_e(const model *m, double e, double k, double v)
{
    return lam_coef(m->damping_law, e) * k / (v > 1e-9 ? v : 1e-9);
}

double
model_visc_restitution(const model *m, double k, double h)
{
    if (!(k > 0.0) || !(h > 0.0))
        return 0.0;
    double z = 0.5 * m->c * sqrt(h / k);
    if (!(z < 1.0))
        return 0.0;
    double e = exp(-M_PI * z / sqrt(1.0 - z * z));
    return e >= MODEL_E_MIN ? e : 0.0;
}

/* ===== Evaluation on an interval ===== */

double
model_phase(const model *m, int side, double u)
{
    double q = u * m->invT + m->phase0 + (side == MODEL_BACK ? m->dphi_k : 0.0);
    q -= floor(q);
    return q;
}

void
model_eval(const model *m, const model_ivl *iv, double u, model_stage *s)
{
    double q = u * m->invT + m->phase0;
    double pd = q - iv->bd;
    double pk = q + m->dphi_k - iv->bk;
    s->F = m->Fm + m->famp * cos(m->omega * u);
    s->kd = model_k(m, MODEL_DRIVE, iv->zd, pd);
    s->kk = model_k(m, MODEL_BACK, iv->zk, pk);
    s->hd = model_h(m, MODEL_DRIVE, iv->zd, pd);
    s->hk = model_h(m, MODEL_BACK, iv->zk, pk);
    s->Ad = s->hd * s->kd;
    s->Bd = s->hd * m->c;
    s->Ak = s->hk * s->kk;
    s->Bk = s->hk * m->c;
}

void
model_eval_side(const model *m, const model_ivl *iv, double u, int side, model_stage *s)
{
    double q = u * m->invT + m->phase0;
    s->F = m->Fm + m->famp * cos(m->omega * u);
    if (side < 0)
        return;   /* F alone */
    if (side == MODEL_DRIVE) {
        double pd = q - iv->bd;
        s->kd = model_k(m, MODEL_DRIVE, iv->zd, pd);
        s->hd = model_h(m, MODEL_DRIVE, iv->zd, pd);
    } else {
        double pk = q + m->dphi_k - iv->bk;
        s->kk = model_k(m, MODEL_BACK, iv->zk, pk);
        s->hk = model_h(m, MODEL_BACK, iv->zk, pk);
    }
}

int
model_find_ivl(const model *m, double u)
{
    int lo = 0, hi = m->nivl - 1;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (m->ivl[mid].u0 <= u)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

/* ===== The period grid ===== */

typedef struct bp {
    double q;                 /* position in the period, (0, 1] */
    unsigned ev;              /* MODEL_EV_* at this breakpoint */
    int grid;                 /* 1 for a uniform grid point */
} bp;

static int
bp_cmp(const void *a, const void *b)
{
    double qa = ((const bp *)a)->q, qb = ((const bp *)b)->q;
    return (qa > qb) - (qa < qb);
}

/* Fraction of the period at which a phase target is reached, in (0, 1]; an
 * event at the very start of the period is the end of the previous one. */
static double
event_q(double target, double offset, double tiny)
{
    double q = target - offset;
    q -= floor(q);
    if (q < tiny || q > 1.0)
        q = 1.0;
    return q;
}

/* Fill the grid of m (capacity checked by the caller). */
static void
build_grid(model *m, bp *b)
{
    int steps = m->steps, nb = 0;
    const double tiny = MODEL_MERGE_FRAC / (double)steps;
    for (int i = 1; i <= steps; i++) {
        b[nb].q = i == steps ? 1.0 : (double)i / (double)steps;
        b[nb].ev = i == steps ? MODEL_EV_PERIOD : 0u;
        b[nb].grid = 1;
        nb++;
    }
    const double off_d = m->phase0, off_k = m->phase0 + m->dphi_k;
    const struct { double t, off; unsigned ev; } evs[4] = {
        {0.0, off_d, MODEL_EV_D0}, {m->phi_s, off_d, MODEL_EV_DS},
        {0.0, off_k, MODEL_EV_K0}, {m->phi_s, off_k, MODEL_EV_KS}};
    for (int i = 0; i < 4; i++) {
        b[nb].q = event_q(evs[i].t, evs[i].off, tiny);
        b[nb].ev = evs[i].ev;
        b[nb].grid = 0;
        nb++;
    }
    qsort(b, (size_t)nb, sizeof *b, bp_cmp);

    /* Merge breakpoints closer than MODEL_MERGE_FRAC of a step: an event
     * absorbs a grid point (the event time wins), the period end absorbs
     * everything (q = 1 stays exact). */
    int nm = 0;
    for (int i = 0; i < nb; i++) {
        if (nm > 0 && b[i].q - b[nm - 1].q < tiny) {
            bp *p = &b[nm - 1];
            if (b[i].ev & MODEL_EV_PERIOD)
                p->q = 1.0;
            else if (p->grid && !b[i].grid && !(p->ev & MODEL_EV_PERIOD))
                p->q = b[i].q;
            p->ev |= b[i].ev;
            p->grid = p->grid && b[i].grid;
            continue;
        }
        b[nm++] = b[i];
    }
    m->nivl = 0;
    double q0 = 0.0;
    for (int i = 0; i < nm; i++) {
        model_ivl *iv = &m->ivl[m->nivl++];
        double q1 = b[i].q;
        iv->u0 = q0 * m->T;
        double u1 = q1 >= 1.0 ? m->T : q1 * m->T;
        iv->h = u1 - iv->u0;
        iv->h2 = 0.5 * iv->h;
        iv->h6 = iv->h / 6.0;
        iv->ev = b[i].ev;
        /* The zones of both sides at the interval midpoint; events cut
         * the grid, so they hold on the whole interval. */
        double qm = 0.5 * (q0 + q1);
        double pd = qm + m->phase0, pk = qm + m->phase0 + m->dphi_k;
        iv->bd = floor(pd);
        iv->bk = floor(pk);
        iv->zd = pd - iv->bd < m->phi_s ? PC_DOUBLE : PC_SINGLE;
        iv->zk = pk - iv->bk < m->phi_s ? PC_DOUBLE : PC_SINGLE;
        model_eval(m, iv, iv->u0, &iv->s[0]);
        model_eval(m, iv, iv->u0 + iv->h2, &iv->s[1]);
        model_eval(m, iv, iv->u0 + iv->h, &iv->s[2]);
        q0 = q1;
    }
}

static int
check_finite(const char *name, double v, sd_err *err)
{
    if (!isfinite(v))
        return sd_err_set(err, SD_EINVAL, "%s is not a finite number", name);
    return SD_OK;
}

/* The parameters a model reads, checked (finite, in range, a known mode)
 * with the geometry and tables it would borrow: *tab_k and *tab_c say
 * which tables it reads.  Nothing is changed. */
static int
model_check(const sd_params *p, const geom_pair *g, const mesh_tables *t, int *tab_k,
            int *tab_c, sd_err *err)
{
    int rc;
    const struct { const char *name; double v; } fin[] = {
        {"Fm", p->Fm}, {"omega", p->omega}, {"xi", p->xi}, {"eps", p->eps},
        {"D", p->D}, {"phase0", p->phase0}, {"restitution", p->restitution},
        {"contact_index", p->contact_index}, {"impact_damping", p->impact_damping},
        {"pulse_scale", p->pulse_scale}, {"kratio", p->kratio}, {"kamp", p->kamp},
        {"tol", p->tol}, {"period_tol", p->period_tol}, {"x0", p->x0}, {"v0", p->v0}};
    for (size_t i = 0; i < sizeof fin / sizeof fin[0]; i++)
        if ((rc = check_finite(fin[i].name, fin[i].v, err)) != SD_OK)
            return rc;
    if (!(p->omega > 0.0))
        return sd_err_set(err, SD_EINVAL, "omega must be positive (got %g)", p->omega);
    if (!(p->D >= 0.0))
        return sd_err_set(err, SD_EINVAL, "D must be >= 0 (got %g)", p->D);
    if (!(p->phase0 >= 0.0 && p->phase0 < 1.0))
        return sd_err_set(err, SD_EINVAL, "phase0 must be in [0, 1) (got %g)", p->phase0);
    if (p->steps < 4 || p->steps > (1 << 22))
        return sd_err_set(err, SD_EINVAL, "steps must be in [4, %d] (got %d)", 1 << 22,
                          p->steps);
    if (!(p->restitution > 0.0 && p->restitution <= 1.0))
        return sd_err_set(err, SD_EINVAL, "restitution must be in (0, 1] (got %g)",
                          p->restitution);
    if (!(p->contact_index >= 1.0))
        return sd_err_set(err, SD_EINVAL, "contact_index must be >= 1 (got %g)",
                          p->contact_index);
    if (!(p->tol > 0.0))
        return sd_err_set(err, SD_EINVAL, "tol must be positive (got %g)", p->tol);
    if (!(p->period_tol > 0.0))
        return sd_err_set(err, SD_EINVAL, "period_tol must be positive (got %g)",
                          p->period_tol);
    if (p->xi_factor != 1 && p->xi_factor != 2)
        return sd_err_set(err, SD_EINVAL, "xi_factor must be 1 or 2 (got %d)", p->xi_factor);
    if (p->method < SD_METHOD_RK4 || p->method > SD_METHOD_RK8PD)
        return sd_err_set(err, SD_EINVAL, "unknown method %d", p->method);
    if (p->impacts < SD_IMPACTS_OFF || p->impacts > SD_IMPACTS_FULL)
        return sd_err_set(err, SD_EINVAL, "unknown impacts setting %d", p->impacts);
    if (p->restitution_law != SD_RL_FIXED && p->restitution_law != SD_RL_VISCOUS)
        return sd_err_set(err, SD_EINVAL, "unknown restitution_law %d", p->restitution_law);
    if (p->capture_rule != SD_CAP_DYNAMIC && p->capture_rule != SD_CAP_LOAD)
        return sd_err_set(err, SD_EINVAL, "unknown capture_rule %d", p->capture_rule);
    if (p->mesh_stiffness < SD_KW_TABLE || p->mesh_stiffness > SD_KW_SQUARE)
        return sd_err_set(err, SD_EINVAL, "unknown mesh_stiffness %d", p->mesh_stiffness);
    if (p->mesh_stiffness == SD_KW_SQUARE && !(p->kratio > 0.0))
        return sd_err_set(err, SD_EINVAL, "kratio must be positive (got %g)", p->kratio);
    if (p->mesh_stiffness == SD_KW_SINE && !(fabs(p->kamp) < 1.0))
        return sd_err_set(err, SD_EINVAL, "kamp must be in (-1, 1) (got %g)", p->kamp);
    double phi_s = g->eps_m - 1.0;
    if (!(phi_s > 0.0 && phi_s < 1.0))
        return sd_err_set(err, SD_EINVAL, "contact ratio %g outside (1, 2)", g->eps_m);
    *tab_k = *tab_c = 0;
    if (p->mesh_stiffness == SD_KW_TABLE) {
        if (t == NULL || !t->have_stiffness)
            return sd_err_set(err, SD_EINVAL,
                              "mesh_stiffness table needs the mesh stiffness tables");
        if (!(t->k_av > 0.0) || !isfinite(t->k_av))
            return sd_err_set(err, SD_EINVAL, "mean mesh stiffness k_av = %g is not "
                              "positive", t->k_av);
        *tab_k = 1;
    }
    if (t != NULL && t->have_contact)
        *tab_c = 1;
    if (*tab_k || *tab_c) {
        const pcurve *c = *tab_k ? &t->drive.k : &t->drive.h;
        if (fabs(c->phi_s - phi_s) > 1e-9)
            return sd_err_set(err, SD_EINVAL, "mesh tables were built for a zone boundary "
                              "%.12g, the geometry has %.12g", c->phi_s, phi_s);
    }

    return SD_OK;
}

/* Every dynamic input copied into the model, with the constants derived
 * from them (T, the forcing amplitude, the square wave's levels, ...). */
static void
model_copy(model *m, const sd_params *p, const geom_pair *g, const mesh_tables *t,
           int tab_k, int tab_c)
{
    double phi_s = g->eps_m - 1.0;
    m->Fm = p->Fm;
    m->omega = p->omega;
    m->xi = p->xi;
    m->eps = p->eps;
    m->D = p->D;
    m->phase0 = p->phase0;
    m->xi_factor = p->xi_factor;
    m->c = (double)p->xi_factor * p->xi;
    m->T = 2.0 * M_PI / p->omega;
    m->invT = 1.0 / m->T;
    m->famp = p->eps * p->omega * p->omega;
    m->impacts = p->impacts;
    m->backside = p->backside;
    m->damping_law = p->damping_law;
    m->e = p->restitution;
    m->n = p->contact_index;
    m->cv = p->impact_damping;
    m->a_s1 = p->pulse_scale;
    m->preload = p->preload;
    m->lam_coef = lam_coef(p->damping_law, p->restitution);
    m->rlaw = p->restitution_law;
    m->caprule = p->capture_rule;
    m->I_el = gsl_sf_beta(1.0 / (m->n + 1.0), 0.5) / (m->n + 1.0);
    m->method = p->method;
    m->impact_steps = p->impact_steps;
    m->steps = p->steps;
    m->tol = p->tol;
    m->period_tol = p->period_tol;
    m->lyap_tol = p->lyap_tol;
    m->transient = p->transient;
    m->keep = p->keep;
    m->x0 = p->x0;
    m->v0 = p->v0;
    m->xbound = 1e6 * (p->D > 1.0 ? p->D : 1.0);
    m->phi_s = phi_s;
    m->dphi_k = p->backside_phase == SD_BSPHASE_ZERO ? 0.0 : g->dphi_k;
    m->kwave = p->mesh_stiffness;
    m->kratio = p->kratio;
    m->k_lo = 1.0 / (1.0 + (p->kratio - 1.0) * phi_s);
    m->k_hi = p->kratio * m->k_lo;
    m->kamp = p->kamp;
    m->tab = (tab_k || tab_c) ? t : NULL;
    m->tab_k = tab_k;
    m->tab_c = tab_c;
    m->inv_kav = tab_k ? 1.0 / t->k_av : 1.0;
}

int
model_build(model *m, const sd_params *p, const geom_pair *g, const mesh_tables *t,
            sd_err *err)
{
    /* Validate first: a failed build leaves m as it was. */
    int tab_k, tab_c, rc = model_check(p, g, t, &tab_k, &tab_c, err);
    if (rc != SD_OK)
        return rc;
    /* Allocate: at most steps + 4 intervals (four time events). */
    int need = p->steps + 4;
    bp *b = malloc((size_t)need * sizeof *b);
    if (b == NULL)
        return sd_err_set(err, SD_ENOMEM, "out of memory for a %d-point grid", need);
    if (need > m->cap_ivl) {
        model_ivl *iv = malloc((size_t)need * sizeof *iv);
        if (iv == NULL) {
            free(b);
            return sd_err_set(err, SD_ENOMEM, "out of memory for a %d-interval grid", need);
        }
        free(m->ivl);
        m->ivl = iv;
        m->cap_ivl = need;
    }

    model_copy(m, p, g, t, tab_k, tab_c);
    build_grid(m, b);
    free(b);
    m->gen++;
    return SD_OK;
}

double
model_lambda_max(const model *m)
{
    double kmax = 0.0;
    for (int side = 0; side < 2; side++)
        for (int zone = 0; zone < 2; zone++) {
            double lo = zone == PC_DOUBLE ? 0.0 : m->phi_s, hi = zone == PC_DOUBLE ? m->phi_s : 1.0;
            for (int j = 0; j <= 32; j++) {
                double phi = lo + (hi - lo) * (double)j / 32.0;
                double k = model_h(m, side, zone, phi) * model_k(m, side, zone, phi);
                if (k > kmax)
                    kmax = k;
            }
        }
    /* Underdamped: |lambda| = sqrt(k); overdamped: the larger real root. */
    double c2 = 0.5 * m->c, lam = sqrt(kmax);
    if (c2 * c2 > kmax)
        lam = c2 + sqrt(c2 * c2 - kmax);
    return lam;
}

int
model_rk4_steps_min(const model *m)
{
    double n = ceil(m->T * model_lambda_max(m) / RK4_STABLE);
    return n < 1.0 ? 1 : n > 1e9 ? 1000000000 : (int)n;
}
