/* cmd-continue.c - continue and branches: continuation of the last orbit in
 * one parameter, and the branches' tables, report and overlays (contui.h;
 * the session's continuation state is contui.c). */
#include <config.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "contui.h"
#include "core/continue.h"
#include "plot-int.h"
#include "progress.h"
#include "sweepui.h"
#include "sweepui-int.h"
#include "table.h"
#include "util.h"

/* ===================== Tables ===================== */

static struct table *
branch_table(const struct ui_branch *u)
{
    const cont_branch *b = &u->b;
    double f = contui_unit_of(b->pd);
    char title[200];
    snprintf(title, sizeof title, "branch %d: P-%d continued in %s from %.10g to %.10g", b->id,
             b->N, b->pd->name, b->p0 / f, b->target / f);
    struct table *t = table_new("branch", title);
    table_col(t, b->pd->name, b->pd->dim != SD_DIM_NONE ? b->pd->unit : "", "%.12g");
    static const struct table_coldef columns[] = {
        {"point", "", "%.0f"},
        {"x", "", "%.12g"},
        {"v", "", "%.12g"},
        {"mu1_re", "", "%.10g"},
        {"mu1_im", "", "%.10g"},
        {"mu2_re", "", "%.10g"},
        {"mu2_im", "", "%.10g"},
        {"stable", "", "%.0f"},
        {NULL, NULL, NULL}};
    table_cols(t, columns);
    table_tagcol(t, "stability");
    for (size_t k = 0; k < b->n; k++) {
        const cont_point *q = &b->pt[k];
        for (int j = 0; j < b->N; j++) {
            double v[9] = {q->p / f, j + 1, b->px[k * (size_t)b->N + (size_t)j],
                           b->pv[k * (size_t)b->N + (size_t)j], q->mu_re[0], q->mu_im[0],
                           q->mu_re[1], q->mu_im[1], q->stable};
            table_row(t, v, q->stable ? "stable" : "unstable");
        }
    }
    table_header_line(t, "branch %d: %zu points of P-%d, %s", b->id, b->n, b->N, b->msg);
    for (size_t i = 0; i < b->nev; i++) {
        const cont_event *e = &b->ev[i];
        char mu[96];
        contui_mu_text(e->mu_re, e->mu_im, mu, sizeof mu);
        table_header_line(t, "bifurcation %s at %s %.12g (bracket %.3g%s), multiplier %s",
                          cont_event_word(e->type), b->pd->name, e->p / f, e->width / f,
                          e->located ? "" : ", not located", mu);
    }
    return t;
}

struct table *
contui_branch_table(struct session *s, long id)
{
    struct ui_branch *u = contui_find_branch(s, id);
    if (u == NULL) {
        if (s->cont == NULL || s->cont->nbr == 0)
            sess_error(s, "export: no branch yet: run `continue PARAM TO` first");
        else
            sess_error(s, "export: no branch %ld (see `branches`)", id);
        return NULL;
    }
    return branch_table(u);
}

/* ===================== The report ===================== */

static void
event_line(FILE *f, const cont_branch *b, const cont_event *e, double uf)
{
    char mu[96], what[64], tail[260] = "";
    contui_mu_text(e->mu_re, e->mu_im, mu, sizeof mu);
    if (e->type == CONT_EV_GRAZE)
        snprintf(what, sizeof what, "grazing (%s)", e->side == MODEL_BACK ? "back" : "drive");
    else
        snprintf(what, sizeof what, "%s", cont_event_name(e->type));
    if (e->type == CONT_EV_GRAZE)
        snprintf(tail, sizeof tail, "  %s: %s -> %s",
                 e->graze_kind == CONT_GK_END    ? "the family ends"
                 : e->graze_kind == CONT_GK_FOLD ? "the family turns (non-smooth fold)"
                                                 : "the family persists",
                 e->seq_before, e->seq_after);
    else if (e->type == CONT_EV_SEQ)
        snprintf(tail, sizeof tail, "  %s -> %s", e->seq_before, e->seq_after);
    char test[40];
    if (isnan(e->resid))
        snprintf(test, sizeof test, "-");
    else
        snprintf(test, sizeof test, "%.2g", e->resid);
    char nl[140] = "";
    if (!e->located)
        snprintf(nl, sizeof nl, " (not located: %s)", e->why[0] ? e->why : "bracket not reduced");
    fprintf(f, "  %16.10f %-22s %-36s %9s %8.2g%s%s\n", e->p / uf, what, mu, test,
            e->width / uf, nl, tail);
    (void)b;
}

