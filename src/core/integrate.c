/* integrate.c - event-accurate integration with the mode machine (see integrate.h):
 * names, the workspace, and the driver of a run of intervals. */
#include <config.h>
#include "integrate-internal.h"

/* ===== Names ===== */

int
integ_mode_side(int mode)
{
    return ig_side(mode);
}

int
integ_mode_is_impact(int mode)
{
    return ig_is_impact(mode);
}

const char *
integ_mode_name(int mode)
{
    static const char *const names[INTEG_NMODES] = {"gap", "mesh_d", "mesh_k", "impact_d",
                                                    "impact_k"};
    return mode >= 0 && mode < INTEG_NMODES ? names[mode] : "?";
}

double
integ_tau(const integ_state *st, const model *m)
{
    (void)m;
    return st->tau_org + (double)(st->m - st->m_org) * st->T_org;
}

double
integ_force(const model *m, const integ_state *st, const model_stage *s)
{
    return force_xv(NULL, m, st, s, st->x, st->v);
}

/* ===== Workspace and state ===== */

void
integ_ws_init(integ_ws *ws)
{
    memset(ws, 0, sizeof *ws);
    ws->method = -1;
    ws->pmax = -HUGE_VAL;
    ws->pmin = HUGE_VAL;
}

void
integ_ws_clear_counters(integ_ws *ws)
{
    ws->n_step = ws->n_sub = ws->n_loc = ws->n_adapt = 0;
    ws->modes = 0;
    ws->pmax = -HUGE_VAL;
    ws->pmin = HUGE_VAL;
    ws->t_loc = 0.0;
}

/* Free the steppers and evolutions of every dimension. */
static void
ws_free_steppers(integ_ws *ws)
{
    for (int p = 0; p <= INTEG_MAX_PULSE; p++) {
        if (ws->ge[p] != NULL)
            gsl_odeiv2_evolve_free(ws->ge[p]);
        if (ws->gs[p] != NULL)
            gsl_odeiv2_step_free(ws->gs[p]);
        ws->ge[p] = NULL;
        ws->gs[p] = NULL;
    }
}

void
integ_ws_free(integ_ws *ws)
{
    if (ws == NULL)
        return;
    ws_free_steppers(ws);
    if (ws->gc != NULL)
        gsl_odeiv2_control_free(ws->gc);
    ws->gc = NULL;
    ws->method = -1;
}

/* The stepper and evolution of the adaptive method for a state with np
 * pulses (2 + 2 np components), allocated on first use.  A component that
 * is not there changes nothing in GSL's step (the components are
 * independent) nor in its control (the largest error ratio over the
 * components, to which an identically zero component adds 0), so the
 * steps are those of the one stepper of dimension INTEG_DIM_MAX this
 * replaces, without its work on 18 zeros. */
int
ig_ws_stepper(integ_ws *ws, int np, sd_err *err)
{
    if (ws->gs[np] != NULL && ws->ge[np] != NULL)
        return SD_OK;
    const gsl_odeiv2_step_type *type =
        ws->method == SD_METHOD_RKF45 ? gsl_odeiv2_step_rkf45 : gsl_odeiv2_step_rk8pd;
    const size_t dim = 2 + 2 * (size_t)np;
    if (ws->gs[np] == NULL && (ws->gs[np] = gsl_odeiv2_step_alloc(type, dim)) == NULL)
        return sd_err_set(err, SD_ENOMEM, "out of memory for the %s stepper",
                          model_method_name(ws->method));
    if (ws->ge[np] == NULL && (ws->ge[np] = gsl_odeiv2_evolve_alloc(dim)) == NULL)
        return sd_err_set(err, SD_ENOMEM, "out of memory for the evolution");
    return SD_OK;
}

/* Forget the last derivative of every evolution (GSL reuses it as the
 * first stage of its next step). */
void
ig_ws_evolve_reset(integ_ws *ws)
{
    if (ws->ge[0] == NULL)
        return;   /* rk4 only so far: no evolution at all */
    for (int p = 0; p <= INTEG_MAX_PULSE; p++)
        if (ws->ge[p] != NULL)
            gsl_odeiv2_evolve_reset(ws->ge[p]);
}

