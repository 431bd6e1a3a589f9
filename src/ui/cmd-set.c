/* cmd-set.c - set: change parameters, all or nothing. */
#include <config.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "core/operating.h"
#include "session.h"
#include "util.h"

/* Apply NAME VALUE / NAME=VALUE pairs to a copy; commit only if every pair
 * parses and the resulting gear pair passes the geometry checks. */
static enum cmd_retval
cmd_set_exec(struct session *s, const struct cmd_args *a)
{
    int argc = a->argc;
    char **argv = a->argv;
    sd_params p = s->params, before = s->params;
    sd_err err;
    const param_desc **named = xmalloc((size_t)argc * sizeof *named);
    int nnamed = 0;
    const param_desc *prev = NULL;   /* the last parameter set, and its value */
    const char *prev_value = NULL;

    for (int i = 1; i < argc; i++) {
        char *name, *value;
        char *eq = strchr(argv[i], '=');
        if (eq != NULL) {
            *eq = '\0';
            name = argv[i];
            value = eq + 1;
            if (*value == '\0' && i + 1 < argc)
                value = argv[++i];      /* "name= value" */
        } else if (i + 1 < argc && strcmp(argv[i + 1], "=") == 0 && i + 2 < argc) {
            name = argv[i];
            value = argv[i + 2];        /* "name = value" */
            i += 2;
        } else if (i + 1 < argc) {
            name = argv[i];
            value = argv[++i];
        } else {
            /* A last word that is no parameter, after a parameter that takes
             * no unit ("set mem_limit 2048 MiB"): the word, not a missing
             * value (a unit word of a dimension is handled below). */
            if (prev != NULL && params_lookup(argv[i], NULL) == NULL)
                sess_error(s, "set: '%s' after '%s %s' is not a parameter (%s takes a plain "
                           "number, no unit word)", argv[i], prev->name, prev_value,
                           prev->name);
            else
                sess_error(s, "set: parameter '%s' has no value (usage: set NAME VALUE...)",
                           argv[i]);
            free(named);
            return CMD_ERROR;
        }
        const param_desc *d = params_lookup(name, &err);
        if (d == NULL) {
            /* `set output FILE` (gnuplot): output is a command of its own. */
            const struct cmd_entry *c = cmd_find(s->cmds, name, NULL, 0);
            if (c != NULL && strcmp(c->name, name) == 0) {
                /* A command with forms (sweep, map) declares no args. */
                const char *ca = c->args != NULL ? c->args : "";
                sess_error(s, "set: '%s' is not a parameter but a command of its own "
                              "(`%s%s%s`; `help %s`)", name, name, ca[0] ? " " : "", ca, name);
            }
            else
                sess_error(s, "%s", err.msg);
            free(named);
            return CMD_ERROR;
        }
        const char *raw = value;
        /* "set module 4 mm": a unit of the parameter's dimension as the next
         * word belongs to the number before it (gear files write it so). */
        char *joined = NULL;
        double f;
        size_t vn = strlen(value);
        if (i + 1 < argc && d->dim != SD_DIM_NONE && vn > 0
            && strchr("0123456789.", value[vn - 1]) != NULL) {
            /* A unit of two words, as `show` prints N m: "set torque 200 N m". */
            char *two = i + 2 < argc ? xasprintf("%s %s", argv[i + 1], argv[i + 2]) : NULL;
            if (params_unit_factor(d->dim, argv[i + 1], &f) == 0) {
                value = joined = xasprintf("%s %s", value, argv[i + 1]);
                i++;
            } else if (two != NULL && params_unit_factor(d->dim, two, &f) == 0) {
                value = joined = xasprintf("%s %s", value, two);
                i += 2;
            } else if (strchr(argv[i + 1], '=') == NULL
                       && !(i + 2 < argc && strcmp(argv[i + 2], "=") == 0)
                       && params_lookup(argv[i + 1], NULL) == NULL) {
                /* A next word that is no parameter and no unit: read as this
                 * value's unit, so that the error names the units ("set
                 * power 0.8 kw": power: unknown unit 'kw' (use W kW MW)),
                 * not a parameter 'kw' without a value, nor the number
                 * alone in the default unit ("set viscosity 0.03 Pa s" was
                 * 0.03 cP, out of range). */
                value = joined = xasprintf("%s %s", value, argv[i + 1]);
                i++;
            }
            free(two);
        }
        param_value v;
        int prc = params_parse(d, value, &v, &err);
        free(joined);
        if (prc != SD_OK) {
            sess_error(s, "%s", err.msg);
            free(named);
            return CMD_ERROR;
        }
        params_store(&p, d, &v);
        named[nnamed++] = d;
        prev = d;
        prev_value = raw;
    }
    /* Under mapping operating omega, Fm (and eps with ste given) follow from
     * the operating point: setting one is refused, naming its inputs. */
    for (int i = 0; i < nnamed; i++) {
        const param_desc *d = named[i];
        if (op_follows(&p, d)) {
            free(named);
            sess_error(s, "set: %s follows from the operating point under mapping operating "
                       "(set %s instead, or mapping dimensionless); nothing changed", d->name,
                       op_input_of(d));
            return CMD_ERROR;
        }
    }
    free(named);
    int rc = sess_commit_params(s, &p, &err);
    if (rc != SD_OK) {
        /* The operating point's own refusals (SD_EPOINT) name themselves. */
        sess_error(s, rc == SD_EPOINT ? "set: %s; nothing changed"
                                      : "gear pair refused: %s; nothing changed", err.msg);
        return CMD_ERROR;
    }
    sess_replay_params(s, &before);
    return CMD_OK;
}

const struct cmd_entry cmd_set_entry = {
    .name = "set",
    .args = "NAME VALUE [NAME VALUE]...",
    .help = "set parameters (all or nothing; units allowed: 40um, 3000rpm)",
    .longhelp =
        "Sets one or more parameters; NAME=VALUE works too. Either every\n"
        "assignment is valid and all are applied, or none is. Dimensional\n"
        "values may carry a unit, also after a space (set module 4mm,\n"
        "set module 4 mm, set power 0.8kW,\n"
        "set backlash 40um, set E1 206GPa); a bare number is read in the\n"
        "unit that `show` prints. Names and words may be abbreviated to a\n"
        "unique prefix. A gear pair that fails the geometry checks (contact\n"
        "ratio outside (1, 2), interference, pointed teeth) is refused.\n"
        "See `show` for every parameter, its unit, default and range.",
    .min_args = 1, .max_args = -1,
    .complete = CMPL_PARAM_VALUE,
    /* Not CMD_STATE: `save` gets the canonical `set NAME=VALUE` of what
     * changed (sess_replay_params), not the words typed. */
    .exec = cmd_set_exec
};
