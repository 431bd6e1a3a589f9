/* integrate-mode.c - the mode machine: contact changes, impact episodes, switching
 * impacts and the bookkeeping at step ends. */
#include <config.h>
#include "integrate-internal.h"

/* ===== Events and transitions ===== */

static void
ev_fill(integ_event *e, const model *m, const integ_state *st, const model_ivl *iv, int type,
        int side, double u, double tau0)
{
    memset(e, 0, sizeof *e);
    e->type = type;
    e->side = side;
    e->zone = side == MODEL_BACK ? iv->zk : iv->zd;
    e->m = st->m;
    e->tau = tau0 + u;
    e->phi = model_phase(m, side, u);
    e->x = st->x;
    e->v = st->v;
}

static void
ev_episode(integ_event *e, const integ_state *st)
{
    e->tau_in = st->tau_in;
    e->phi_in = st->phi_in;
    e->zone_in = st->zone_in;
    e->v_in = st->v_in;
    e->lam = st->lam;
    e->f_peak = st->f_peak;
    e->d_max = st->d_max;
    e->dur = e->tau - st->tau_in;
    e->no_capture = st->no_capture;
}

static void
emit(integ_ws *ws, const integ_event *e)
{
    if (ws->sink != NULL)
        ws->sink(ws->sink_ctx, e);
}

/* Remove pulse p (order of the others kept: determinism). */
static void
pulse_remove(integ_state *st, int p)
{
    for (int q = p; q + 1 < st->npulse; q++)
        st->pulse[q] = st->pulse[q + 1];
    st->npulse--;
}

static void
pulses_drop_side(integ_state *st, int side)
{
    for (int p = st->npulse - 1; p >= 0; p--)
        if (st->pulse[p].side == side)
            pulse_remove(st, p);
}

static void end_impact(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv,
                       double u, int capture, const model_stage *c, double *w, double tau0);

/* lambda-bar of an episode entered on `side` at stiffness k0, friction
 * factor h0 and approach speed vin (MODEL.md 6.4): under restitution_law
 * viscous from the restitution of the mesh law's spring-dashpot there
 * (*cap_now set when it cannot rebound), else from `restitution`. */
static double
episode_lambda(const model *m, double k0, double h0, double vin, int *cap_now)
{
    double e_ep = m->rlaw == SD_RL_VISCOUS ? model_visc_restitution(m, k0, h0) : m->e;
    *cap_now = !(e_ep > 0.0);
    if (m->rlaw == SD_RL_VISCOUS)
        return *cap_now ? 0.0 : model_lambda_e(m, e_ep, k0, vin);
    return model_lambda(m, k0, vin);
}

/* d lambda-bar / d tau0 of an entry at local time u of interval iv, at a
 * fixed approach speed: the tables are smooth inside an interval, so a
 * central difference over 1e-6 of the interval (one-sided at its ends)
 * errs by about 1e-9 of lambda-bar's own scale. */
static double
episode_lambda_rate(const model *m, const model_ivl *iv, int side, double u, double vin)
{
    const double eta = 1e-6 * iv->h;
    double ua = u - eta > iv->u0 ? u - eta : iv->u0;
    double ub = u + eta < iv->u0 + iv->h ? u + eta : iv->u0 + iv->h;
    if (!(ub > ua))
        return 0.0;
    model_stage a, b;
    int cap;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    model_eval_side(m, iv, ua, side, &a);
    model_eval_side(m, iv, ub, side, &b);
    double la = side == MODEL_DRIVE ? episode_lambda(m, a.kd, a.hd, vin, &cap)
                                    : episode_lambda(m, a.kk, a.hk, vin, &cap);
    double lb = side == MODEL_DRIVE ? episode_lambda(m, b.kd, b.hd, vin, &cap)
                                    : episode_lambda(m, b.kk, b.hk, vin, &cap);
    return (lb - la) / (ub - ua);
}

/* Transitions.  The saltation matrices of MODEL.md 7.2 act on the tangent
 * w at the events (S = I + (f+ - f-) grad g^T / (grad g . f-)): entering
 * a linear mesh S = [[1,0],[-c h_j,1]], leaving it S = [[1,0],[+c h_j,1]],
 * entering an impact episode S = [[1,0],[-c_v c h_j,1]] with the episode's
 * lambda-bar variation set from the entry's, a capture S = diag(1, a+/a-)
 * (x'' after and before it), h_j at the event; a bounce, a clamp switch and
 * the time events are continuous in the force: S = I. */