int
integ_ws_setup(integ_ws *ws, int method, double tol, sd_err *err)
{
    if (method == SD_METHOD_RK4) {
        ws->method = method;
        return SD_OK;
    }
    if (method != SD_METHOD_RKF45 && method != SD_METHOD_RK8PD)
        return sd_err_set(err, SD_EINVAL, "unknown integration method %d", method);
    if (!(tol > 0.0))
        return sd_err_set(err, SD_EINVAL, "integration tolerance must be positive");
    const gsl_odeiv2_step_type *type =
        method == SD_METHOD_RKF45 ? gsl_odeiv2_step_rkf45 : gsl_odeiv2_step_rk8pd;
    if (ws->gs[0] != NULL && ws->gs[0]->type != type)
        ws_free_steppers(ws);
    if (ws->gc == NULL) {
        ws->gc = gsl_odeiv2_control_y_new(tol, tol);
        if (ws->gc == NULL)
            return sd_err_set(err, SD_ENOMEM, "out of memory for the step control");
    } else if (ws->tol != tol) {
        gsl_odeiv2_control_init(ws->gc, tol, tol, 1.0, 0.0);
    }
    ws->method = method;
    ws->tol = tol;
    return ig_ws_stepper(ws, 0, err);
}

void
integ_state_init(integ_state *st, const model *m, double x, double v)
{
    memset(st, 0, sizeof *st);
    st->x = x;
    st->v = v;
    st->T_org = m->T;
    st->mode = x > m->D ? INTEG_MESH_D : x < -m->D ? INTEG_MESH_K : INTEG_GAP;
}

/* ===== A run of intervals ===== */

/* An impact state whose clamp agrees with the bracket at the start of
 * interval i (after a stiffness jump it may not: the general path resolves). */
int
ig_impact_consistent(const model *m, const integ_state *st, int i)
{
    double d, dd;
    impact_deformation(m, st->mode, st->x, st->v, &d, &dd);
    return d >= 0.0
           && (impact_bracket(NULL, m, st, &m->ivl[i].s[0], st->x, st->v) < 0.0) == st->clamped;
}

static int
run_range(integ_ws *ws, const model *m, integ_state *st, int i, int iend, double *w,
          int per_ivl, sd_err *err)
{
    int rc = integ_ws_setup(ws, m->method, m->tol, err);
    if (rc != SD_OK)
        return rc;
    if (st->T_org != m->T) {
        /* omega changed: keep the tau labels continuous. */
        st->tau_org += (double)(st->m - st->m_org) * st->T_org;
        st->m_org = st->m;
        st->T_org = m->T;
    }
    const double tau0 = integ_tau(st, m);
    const int fast_ok = m->method == SD_METHOD_RK4 && w == NULL;
    const int p109 = SD_USE_POW109 && m->n == SD_N109;
    const int graded = ep_graded(m);
    while (i < iend) {
        if (fast_ok && st->npulse == 0
            && (st->mode <= INTEG_MESH_K
                || (ig_impact_consistent(m, st, i)
                    && !(graded && ep_near_entry(m, st, m->ivl[i].u0))))) {
            /* per_ivl: the impact loop stops at each interval end and
             * restarts from (x, x'), as a call per interval does; it carries
             * the deformation d = x -+ D through a run, which rounds
             * differently from d taken from x anew. */
            const int ie = per_ivl && st->mode > INTEG_MESH_K ? i + 1 : iend;
            int why = ig_fast_range(ws, m, st, &i, ie, p109, tau0);
            if (why == FAST_TIME) {
                ig_time_event(ws, m, st, &m->ivl[i - 1], tau0);
                continue;
            }
            if (why == FAST_DONE) {
                if (i < iend)
                    continue;
                break;
            }
        }
        rc = ig_slow_interval(ws, m, st, i, w, tau0, err);
        if (rc != SD_OK)
            return rc;
        ws->n_step++;
        if (m->ivl[i].ev)
            ig_time_event(ws, m, st, &m->ivl[i], tau0);
        i++;
    }
    if (iend == m->nivl)
        st->m++;
    return SD_OK;
}

int
integ_period(integ_ws *ws, const model *m, integ_state *st, sd_err *err)
{
    return run_range(ws, m, st, 0, m->nivl, NULL, 0, err);
}

int
integ_intervals(integ_ws *ws, const model *m, integ_state *st, int i, int iend, sd_err *err)
{
    if (i < 0 || iend <= i || iend > m->nivl)
        return sd_err_set(err, SD_EINVAL, "intervals [%d, %d) outside [0, %d)", i, iend,
                          m->nivl);
    return run_range(ws, m, st, i, iend, NULL, 1, err);
}

int
integ_interval(integ_ws *ws, const model *m, integ_state *st, int i, double *w, sd_err *err)
{
    if (i < 0 || i >= m->nivl)
        return sd_err_set(err, SD_EINVAL, "interval %d outside [0, %d)", i, m->nivl);
    return run_range(ws, m, st, i, i + 1, w, 0, err);
}