static void
report(struct session *s, const struct ui_branch *u)
{
    const cont_branch *b = &u->b;
    FILE *f = s->out;
    double uf = contui_unit_of(b->pd);
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (size_t k = 0; k < b->n; k++) {
        lo = fmin(lo, b->pt[k].p);
        hi = fmax(hi, b->pt[k].p);
    }
    fprintf(f, "branch %d: P-%d in %s, %zu points over [%.10g, %.10g] (%ld orbits solved): "
            "%s\n", b->id, b->N, b->pd->name, b->n, lo / uf, hi / uf, b->orbits, b->msg);
    if (b->parent)
        fprintf(f, "  switched from branch %d at its period doubling\n", b->parent);
    /* Stability along the branch, in runs. */
    fprintf(f, "  stability:");
    size_t k0 = 0;
    for (size_t k = 1; k <= b->n; k++)
        if (k == b->n || b->pt[k].stable != b->pt[k0].stable) {
            fprintf(f, "%s %s %.10g .. %.10g", k0 ? "," : "",
                    b->pt[k0].stable ? "stable" : "unstable", b->pt[k0].p / uf,
                    b->pt[k - 1].p / uf);
            k0 = k;
        }
    fprintf(f, "\n");
    if (b->nev == 0) {
        fprintf(f, "  no bifurcation on the branch\n");
        return;
    }
    int nloc = 0;
    for (size_t i = 0; i < b->nev; i++)
        nloc += b->ev[i].located;
    fprintf(f, "  %zu bifurcation%s, %d located to %.3g in %s (test: the test function at the "
            "located orbit):\n", b->nev, b->nev == 1 ? "" : "s", nloc, CONT_TOLP / uf,
            b->pd->name);
    fprintf(f, "  %16s %-22s %-36s %9s %8s\n", b->pd->name, "type", "multiplier", "test",
            "bracket");
    for (size_t i = 0; i < b->nev; i++)
        event_line(f, b, &b->ev[i], uf);
}

/* ===================== continue ===================== */

/* The last located period doubling of the latest branch holding one. */
static const cont_event *
last_pd(struct session *s, struct ui_branch **from)
{
    struct sess_cont *c = s->cont;
    for (int i = c != NULL ? c->nbr - 1 : -1; i >= 0; i--)
        for (size_t j = c->br[i]->b.nev; j-- > 0;)
            if (c->br[i]->b.ev[j].type == CONT_EV_PD && c->br[i]->b.ev[j].located) {
                *from = c->br[i];
                return &c->br[i]->b.ev[j];
            }
    return NULL;
}

/* What `continue` was asked: the parameter and target, the options, the
 * base it starts at, and with --branch pd the parent branch and its
 * period doubling. */
struct cont_req {
    int switching;
    const param_desc *pd;
    double target, uf, p0;
    cont_opts o;
    const sd_params *base;
    struct ui_branch *parent;
    const cont_event *pd_ev;
};

/* PARAM and TO (or --branch pd's): the parameter, and the target in its
 * storage unit; -1 after reporting. */
static int
continue_param(struct session *s, const struct cmd_args *a, struct cont_req *q)
{
    sd_err e;
    if (q->switching) {
        q->pd_ev = last_pd(s, &q->parent);
        if (q->pd_ev == NULL) {
            sess_error(s, "continue --branch pd: no period doubling located on any branch yet "
                          "(`continue PARAM TO` finds them)");
            return -1;
        }
        if (2 * q->parent->b.N > ORBIT_NMAX) {
            sess_error(s, "continue --branch pd: the doubled period %d is past %d",
                       2 * q->parent->b.N, ORBIT_NMAX);
            return -1;
        }
        q->pd = q->parent->b.pd;
        q->target = q->parent->b.target;
    }
    if (a->argc != 3)
        return 0;
    const param_desc *named = cont_find_param(a->argv[1], &e);
    if (named == NULL) {
        sess_error(s, "continue: %s", e.msg);
        return -1;
    }
    if (q->pd != NULL && named != q->pd) {
        sess_error(s, "continue --branch pd: the period doubling is on a branch in %s, "
                      "not %s", q->pd->name, named->name);
        return -1;
    }
    q->pd = named;
    param_value v;
    if (params_parse(q->pd, a->argv[2], &v, &e) != SD_OK) {
        sess_error(s, "continue: TO: %s", e.msg);
        return -1;
    }
    q->target = v.x;
    return 0;
}

