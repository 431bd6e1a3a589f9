/* format.c - shared text output (see format.h). */
#include <config.h>
#include "format.h"

#include <string.h>
#include <strings.h>

const char *const fmt_groups[] = {
    "gear", "operating", "lubricant", "model", "study", "numerics", "display", NULL
};

int
fmt_is_group(const char *name)
{
    for (int i = 0; fmt_groups[i] != NULL; i++)
        if (strcmp(fmt_groups[i], name) == 0)
            return 1;
    return 0;
}

int
fmt_resolve(const char *w, const char *const *words, const char **word,
            const param_desc **pd, char *msg, size_t n)
{
    size_t len = strlen(w);
    *word = NULL;
    *pd = NULL;
    for (int i = 0; words[i] != NULL; i++)
        if (strcmp(words[i], w) == 0) {
            *word = words[i];
            return 1;
        }
    for (size_t i = 0; i < params_count; i++)
        if (strcmp(params_table[i].name, w) == 0) {
            *pd = &params_table[i];
            return 2;
        }
    char cands[400] = "";
    int nhits = 0;
    const char *hit_word = NULL;
    const param_desc *hit_pd = NULL;
    for (int i = 0; len > 0 && words[i] != NULL; i++)
        if (strncmp(words[i], w, len) == 0) {
            hit_word = words[i];
            strncat(cands, nhits++ ? ", " : "", sizeof cands - strlen(cands) - 1);
            strncat(cands, words[i], sizeof cands - strlen(cands) - 1);
        }
    for (size_t i = 0; len > 0 && i < params_count; i++) {
        const char *name = params_table[i].name;
        if (strncmp(name, w, len) == 0 || strcasecmp(name, w) == 0) {
            hit_pd = &params_table[i];
            strncat(cands, nhits++ ? ", " : "", sizeof cands - strlen(cands) - 1);
            strncat(cands, name, sizeof cands - strlen(cands) - 1);
        }
    }
    if (nhits == 1) {
        *word = hit_word;
        *pd = hit_pd;
        return hit_word != NULL ? 1 : 2;
    }
    if (nhits > 1) {
        snprintf(msg, n, "ambiguous '%s', could be: %s", w, cands);
        return 0;
    }
    /* Unknown: the nearest of the words and the names together, and the
     * words there are (the names are many: `show` lists them). */
    const char *best = NULL;
    int limit = len / 3 + 1 < 63 ? (int)(len / 3 + 1) : 63, bestd = limit + 1;
    for (int i = 0; len > 0 && words[i] != NULL; i++) {
        int d = sd_edit_distance_max(w, words[i], limit);
        if (d < bestd) {
            bestd = d;
            best = words[i];
        }
    }
    const char *pbest = len > 0 ? params_suggest(w) : NULL;
    if (pbest != NULL && (best == NULL || sd_edit_distance(w, pbest) < bestd))
        best = pbest;
    char list[400] = "";
    for (int i = 0; words[i] != NULL; i++) {
        size_t at = strlen(list);
        snprintf(list + at, sizeof list - at, "%s%s", i ? ", " : "", words[i]);
    }
    char hint[100] = "";
    if (best != NULL)
        snprintf(hint, sizeof hint, "; did you mean '%s'?", best);
    snprintf(msg, n, "%s '%s'%s (words: %s; or a parameter name, as `show` lists)",
             len == 0 ? "empty word" : "unknown word or parameter", w, hint, list);
    return 0;
}

void
fmt_param_header(FILE *out)
{
    fprintf(out, "  %-15s %-12s %-8s %-12s %s\n", "name", "value", "unit", "default",
            "meaning");
}

void
fmt_param_row(FILE *out, const sd_params *p, const param_desc *d)
{
    char val[48], def[48];
    params_format(p, d, val, sizeof val);
    params_format_default(d, def, sizeof def);
    fprintf(out, "%c %-15s %-12s %-8s %-12s %s\n", params_is_changed(p, d) ? '*' : ' ',
            d->name, val, d->unit, def, d->help);
}
