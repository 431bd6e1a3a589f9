/* cmd-continue2.c - continue2: the two-parameter locus of a bifurcation a
 * branch located (the numerics are src/core/continue2.c), its table for
 * `export locus`, and its curve over a map's figure (contui.h). */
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
#include "table.h"
#include "util.h"

/* The kinds continue2 follows, as their words. */
static int
kind_of(const char *w)
{
    if (strcmp(w, "pd") == 0)
        return CONT_EV_PD;
    if (strcmp(w, "fold") == 0)
        return CONT_EV_FOLD;
    if (strcmp(w, "grazing") == 0 || strcmp(w, "graze") == 0)
        return CONT_EV_GRAZE;
    return -1;
}

/* The last located event of kind on branch b, or NULL. */
static const cont_event *
last_event(const cont_branch *b, int kind)
{
    for (size_t j = b->nev; j-- > 0;)
        if (b->ev[j].type == kind && b->ev[j].located)
            return &b->ev[j];
    return NULL;
}

static const cont_locus *
find_locus(struct session *s, long id)
{
    const cont_locus *const *L;
    size_t n = contui_loci(s, &L);
    if (n == 0)
        return NULL;
    if (id == 0)
        return L[n - 1];
    for (size_t i = 0; i < n; i++)
        if (L[i]->id == id)
            return L[i];
    return NULL;
}

struct table *
contui_locus_table(struct session *s, long id)
{
    const cont_locus *L = find_locus(s, id);
    if (L == NULL) {
        if (find_locus(s, 0) == NULL)
            sess_error(s, "export: no locus yet: run `continue2 pd|fold|grazing PARAM TO` "
                          "first");
        else
            sess_error(s, "export: no locus %ld (see `branches`)", id);
        return NULL;
    }
    double f1 = contui_unit_of(L->pd1), f2 = contui_unit_of(L->pd2);
    char title[200];
    snprintf(title, sizeof title, "locus %d: the %s of the P-%d in (%s, %s)", L->id,
             cont_event_name(L->type), L->N, L->pd1->name, L->pd2->name);
    struct table *t = table_new("locus", title);
    table_col(t, L->pd1->name, L->pd1->dim != SD_DIM_NONE ? L->pd1->unit : "", "%.12g");
    table_col(t, L->pd2->name, L->pd2->dim != SD_DIM_NONE ? L->pd2->unit : "", "%.12g");
    static const struct table_coldef columns[] = {
        {"x", "", "%.12g"},
        {"v", "", "%.12g"},
        {"test", "", "%.6g"},
        {"bracket", "", "%.3g"},
        {"mu_re", "", "%.10g"},
        {"mu_im", "", "%.10g"},
        {NULL, NULL, NULL}};
    table_cols(t, columns);
    for (size_t k = 0; k < L->n; k++) {
        const cont_locus_pt *q = &L->pt[k];
        double v[8] = {q->p1 / f1, q->p2 / f2, q->z[0], q->z[1], q->resid, q->width / f1,
                       q->mu_re, q->mu_im};
        table_row(t, v, NULL);
    }
    table_header_line(t, "locus %d: %zu points from branch %d, %s", L->id, L->n, L->from,
                      L->msg);
    return t;
}

void
contui_loci_series(struct session *s, const param_desc *px, const param_desc *py,
                   struct figure *f)
{
    const cont_locus *const *L;
    size_t n = contui_loci(s, &L);
    static const char *const dash[] = {"1", "2", "4", "5"};
    int k = 0;
    for (size_t i = 0; i < n; i++) {
        int swap;
        if (L[i]->pd1 == px && L[i]->pd2 == py)
            swap = 0;
        else if (L[i]->pd1 == py && L[i]->pd2 == px)
            swap = 1;
        else
            continue;
        char title[120], with[120];
        snprintf(title, sizeof title, "%s, P-%d (locus %d)",
                 L[i]->type == CONT_EV_PD     ? "PD"
                 : L[i]->type == CONT_EV_FOLD ? "fold"
                                              : "grazing",
                 L[i]->N, L[i]->id);
        snprintf(with, sizeof with, "with lines lw 2.5 dt %s lc rgb \"#000000\"", dash[k++ % 4]);
        struct series *sr = series_add(f, title, with);
        if (sr == NULL)
            return;
        double f1 = contui_unit_of(L[i]->pd1), f2 = contui_unit_of(L[i]->pd2);
        for (size_t j = 0; j < L[i]->n; j++) {
            double a = L[i]->pt[j].p1 / f1, b = L[i]->pt[j].p2 / f2;
            series_point(sr, swap ? b : a, swap ? a : b);
        }
    }
}