static void
enter_contact(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv, int side,
              double u, const model_stage *c, double *w, double tau0)
{
    integ_event e;
    double k0 = side == MODEL_DRIVE ? c->kd : c->kk;
    double h0 = side == MODEL_DRIVE ? c->hd : c->hk;
    int cap_now = 0;
    if (m->impacts == SD_IMPACTS_OFF) {
        st->mode = side == MODEL_DRIVE ? INTEG_MESH_D : INTEG_MESH_K;
        if (w != NULL)
            w[1] -= m->c * h0 * w[0];
        ev_fill(&e, m, st, iv, INTEG_EV_CONTACT, side, u, tau0);
        e.v_in = fabs(st->v);
    } else {
        st->mode = side == MODEL_DRIVE ? INTEG_IMPACT_D : INTEG_IMPACT_K;
        st->clamped = 0;
        st->v_in = fabs(st->v);
        /* restitution_law viscous: the episode's restitution is that of the
         * linear spring-dashpot of the mesh law at this stiffness (6.4);
         * none (overdamped) makes the episode a capture at once. */
        st->lam = episode_lambda(m, k0, h0, st->v_in, &cap_now);
        if (w != NULL) {
            /* The entry time moves by -dx/x'; the approach speed by the
             * speed's change at the crossing (x'' = F in the gap, no pulses
             * with a tangent); lambda-bar ~ k_j(tau0) / v-, floored at 1e-9. */
            const double dtau = -w[0] / st->v;
            const double dvin = (st->v > 0.0 ? 1.0 : -1.0) * (w[1] + c->F * dtau);
            double dlam = 0.0;
            if (st->lam != 0.0 && !cap_now) {
                dlam = episode_lambda_rate(m, iv, side, u, st->v_in) * dtau;
                if (st->v_in > 1e-9)
                    dlam -= st->lam / st->v_in * dvin;
            }
            w[1] -= (cap_now ? 1.0 : m->cv) * m->c * h0 * w[0];
            w[2] = dlam;
        }
        st->tau_in = tau0 + u;
        st->u_in = u;
        st->m_in = st->m;
        st->phi_in = model_phase(m, side, u);
        st->zone_in = side == MODEL_BACK ? iv->zk : iv->zd;
        st->f_peak = 0.0;
        st->d_max = 0.0;
        /* Rule 5: closed-form impact peak against the linear-law peak. */
        double n = m->n, vv = st->v_in;
        double f_ik = k0 * pow((n + 1.0) * vv * vv / (2.0 * k0), n / (n + 1.0));
        double f_k = vv * sqrt(k0);
        st->no_capture = side == MODEL_BACK && m->backside == SD_BACKSIDE_LITERAL && f_ik < f_k;
        /* capture_rule load: the impact maintains disengagement (no capture
         * in this episode) while its closed-form peak, as a force in the
         * EOM (h f_ik), exceeds the load the side carries at this instant:
         * the external force F on the drive side, -F on the back side. */
        if (m->caprule == SD_CAP_LOAD) {
            double load = side == MODEL_DRIVE ? c->F : -c->F;
            if (h0 * f_ik > load)
                st->no_capture = 1;
        }
        if (cap_now)
            st->no_capture = 0;
        ev_fill(&e, m, st, iv, INTEG_EV_IMPACT, side, u, tau0);
        ev_episode(&e, st);
        e.dur = 0.0;
        e.f_ikmax = f_ik;
        e.f_k = f_k;
    }
    ws->modes |= 1u << st->mode;
    emit(ws, &e);
    if (cap_now)   /* the entry's saltation above is that of the linear mesh */
        end_impact(ws, m, st, iv, u, 1, c, NULL, tau0);
}

static void
leave_contact(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv, double u,
              const model_stage *c, double *w, double tau0)
{
    integ_event e;
    int side = ig_side(st->mode);
    double h0 = side == MODEL_DRIVE ? c->hd : c->hk;
    if (w != NULL)
        w[1] += m->c * h0 * w[0];
    st->mode = INTEG_GAP;
    pulses_drop_side(st, side);
    ws->modes |= 1u << INTEG_GAP;
    ev_fill(&e, m, st, iv, INTEG_EV_SEPARATE, side, u, tau0);
    emit(ws, &e);
}

