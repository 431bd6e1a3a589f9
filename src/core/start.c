/* start.c - start protocols (see start.h). */
#include <config.h>
#include <string.h>
#include "start.h"
#include "trajectory.h"

const char *
sd_start_name(int kind)
{
    switch (kind) {
    case SD_START_REST: return "rest";
    case SD_START_NOIMPACT: return "noimpact";
    case SD_START_STATE: return "state";
    case SD_START_RAMP: return "ramp";
    default: return "?";
    }
}

const char *
sd_start_ramp_check(const param_desc *d)
{
    if (d->type != SD_PT_REAL)
        return "it is not a real number";
    if (!(d->stages & SD_ST_MODEL) || (d->stages & (SD_ST_GEOM | SD_ST_MESH | SD_ST_CONTACT)))
        return "it is not an operating or model parameter of the equation of motion "
               "(the mesh tables would change on the way)";
    return NULL;
}

/* Run n periods of the model of p from (*x, *v) and leave the end state
 * there.  A trajectory without a history ring: only the state is read. */
static int
settle(const sd_params *p, const geom_pair *g, const mesh_tables *t, int64_t n,
       const sd_cancel *cancel, double *x, double *v, sd_err *err)
{
    model m;
    traj tr;
    model_init(&m);
    traj_init(&tr);
    tr.no_hist = 1;
    int rc = model_build(&m, p, g, t, err);
    if (rc == SD_OK)
        rc = traj_set_state(&tr, &m, *x, *v, err);
    if (rc == SD_OK)
        rc = traj_run(&tr, &m, n, cancel, err);
    if (rc == SD_OK) {
        *x = tr.st.x;
        *v = tr.st.v;
    }
    traj_free(&tr);
    model_free(&m);
    return rc;
}

int
sd_start_state(const sd_start *s, const sd_params *p, const geom_pair *g,
               const mesh_tables *t, const sd_cancel *cancel, double *x, double *v,
               sd_err *err)
{
    *x = p->x0;
    *v = p->v0;
    switch (s->kind) {
    case SD_START_REST:
        return SD_OK;
    case SD_START_STATE:
        *x = s->x;
        *v = s->v;
        return SD_OK;
    case SD_START_NOIMPACT: {
        sd_params q = *p;
        q.impacts = SD_IMPACTS_OFF;
        int rc = settle(&q, g, t, s->periods, cancel, x, v, err);
        if (rc != SD_OK && rc != SD_EINTR)
            sd_err_prefix(err, "the no-impact run");
        return rc;
    }
    case SD_START_RAMP: {
        const char *why = sd_start_ramp_check(s->param);
        if (why != NULL)
            return sd_err_set(err, SD_EINVAL, "%s cannot be ramped: %s", s->param->name, why);
        if (s->stages < 1 || s->periods < 1)
            return sd_err_set(err, SD_EINVAL, "a ramp needs at least one stage of one period");
        param_value to, at;
        params_load(p, s->param, &to);
        for (int i = 0; i <= s->stages; i++) {
            sd_params q = *p;
            /* The stage values exactly: from, then from + i (to - from)/stages,
             * and the present value itself at the last stage. */
            at.mode = to.mode;
            at.x = i == s->stages ? to.x
                   : s->from + (double)i * (to.x - s->from) / (double)s->stages;
            if (params_check_value(s->param, &at, err) != SD_OK)
                return err->code;
            params_store(&q, s->param, &at);
            int rc = settle(&q, g, t, s->periods, cancel, x, v, err);
            if (rc != SD_OK) {
                if (rc != SD_EINTR)
                    sd_err_prefix(err, "ramp stage %d of %d (%s %.6g)", i, s->stages,
                                  s->param->name, at.x);
                return rc;
            }
        }
        return SD_OK;
    }
    default:
        return sd_err_set(err, SD_EINVAL, "unknown start protocol %d", s->kind);
    }
}