void
contui_loci_crossings(struct session *s, struct figure *f)
{
    const sweep *sw = sweepui_current(s);
    const cont_locus *const *L;
    size_t n = contui_loci(s, &L);
    if (sw == NULL || n == 0)
        return;
    /* The diagram's x extent of the points: the lines span it. */
    double ylo = HUGE_VAL, yhi = -HUGE_VAL;
    for (int d = 0; d < sw->ndir; d++)
        for (int i = 0; i < sw->spec.n; i++) {
            const sweep_point *p = &sw->pts[d][i];
            for (int k = 0; k < p->npc && p->x != NULL; k++) {
                ylo = fmin(ylo, p->x[k]);
                yhi = fmax(yhi, p->x[k]);
            }
        }
    if (!(yhi >= ylo))
        return;
    double unit = sweepui_unit(sw);
    int first = 1;
    for (size_t i = 0; i < n; i++) {
        /* The sweep's parameter is the locus's first (the crossing where its
         * second has the sweep's value) or its second (the reverse). */
        int along2 = L[i]->pd2 == sw->pd;
        if (!along2 && L[i]->pd1 != sw->pd)
            continue;
        const param_desc *other = along2 ? L[i]->pd1 : L[i]->pd2;
        param_value ov;
        params_load(&sw->base, other, &ov);
        for (size_t k = 0; k + 1 < L[i]->n; k++) {
            const cont_locus_pt *a = &L[i]->pt[k], *b = &L[i]->pt[k + 1];
            double oa = along2 ? a->p1 : a->p2, ob = along2 ? b->p1 : b->p2;
            if (!((oa - ov.x) * (ob - ov.x) <= 0.0) || oa == ob)
                continue;
            double t = (ov.x - oa) / (ob - oa);
            double xa = along2 ? a->p2 : a->p1, xb = along2 ? b->p2 : b->p1;
            double xc = (xa + t * (xb - xa)) / unit;
            char title[120];
            snprintf(title, sizeof title, "%s", first ? "loci of continue2" : "");
            struct series *sr = series_add(f, title, "with lines lw 1.5 dt 3 lc rgb \"#000000\"");
            if (sr == NULL)
                return;
            series_point(sr, xc, ylo);
            series_point(sr, xc, yhi);
            first = 0;
        }
    }
}

