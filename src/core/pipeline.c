/* pipeline.c - cached preprocessing stages (see pipeline.h). */
#include <config.h>
#include "pipeline.h"

#include <string.h>

static const char *const stage_names[PIPE_NSTAGES] = {"geometry", "stiffness", "contact"};

void
pipe_init(sd_pipeline *pl)
{
    memset(pl, 0, sizeof *pl);
    mesh_tables_init(&pl->mesh);
    for (int i = 0; i < PIPE_NSTAGES; i++)
        pl->stage[i].name = stage_names[i];
}

void
pipe_free(sd_pipeline *pl)
{
    if (pl == NULL)
        return;
    stiff_free(&pl->stiff);
    mesh_tables_free(&pl->mesh);
    pipe_init(pl);
}

uint64_t
pipe_key(const sd_params *p, int stage)
{
    /* The registry's stage tags are the only declaration of what a stage
     * reads (params.h); nothing is patched here. */
    static const unsigned bit[PIPE_NSTAGES] = {SD_ST_GEOM, SD_ST_MESH, SD_ST_CONTACT};
    if (stage < 0 || stage >= PIPE_NSTAGES)
        return 0;
    return params_stage_key(p, bit[stage]);
}

int
pipe_update_to(sd_pipeline *pl, const sd_params *p, int upto, sd_err *err)
{
    uint64_t key[PIPE_NSTAGES] = {0};
    int stale[PIPE_NSTAGES] = {0};
    int st = SD_OK;
    if (upto < PIPE_GEOM || upto >= PIPE_NSTAGES)
        return sd_err_set(err, SD_EINVAL, "unknown pipeline stage %d", upto);

    /* A stage is stale when it holds nothing or its key changed.  The keys
     * of later stages contain the inputs of the earlier ones they read, so
     * a change upstream reaches them through the key alone. */
    for (int i = 0; i <= upto; i++) {
        key[i] = pipe_key(p, i);
        stale[i] = !pl->stage[i].held || pl->stage[i].key != key[i];
    }

    /* Compute every stale stage aside; commit all or nothing. */
    geom_pair g = pl->geom;
    stiff_model sm;
    mesh_tables nt;
    int new_stiff = 0, new_tables = 0;
    memset(&sm, 0, sizeof sm);
    mesh_tables_init(&nt);
    fric_op fo = pl->fric;

    if (stale[PIPE_GEOM]) {
        st = geom_compute(p, &g, err);
        if (st != SD_OK)
            return st;
    }
    if (upto >= PIPE_STIFF && stale[PIPE_STIFF]) {
        st = stiff_init(&sm, p, &g, err);
        if (st != SD_OK)
            return st;
        new_stiff = 1;
        st = mesh_build_stiffness(p, &g, &nt, err);
        if (st != SD_OK)
            goto fail;
        new_tables = 1;
    }
    if (upto >= PIPE_CONTACT && (stale[PIPE_CONTACT] || new_tables)) {
        stale[PIPE_CONTACT] = 1;
        st = fric_op_init(&fo, p, &g, err);
        if (st != SD_OK)
            goto fail;
        /* With new stiffness tables the contact curves go into the new
         * set; otherwise mesh_build_contact swaps them into the held
         * tables only on success. */
        st = mesh_build_contact(p, &g, new_tables ? &nt : &pl->mesh, err);
        if (st != SD_OK)
            goto fail;
    } else if (upto >= PIPE_CONTACT) {
        stale[PIPE_CONTACT] = 0;
    }

    /* Commit. */
    if (stale[PIPE_GEOM])
        pl->geom = g;
    if (new_stiff) {
        stiff_free(&pl->stiff);
        pl->stiff = sm;
    }
    if (new_tables) {
        mesh_tables_free(&pl->mesh);
        pl->mesh = nt;
        if (upto < PIPE_CONTACT) {
            /* The old contact curves went with the old tables. */
            pl->stage[PIPE_CONTACT].held = 0;
        }
    }
    if (upto >= PIPE_CONTACT && stale[PIPE_CONTACT]) {
        pl->fric = fo;
        pl->lsr = p->lsr;
    }
    for (int i = 0; i <= upto; i++) {
        pipe_stage *s = &pl->stage[i];
        if (stale[i]) {
            s->held = 1;
            s->key = key[i];
            s->computed++;
            s->last = PIPE_COMPUTED;
        } else {
            s->reused++;
            s->last = PIPE_REUSED;
        }
    }
    return SD_OK;

fail:
    if (new_stiff)
        stiff_free(&sm);
    mesh_tables_free(&nt);
    return st;
}

int
pipe_update(sd_pipeline *pl, const sd_params *p, sd_err *err)
{
    return pipe_update_to(pl, p, PIPE_CONTACT, err);
}

const pipe_stage *
pipe_stage_get(const sd_pipeline *pl, int i)
{
    if (i < 0 || i >= PIPE_NSTAGES)
        return NULL;
    return &pl->stage[i];
}

const char *
pipe_action_name(int last)
{
    switch (last) {
    case PIPE_COMPUTED: return "computed";
    case PIPE_REUSED: return "reused";
    default: return "-";
    }
}

int
pipe_eval(const sd_pipeline *pl, int side, double phi, int zone, unsigned flags,
          mesh_point *out, sd_err *err)
{
    if (!pl->stage[PIPE_STIFF].held)
        return sd_err_set(err, SD_EINVAL, "no stiffness model held: update the pipeline first");
    int have_c = pl->stage[PIPE_CONTACT].held;
    return mesh_eval(&pl->stiff, have_c ? &pl->fric : NULL, &pl->geom,
                     have_c ? pl->lsr : SD_LSR_LINEAR, side, phi, zone, flags, out, err);
}
