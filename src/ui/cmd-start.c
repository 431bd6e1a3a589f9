/* cmd-start.c - start: set the trajectory's start state by a named protocol. */
#include <config.h>
#include <string.h>
#include "cmd.h"
#include "core/start.h"
#include "core/trajectory.h"
#include "session.h"

static enum cmd_retval
cmd_start_exec(struct session *s, const struct cmd_args *a)
{
    char **argv = a->argv;
    int argc = a->argc;
    sd_start sp = {.kind = SD_START_REST, .periods = s->params.transient,
                   .stages = SD_START_STAGES};
    /* The forms declare each protocol's arguments; the parser has counted them. */
    const char *w = a->sub->name;
    long n;
    if (strcmp(w, "noimpact") == 0) {
        sp.kind = SD_START_NOIMPACT;
        if (argc == 3) {
            if (cmd_arg_int(s, argv[2], "start: periods", 1, 100000000, &n) != 0)
                return CMD_ERROR;
            sp.periods = n;
        }
    } else if (strcmp(w, "state") == 0) {
        sp.kind = SD_START_STATE;
        if (cmd_arg_param(s, "start: state", "x0", argv[2], &sp.x) != 0
            || cmd_arg_param(s, "start: state", "v0", argv[3], &sp.v) != 0)
            return CMD_ERROR;
    } else if (strcmp(w, "ramp") == 0) {
        sp.kind = SD_START_RAMP;
        sd_err err;
        sp.param = params_lookup(argv[2], &err);
        if (sp.param == NULL) {
            sess_error(s, "start: %s", err.msg);
            return CMD_ERROR;
        }
        const char *why = sd_start_ramp_check(sp.param);
        if (why != NULL) {
            sess_error(s, "start: %s cannot be ramped: %s", sp.param->name, why);
            return CMD_ERROR;
        }
        param_value v;
        if (params_parse(sp.param, argv[3], &v, &err) != SD_OK
            || params_check_value(sp.param, &v, &err) != SD_OK) {
            sess_error(s, "start: ramp FROM: %s", err.msg);
            return CMD_ERROR;
        }
        sp.from = v.x;
        if (argc >= 5) {
            if (cmd_arg_int(s, argv[4], "start: stages", 1, 10000, &n) != 0)
                return CMD_ERROR;
            sp.stages = (int)n;
        }
        if (argc == 6) {
            if (cmd_arg_int(s, argv[5], "start: periods per stage", 1, 100000000, &n) != 0)
                return CMD_ERROR;
            sp.periods = n;
        }
    }
    if (sess_model(s) != 0)
        return CMD_ERROR;
    sd_err err;
    double x, v;
    int rc = sd_start_state(&sp, &s->params, sess_geom(s), &s->pipe.mesh, &sd_interrupted, &x, &v,
                            &err);
    if (rc == SD_EINTR) {
        sess_error(s, "start: interrupted; the trajectory is unchanged");
        return CMD_ERROR;
    }
    if (rc != SD_OK || traj_set_state(&s->tr, &s->mdl, x, v, &err) != SD_OK) {
        sess_error(s, "start: %s; the trajectory is unchanged", err.msg);
        return CMD_ERROR;
    }
    s->tr_dirty = 0;
    snprintf(s->start_desc, sizeof s->start_desc, "%s", sd_start_name(sp.kind));
    switch (sp.kind) {
    case SD_START_REST:
        fprintf(s->out, "start: rest: x %.9g, x' %.9g at tau 0 (x0, v0)\n", x, v);
        break;
    case SD_START_STATE:
        fprintf(s->out, "start: state: x %.9g, x' %.9g at tau 0\n", x, v);
        break;
    case SD_START_NOIMPACT:
        fprintf(s->out, "start: noimpact: x %.9g, x' %.9g at tau 0, the no-impact model's "
                "state after %lld periods from rest\n", x, v, (long long)sp.periods);
        break;
    default: {
        char from[64], to[64];
        param_value pv = {.x = sp.from};
        params_format_value(sp.param, &pv, from, sizeof from);
        params_format(&s->params, sp.param, to, sizeof to);
        fprintf(s->out, "start: ramp: x %.9g, x' %.9g at tau 0, after %s from %s to %s in %d "
                "stages of %lld periods\n", x, v, sp.param->name, from, to, sp.stages,
                (long long)sp.periods);
        snprintf(s->start_desc, sizeof s->start_desc, "ramp in %s from %s", sp.param->name,
                 from);
    }
    }
    return CMD_OK;
}

static const struct cmd_sub start_subs[] = {
    {"rest", "", "(x0, v0), as `run --from-rest`", 0, 0, CMD_STATE, CMPL_NONE, NULL, NULL, NULL},
    {"noimpact", "[N]", "the no-impact model's state after N periods from rest", 0, 1,
     CMD_STATE, CMPL_NONE, NULL, NULL, NULL},
    {"state", "X V", "the state (X, V), as `ic X V`", 2, 2, CMD_STATE, CMPL_NONE, NULL, NULL, NULL},
    {"ramp", "PARAM FROM [STAGES [PERIODS]]", "continuation in PARAM from FROM to its value",
     2, 4, CMD_STATE, CMPL_PARAM, NULL, NULL, NULL},
    {NULL, NULL, NULL, 0, 0, 0, 0, NULL, NULL, NULL}
};

const struct cmd_entry cmd_start_entry = {
    .name = "start",
    .help = "start the trajectory from a named protocol's state (tau = 0; logs cleared)",
    .longhelp =
        "Sets the state the next `run` starts from, at tau = 0, by a start\n"
        "protocol (MODEL.md 7.5), and clears the history, Poincare points and\n"
        "logs; `transient` and the start-up counts then count from there.\n"
        "  rest           (x0, v0), as `run --from-rest`;\n"
        "  noimpact [N]   the no-impact model's state (impacts off, all else the\n"
        "                 same) after N periods from rest (default transient): the\n"
        "                 attractor the model without impacts settles on;\n"
        "  state X V      the state (X, V), as `ic X V`;\n"
        "  ramp PARAM FROM [STAGES [PERIODS]]\n"
        "                 continuation in PARAM (an operating or model parameter):\n"
        "                 from rest at PARAM = FROM, then STAGES equal steps (default\n"
        "                 10) to its present value, PERIODS periods at each (default\n"
        "                 transient), the state carried over.\n"
        "Where attractors coexist, the protocol decides which one `run` reports.",
    .flags = CMD_SLOW,
    .subs = start_subs,
    .exec = cmd_start_exec
};