static void
end_impact(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv, double u,
           int capture, const model_stage *c, double *w, double tau0)
{
    integ_event e;
    int side = ig_side(st->mode);
    double d, dd;
    impact_deformation(m, st->mode, st->x, st->v, &d, &dd);
    ev_fill(&e, m, st, iv, capture ? INTEG_EV_CAPTURE : INTEG_EV_BOUNCE, side, u, tau0);
    ev_episode(&e, st);
    if (capture) {
        /* The force jumps from h k d^n to h k d (MODEL.md 6.4 rule 3). */
        e.delta = d;
        e.jump = d > 0.0 ? 1.0 - pow(d, m->n - 1.0) : 0.0;
        if (w != NULL) {
            /* x'' on the surface d' = 0 before (k d^n) and after (k d). */
            const double sg = side == MODEL_DRIVE ? 1.0 : -1.0;
            const double k = mode_k(st->mode, c), h = mode_h(st->mode, c);
            const double am = c->F - sg * h * k * contact_pow(&ws->pw, m, d);
            const double ap = c->F - sg * h * k * (d > 0.0 ? d : 0.0);
            if (am != 0.0 && isfinite(ap / am)) {
                w[1] *= ap / am;
                w[3] += log(fabs(ap / am));
            }
        }
        st->mode = side == MODEL_DRIVE ? INTEG_MESH_D : INTEG_MESH_K;
    } else {
        e.v_out = fabs(st->v);
        st->mode = INTEG_GAP;
    }
    st->clamped = 0;
    st->no_capture = 0;
    if (w != NULL)
        w[2] = 0.0;   /* no episode: lambda-bar is not read */
    ws->modes |= 1u << st->mode;
    emit(ws, &e);
}

/* Make the mode agree with the state (chained transitions at one instant,
 * e.g. D = 0, and the clamp after a stiffness jump). */
void
ig_resolve(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv, double u,
           const model_stage *c, double *w, double tau0)
{
    for (int it = 0; it < 8; it++) {
        double d, dd;
        switch (st->mode) {
        case INTEG_GAP:
            if (st->x > m->D) {
                enter_contact(ws, m, st, iv, MODEL_DRIVE, u, c, w, tau0);
                continue;
            }
            if (st->x < -m->D) {
                enter_contact(ws, m, st, iv, MODEL_BACK, u, c, w, tau0);
                continue;
            }
            break;
        case INTEG_MESH_D:
        case INTEG_MESH_K:
            if (st->mode == INTEG_MESH_D ? st->x < m->D : st->x > -m->D) {
                leave_contact(ws, m, st, iv, u, c, w, tau0);
                continue;
            }
            break;
        default:
            impact_deformation(m, st->mode, st->x, st->v, &d, &dd);
            if (d < 0.0) {
                end_impact(ws, m, st, iv, u, 0, c, w, tau0);
                continue;
            }
            st->clamped = impact_bracket(&ws->pw, m, st, c, st->x, st->v) < 0.0;
            break;
        }
        break;
    }
    for (int p = st->npulse - 1; p >= 0; p--)
        if (st->pulse[p].d < 0.0)
            pulse_remove(st, p);
}

void
ig_transition(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv, int k, double u,
              const model_stage *c, double *w, double tau0)
{
    switch (k) {
    case EVF_UP: enter_contact(ws, m, st, iv, MODEL_DRIVE, u, c, w, tau0); break;
    case EVF_DOWN: enter_contact(ws, m, st, iv, MODEL_BACK, u, c, w, tau0); break;
    case EVF_LEAVE_D:
    case EVF_LEAVE_K: leave_contact(ws, m, st, iv, u, c, w, tau0); break;
    case EVF_SEP: end_impact(ws, m, st, iv, u, 0, c, w, tau0); break;
    case EVF_CAPTURE: end_impact(ws, m, st, iv, u, 1, c, w, tau0); break;
    case EVF_CLAMP: st->clamped = !st->clamped; break;
    default: pulse_remove(st, k - EVF_PULSE); break;
    }
}

/* Bookkeeping at a step end or event point: episode peak, extremes, sample. */
void
ig_after_step(integ_ws *ws, const model *m, integ_state *st, const model_stage *c, double tau)
{
    double P = force_xv(&ws->pw, m, st, c, st->x, st->v);
    if (ig_is_impact(st->mode)) {
        double d, dd;
        impact_deformation(m, st->mode, st->x, st->v, &d, &dd);
        if (fabs(P) > st->f_peak)
            st->f_peak = fabs(P);
        if (d > st->d_max)
            st->d_max = d;
    }
    if (st->mode != INTEG_GAP) {
        if (P > ws->pmax)
            ws->pmax = P;
        if (P < ws->pmin)
            ws->pmin = P;
    }
    if (ws->ring != NULL)
        ring_put(ws->ring, tau, st->x, st->v, P, mode_k(st->mode, c), st->mode);
}

