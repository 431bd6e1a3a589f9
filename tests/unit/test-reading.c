/* test-reading.c - readings of the impact model: every reading applies,
 * is recognised again, sets the same switches (so readings compose like
 * presets), `default` is the registry's defaults, custom states name
 * exactly the switches that differ, and a bad reading changes nothing. */
#include <config.h>
#include <string.h>
#include "core/params.h"
#include "core/reading.h"
#include "core/sweep.h"
#include "tap.h"

/* Equal, parameter by parameter, as stored (doubles bit for bit: a reading
 * must give exactly the state that `set` with the same words gives). */
static int
same_params(const sd_params *a, const sd_params *b, const char **first)
{
    for (size_t i = 0; i < params_count; i++) {
        param_value va, vb;
        params_load(a, &params_table[i], &va);
        params_load(b, &params_table[i], &vb);
        if (memcmp(&va.x, &vb.x, sizeof va.x) != 0 || va.mode != vb.mode) {
            if (first != NULL)
                *first = params_table[i].name;
            return 0;
        }
    }
    return 1;
}

/* Set one parameter as `set` does. */
static void
set1(sd_params *p, const char *name, const char *value)
{
    const param_desc *d = params_lookup(name, NULL);
    param_value v;
    if (d == NULL || params_parse(d, value, &v, NULL) != SD_OK) {
        ok(0, "set %s %s", name, value);
        return;
    }
    params_store(p, d, &v);
}

/* A state far from the defaults in every group. */
static void
scrambled(sd_params *p)
{
    params_default(p);
    set1(p, "impacts", "full");
    set1(p, "restitution", "0.3");
    set1(p, "damping_law", "flores");
    set1(p, "contact_index", "1.9");
    set1(p, "impact_damping", "0");
    set1(p, "pulse_scale", "3");
    set1(p, "backside", "literal");
    set1(p, "backside_phase", "zero");
    set1(p, "xi_factor", "2");
    set1(p, "lsr", "coupled");
    set1(p, "mesh_stiffness", "square");
    set1(p, "kratio", "2.5");
    set1(p, "kamp", "0.5");
    set1(p, "friction", "off");
    set1(p, "preload", "off");
    set1(p, "Fm", "0.08");
    set1(p, "omega", "1.7");
    set1(p, "xi", "0.3");
    set1(p, "steps", "1024");
    set1(p, "z1", "23");
}


/* Write sw (no points needed) to text, optionally without its reading
 * line, read it back; returns the text (static) and *rc of the read. */
static const char *
sweep_roundtrip(const sweep *sw, int drop_reading, int *rc, uint64_t *key)
{
    static char text[1 << 16];
    FILE *f = tmpfile();
    sd_err err;
    *rc = -1;
    if (f == NULL || sweep_write(f, sw, &err) != SD_OK) {
        if (f != NULL)
            fclose(f);
        return "";
    }
    rewind(f);
    size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = '\0';
    fclose(f);
    char edited[1 << 16];
    size_t m = 0;
    for (const char *line = text; *line != '\0';) {
        const char *end = strchr(line, '\n');
        size_t len = end != NULL ? (size_t)(end - line) + 1 : strlen(line);
        if (!(drop_reading && strncmp(line, "reading ", 8) == 0)) {
            memcpy(edited + m, line, len);
            m += len;
        }
        line += len;
    }
    f = tmpfile();
    if (f == NULL)
        return text;
    fwrite(edited, 1, m, f);
    rewind(f);
    sweep back;
    *rc = sweep_read(f, &back, &err);
    fclose(f);
    if (*rc == SD_OK) {
        *key = back.key;
        sweep_free(&back);
    } else {
        printf("# read: %s\n", err.msg);
    }
    return text;
}