static enum cmd_retval
cmd_continue2_exec(struct session *s, const struct cmd_args *a)
{
    int kind = kind_of(a->argv[1]);
    if (kind < 0) {
        char near[64], hint[100] = "";
        if (cmd_nearest("pd|fold|grazing", a->argv[1], near, sizeof near) == 0)
            snprintf(hint, sizeof hint, "; did you mean '%s'?", near);
        sess_error(s, "continue2: follows pd, fold or grazing (got '%s')%s", a->argv[1], hint);
        return CMD_ERROR;
    }
    sd_err e;
    const param_desc *pd2 = cont_find_param(a->argv[2], &e);
    if (pd2 == NULL) {
        sess_error(s, "continue2: %s", e.msg);
        return CMD_ERROR;
    }
    param_value tv;
    if (params_parse(pd2, a->argv[3], &tv, &e) != SD_OK) {
        sess_error(s, "continue2: TO: %s", e.msg);
        return CMD_ERROR;
    }
    /* The branch: --branch ID, or the latest with a located event of the kind. */
    long bid = cmd_opt_long(a, "--branch", 0);
    const sd_params *base = NULL;
    const cont_branch *b = NULL;
    const cont_event *ev = NULL;
    if (bid > 0) {
        b = contui_branch(s, bid, &base);
        if (b == NULL) {
            sess_error(s, "continue2: no branch %ld (see `branches`)", bid);
            return CMD_ERROR;
        }
        ev = last_event(b, kind);
    } else {
        const cont_branch *latest = contui_branch(s, 0, &base);
        for (long id = latest != NULL ? latest->id : 0; id > 0 && ev == NULL; id--) {
            const sd_params *bb;
            const cont_branch *c = contui_branch(s, id, &bb);
            if (c != NULL && (ev = last_event(c, kind)) != NULL) {
                b = c;
                base = bb;
            }
        }
    }
    if (ev == NULL) {
        sess_error(s, "continue2: no %s located on %s yet (`continue PARAM TO` finds them)",
                   cont_event_name(kind), bid > 0 ? "that branch" : "any branch");
        return CMD_ERROR;
    }
    if (pd2 == b->pd) {
        sess_error(s, "continue2: the second parameter must differ from the branch's (%s)",
                   b->pd->name);
        return CMD_ERROR;
    }
    /* The tables of the branch's base must be the session's. */
    for (int i = 0; i < PIPE_NSTAGES; i++) {
        const pipe_stage *ps = pipe_stage_get(&s->pipe, i);
        if (!(ps->held && ps->key == pipe_key(base, i))) {
            sess_error(s, "continue2: the gear pair or tables changed since branch %d was "
                          "computed", b->id);
            return CMD_ERROR;
        }
    }
    cont_opts o;
    cont_opts_default(&o);
    double f1 = contui_unit_of(b->pd), f2 = contui_unit_of(pd2);
    param_value p20;
    params_load(base, pd2, &p20);
    const char *st = cmd_opt(a, "--step");
    if (st != NULL) {
        if (cmd_arg_double(s, st, "continue2: --step", &o.h0) != 0)
            return CMD_ERROR;
        o.h0 *= f2;
        if (!(o.h0 > 0.0 && o.h0 <= fabs(tv.x - p20.x))) {
            sess_error(s, "continue2: --step needs a value in (0, |TO - %s|] = (0, %.6g] (got "
                       "%g)", pd2->name, fabs(tv.x - p20.x) / f2, o.h0 / f2);
            return CMD_ERROR;
        }
    }
    o.maxpts = (int)cmd_opt_long(a, "--max", 0);
    fprintf(s->out, "continue2: the %s of branch %d (P-%d) at %s %.10g, in %s from %.10g to "
            "%.10g\n", cont_event_name(kind), b->id, b->N, b->pd->name, ev->p / f1, pd2->name,
            p20.x / f2, tv.x / f2);
    cont_locus L;
    cont_locus_init(&L);
    struct progress pr;
    progress_begin(s, &pr, "continue2", "points");
    int rc = cont_locus_run(base, b->pd, pd2, sess_geom(s), &s->pipe.mesh, b, ev, tv.x, &o,
                            &sd_interrupted, &pr.pg, &L, &e);
    progress_end(&pr);
    if (rc != SD_OK && rc != SD_EINTR) {
        sess_error(s, "continue2: %s", e.msg);
        cont_locus_free(&L);
        return CMD_ERROR;
    }
    L.from = b->id;
    int id = contui_keep_locus(s, &L);
    const cont_locus *K = find_locus(s, id);
    sess_keep_table(s, contui_locus_table(s, id));
    double lo1, hi1, lo2, hi2;
    cont_locus_range(K, &lo1, &hi1, &lo2, &hi2);
    fprintf(s->out, "locus %d: %zu points, %s over [%.10g, %.10g], %s over [%.10g, %.10g] (%ld "
            "orbits solved): %s\n", K->id, K->n, pd2->name, lo2 / f2, hi2 / f2, b->pd->name,
            lo1 / f1, hi1 / f1, K->orbits, K->msg);
    fprintf(s->out, "  %16s %16s %9s %9s  %s\n", pd2->name, b->pd->name, "test", "bracket",
            "multiplier");
    for (size_t k = 0; k < K->n; k++) {
        char mu[96];
        contui_mu_text(K->pt[k].mu_re, K->pt[k].mu_im, mu, sizeof mu);
        fprintf(s->out, "  %16.10f %16.10f %9.2g %9.2g  %s\n", K->pt[k].p2 / f2,
                K->pt[k].p1 / f1, K->pt[k].resid, K->pt[k].width / f1, mu);
    }
    if (rc == SD_EINTR) {
        sess_error(s, "continue2: %s", K->msg);
        return CMD_ERROR;
    }
    return CMD_OK;
}

static const char *const kind_words[] = {"pd", "fold", "grazing", NULL};

static const struct cmd_opt continue2_opts[] = {
    {"--branch", OPT_INT, "ID", "the branch to follow (default: the latest with one)", 1,
     1000000000, 0},
    {"--step", OPT_NUMBER, "H", "first step in PARAM (default |TO - start|/20)", 0, 0, 0},
    {"--max", OPT_INT, "N", "most points on the locus (default 200)", 2, CONT_MAXPTS, 0},
    {NULL, 0, NULL, NULL, 0, 0, 0}
};

const struct cmd_entry cmd_continue2_entry = {
    .name = "continue2",
    .args = "pd|fold|grazing PARAM TO",
    .help = "the locus of a located bifurcation in a second parameter",
    .longhelp =
        "Traces the last period doubling, fold or grazing located on a branch\n"
        "(--branch ID, else the latest branch with one) as the second real\n"
        "parameter PARAM of the dimensionless model goes from its value at the\n"
        "branch's parameters to TO: each point the bifurcation of the same kind\n"
        "located on a short branch in the first parameter at that PARAM (to\n"
        "1e-8, a grazing's margin below 1e-10), across a window about the value\n"
        "the last two points predict; the step (--step H the first, as a change\n"
        "of PARAM) halves when it is not found there and grows after an easy\n"
        "point; --max N points at most. Prints the locus's points. The loci are\n"
        "kept with the branches (`branches`, `export locus [ID] FILE`) and drawn\n"
        "over a map in the same two parameters (`plot map --loci`, and marked\n"
        "in `map`'s terminal view). Ctrl-C stops it, keeping its points.",
    .min_args = 3, .max_args = 3,
    .flags = CMD_SLOW,
    .complete = CMPL_WORDS,
    .words = kind_words,
    .opts = continue2_opts,
    .results = "locus",
    .exec = cmd_continue2_exec
};