/* ===== Switching impacts (S0 diagnostics, S1 pulses) ===== */

static void
one_switch(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv, int side,
           int at, int pair, double P, double dL, double Lm, double Lp, double k, double f,
           int both, double u, double tau0)
{
    double aP = fabs(P), dF = fabs(dL) * aP, n = m->n;
    if (!(dF > 0.0) || !(k > 0.0))
        return;
    double d0 = pow(dF / k, 1.0 / n);
    double vm = sqrt(2.0 * k * pow(d0, n + 1.0) / (n + 1.0));
    double fpre = (m->preload == SD_ON && both) ? fmax(Lm, Lp) * aP : 0.0;
    double dm = fpre > 0.0 ? pow(fpre / k, 1.0 / n) : 0.0;
    integ_event e;
    ev_fill(&e, m, st, iv, INTEG_EV_SWITCH, side, u, tau0);
    e.pair = pair;
    e.at_switch = at;
    e.dL = dL;
    e.P = P;
    e.dF = dF;
    e.v_in = vm;
    e.k_pair = k;
    e.f_pre = fpre;
    e.f_sw = k * pow(d0 + dm, n);
    e.f_inc = e.f_sw - fpre;
    e.t_imp = vm > 0.0 ? 1.5 * d0 / vm + 1.5 * d0 / (m->e * vm) : 0.0;
    e.t_el = vm > 0.0 ? 2.0 * m->I_el * d0 / vm : 0.0;
    emit(ws, &e);
    /* S1: a pulse on the pair while it is in compression. */
    int compressive = side == MODEL_DRIVE ? P > 0.0 : P < 0.0;
    if (m->impacts == SD_IMPACTS_FULL && compressive && vm > 0.0
        && st->npulse < INTEG_MAX_PULSE) {
        integ_pulse *q = &st->pulse[st->npulse++];
        q->d = 0.0;
        q->dv = vm;
        q->k = k;
        q->lam = model_lambda(m, k, vm);
        q->g = (side == MODEL_DRIVE ? 1.0 : -1.0) * (dL > 0.0 ? 1.0 : -1.0) * m->a_s1 * f;
        q->side = side;
    }
}

static void
switch_impacts(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv, int side,
               int at, double tau0)
{
    double u = iv->u0 + iv->h;
    double P = force_xv(&ws->pw, m, st, &iv->s[2], st->x, st->v);   /* just before the switch */
    model_pairs L, R;
    if (at == 0) {
        /* phi_j = 0: pair i meshes in; the old pair 1 becomes pair 2. */
        model_pairs_at(m, side, PC_SINGLE, 1.0, &L);
        model_pairs_at(m, side, PC_DOUBLE, 0.0, &R);
        one_switch(ws, m, st, iv, side, at, 1, P, R.L[0], 0.0, R.L[0], R.kp[0], R.f[0], 0, u,
                   tau0);
        one_switch(ws, m, st, iv, side, at, 2, P, R.L[1] - L.L[0], L.L[0], R.L[1], R.kp[1],
                   R.f[1], 1, u, tau0);
    } else {
        /* phi_j = eps_m - 1: pair 1 takes the whole load, pair 2 meshes out. */
        model_pairs_at(m, side, PC_DOUBLE, m->phi_s, &L);
        model_pairs_at(m, side, PC_SINGLE, m->phi_s, &R);
        one_switch(ws, m, st, iv, side, at, 1, P, R.L[0] - L.L[0], L.L[0], R.L[0], R.kp[0],
                   R.f[0], 1, u, tau0);
        one_switch(ws, m, st, iv, side, at, 2, P, -L.L[1], L.L[1], 0.0, L.kp[1], L.f[1], 0, u,
                   tau0);
    }
}

void
ig_time_event(integ_ws *ws, const model *m, integ_state *st, const model_ivl *iv, double tau0)
{
    unsigned ev = iv->ev;
    if (m->impacts == SD_IMPACTS_OFF)
        return;
    if (st->mode == INTEG_MESH_D && (ev & (MODEL_EV_D0 | MODEL_EV_DS)))
        switch_impacts(ws, m, st, iv, MODEL_DRIVE, (ev & MODEL_EV_D0) ? 0 : 1, tau0);
    if (st->mode == INTEG_MESH_K && (ev & (MODEL_EV_K0 | MODEL_EV_KS)))
        switch_impacts(ws, m, st, iv, MODEL_BACK, (ev & MODEL_EV_K0) ? 0 : 1, tau0);
}