int
main(void)
{
    sd_params def, p, q;
    sd_err e;
    const char *where = "";
    gsl_set_error_handler_off();
    params_default(&def);

    /* The table itself. */
    ok(reading_count >= 4, "%zu readings shipped", reading_count);
    ok(strcmp(reading_table[0].name, "elastic") == 0, "the first reading is elastic (the defaults)");
    int names_ok = 1, text_ok = 1;
    for (size_t i = 0; i < reading_count; i++) {
        const reading *r = &reading_table[i];
        if (strcmp(r->name, "list") == 0 || strcmp(r->name, "show") == 0
            || strcmp(r->name, "custom") == 0 || strchr(r->name, ' ') != NULL)
            names_ok = 0;
        for (size_t j = i + 1; j < reading_count; j++)
            if (strcmp(r->name, reading_table[j].name) == 0)
                names_ok = 0;
        size_t ls = strlen(r->summary), lr = strlen(r->reason);
        if (ls == 0 || ls > 80 || strchr(r->summary, '\n') != NULL || lr == 0
            || r->reason[lr - 1] != '\n')
            text_ok = 0;
    }
    ok(names_ok, "names unique, one word, not list/show/custom");
    ok(text_ok, "every reading has a one-line summary and a reason");

    /* The switch list: registry names, and the whole model group but the
     * operating point (a new model switch must join the list). */
    int sw_ok = 1;
    for (size_t i = 0; i < reading_nswitches; i++) {
        const param_desc *d = params_lookup(reading_switches[i], NULL);
        if (d == NULL || strcmp(d->name, reading_switches[i]) != 0)
            sw_ok = 0;
    }
    ok(sw_ok && reading_switches[reading_nswitches] == NULL, "%zu switches, all parameters",
       reading_nswitches);
    static const char *const point[] = {"Fm", "omega", "xi", "eps", "D", "phase0", NULL};
    for (size_t i = 0; i < params_count; i++) {
        const param_desc *d = &params_table[i];
        int is_point = 0;
        for (int k = 0; point[k] != NULL; k++)
            is_point |= strcmp(point[k], d->name) == 0;
        if (strcmp(d->group, "model") == 0)
            ok(reading_is_switch(d->name) == !is_point, "model parameter %s: %s", d->name,
               is_point ? "operating point, not a switch" : "a switch");
        else if (strcmp(d->name, "friction") != 0 && strcmp(d->name, "preload") != 0
                 && reading_is_switch(d->name))
            ok(0, "%s (group %s) is a switch", d->name, d->group);
    }
    ok(reading_is_switch("friction") && reading_is_switch("preload"),
       "friction and preload are switches");

    /* Every reading applies, to the defaults and to a scrambled state, and
     * sets every switch: afterwards it is the current reading. */
    for (size_t i = 0; i < reading_count; i++) {
        const reading *r = &reading_table[i];
        p = def;
        int rc = reading_apply(r, &p, &e);
        ok(rc == SD_OK, "%s applies to the defaults%s%s", r->name, rc ? ": " : "",
           rc ? e.msg : "");
        ok(reading_match(&p) == r, "%s is recognised after applying it", r->name);
        int nd = -1;
        ok(reading_nearest(&p, NULL, &nd) == r && nd == 0, "%s is its own nearest", r->name);
        char buf[400];
        reading_describe(&p, buf, sizeof buf);
        ok(strcmp(buf, r->name) == 0, "described as '%s'", buf);
        /* Composition: B after A (any A, and after a scrambled state) is B. */
        for (size_t j = 0; j < reading_count; j++) {
            sd_params ab = def, b = def;
            reading_apply(&reading_table[j], &ab, NULL);
            reading_apply(r, &ab, NULL);
            reading_apply(r, &b, NULL);
            where = "none";
            ok(same_params(&ab, &b, &where),
               "%s after %s equals %s on the defaults (first difference: %s)", r->name,
               reading_table[j].name, r->name, where);
        }
        scrambled(&q);
        sd_params before = q;
        ok(reading_apply(r, &q, &e) == SD_OK && reading_match(&q) == r,
           "%s applies to a scrambled state and is recognised", r->name);
        /* Nothing but the switches moved: the scrambled Fm, omega, xi, the
         * numerics and the gear are kept. */
        int kept = 1;
        for (size_t k = 0; k < params_count; k++) {
            const param_desc *d = &params_table[k];
            param_value va, vb;
            params_load(&before, d, &va);
            params_load(&q, d, &vb);
            if (!reading_is_switch(d->name)
                && (memcmp(&va.x, &vb.x, sizeof va.x) != 0 || va.mode != vb.mode))
                kept = 0;
        }
        ok(kept && q.Fm == 0.08 && q.steps == 1024 && q.z1 == 23,
           "%s leaves the operating point, numerics and gear alone", r->name);
        /* Switches alone: every switch of the scrambled state was replaced. */
        sd_params fresh = def;
        reading_apply(r, &fresh, NULL);
        int all = 1;
        for (size_t k = 0; k < reading_nswitches; k++) {
            const param_desc *d = params_lookup(reading_switches[k], NULL);
            param_value va, vb;
            params_load(&q, d, &va);
            params_load(&fresh, d, &vb);
            if (memcmp(&va.x, &vb.x, sizeof va.x) != 0 || va.mode != vb.mode)
                all = 0;
        }
        ok(all, "%s sets every switch of the scrambled state", r->name);
    }

    /* The first reading, `elastic`, is the registry's defaults exactly, and
     * the defaults are `elastic`. */
    const reading *rd = reading_lookup("elastic", &e);
    p = def;
    where = "none";
    ok(rd != NULL && reading_apply(rd, &p, NULL) == SD_OK && same_params(&p, &def, &where),
       "elastic reading equals params_default (first difference: %s)", where);
    ok(reading_match(&def) == rd, "the defaults match the elastic reading");
    scrambled(&p);
    reading_apply(rd, &p, NULL);
    ok(p.impacts == SD_IMPACTS_BOUNDARY && p.restitution == 1.0
       && p.damping_law == SD_DL_PAPER && p.contact_index == 10.0 / 9.0
       && p.impact_damping == 1.0 && p.backside == SD_BACKSIDE_LITERAL
       && p.restitution_law == SD_RL_FIXED && p.friction == SD_ON,
       "elastic: boundary impacts, e 1, c_v 1, n 10/9 exactly, literal back side");

    /* The shipped readings say what the issue says they are. */
    const reading *rn = reading_lookup("noimpact", NULL), *rb = reading_lookup("best161", NULL),
                  *rl = reading_lookup("literal", NULL), *ri = reading_lookup("line", NULL),
                  *rv = reading_lookup("viscous", NULL);
    ok(rn != NULL && rb != NULL && rl != NULL && ri != NULL && rv != NULL,
       "noimpact, best161, literal, line and viscous exist");
    if (rn != NULL && rb != NULL && rl != NULL && ri != NULL && rv != NULL) {
        reading_diff dv[READING_MAX_SET];
        p = def;
        reading_apply(rn, &p, NULL);
        int n = reading_diffs(rd, &p, NULL, dv, READING_MAX_SET, NULL);
        ok(p.impacts == SD_IMPACTS_OFF && n == 1 && strcmp(dv[0].d->name, "impacts") == 0,
           "noimpact is elastic with impacts off only");
        /* line: round 1's defaults, e 0.8 and the dynamic back side. */
        p = def;
        reading_apply(ri, &p, NULL);
        n = reading_diffs(rd, &p, NULL, dv, READING_MAX_SET, NULL);
        ok(p.restitution == 0.8 && p.backside == SD_BACKSIDE_DYNAMIC && n == 2,
           "line: elastic with e 0.8 and the dynamic back side (%d differ)", n);
        p = def;
        reading_apply(rv, &p, NULL);
        n = reading_diffs(rd, &p, NULL, dv, READING_MAX_SET, NULL);
        ok(p.restitution_law == SD_RL_VISCOUS && p.damping_law == SD_DL_HUGUO
           && p.impact_damping == 0.0 && p.backside == SD_BACKSIDE_LITERAL,
           "viscous: e from xi, huguo, c_v 0, literal back side (%d differ)", n);
        p = def;
        reading_apply(rb, &p, NULL);
        n = reading_diffs(ri, &p, NULL, dv, READING_MAX_SET, NULL);
        ok(p.restitution == 0.95 && p.damping_law == SD_DL_HUGUO && p.contact_index == 1.5
           && p.impact_damping == 1.0 && n == 3,
           "best161: e 0.95, huguo, n 1.5, c_v 1, the rest as line (%d differ)", n);
        p = def;
        reading_apply(rl, &p, NULL);
        n = reading_diffs(ri, &p, NULL, dv, READING_MAX_SET, NULL);
        ok(p.backside == SD_BACKSIDE_LITERAL && n == 1, "literal: line with backside literal only");
    }

    /* No two readings are the same set of switches. */
    int distinct = 1;
    for (size_t i = 0; i < reading_count; i++) {
        p = def;
        reading_apply(&reading_table[i], &p, NULL);
        for (size_t j = 0; j < reading_count; j++)
            if (j != i && reading_diffs(&reading_table[j], &p, NULL, NULL, 0, NULL) == 0)
                distinct = 0;
    }
    ok(distinct, "no two readings are identical");

    /* Every reading names a count of MODEL.md 7.1. */
    for (size_t i = 0; i < reading_count; i++)
        ok(reading_count_help(reading_table[i].count) != NULL, "%s counts '%s'",
           reading_table[i].name, reading_table[i].count ? reading_table[i].count : "(null)");
    ok(reading_count_help("bounces") == NULL && reading_count_help(NULL) == NULL,
       "an unknown count family has no meaning");

    /* Custom states: exactly the differing switches, with both values. */
    p = def;
    set1(&p, "restitution", "0.9");
    reading_diff dv[READING_MAX_SET];
    int nd = -1;
    ok(reading_match(&p) == NULL, "restitution 0.9: custom");
    ok(reading_nearest(&p, NULL, &nd) == rd && nd == 1, "nearest elastic, one switch off");
    int n = reading_diffs(rd, &p, NULL, dv, READING_MAX_SET, NULL);
    ok(n == 1 && strcmp(dv[0].d->name, "restitution") == 0 && dv[0].have.x == 0.9
       && dv[0].want.x == 1.0, "the difference is restitution 0.9 against 1");
    char buf[600];
    reading_describe(&p, buf, sizeof buf);
    ok(strcmp(buf, "custom, nearest elastic, differs in: restitution 0.9 (elastic: 1)") == 0,
       "described: %s", buf);
    reading_label(&p, NULL, buf, sizeof buf);
    ok(strcmp(buf, "custom (nearest elastic)") == 0, "label: %s", buf);
    reading_label(&p, "restitution", buf, sizeof buf);
    ok(strcmp(buf, "elastic, restitution swept") == 0, "label with restitution swept: %s", buf);
    reading_label(&p, "Fm", buf, sizeof buf);
    ok(strcmp(buf, "custom (nearest elastic)") == 0, "label with Fm swept: %s", buf);
    ok(reading_match_skip(&p, "restitution") == rd, "match leaving the swept switch out");

    /* Two switches off: the nearest reading is the one that shares one. */
    set1(&p, "backside", "dynamic");
    n = reading_diffs(rd, &p, NULL, dv, READING_MAX_SET, NULL);
    ok(n == 2 && strcmp(dv[0].d->name, "restitution") == 0
       && strcmp(dv[1].d->name, "backside") == 0, "two differences from elastic, in order");
    ok(reading_nearest(&p, NULL, &nd) == ri && nd == 1, "nearest is line (1 switch off)");
    reading_describe(&p, buf, sizeof buf);
    ok(strcmp(buf, "custom, nearest line, differs in: restitution 0.9 (line: 0.8)") == 0,
       "described: %s", buf);
    set1(&p, "lsr", "coupled");
    set1(&p, "contact_index", "1.3");
    reading_describe(&p, buf, sizeof buf);
    ok(strcmp(buf, "custom, nearest line, differs in: restitution 0.9 (line: 0.8), "
                   "contact_index 1.3 (line: 1.111111111), lsr coupled (line: linear)")
           == 0,
       "three differences listed: %s", buf);

    /* Parameters outside the switches never change the reading. */
    p = def;
    set1(&p, "Fm", "0.005");
    set1(&p, "eps", "0.9");
    set1(&p, "steps", "2048");
    set1(&p, "method", "rk8pd");
    set1(&p, "z2", "30");
    set1(&p, "impact_k", "mi");
    ok(reading_match(&p) == rd, "operating point, numerics, gear, impact_k: still elastic");

    /* Lookup: exact, prefix, misspelling, nothing close. */
    ok(reading_lookup("best", NULL) == rb, "prefix 'best'");
    ok(reading_lookup("lit", NULL) == rl, "prefix 'lit'");
    ok(reading_lookup("elastc", &e) == NULL && e.code == SD_ENOTFOUND
       && strstr(e.msg, "did you mean 'elastic'") != NULL, "misspelling: %s", e.msg);
    ok(reading_lookup("xyzzyq", &e) == NULL && e.code == SD_ENOTFOUND
       && strstr(e.msg, "reading list") != NULL, "nothing close: %s", e.msg);
    ok(reading_lookup("", &e) == NULL, "empty name");

    /* All or nothing: a reading that fails anywhere changes nothing. */
    static const reading bad_value = {
        "bad", "a bad value", "x\n",
        {{"impacts", "full"}, {"restitution", "0.9"}, {"damping_law", "nosuchlaw"},
         {NULL, NULL}}, "episode"};
    static const reading bad_param = {
        "bad", "not a switch", "x\n",
        {{"impacts", "full"}, {"Fm", "0.3"}, {NULL, NULL}}, "episode"};
    static const reading bad_prefix = {
        "bad", "a prefix", "x\n", {{"impacts", "full"}, {"restit", "0.9"}, {NULL, NULL}}, "episode"};
    static const reading twice = {
        "bad", "set twice", "x\n",
        {{"impacts", "full"}, {"impacts", "off"}, {NULL, NULL}}, "episode"};
    const reading *bads[] = {&bad_value, &bad_param, &bad_prefix, &twice};
    const char *why[] = {"bad value", "not a switch", "prefix of a name", "switch set twice"};
    for (int k = 0; k < 4; k++) {
        scrambled(&p);
        q = p;
        int rc = reading_apply(bads[k], &p, &e);
        ok(rc != SD_OK && same_params(&p, &q, NULL), "%s: refused, nothing changed (%s)",
           why[k], e.msg);
    }
    /* A reading that leaves a switch out is refused, after every set parsed. */
    reading partial = reading_table[0];
    for (int k = 0; k < READING_MAX_SET; k++)
        if (partial.set[k].param != NULL && strcmp(partial.set[k].param, "kamp") == 0) {
            for (int j = k; j + 1 < READING_MAX_SET; j++)
                partial.set[j] = partial.set[j + 1];
            partial.set[READING_MAX_SET - 1].param = NULL;
            break;
        }
    scrambled(&p);
    q = p;
    ok(reading_apply(&partial, &p, &e) != SD_OK && same_params(&p, &q, NULL)
       && strstr(e.msg, "does not set kamp") != NULL, "missing switch refused: %s", e.msg);

    /* The sweep file names the reading of its base (for the reader; the key
     * already hashes the switches), and reads back with or without it. */
    sweep_spec sp;
    memset(&sp, 0, sizeof sp);
    snprintf(sp.param, sizeof sp.param, "Fm");
    sp.from = 0.1;
    sp.to = 0.2;
    sp.n = 3;
    sp.dirs = SWEEP_UP;
    sp.transient = 10;
    sp.keep = 4;
    sweep sw;
    p = def;
    reading_apply(rb, &p, NULL);
    if (sweep_init(&sw, &sp, &p, &e) == SD_OK) {
        int rc;
        uint64_t key = 0;
        const char *text = sweep_roundtrip(&sw, 0, &rc, &key);
        ok(strstr(text, "\nreading best161\n") != NULL, "sweep file: 'reading best161' line");
        ok(rc == SD_OK && key == sw.key, "read back with the line, same key");
        sweep_roundtrip(&sw, 1, &rc, &key);
        ok(rc == SD_OK && key == sw.key, "read back without the line, same key");
        sweep_free(&sw);
    } else {
        ok(0, "sweep_init: %s", e.msg);
    }
    snprintf(sp.param, sizeof sp.param, "restitution");
    sp.from = 0.5;
    sp.to = 0.9;
    p = def;
    set1(&p, "restitution", "0.9");
    if (sweep_init(&sw, &sp, &p, &e) == SD_OK) {
        int rc;
        uint64_t key = 0;
        const char *text = sweep_roundtrip(&sw, 0, &rc, &key);
        ok(strstr(text, "\nreading elastic, restitution swept\n") != NULL && rc == SD_OK,
           "sweep of a switch: 'reading elastic, restitution swept'");
        sweep_free(&sw);
    } else {
        ok(0, "sweep_init: %s", e.msg);
    }

    return tap_done();
}