/* The request checked: the arguments, the options, the orbit to start
 * from (or the parent's tables) and the step; -1 after reporting. */
static int
continue_request(struct session *s, const struct cmd_args *a, struct cont_req *q)
{
    memset(q, 0, sizeof *q);
    q->switching = cmd_opt(a, "--branch") != NULL;
    if (!q->switching && a->argc != 3) {
        sess_error(s, "continue: give PARAM TO (or --branch pd to switch at the last period "
                      "doubling)");
        return -1;
    }
    if (a->argc == 2) {
        sess_error(s, "continue: give PARAM and TO, or neither with --branch pd");
        return -1;
    }
    if (sess_model(s) != 0 || continue_param(s, a, q) != 0)
        return -1;
    q->uf = contui_unit_of(q->pd);
    cont_opts_default(&q->o);
    const char *st = cmd_opt(a, "--step");
    if (st != NULL) {
        if (cmd_arg_double(s, st, "continue: --step", &q->o.h0) != 0)
            return -1;
        q->o.h0 *= q->uf;
    }
    q->o.maxpts = (int)cmd_opt_long(a, "--max", 0);
    q->base = q->switching ? &q->parent->base : &s->params;
    param_value p0v;
    params_load(q->base, q->pd, &p0v);
    q->p0 = q->switching ? q->pd_ev->p : p0v.x;
    struct sess_cont *sc = contui_state(s);
    if (!q->switching) {
        if (!sc->have_orbit) {
            sess_error(s, "continue: no orbit yet: `orbit [N]` finds the periodic orbit to "
                          "continue");
            return -1;
        }
        if (sc->orb_key != s->mdl_key) {
            sess_error(s, "continue: the parameters changed since the last `orbit`: run "
                          "`orbit` again at these parameters");
            return -1;
        }
    }
    if (!(q->target != q->p0)) {
        sess_error(s, "continue: TO equals the start value %.10g of %s", q->p0 / q->uf,
                   q->pd->name);
        return -1;
    }
    if (st != NULL && !(q->o.h0 > 0.0 && q->o.h0 <= fabs(q->target - q->p0))) {
        sess_error(s, "continue: --step needs a value in (0, |TO - %s|] = (0, %.6g] (got %g)",
                   q->pd->name, fabs(q->target - q->p0) / q->uf, q->o.h0 / q->uf);
        return -1;
    }
    /* The tables of the branch's base: the session's when they match it. */
    if (q->switching) {
        int same = 1;
        for (int i = 0; i < PIPE_NSTAGES; i++) {
            const pipe_stage *ps = pipe_stage_get(&s->pipe, i);
            same &= ps->held && ps->key == pipe_key(q->base, i);
        }
        if (!same) {
            sess_error(s, "continue --branch pd: the gear pair or tables changed since branch "
                          "%d was computed", q->parent->b.id);
            return -1;
        }
    }
    return 0;
}

