/* cmd.c - the words of a command line: the tokenizer, looking a name up
 * in a command table, the replay record and the argument helpers (see
 * cmd.h).  The bottom of the command files: the declarations are parsed,
 * shown and completed by cmdopt.c, lines are run by dispatch.c, the
 * table is commands.c, and this file uses none of them. */
#include <config.h>
#include "cmd.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "session.h"
#include "util.h"
#include "core/params.h"

/* ===================== Lookup ===================== */

const char *
cmd_nearest_name(const struct cmd_entry *const *tab, const char *name)
{
    /* Nearest name by edit distance, when it is close (at most a third of
     * the word, plus one: the distance is only computed that far). */
    size_t len = strlen(name);
    const char *best = NULL;
    int bestd = 1 << 30;
    int limit = len / 3 + 1 < 63 ? (int)(len / 3 + 1) : 63;
    for (int i = 0; tab[i] != NULL; i++) {
        int d = sd_edit_distance_max(name, tab[i]->name, limit);
        if (d < bestd) {
            bestd = d;
            best = tab[i]->name;
        }
    }
    return best != NULL && bestd <= limit ? best : NULL;
}

const struct cmd_entry *
cmd_find(const struct cmd_entry *const *tab, const char *name, char *cause, size_t causelen)
{
    size_t len = strlen(name);
    const struct cmd_entry *hit = NULL;
    int nhits = 0;
    char cands[400] = "";

    for (int i = 0; tab[i] != NULL; i++)
        if (strcmp(tab[i]->name, name) == 0)
            return tab[i];
    for (int i = 0; tab[i] != NULL; i++)
        if (tab[i]->alias != NULL && strcmp(tab[i]->alias, name) == 0)
            return tab[i];
    for (int i = 0; len > 0 && tab[i] != NULL; i++)
        if (strncmp(tab[i]->name, name, len) == 0) {
            hit = tab[i];
            if (nhits++ > 0)
                strncat(cands, ", ", sizeof cands - strlen(cands) - 1);
            strncat(cands, tab[i]->name, sizeof cands - strlen(cands) - 1);
        }
    if (nhits == 1)
        return hit;
    if (nhits > 1) {
        if (cause != NULL)
            snprintf(cause, causelen, "ambiguous command '%s', could be: %s", name, cands);
        return NULL;
    }
    const char *best = cmd_nearest_name(tab, name);
    if (cause != NULL && best != NULL)
        snprintf(cause, causelen, "unknown command '%s'; did you mean '%s'?", name, best);
    else if (cause != NULL)
        snprintf(cause, causelen, "unknown command '%s' (type 'help' for a list)", name);
    return NULL;
}

/* ===================== Tokenizer ===================== */

static char redirect_text[] = ">";
char *const cmd_redirect_word = redirect_text;

int
cmd_tokenize(const char *line, char ***argvp)
{
    size_t cap = 8, n = 0, len = strlen(line);
    char **argv = xmalloc(cap * sizeof *argv);
    char *word = xmalloc(len + 2);
    const char *c = line;

    for (;;) {
        while (*c == ' ' || *c == '\t' || *c == '\r' || *c == '\n')
            c++;
        if (*c == '\0' || *c == '#')
            break;
        size_t w = 0;
        int quoted = 0, gt = *c == '>';   /* an unquoted '>' starts it: `CMD >FILE` */
        if (*c == ';') {
            word[w++] = ';';
            c++;
        } else {
            while (*c != '\0') {
                if (*c == '"') {
                    quoted = 1;
                    c++;
                    while (*c != '\0' && *c != '"') {
                        if (*c == '\\' && (c[1] == '"' || c[1] == '\\'))
                            c++;
                        word[w++] = *c++;
                    }
                    if (*c != '"') {
                        free(word);
                        cmd_free_words((int)n, argv);
                        *argvp = NULL;
                        return -1;
                    }
                    c++;
                    continue;
                }
                if (*c == ' ' || *c == '\t' || *c == ';' || *c == '#' || *c == '\r'
                    || *c == '\n')
                    break;
                word[w++] = *c++;
            }
        }
        word[w] = '\0';
        if (n + 3 > cap) {
            cap *= 2;
            argv = xrealloc(argv, cap * sizeof *argv);
        }
        /* A quoted ";" is a word, not a separator: mark separators apart;
         * an unquoted ">" is the redirection of `CMD > FILE`. */
        if (!quoted && strcmp(word, ";") == 0)
            argv[n++] = NULL;
        else if (!quoted && strcmp(word, ">") == 0)
            argv[n++] = cmd_redirect_word;
        else if (gt && w > 1) {
            argv[n++] = cmd_redirect_word;        /* ">FILE": the file is the rest */
            argv[n++] = xstrdup(word + 1);
        } else
            argv[n++] = xstrdup(word);
    }
    free(word);
    argv[n] = NULL;
    *argvp = argv;
    return (int)n;
}

void
cmd_free_words(int argc, char **argv)
{
    if (argv == NULL)
        return;
    for (int i = 0; i < argc; i++)
        if (argv[i] != cmd_redirect_word)
            free(argv[i]);
    free(argv);
}

/* ===================== Replay ===================== */

void
cmd_replay(struct session *s, const struct cmd_args *a)
{
    /* The arguments as given, then every option given, by its declared
     * name, with its value (an OPT_WORD's whole word), in the declared
     * order: a prefix or a repeated option typed today replays the same. */
    char **keep = xcalloc((size_t)a->argc + 2 * CMD_MAX_OPTS + 1, sizeof *keep);
    int nkeep = 0;
    for (int i = 0; i < a->argc; i++)
        keep[nkeep++] = a->argv[i];
    for (int k = 0; a->opts != NULL && a->opts[k].name != NULL && k < CMD_MAX_OPTS; k++) {
        if (a->val[k] == NULL || a->opts[k].kind == OPT_FILE)
            continue;
        keep[nkeep++] = (char *)a->opts[k].name;
        if (a->opts[k].kind != OPT_FLAG)
            keep[nkeep++] = (char *)a->val[k];
    }
    sess_replay_add(s, nkeep, keep);
    free(keep);
}

/* ===================== Argument helpers ===================== */

int
cmd_arg_double(struct session *s, const char *text, const char *what, double *v)
{
    double x;
    if (params_parse_decimal(text, &x) != 0) {
        sess_error(s, "%s must be a decimal number, got '%s'", what, text);
        return -1;
    }
    *v = x;
    return 0;
}

int
cmd_arg_param(struct session *s, const char *who, const char *name, const char *text, double *v)
{
    sd_err e;
    param_value pv;
    const param_desc *d = params_lookup(name, &e);
    if (d == NULL || params_parse(d, text, &pv, &e) != SD_OK) {
        sess_error(s, "%s: %s", who, e.msg);
        return -1;
    }
    *v = pv.x;
    return 0;
}

int
cmd_arg_int(struct session *s, const char *text, const char *what, long lo, long hi, long *v)
{
    char *end;
    errno = 0;
    long x = strtol(text, &end, 10);
    if (end == text || *end != '\0' || errno == ERANGE || x < lo || x > hi) {
        sess_error(s, "%s must be an integer in [%ld, %ld], got '%s'", what, lo, hi, text);
        return -1;
    }
    *v = x;
    return 0;
}
