/* reading.c - the readings of the impact model (see reading.h, MODEL.md 6.6). */
#include <config.h>
#include "reading.h"

#include <stddef.h>
#include <stdio.h>
#include <string.h>

const char *const reading_switches[] = {
    "impacts", "restitution", "damping_law", "contact_index", "impact_damping", "pulse_scale",
    "backside", "backside_phase", "xi_factor", "lsr", "mesh_stiffness", "kratio", "kamp",
    "friction", "preload", "restitution_law", "capture_rule", NULL
};
const size_t reading_nswitches = sizeof reading_switches / sizeof reading_switches[0] - 1;

/* The named counts of MODEL.md 7.1, by family: the harness reads NAME_startup
 * at start-up and NAME_max over a steady window where they exist, else NAME. */
const char *const reading_counts[] = {"episode", "periods", "entries", NULL};
static const char *const count_help[] = {
    "bounces of one boundary-impact episode, up to its capture",
    "consecutive forcing periods that each hold a boundary impact",
    "contact entries from the start until the pair stays in mesh",
};

const char *
reading_count_help(const char *count)
{
    for (size_t i = 0; reading_counts[i] != NULL; i++)
        if (count != NULL && strcmp(count, reading_counts[i]) == 0)
            return count_help[i];
    return NULL;
}

/* 10/9 written with 17 significant digits, which reads back as the double
 * nearest to 10/9: the registry default of contact_index. */
#define N_LINE "1.1111111111111112"

/* The switches no shipped reading varies, at their registry defaults: the
 * operating conditions of the contact (friction, load sharing, stiffness
 * waveform, back-side phase, damping convention) and the diagnostics. */
#define SHARED \
    {"pulse_scale", "1"}, {"backside_phase", "derived"}, {"xi_factor", "1"}, \
    {"lsr", "linear"}, {"mesh_stiffness", "table"}, {"kratio", "1.5"}, {"kamp", "0.2"}, \
    {"friction", "on"}, {"preload", "on"}, {"capture_rule", "dynamic"}, {NULL, NULL}

/* Every entry sets every switch (the varying ones first, then SHARED);
 * reading_apply checks that each is set exactly once.  The first entry is
 * the registry's defaults (tests/unit/test-reading checks it). */