static enum cmd_retval
cmd_continue_exec(struct session *s, const struct cmd_args *a)
{
    struct cont_req q;
    if (continue_request(s, a, &q) != 0)
        return CMD_ERROR;
    struct sess_cont *sc = contui_state(s);
    sd_err e;
    cont_ctx ctx;
    if (cont_ctx_init(&ctx, q.base, q.pd, sess_geom(s), &s->pipe.mesh, &e) != SD_OK) {
        sess_error(s, "continue: %s", e.msg);
        cont_ctx_free(&ctx);
        return CMD_ERROR;
    }
    ctx.cancel = &sd_interrupted;
    struct ui_branch *u = xcalloc(1, sizeof *u);
    cont_branch_init(&u->b);
    u->base = *q.base;
    int rc;
    if (q.switching) {
        u->b.parent = q.parent->b.id;
        rc = cont_start_pd(&ctx, &q.parent->b, q.pd_ev, q.target, &q.o, &u->b, &e);
    } else {
        rc = cont_start(&ctx, &sc->orb, q.target, &q.o, &u->b, &e);
    }
    if (rc != SD_OK) {
        sess_error(s, "continue: %s", e.msg);
        cont_ctx_free(&ctx);
        cont_branch_free(&u->b);
        free(u);
        return CMD_ERROR;
    }
    u->b.parent = q.switching ? q.parent->b.id : 0;
    u->b.id = ++sc->next_id;
    if (q.switching)
        fprintf(s->out, "continue: P-%d from the period doubling of branch %d at %s %.10g "
                "towards %.10g\n", u->b.N, q.parent->b.id, q.pd->name, q.p0 / q.uf,
                q.target / q.uf);
    else
        fprintf(s->out, "continue: P-%d in %s from %.10g to %.10g\n", u->b.N, q.pd->name,
                q.p0 / q.uf, q.target / q.uf);
    struct progress pr;
    progress_begin(s, &pr, "continue", "points");
    rc = cont_run(&ctx, &u->b, &q.o, &pr.pg, &e);
    progress_end(&pr);
    cont_ctx_free(&ctx);
    if (rc == SD_ENOMEM) {
        sess_error(s, "continue: %s", e.msg);
        cont_branch_free(&u->b);
        free(u);
        return CMD_ERROR;
    }
    contui_keep_branch(s, u);
    sess_keep_table(s, branch_table(u));
    report(s, u);
    if (rc == SD_EINTR) {
        sess_error(s, "continue: %s", u->b.msg);
        return CMD_ERROR;
    }
    return CMD_OK;
}

