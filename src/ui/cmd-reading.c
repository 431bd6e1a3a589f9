/* cmd-reading.c - reading: the named readings of the impact model. */
#include <config.h>
#include <string.h>
#include "cmd.h"
#include "session.h"
#include "core/reading.h"

/* "default: SUMMARY", or "custom, nearest default, differs in: ...". */
static void
print_current(struct session *s)
{
    const reading *r = reading_match(&s->params);
    if (r != NULL) {
        fprintf(s->out, "%s: %s\n", r->name, r->summary);
        return;
    }
    char buf[1024];
    reading_describe(&s->params, buf, sizeof buf);
    fprintf(s->out, "%s\n", buf);
}

static void
print_list(struct session *s)
{
    const reading *cur = reading_match(&s->params);
    for (size_t i = 0; i < reading_count; i++) {
        const reading *r = &reading_table[i];
        fprintf(s->out, "%c %-10s %s\n", r == cur ? '*' : ' ', r->name, r->summary);
    }
    if (cur == NULL) {
        char buf[200];
        reading_label(&s->params, NULL, buf, sizeof buf);
        fprintf(s->out, "(current: %s)\n", buf);
    }
}

/* The switches of r beside the registry's defaults and the session's
 * values ('*' where the reading departs from the default), then its
 * reasons. */
static enum cmd_retval
print_reading(struct session *s, const reading *r)
{
    sd_params p;
    sd_err err;
    params_default(&p);
    if (reading_apply(r, &p, &err) != SD_OK) {
        sess_error(s, "reading: %s", err.msg);
        return CMD_ERROR;
    }
    fprintf(s->out, "%s: %s\n", r->name, r->summary);
    fprintf(s->out, "  %-15s %-12s %-12s %s\n", "switch", "value", "default", "now");
    for (int k = 0; k < READING_MAX_SET && r->set[k].param != NULL; k++) {
        const param_desc *d = params_lookup(r->set[k].param, NULL);
        char val[48], def[48], now[48];
        params_format(&p, d, val, sizeof val);
        params_format_default(d, def, sizeof def);
        params_format(&s->params, d, now, sizeof now);
        fprintf(s->out, "%c %-15s %-12s %-12s %s\n", params_is_changed(&p, d) ? '*' : ' ',
                d->name, val, def, now);
    }
    fprintf(s->out, "  count: %s (%s)\n", r->count, reading_count_help(r->count));
    fputs(r->reason, s->out);
    return CMD_OK;
}

static enum cmd_retval
cmd_reading_exec(struct session *s, const struct cmd_args *a)
{
    int argc = a->argc;
    char **argv = a->argv;
    sd_err err;
    if (argc == 1) {
        print_current(s);
        return CMD_OK;
    }
    if (strcmp(argv[1], "list") == 0) {
        print_list(s);
        return CMD_OK;
    }
    if (strcmp(argv[1], "show") == 0) {
        const reading *r = reading_lookup(argv[2], &err);
        if (r == NULL) {
            sess_error(s, "reading: %s", err.msg);
            return CMD_ERROR;
        }
        return print_reading(s, r);
    }
    const reading *r = reading_lookup(argv[1], &err);
    if (r == NULL) {
        /* Not a reading: perhaps a misspelt subcommand (`reading shwo`). */
        char near[64];
        if (reading_suggest(argv[1]) == NULL
            && cmd_nearest("list|show", argv[1], near, sizeof near) == 0)
            sess_error(s, "reading: %s; or did you mean the subcommand '%s'?", err.msg, near);
        else
            sess_error(s, "reading: %s", err.msg);
        return CMD_ERROR;
    }
    sd_params p = s->params;
    if (reading_apply(r, &p, &err) != SD_OK) {
        sess_error(s, "reading: %s; nothing changed", err.msg);
        return CMD_ERROR;
    }
    if (sess_commit_params(s, &p, &err) != SD_OK) {
        sess_error(s, "reading: refused: %s; nothing changed", err.msg);
        return CMD_ERROR;
    }
    /* Replayed by `save` under its full name, so that a prefix typed today
     * cannot become ambiguous when a reading is added. */
    char *words[2] = {argv[0], (char *)r->name};
    sess_replay_add(s, 2, words);
    return CMD_OK;
}

static const char *const reading_words[] = {"list", "show", NULL};
/* `reading NAME` records itself for `save` under the reading's full name
 * (a prefix typed today could become ambiguous), so no form has CMD_STATE. */
static const struct cmd_sub reading_subs[] = {
    {"", "[NAME]", "the current reading, or apply the reading NAME", 0, 1, 0, CMPL_READING,
     reading_words, NULL, NULL},
    {"list", "", "every shipped reading", 0, 0, 0, CMPL_NONE, NULL, NULL, NULL},
    {"show", "NAME", "the switches and the reasons of one reading", 1, 1, 0, CMPL_READING, NULL,
     NULL, NULL},
    {NULL, NULL, NULL, 0, 0, 0, 0, NULL, NULL, NULL}
};

const struct cmd_entry cmd_reading_entry = {
    .name = "reading",
    .help = "readings of the impact model: named sets of the model switches",
    .longhelp =
        "A reading is a named, documented set of the model switches that the\n"
        "paper leaves open (impacts restitution damping_law contact_index\n"
        "impact_damping pulse_scale backside backside_phase xi_factor lsr\n"
        "mesh_stiffness kratio kamp friction preload restitution_law\n"
        "capture_rule), with the count it takes for the paper's consecutive\n"
        "impacts; doc/MODEL.md 6.6 gives each one's reasons. `reading` prints\n"
        "the current one: the reading whose switches all hold their values\n"
        "now, or `custom` with the nearest reading and the switches that differ\n"
        "(it is worked out from the parameters, so a `set` shows at once).\n"
        "`reading list` lists them, '*' marking the current one; `reading show\n"
        "NAME` prints its switches (with the defaults they change and the\n"
        "values that differ now), its count and its reasons. `reading NAME`\n"
        "applies it, all or nothing: every switch is set, the operating point\n"
        "(Fm omega xi eps D phase0), the gear and the numerics are kept. Names\n"
        "may be abbreviated to a unique prefix. Shipped: elastic (the defaults:\n"
        "e = 1, the mesh damping the only loss, the paper's back-side rule),\n"
        "line (round 1's defaults, e 0.8), literal (line with the paper's\n"
        "back-side rule), viscous (e from the mesh damping), best161 (the best\n"
        "of the round-1 switches, n 3/2), noimpact (impacts off). `make\n"
        "reproduce` writes doc/REPRODUCTION.md: what each reproduces.",
    .subs = reading_subs,
    .exec = cmd_reading_exec
};