const reading reading_table[] = {
    {"elastic", "the mesh damping is the only loss: elastic contact law, paper's back-side rule",
     "Boundary impacts follow the compliant law k d^n + c_xi xi d' of MODEL.md 6.4 with\n"
     "the paper's line-contact exponent n = 10/9 and no hysteresis of their own (e = 1,\n"
     "so lambda = 0 under every damping law): the energy an impact loses is what the\n"
     "viscous mesh damping xi takes while the flanks are in contact (c_v = 1), the one\n"
     "loss the paper varies and the one its counts follow. A back-side entry whose\n"
     "closed-form peak F_ikmax stays below the linear mesh's F_k bounces off and never\n"
     "meshes: the paper's own rule (MODEL.md 6.4 rule 5). No constant is assumed that\n"
     "the paper does not give. Consecutive impacts are counted as bounces of one\n"
     "episode.\n",
     {{"impacts", "boundary"}, {"restitution", "1"}, {"damping_law", "paper"},
      {"contact_index", N_LINE}, {"impact_damping", "1"}, {"backside", "literal"},
      {"restitution_law", "fixed"}, SHARED}, "episode"},
    {"line", "round 1's default: compliant line contact, e 0.8, the paper's damping factor",
     "Boundary impacts follow the compliant contact law k d^n + lambda d^n d' with the\n"
     "line-contact exponent n = 10/9 on the dimensionless deformation (scale factor 1),\n"
     "the paper's hysteresis factor lambda (the restitution loss put into the recovery),\n"
     "e = 0.8 (not given in the paper), and the viscous mesh damping kept during the\n"
     "impact (c_v = 1), so that xi acts on the bounces. The back side meshes whenever\n"
     "it is reached. Consecutive impacts are counted as bounces of one episode.\n",
     {{"impacts", "boundary"}, {"restitution", "0.8"}, {"damping_law", "paper"},
      {"contact_index", N_LINE}, {"impact_damping", "1"}, {"backside", "dynamic"},
      {"restitution_law", "fixed"}, SHARED}, "episode"},
    {"literal", "line with the paper's literal back-side rule: F_ikmax < F_k, no back mesh",
     "As `line`, but a back-side entry whose closed-form impact peak F_ikmax stays\n"
     "below the peak F_k of linear meshing from the same speed bounces off and never\n"
     "meshes (MODEL.md 6.4 rule 5): the paper's reason why the impact system avoids\n"
     "back-side contact where the no-impact one enters it. With the contact-law scale\n"
     "factor 1 the rule fires for v- < 0.58 sqrt(k_k).\n",
     {{"impacts", "boundary"}, {"restitution", "0.8"}, {"damping_law", "paper"},
      {"contact_index", N_LINE}, {"impact_damping", "1"}, {"backside", "literal"},
      {"restitution_law", "fixed"}, SHARED}, "episode"},
    {"viscous", "restitution from the mesh damping per impact, Hu-Guo factor, paper's back rule",
     "Each episode's restitution is that of the linear mesh law's own spring-dashpot,\n"
     "e = exp(-pi zeta/sqrt(1 - zeta^2)), zeta = c_xi xi sqrt(h/k)/2 at the crossing\n"
     "(MODEL.md 6.4 rule 6), so xi sets the loss per bounce with no assumed e. The\n"
     "loss is then in lambda, which the Hu-Guo factor makes the integrated contact\n"
     "honour within 1 %, and the viscous term is off during impacts (c_v = 0) so as\n"
     "not to count it twice. Line contact n = 10/9; the paper's back-side rule.\n",
     {{"impacts", "boundary"}, {"restitution", "0.8"}, {"damping_law", "huguo"},
      {"contact_index", N_LINE}, {"impact_damping", "0"}, {"backside", "literal"},
      {"restitution_law", "viscous"}, SHARED}, "episode"},
    {"best161", "the best of the 161-combination search: e 0.95, Hu-Guo damping, n 3/2",
     "A nearly elastic impact (e = 0.95: hardened steel teeth meeting at low speed,\n"
     "where little energy goes into plastic work) whose restitution the contact ODE\n"
     "honours: the Hu-Guo factor keeps the damping in compression and recovery, and\n"
     "the realised e equals the nominal one within 1 % (MODEL.md 5.3), where the\n"
     "paper's factor loses more. The contact law stiffens with the Hertzian\n"
     "point-contact exponent n = 3/2 (a first touch at a point, as on crowned or\n"
     "slightly misaligned teeth) instead of the paper's 10/9, which the dimensional\n"
     "impact studies then also use. The viscous mesh damping stays on during impacts.\n"
     "Found by issue 9's search over the round-1 switches; not the default because\n"
     "n = 3/2 contradicts the paper's line-contact law (MODEL.md 6.6).\n",
     {{"impacts", "boundary"}, {"restitution", "0.95"}, {"damping_law", "huguo"},
      {"contact_index", "1.5"}, {"impact_damping", "1"}, {"backside", "dynamic"},
      {"restitution_law", "fixed"}, SHARED}, "episode"},
    {"noimpact", "the paper's system without impacts: piecewise-linear mesh, no contact law",
     "A flank that reaches the boundary meshes at once with the linear mesh stiffness\n"
     "and the viscous damping (MODEL.md 6.2): no restitution, no contact law, no\n"
     "impact episode, so nothing is counted as an impact. This is the model the paper\n"
     "compares against; every other switch is as in `elastic` (none is read).\n",
     {{"impacts", "off"}, {"restitution", "1"}, {"damping_law", "paper"},
      {"contact_index", N_LINE}, {"impact_damping", "1"}, {"backside", "literal"},
      {"restitution_law", "fixed"}, SHARED}, "entries"},
};
const size_t reading_count = sizeof reading_table / sizeof reading_table[0];

#undef N_LINE
#undef SHARED

int
reading_is_switch(const char *param)
{
    for (size_t i = 0; i < reading_nswitches; i++)
        if (strcmp(reading_switches[i], param) == 0)
            return 1;
    return 0;
}

/* ===================== Lookup ===================== */

static sd_names
reading_names(void)
{
    sd_names t = {reading_table, reading_count, sizeof reading_table[0],
                  offsetof(reading, name), "reading", "reading list"};
    return t;
}

const char *
reading_suggest(const char *name)
{
    sd_names t = reading_names();
    return sd_names_suggest(&t, name);
}

const reading *
reading_lookup(const char *name, sd_err *err)
{
    sd_names t = reading_names();
    long i = sd_names_lookup(&t, name, err);
    return i < 0 ? NULL : &reading_table[i];
}

/* ===================== Values ===================== */

/* The switch named by one entry, by exact name only (a prefix in the table
 * would change meaning when a parameter is added). */
static const param_desc *
set_desc(const reading *r, const reading_set *rs, sd_err *err)
{
    const param_desc *d = params_lookup(rs->param, NULL);
    if (d == NULL || strcmp(d->name, rs->param) != 0) {
        sd_err_set(err, SD_EINVAL, "reading %s: '%s' is not a parameter", r->name, rs->param);
        return NULL;
    }
    if (!reading_is_switch(d->name)) {
        sd_err_set(err, SD_EINVAL, "reading %s: '%s' is not a model switch", r->name, d->name);
        return NULL;
    }
    return d;
}

/* The parsed value of one entry. */
static int
set_value(const reading *r, const reading_set *rs, const param_desc **d, param_value *v,
          sd_err *err)
{
    sd_err e;
    if ((*d = set_desc(r, rs, err)) == NULL)
        return SD_EINVAL;
    if (params_parse(*d, rs->value, v, &e) != SD_OK)
        return sd_err_set(err, SD_EINVAL, "reading %s: %s", r->name, e.msg);
    return SD_OK;
}

