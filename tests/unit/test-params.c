/* test-params.c - the parameter registry: defaults, lookup, units, ranges,
 * enumerations, value-or-word parameters, stage hashes. */
#include <config.h>
#include <math.h>
#include <string.h>
#include "core/params.h"
#include "tap.h"

static int
parse(const char *name, const char *text, param_value *v, sd_err *e)
{
    const param_desc *d = params_lookup(name, e);
    return d == NULL ? -1 : params_parse(d, text, v, e);
}

int
main(void)
{
    sd_params p;
    sd_err e;
    param_value v;
    gsl_set_error_handler_off();
    params_default(&p);

    /* Defaults: the reference pair (MODEL.md 1.1) and 6.5. */
    ok(p.z1 == 21 && p.z2 == 26, "teeth 21/26");
    is_rel(p.module, 5e-3, 0, "module 5 mm");
    is_rel(p.alpha, 20 * M_PI / 180, 1e-15, "alpha0 20 deg");
    ok(p.I1 == 0.21e-6 && p.I2 == 0.26e-6, "inertias in kg m^2");
    ok(p.backlash_mode == SD_BACKLASH_UNSET, "backlash has no default");
    ok(p.impacts == SD_IMPACTS_BOUNDARY && p.damping_law == SD_DL_PAPER, "impact defaults");
    ok(p.steps == 512 && p.transient == 500 && p.keep == 200, "numerics defaults");
    is_rel(p.contact_index, 10.0 / 9.0, 1e-15, "n = 10/9");
    ok(p.xi_factor == 1, "xi_factor 1 as printed");
    for (size_t i = 0; i < params_count; i++)
        if (params_is_changed(&p, &params_table[i]))
            ok(0, "default %s reported as changed", params_table[i].name);

    /* Registry integrity: unique names, defaults inside their ranges. */
    int uniq = 1, inrange = 1;
    for (size_t i = 0; i < params_count; i++) {
        const param_desc *d = &params_table[i];
        for (size_t j = i + 1; j < params_count; j++)
            if (strcmp(d->name, params_table[j].name) == 0)
                uniq = 0;
        if ((d->type == SD_PT_INT || d->type == SD_PT_REAL) && (d->def < d->lo || d->def > d->hi))
            inrange = 0;
        if (d->help == NULL || d->help[0] == '\0')
            inrange = 0;
    }
    ok(uniq, "parameter names unique");
    ok(inrange, "defaults inside ranges, every parameter has a meaning");

    /* Lookup: exact, unique prefix, ambiguity, suggestion. */
    ok(params_lookup("omega", &e) != NULL, "exact name");
    ok(params_lookup("vis", &e) != NULL && strcmp(params_lookup("vis", &e)->name, "viscosity") == 0,
       "unique prefix");
    ok(params_lookup("imp", &e) == NULL && e.code == SD_EAMBIG
       && strstr(e.msg, "impacts, impact_damping, impact_k") != NULL,
       "ambiguous prefix lists candidates: %s", e.msg);
    ok(params_lookup("omgea", &e) == NULL && e.code == SD_ENOTFOUND
       && strstr(e.msg, "did you mean 'omega'") != NULL, "misspelling suggests: %s", e.msg);
    ok(params_lookup("zzzzzz", &e) == NULL && strstr(e.msg, "did you mean") == NULL,
       "nothing close: no suggestion");
    ok(params_lookup("D", &e) != NULL, "'D' is exact, not ambiguous");
    /* "" is one edit from every one-letter name: it suggests none (issue 24). */
    ok(params_lookup("", &e) == NULL && e.code == SD_ENOTFOUND
       && strcmp(e.msg, "empty parameter name (see 'show')") == 0 && params_suggest("") == NULL,
       "an empty name is named so, with no suggestion: %s", e.msg);
    ok(sd_edit_distance("omgea", "omega") == 1, "transposition counts as one edit");
    {
        /* The bounded distance is the distance capped at max + 1, for
         * every pair of these words and every bound up to 8. */
        static const char *const w[] = {"", "o", "omega", "omgea", "OMEGA", "mega", "omegas",
                                        "stiffness", "stifness", "sfitfness", "sweep",
                                        "swept", "ab", "ba", "abc", "cab", "xyzzy",
                                        "abcdefghijklmnopqrstuvwxyzabcdefghijklmnopqrstuvwxyz0123456789ab",
                                        "backlash_mode", "kcablash"};
        size_t nw = sizeof w / sizeof w[0];
        int bad = 0, cases = 0;
        for (size_t i = 0; i < nw; i++)
            for (size_t j = 0; j < nw; j++)
                for (int m = 0; m <= 8; m++) {
                    int d = sd_edit_distance(w[i], w[j]);
                    int want = d <= m ? d : m + 1;
                    bad += sd_edit_distance_max(w[i], w[j], m) != want;
                    cases++;
                }
        ok(bad == 0, "bounded edit distance = the distance capped at max + 1 (%d of %d differ)",
           bad, cases);
    }

    /* Units. */
    ok(parse("backlash", "40um", &v, &e) == 0 && v.x == 40e-6 && v.mode == SD_BACKLASH_VALUE,
       "40um is exactly 40e-6 m");
    ok(parse("module", "5", &v, &e) == 0 && v.x == 5e-3, "bare number in the display unit (mm)");
    ok(parse("module", "0.004 m", &v, &e) == 0 && v.x == 0.004, "space before the unit");
    ok(parse("I1", "0.21kgmm2", &v, &e) == 0 && v.x == 0.21e-6, "0.21 kgmm2 == 0.21e-6 exactly");
    ok(parse("I1", "2.1e-1kgmm2", &v, &e) == 0 && v.x == 0.21e-6, "exponent plus unit exponent");
    ok(parse("power", "0.8kW", &v, &e) == 0 && v.x == 800.0, "0.8 kW");
    ok(parse("viscosity", "30cP", &v, &e) == 0 && v.x == 30e-3, "30 cP");
    ok(parse("E1", "206GPa", &v, &e) == 0 && v.x == 206e9, "206 GPa");
    ok(parse("speed", "60rad/s", &v, &e) == 0 && fabs(v.x - 60 * 60 / (2 * M_PI)) < 1e-9,
       "rad/s to rpm");
    ok(parse("alpha", "0.35rad", &v, &e) == 0 && v.x == 0.35, "angle in rad");
    ok(parse("module", "5kg", &v, &e) == SD_EINVAL && strstr(e.msg, "unknown unit 'kg'"),
       "wrong unit: %s", e.msg);
    ok(parse("Fm", "1mm", &v, &e) == SD_EINVAL && strstr(e.msg, "dimensionless"),
       "unit on a dimensionless parameter: %s", e.msg);

    /* Ranges and messages. */
    ok(parse("z1", "-3", &v, &e) == SD_EINVAL
       && strcmp(e.msg, "z1 must be an integer >= 12 (teeth), got -3") == 0,
       "below range: %s", e.msg);
    ok(parse("z1", "401", &v, &e) == SD_EINVAL && strstr(e.msg, "<= 400"), "above range: %s",
       e.msg);
    ok(parse("z1", "21.5", &v, &e) == SD_EINVAL && strstr(e.msg, "an integer in [12, 400]"),
       "not an integer: %s", e.msg);
    ok(parse("xi", "abc", &v, &e) == SD_EINVAL && strstr(e.msg, "a number in [0, 10]"),
       "not a number: %s", e.msg);
    ok(parse("xi", "nan", &v, &e) == SD_EINVAL, "nan refused");
    ok(parse("xi", "inf", &v, &e) == SD_EINVAL, "inf refused");
    ok(parse("xi", "1e400", &v, &e) == SD_EINVAL, "overflow refused");
    ok(parse("steps", "8", &v, &e) == SD_EINVAL, "steps below 16 refused");

    /* Enumerations and value-or-word parameters. */
    ok(parse("impacts", "b", &v, &e) == 0 && v.mode == SD_IMPACTS_BOUNDARY, "word prefix");
    ok(parse("impacts", "bogus", &v, &e) == SD_EINVAL && strstr(e.msg, "off|boundary|full"),
       "bad word lists the choices: %s", e.msg);
    ok(parse("impact_k", "mi", &v, &e) == 0 && v.mode == SD_IMPK_MI, "impact_k mi");
    ok(parse("impact_k", "4.1e8", &v, &e) == 0 && v.mode == SD_IMPK_VALUE && v.x == 4.1e8,
       "impact_k value");
    ok(parse("impact_k", "0", &v, &e) == SD_EINVAL && strstr(e.msg, "event|mi or a number"),
       "impact_k out of range: %s", e.msg);
    ok(parse("tip_radius", "derived", &v, &e) == 0 && v.mode == SD_TIP_DERIVED, "tip derived");

    /* Store, format, reset. */
    const param_desc *d = params_lookup("backlash", &e);
    parse("backlash", "40um", &v, &e);
    params_store(&p, d, &v);
    char buf[64];
    params_format(&p, d, buf, sizeof buf);
    ok(strcmp(buf, "40") == 0, "backlash shown as 40 (um): %s", buf);
    ok(params_is_changed(&p, d), "backlash changed");
    params_reset_one(&p, d);
    params_format(&p, d, buf, sizeof buf);
    ok(strcmp(buf, "unset") == 0 && !params_is_changed(&p, d), "reset to unset");
    params_format_range(params_lookup("module", &e), buf, sizeof buf);
    ok(strcmp(buf, "a number in [0.1, 100] (mm)") == 0, "range text: %s", buf);

    /* Stage hashes: a dynamic parameter touches only the trajectory key. */
    sd_params q = p;
    q.omega = 1.3;
    ok(params_hash(&p, SD_ST_GEOM | SD_ST_MESH | SD_ST_CONTACT)
           == params_hash(&q, SD_ST_GEOM | SD_ST_MESH | SD_ST_CONTACT),
       "omega does not change the table keys");
    /* model_build copies omega into the model. */
    ok(params_stage_key(&p, SD_ST_MODEL) != params_stage_key(&q, SD_ST_MODEL),
       "omega changes the model key");
    ok(params_hash(&p, SD_ST_TRAJ) != params_hash(&q, SD_ST_TRAJ), "omega changes the trajectory key");
    q = p;
    q.z1 = 23;
    ok(params_hash(&p, SD_ST_GEOM) != params_hash(&q, SD_ST_GEOM), "z1 changes the geometry key");
    q = p;
    q.impact_k = 123.0;       /* stale number under the word "event" */
    ok(params_hash(&p, SD_ST_STUDY) == params_hash(&q, SD_ST_STUDY),
       "a word-valued parameter hashes its word, not a stale number");
    return tap_done();
}
