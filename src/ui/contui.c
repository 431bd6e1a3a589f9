/* contui.c - the session's continuation state: the last orbit, the
 * branches and the loci (contui.h).  It calls the core's and util's
 * functions only, so the session can free it without an arrow back up to
 * the commands. */
#include <config.h>
#include "contui.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "util.h"

struct sess_cont *
contui_state(struct session *s)
{
    if (s->cont == NULL)
        s->cont = xcalloc(1, sizeof *s->cont);
    return s->cont;
}

void
contui_free(struct session *s)
{
    struct sess_cont *c = s->cont;
    if (c == NULL)
        return;
    for (int i = 0; i < c->nbr; i++) {
        cont_branch_free(&c->br[i]->b);
        free(c->br[i]);
    }
    for (int i = 0; i < c->nloc; i++) {
        cont_locus_free(c->loc[i]);
        free(c->loc[i]);
    }
    free(c);
    s->cont = NULL;
}

const cont_branch *
contui_branch(struct session *s, long id, const sd_params **base)
{
    struct ui_branch *u = contui_find_branch(s, id);
    if (u != NULL && base != NULL)
        *base = &u->base;
    return u != NULL ? &u->b : NULL;
}

int
contui_keep_locus(struct session *s, cont_locus *L)
{
    struct sess_cont *c = contui_state(s);
    if (c->nloc == CONTUI_MAX_BRANCHES) {
        cont_locus_free(c->loc[0]);
        free(c->loc[0]);
        memmove(c->loc, c->loc + 1, (CONTUI_MAX_BRANCHES - 1) * sizeof c->loc[0]);
        c->nloc--;
    }
    cont_locus *k = xcalloc(1, sizeof *k);
    *k = *L;
    cont_locus_init(L);   /* the points now belong to the session */
    k->id = ++c->next_locus;
    c->loc[c->nloc++] = k;
    return k->id;
}

size_t
contui_loci(struct session *s, const cont_locus *const **out)
{
    struct sess_cont *c = s->cont;
    if (c == NULL || c->nloc == 0) {
        *out = NULL;
        return 0;
    }
    *out = (const cont_locus *const *)c->loc;
    return (size_t)c->nloc;
}

void
contui_set_orbit(struct session *s, const orbit_result *r)
{
    struct sess_cont *c = contui_state(s);
    c->orb = *r;
    c->have_orbit = 1;
    c->orb_key = s->mdl_key;
}

/* The display unit's factor of pd (storage = display x f). */
double
contui_unit_of(const param_desc *pd)
{
    double f = 1.0;
    if (pd->dim != SD_DIM_NONE && params_unit_factor(pd->dim, pd->unit, &f) != 0)
        f = 1.0;
    return f;
}

struct ui_branch *
contui_find_branch(struct session *s, long id)
{
    struct sess_cont *c = s->cont;
    if (c == NULL || c->nbr == 0)
        return NULL;
    if (id == 0)
        return c->br[c->nbr - 1];
    for (int i = 0; i < c->nbr; i++)
        if (c->br[i]->b.id == id)
            return c->br[i];
    return NULL;
}

void
contui_keep_branch(struct session *s, struct ui_branch *u)
{
    struct sess_cont *c = contui_state(s);
    if (c->nbr == CONTUI_MAX_BRANCHES) {
        cont_branch_free(&c->br[0]->b);
        free(c->br[0]);
        memmove(c->br, c->br + 1, (CONTUI_MAX_BRANCHES - 1) * sizeof c->br[0]);
        c->nbr--;
    }
    c->br[c->nbr++] = u;
}

void
contui_mu_text(double re, double im, char *buf, size_t n)
{
    if (im == 0.0)
        snprintf(buf, n, "%.10f", re);
    else
        snprintf(buf, n, "%.6f%+.6fi (|mu| %.10f)", re, fabs(im), hypot(re, im));
}