/* Equal as stored values: the number of a value-or-word parameter counts
 * only when it holds a value (the rule of params_is_changed). */
static int
same_value(const param_desc *d, const param_value *a, const param_value *b)
{
    switch (d->type) {
    case SD_PT_INT:
    case SD_PT_REAL:
        return a->x == b->x;
    case SD_PT_ENUM:
        return a->mode == b->mode;
    default: {
        int nw = 0;
        while (d->words != NULL && d->words[nw] != NULL)
            nw++;
        return a->mode == b->mode && (a->mode < nw || a->x == b->x);
    }
    }
}

int
reading_apply(const reading *r, sd_params *p, sd_err *err)
{
    sd_params q = *p;
    int seen[64] = {0};
    if (reading_nswitches > sizeof seen / sizeof seen[0])
        return sd_err_set(err, SD_EINVAL, "too many switches");
    for (int k = 0; k < READING_MAX_SET && r->set[k].param != NULL; k++) {
        const param_desc *d;
        param_value v;
        int rc = set_value(r, &r->set[k], &d, &v, err);
        if (rc != SD_OK)
            return rc;
        for (size_t i = 0; i < reading_nswitches; i++)
            if (strcmp(reading_switches[i], d->name) == 0 && seen[i]++ > 0)
                return sd_err_set(err, SD_EINVAL, "reading %s sets %s twice", r->name,
                                  d->name);
        params_store(&q, d, &v);
    }
    for (size_t i = 0; i < reading_nswitches; i++)
        if (!seen[i])
            return sd_err_set(err, SD_EINVAL, "reading %s does not set %s", r->name,
                              reading_switches[i]);
    *p = q;
    return SD_OK;
}

/* ===================== Matching ===================== */

int
reading_diffs(const reading *r, const sd_params *p, const char *skip, reading_diff *out,
              int max, sd_err *err)
{
    int n = 0;
    for (int k = 0; k < READING_MAX_SET && r->set[k].param != NULL; k++) {
        const param_desc *d;
        param_value want, have;
        if (set_value(r, &r->set[k], &d, &want, err) != SD_OK)
            return -1;
        if (skip != NULL && strcmp(skip, d->name) == 0)
            continue;
        params_load(p, d, &have);
        if (same_value(d, &have, &want))
            continue;
        if (n < max && out != NULL) {
            out[n].d = d;
            out[n].have = have;
            out[n].want = want;
        }
        n++;
    }
    return n;
}

const reading *
reading_nearest(const sd_params *p, const char *skip, int *ndiff)
{
    const reading *best = NULL;
    int bestn = 1 << 30;
    for (size_t i = 0; i < reading_count; i++) {
        int n = reading_diffs(&reading_table[i], p, skip, NULL, 0, NULL);
        if (n >= 0 && n < bestn) {
            bestn = n;
            best = &reading_table[i];
        }
    }
    if (ndiff != NULL)
        *ndiff = best != NULL ? bestn : -1;
    return best;
}

const reading *
reading_match_skip(const sd_params *p, const char *skip)
{
    int n;
    const reading *r = reading_nearest(p, skip, &n);
    return n == 0 ? r : NULL;
}

const reading *
reading_match(const sd_params *p)
{
    return reading_match_skip(p, NULL);
}

/* ===================== Text ===================== */

void
reading_describe(const sd_params *p, char *buf, size_t n)
{
    int nd;
    const reading *r = reading_nearest(p, NULL, &nd);
    if (n == 0)
        return;
    if (r == NULL) {
        snprintf(buf, n, "custom");
        return;
    }
    if (nd == 0) {
        snprintf(buf, n, "%s", r->name);
        return;
    }
    reading_diff dv[READING_MAX_SET];
    int m = reading_diffs(r, p, NULL, dv, READING_MAX_SET, NULL);
    size_t len = (size_t)snprintf(buf, n, "custom, nearest %s, differs in:", r->name);
    for (int i = 0; i < m && i < READING_MAX_SET && len < n; i++) {
        char have[48], want[48];
        params_format_value(dv[i].d, &dv[i].have, have, sizeof have);
        params_format_value(dv[i].d, &dv[i].want, want, sizeof want);
        len += (size_t)snprintf(buf + len, n - len, "%s %s %s (%s: %s)", i ? "," : "",
                                dv[i].d->name, have, r->name, want);
    }
}

void
reading_label(const sd_params *p, const char *swept, char *buf, size_t n)
{
    int nd;
    const reading *r = reading_nearest(p, swept, &nd);
    if (n == 0)
        return;
    if (r == NULL)
        snprintf(buf, n, "custom");
    else if (nd == 0)
        snprintf(buf, n, "%s", r->name);
    else
        snprintf(buf, n, "custom (nearest %s)", r->name);
    if (swept != NULL && reading_is_switch(swept)) {
        size_t len = strlen(buf);
        if (len < n)
            snprintf(buf + len, n - len, ", %s swept", swept);
    }
}