static const struct cmd_opt continue_opts[] = {
    {"--step", OPT_NUMBER, "H", "first step, as a change of PARAM (default |TO - start|/100; "
     "at most 4 H later)", 0, 0, 0},
    {"--max", OPT_INT, "N", "most points on the branch (default 2000)", 2, CONT_MAXPTS, 0},
    {"--branch", OPT_WORD, "pd", "the period-2N branch from the last period doubling found",
     0, 0, 0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_continue_entry = {
    .name = "continue",
    .args = "PARAM TO",
    .help = "continue the last orbit in a parameter, its bifurcations located",
    .longhelp =
        "Pseudo-arclength continuation of the periodic orbit the last `orbit`\n"
        "found (refused without one, or after the parameters changed) in the\n"
        "real parameter PARAM of the dimensionless model from its value now to\n"
        "TO: each point a converged orbit with its Floquet multipliers, the\n"
        "step halved when the corrector fails and grown after an easy one\n"
        "(--step H the first, as a change of PARAM; --max N points at most).\n"
        "The branch goes round folds. Located to 1e-8 in PARAM on it: period\n"
        "doublings (a multiplier through -1), folds (+1, the branch turns) and\n"
        "branch points (+1 without a turn), Neimark-Sacker bifurcations (a\n"
        "complex pair through |mu| = 1), grazings (an orbit's turning point\n"
        "touching x = +D or -D: a contact segment appears or goes) and other\n"
        "changes of the contact sequence. `continue --branch pd [PARAM TO]`\n"
        "starts the period-2N branch at the last period doubling found,\n"
        "displaced along the eigenvector of -1. Each branch is kept: see\n"
        "`branches`, `export branch [ID] FILE`, `bifurcation --branches` and\n"
        "`plot bifurcation --branches`. Ctrl-C stops a branch, keeping its\n"
        "points.",
    .min_args = 0, .max_args = 2,
    .flags = CMD_SLOW,
    .complete = CMPL_PARAM_FIRST,
    .opts = continue_opts,
    .results = "branch",
    .exec = cmd_continue_exec
};

/* ===================== branches ===================== */

static enum cmd_retval
cmd_branches_exec(struct session *s, const struct cmd_args *a)
{
    (void)a;
    struct sess_cont *c = s->cont;
    if (c == NULL || (c->nbr == 0 && c->nloc == 0)) {
        fprintf(s->out, "no branches yet: `orbit` then `continue PARAM TO` computes one\n");
        return CMD_OK;
    }
    fprintf(s->out, "%3s %-8s %-32s %5s %6s  %s\n", "id", "param", "range", "N", "points",
            "bifurcations (value, multiplier)");
    for (int i = 0; i < c->nbr; i++) {
        const cont_branch *b = &c->br[i]->b;
        double uf = contui_unit_of(b->pd), lo = HUGE_VAL, hi = -HUGE_VAL;
        for (size_t k = 0; k < b->n; k++) {
            lo = fmin(lo, b->pt[k].p);
            hi = fmax(hi, b->pt[k].p);
        }
        char range[64];
        snprintf(range, sizeof range, "%.10g .. %.10g", lo / uf, hi / uf);
        fprintf(s->out, "%3d %-8s %-32s %5d %6zu ", b->id, b->pd->name, range, b->N, b->n);
        if (b->nev == 0)
            fprintf(s->out, " none");
        for (size_t j = 0; j < b->nev; j++) {
            char mu[96];
            contui_mu_text(b->ev[j].mu_re, b->ev[j].mu_im, mu, sizeof mu);
            fprintf(s->out, "%s %s %.10g (%s)", j ? "," : "", cont_event_word(b->ev[j].type),
                    b->ev[j].p / uf, mu);
        }
        if (b->parent)
            fprintf(s->out, "; from branch %d", b->parent);
        fprintf(s->out, "\n");
    }
    if (c->nloc > 0) {
        fprintf(s->out, "loci (continue2):\n%3s %-6s %-8s %-8s %-32s %5s %6s  %s\n", "id",
                "kind", "param", "along", "range of the second", "N", "points", "from");
        for (int i = 0; i < c->nloc; i++) {
            const cont_locus *L = c->loc[i];
            double f2 = contui_unit_of(L->pd2), lo1, hi1, lo, hi;
            cont_locus_range(L, &lo1, &hi1, &lo, &hi);
            char range[64];
            snprintf(range, sizeof range, "%.10g .. %.10g", lo / f2, hi / f2);
            fprintf(s->out, "%3d %-6s %-8s %-8s %-32s %5d %6zu  branch %d; %s\n", L->id,
                    cont_event_word(L->type), L->pd1->name, L->pd2->name, range, L->N, L->n,
                    L->from, L->msg);
        }
    }
    return CMD_OK;
}

const struct cmd_entry cmd_branches_entry = {
    .name = "branches",
    .args = "",
    .help = "the continuation branches of the session",
    .longhelp =
        "Lists the branches `continue` computed: id, parameter, the range of\n"
        "its points, the orbit's period N, the number of points, and the\n"
        "bifurcations on it with their parameter value and critical\n"
        "multiplier (pd period doubling, fold, bp branch point, ns\n"
        "Neimark-Sacker, graze grazing, seq a change of the contact\n"
        "sequence, halve a P-2N meeting the P-N it doubled from). `export\n"
        "branch [ID] FILE` writes one.",
    .min_args = 0, .max_args = 0,
    .exec = cmd_branches_exec
};

/* ===================== Overlays ===================== */

static void
line_push(struct contui_line *l, size_t *cap, double x, double y)
{
    if (l->n == *cap) {
        *cap = *cap ? 2 * *cap : 256;
        l->x = xrealloc(l->x, *cap * sizeof *l->x);
        l->y = xrealloc(l->y, *cap * sizeof *l->y);
    }
    l->x[l->n] = x;
    l->y[l->n++] = y;
}

size_t
contui_lines(struct session *s, const param_desc *pd, double unit, int use_v,
             struct contui_line **out)
{
    struct sess_cont *c = s->cont;
    *out = NULL;
    if (c == NULL)
        return 0;
    size_t nl = 0;
    struct contui_line *L = xcalloc(3 * (size_t)c->nbr + 1, sizeof *L);
    for (int i = 0; i < c->nbr; i++) {
        const cont_branch *b = &c->br[i]->b;
        if (b->pd != pd)
            continue;
        for (int st = 1; st >= 0; st--) {
            struct contui_line *l = &L[nl];
            size_t cap = 0;
            l->id = b->id;
            l->N = b->N;
            l->stable = st;
            for (int j = 0; j < b->N; j++) {
                int open = 0;
                for (size_t k = 0; k < b->n; k++) {
                    /* A run includes the first point of the next run, so
                     * that the solid and dashed pieces meet. */
                    int in = b->pt[k].stable == st || (k > 0 && b->pt[k - 1].stable == st);
                    if (!in) {
                        if (open)
                            line_push(l, &cap, NAN, NAN);
                        open = 0;
                        continue;
                    }
                    const double *y = use_v ? b->pv : b->px;
                    line_push(l, &cap, b->pt[k].p / unit, y[k * (size_t)b->N + (size_t)j]);
                    open = 1;
                }
                if (open)
                    line_push(l, &cap, NAN, NAN);
            }
            if (l->n > 0)
                nl++;
            else {
                free(l->x);
                free(l->y);
                memset(l, 0, sizeof *l);
            }
        }
        struct contui_line *l = &L[nl];
        size_t cap = 0;
        l->id = b->id;
        l->N = b->N;
        l->stable = -1;
        for (size_t j = 0; j < b->nev; j++) {
            /* The orbit at the event: its Poincare points from the branch
             * point after it (the events are located between k and k+1). */
            const cont_event *e = &b->ev[j];
            size_t k = e->k + 1 < b->n ? e->k + 1 : e->k;
            const double *y = use_v ? b->pv : b->px;
            for (int q = 0; q < b->N; q++) {
                double ya = y[e->k * (size_t)b->N + (size_t)q], yb = y[k * (size_t)b->N + (size_t)q];
                double pa = b->pt[e->k].p, pb = b->pt[k].p;
                double w = pb != pa ? (e->p - pa) / (pb - pa) : 0.0;
                line_push(l, &cap, e->p / unit, ya + w * (yb - ya));
            }
        }
        if (l->n > 0)
            nl++;
    }
    if (nl == 0) {
        free(L);
        return 0;
    }
    *out = L;
    return nl;
}

void
contui_lines_free(struct contui_line *l, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        free(l[i].x);
        free(l[i].y);
    }
    free(l);
}

int
contui_figure_series(struct session *s, struct figure *f)
{
    const sweep *sw = sweepui_current(s);
    if (sw == NULL)
        return 0;
    struct contui_line *L;
    size_t n = contui_lines(s, sw->pd, sweepui_unit(sw), 0, &L);
    int nb = 0, nlines = 0;
    for (size_t i = 0; i < n; i++) {
        char title[200], with[120];
        /* The house colours but black, which the points of bifurcation
         * take; thick, over the grey sweep. */
        int lt = 2 + (L[i].id - 1) % 6;
        if (L[i].stable >= 0) {
            int same_n = 0;
            for (size_t j = 0; j < n; j++)
                same_n |= L[j].N == L[i].N && L[j].id != L[i].id;
            if (same_n)
                snprintf(title, sizeof title, "P-%d %s (%d)", L[i].N,
                         L[i].stable ? "stable" : "unstable", L[i].id);
            else
                snprintf(title, sizeof title, "P-%d %s", L[i].N,
                         L[i].stable ? "stable" : "unstable");
            snprintf(with, sizeof with, "with lines lt %d lw 3.5 dt %d", lt,
                     L[i].stable ? 1 : 2);
            nlines++;
        } else {
            snprintf(title, sizeof title, "%s", nb++ ? "" : "bifurcations");
            snprintf(with, sizeof with, "with points lc rgb \"#000000\" pt 6 ps 1.5 lw 2");
        }
        struct series *sr = series_add(f, title, with);
        if (sr == NULL)
            break;
        sr->points = L[i].stable < 0;
        for (size_t k = 0; k < L[i].n; k++)
            series_point(sr, L[i].x[k], L[i].y[k]);
    }
    contui_lines_free(L, n);
    contui_loci_crossings(s, f);
    return nlines;
}
