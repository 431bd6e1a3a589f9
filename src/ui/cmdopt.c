/* cmdopt.c - the command declarations at work: parsing a line against an
 * entry's options and forms, the usage line and the option list of `help`,
 * and completion (see cmd.h). */
#include <config.h>
#include "cmd.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include "session.h"
#include "util.h"
#include "core/params.h"
#include "core/reading.h"

/* ===================== Declarations ===================== */

/* Does word w name one of the '|'-separated alternatives of list? */
static int
in_alts(const char *list, const char *w)
{
    size_t len = strlen(w);
    for (const char *c = list; *c;) {
        const char *bar = strchr(c, '|');
        size_t n = bar != NULL ? (size_t)(bar - c) : strlen(c);
        if (n == len && strncmp(c, w, n) == 0)
            return 1;
        c += n + (bar != NULL);
    }
    return 0;
}

/* The whole word of the alternatives of list that w is, or is a unique
 * prefix of, into buf; 0, or -1 when none or several. */
static int
word_of(const char *list, const char *w, char *buf, size_t bufn)
{
    size_t len = strlen(w);
    int hits = 0;
    if (len == 0)
        return -1;
    if (in_alts(list, w)) {
        snprintf(buf, bufn, "%s", w);
        return 0;
    }
    for (const char *c = list; *c;) {
        const char *bar = strchr(c, '|');
        size_t n = bar != NULL ? (size_t)(bar - c) : strlen(c);
        if (n >= len && strncmp(c, w, len) == 0 && hits++ == 0)
            snprintf(buf, bufn, "%.*s", (int)n, c);
        c += n + (bar != NULL);
    }
    return hits == 1 ? 0 : -1;
}

/* "a, b or c" from "a|b|c". */
static void
alts_words(const char *list, char *buf, size_t n)
{
    size_t len = 0, count = 1, k = 0;
    for (const char *c = list; *c; c++)
        count += *c == '|';
    buf[0] = '\0';
    for (const char *c = list; *c && len < n;) {
        const char *bar = strchr(c, '|');
        size_t w = bar != NULL ? (size_t)(bar - c) : strlen(c);
        k++;
        len += (size_t)snprintf(buf + len, n - len, "%s%.*s",
                                k == 1 ? "" : k == count ? " or " : ", ", (int)w, c);
        c += w + (bar != NULL);
    }
}

/* Does the space-separated list hold word w? */
static int
in_words(const char *list, const char *w)
{
    size_t len = strlen(w);
    for (const char *p = list; p != NULL && *p;) {
        p += strspn(p, " ");
        size_t n = strcspn(p, " ");
        if (n > 0 && n == len && strncmp(p, w, n) == 0)
            return 1;
        p += n;
    }
    return 0;
}

const struct cmd_entry *
cmd_result_entry(const struct cmd_entry *const *tab, const char *name)
{
    for (int i = 0; tab[i] != NULL; i++)
        if (tab[i]->results != NULL && in_words(tab[i]->results, name))
            return tab[i];
    return NULL;
}

static int
cmp_str(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

#define MAX_RESULTS 64        /* result names of all entries */

/* The names `plot` draws (its entry's words), which export takes too;
 * read from the table so that this file names no command. */
static const char *const *
plot_words(const struct cmd_entry *const *tab)
{
    static const char *const none[] = {NULL};
    const struct cmd_entry *e = cmd_find(tab, "plot", NULL, 0);
    return e != NULL && e->words != NULL ? e->words : none;
}

/* Every name export takes, sorted, into words (sorted[] points into words
 * or at plot's names); their count. */
static int
result_names(const struct cmd_entry *const *tab, char words[][32], const char **sorted)
{
    int nw = 0;
    for (int i = 0; tab[i] != NULL; i++)
        for (const char *p = tab[i]->results; p != NULL && *p;) {
            p += strspn(p, " ");
            size_t len = strcspn(p, " ");
            if (len > 0 && nw < MAX_RESULTS) {
                snprintf(words[nw], sizeof words[nw], "%.*s", (int)len, p);
                sorted[nw] = words[nw];
                nw++;
            }
            p += len;
        }
    /* plot's names too ("phase": the trajectory), each once. */
    const char *const *pw = plot_words(tab);
    for (int i = 0; pw[i] != NULL && nw < MAX_RESULTS; i++) {
        int seen = 0;
        for (int k = 0; k < nw; k++)
            seen |= strcmp(sorted[k], pw[i]) == 0;
        if (!seen)
            sorted[nw++] = pw[i];
    }
    qsort(sorted, (size_t)nw, sizeof sorted[0], cmp_str);
    return nw;
}

void
cmd_results_text(const struct cmd_entry *const *tab, char *buf, size_t n)
{
    char words[MAX_RESULTS][32];
    const char *sorted[MAX_RESULTS];
    int nw = result_names(tab, words, sorted);
    size_t at = 0;
    buf[0] = '\0';
    for (int k = 0; k < nw && at < n; k++)
        at += (size_t)snprintf(buf + at, n - at, "%s%s",
                               k == 0 ? "" : k == nw - 1 ? " or " : ", ", sorted[k]);
}

int
cmd_result_nearest(const struct cmd_entry *const *tab, const char *w, char *buf, size_t n)
{
    char words[MAX_RESULTS][32];
    const char *sorted[MAX_RESULTS];
    int nw = result_names(tab, words, sorted);
    size_t len = strlen(w);
    int limit = len / 3 + 1 < 63 ? (int)(len / 3 + 1) : 63, bestd = limit + 1;
    for (int k = 0; len > 0 && k < nw; k++) {
        int d = sd_edit_distance_max(w, sorted[k], limit);
        if (d < bestd) {
            bestd = d;
            snprintf(buf, n, "%s", sorted[k]);
        }
    }
    return bestd <= limit ? 0 : -1;
}

const struct cmd_opt *
cmd_find_opt(const struct cmd_opt *opts, const char *name, int *index)
{
    for (int i = 0; opts != NULL && opts[i].name != NULL; i++)
        if (strcmp(opts[i].name, name) == 0) {
            *index = i;
            return &opts[i];
        }
    return NULL;
}

/* The nearest of the '|'-separated words of list to w (at most a third of
 * w in edits, and at least one, as for command names), into buf; 0, or -1
 * when none is that close. */
int
cmd_nearest(const char *list, const char *w, char *buf, size_t bufn)
{
    /* Options are compared without their dashes: "--rows" is not near
     * "--font" for sharing "--". */
    const char *bare = w + strspn(w, "-");
    size_t len = strlen(bare);
    int limit = len / 3 + 1 < 63 ? (int)(len / 3 + 1) : 63, bestd = limit + 1;
    if (len == 0)
        return -1;
    for (const char *c = list; *c;) {
        const char *bar = strchr(c, '|');
        size_t n = bar != NULL ? (size_t)(bar - c) : strlen(c);
        char one[64];
        snprintf(one, sizeof one, "%.*s", (int)n, c);
        int d = sd_edit_distance_max(bare, one + strspn(one, "-"), limit);
        /* Not when every letter would change: 'y' is not near 'x'. */
        if (d < bestd && d < (int)len) {
            bestd = d;
            snprintf(buf, bufn, "%s", one);
        }
        c += n + (bar != NULL);
    }
    if (bestd <= limit)
        return 0;
    /* No word within the edits: the one word w matches but for case
     * ("timer ON"), or the one it begins ("spectrum fo": force). */
    int ncase = 0, npre = 0;
    char bycase[64] = "", bypre[64] = "";
    for (const char *c = list; *c;) {
        const char *bar = strchr(c, '|');
        size_t n = bar != NULL ? (size_t)(bar - c) : strlen(c);
        char one[64];
        snprintf(one, sizeof one, "%.*s", (int)n, c);
        const char *ob = one + strspn(one, "-");
        if (strcasecmp(ob, bare) == 0 && ncase++ == 0)
            snprintf(bycase, sizeof bycase, "%s", one);
        if (strlen(ob) > len && strncmp(ob, bare, len) == 0 && npre++ == 0)
            snprintf(bypre, sizeof bypre, "%s", one);
        c += n + (bar != NULL);
    }
    if (ncase == 1 || npre == 1) {
        snprintf(buf, bufn, "%s", ncase == 1 ? bycase : bypre);
        return 0;
    }
    return -1;
}

/* Append word to the '|'-separated list buf unless it is there. */
static void
alts_add(char *buf, size_t n, const char *word)
{
    if (in_alts(buf, word))
        return;
    size_t len = strlen(buf);
    snprintf(buf + len, n - len, "%s%s", len > 0 ? "|" : "", word);
}

/* The options a word of form sub may be, '|' apart: its own, or for an
 * unnamed form those of every unnamed form of e. */
static void
form_opts(const struct cmd_entry *e, const struct cmd_sub *sub, char *buf, size_t n)
{
    buf[0] = '\0';
    if (sub == NULL || sub->name[0] != '\0') {
        const struct cmd_opt *opts = sub != NULL ? sub->opts : e->opts;
        for (int i = 0; opts != NULL && opts[i].name != NULL; i++)
            alts_add(buf, n, opts[i].name);
        return;
    }
    for (const struct cmd_sub *f = e->subs; f->name != NULL; f++)
        for (int i = 0; f->name[0] == '\0' && f->opts != NULL && f->opts[i].name != NULL; i++)
            alts_add(buf, n, f->opts[i].name);
}

/* The option named name of the form sub (as form_opts gathers them), or NULL. */
static const struct cmd_opt *
form_opt(const struct cmd_entry *e, const struct cmd_sub *sub, const char *name)
{
    int i;
    if (sub == NULL || sub->name[0] != '\0')
        return cmd_find_opt(sub != NULL ? sub->opts : e->opts, name, &i);
    for (const struct cmd_sub *f = e->subs; f->name != NULL; f++) {
        const struct cmd_opt *o = f->name[0] == '\0' ? cmd_find_opt(f->opts, name, &i) : NULL;
        if (o != NULL)
            return o;
    }
    return NULL;
}

/* Append to buf (of n, len used) with printf. */
#define APPEND(...) \
    do { \
        if (len < n) \
            len += (size_t)snprintf(buf + len, n - len, __VA_ARGS__); \
    } while (0)

/* " [--a] [--b|--c] [--rows N]" of opts, appended. */
static size_t
opts_usage(const struct cmd_opt *opts, char *buf, size_t n, size_t len)
{
    for (int i = 0; opts != NULL && opts[i].name != NULL; i++) {
        const struct cmd_opt *o = &opts[i];
        int joined = i > 0 && o->group > 0 && o->group == opts[i - 1].group;
        int more = o->group > 0 && opts[i + 1].name != NULL && opts[i + 1].group == o->group;
        if (joined) {
            if (len > 0 && len <= n)
                len--;        /* over the "]" */
            APPEND("|%s", o->name);
        } else
            APPEND(" [%s", o->name);
        if (o->kind != OPT_FLAG)
            APPEND(" %s", o->arg);
        APPEND("]");
        (void)more;
    }
    return len;
}

static size_t
form_usage(const struct cmd_sub *f, char *buf, size_t n, size_t len)
{
    size_t at = len;
    if (len < n)
        buf[len] = '\0';     /* a bare form (no name, arguments, options) writes nothing */
    if (f->name[0])
        APPEND("%s", f->name);
    if (f->args[0])
        APPEND("%s%s", len > at ? " " : "", f->args);
    len = opts_usage(f->opts, buf, n, len);
    /* No leading blank when the form has no name nor arguments. */
    if (len > at && len <= n && buf[at] == ' ') {
        memmove(buf + at, buf + at + 1, len - at);
        len--;
    }
    return len;
}

void
cmd_usage_text(const struct cmd_entry *e, const struct cmd_sub *sub, char *buf, size_t n)
{
    size_t len = 0;
    buf[0] = '\0';
    APPEND("%s", e->name);
    if (e->subs == NULL) {
        if (e->args != NULL && e->args[0])
            APPEND(" %s", e->args);
        opts_usage(e->opts, buf, n, len);
        return;
    }
    int first = 1;
    int unnamed = sub != NULL && sub->name[0] == '\0';
    for (const struct cmd_sub *f = e->subs; f->name != NULL; f++) {
        /* An unnamed form stands for all of them (`sweep`, `sweep PARAM ...`). */
        if (sub != NULL && f != sub && !(unnamed && f->name[0] == '\0'))
            continue;
        char one[600];
        size_t l1 = form_usage(f, one, sizeof one, 0);
        if (l1 == 0)
            continue;         /* the bare form (`sweep`) adds nothing */
        APPEND("%s%s", first ? " " : " | ", one);
        first = 0;
    }
}

enum cmd_retval
cmd_usage(struct session *s, const struct cmd_entry *e, const struct cmd_sub *sub)
{
    char u[1200];
    cmd_usage_text(e, sub, u, sizeof u);
    sess_error(s, "%s: wrong arguments (usage: %s)", e->name, u);
    return CMD_ERROR;
}

/* "  --rows N              grid rows per mesh period" lines. */
static void
help_opts(FILE *f, const struct cmd_opt *opts, const char *indent)
{
    for (int i = 0; opts != NULL && opts[i].name != NULL; i++) {
        const struct cmd_opt *o = &opts[i];
        char head[160];
        snprintf(head, sizeof head, "%s%s%s", o->name, o->kind != OPT_FLAG ? " " : "",
                 o->kind != OPT_FLAG ? o->arg : "");
        if (strlen(head) > 20)
            fprintf(f, "%s%s\n%s%-20s %s\n", indent, head, indent, "", o->help);
        else
            fprintf(f, "%s%-20s %s\n", indent, head, o->help);
    }
}

void
cmd_help_options(FILE *f, const struct cmd_entry *e)
{
    if (e->subs == NULL) {
        if (e->opts != NULL && e->opts[0].name != NULL) {
            fprintf(f, "  options:\n");
            help_opts(f, e->opts, "    ");
        }
        return;
    }
    fprintf(f, "  forms:\n");
    for (const struct cmd_sub *s = e->subs; s->name != NULL; s++) {
        char u[600];
        size_t len = form_usage(s, u, sizeof u, 0);
        fprintf(f, "    %s%s%s%s\n", e->name, len > 0 ? " " : "", u,
                s->flags & CMD_WRITES ? "  (writes a file)" : "");
        fprintf(f, "        %s\n", s->help);
        help_opts(f, s->opts, "        ");
    }
}

#undef APPEND

/* ===================== Parsing ===================== */

const char *
cmd_opt(const struct cmd_args *a, const char *name)
{
    int i;
    if (cmd_find_opt(a->opts, name, &i) == NULL)
        return NULL;
    return a->val[i];
}

int
cmd_flag(const struct cmd_args *a, const char *name)
{
    return cmd_opt(a, name) != NULL;
}

long
cmd_opt_long(const struct cmd_args *a, const char *name, long dflt)
{
    const char *v = cmd_opt(a, name);
    return v != NULL ? strtol(v, NULL, 10) : dflt;
}

void
cmd_args_free(struct cmd_args *a)
{
    free(a->argv);
    a->argv = NULL;
    for (int i = 0; i < CMD_MAX_OPTS; i++) {
        free(a->held[i]);
        a->held[i] = NULL;
    }
}

/* Does word w look like an option (of opts, or any "--word")? */
static int
is_option(const struct cmd_entry *e, const struct cmd_opt *opts, const char *w)
{
    int i;
    if (cmd_find_opt(opts, w, &i) != NULL)
        return 1;
    return w[0] == '-' && w[1] == '-' && w[2] != '\0' && !(e->flags & CMD_FREE_WORDS);
}

/* "sweep load" for a named form, else the command's name, into buf. */
static const char *
form_title(const struct cmd_entry *e, const struct cmd_sub *sub, char *buf, size_t n)
{
    if (sub != NULL && sub->name[0] != '\0' && strchr(sub->name, '|') == NULL)
        snprintf(buf, n, "%s %s", e->name, sub->name);
    else
        snprintf(buf, n, "%s", e->name);
    return buf;
}

/* An option the form does not have: the word, the nearest option and
 * the options there are. */
static void
opt_unknown(const struct cmd_entry *e, const struct cmd_sub *sub, const char *w, char *cause,
            size_t n)
{
    char all[600], near[64], list[700], u[1200];
    form_opts(e, sub, all, sizeof all);
    alts_words(all, list, sizeof list);
    cmd_usage_text(e, sub, u, sizeof u);
    char title[64], hint[100] = "";
    form_title(e, sub, title, sizeof title);
    if (all[0] == '\0') {
        snprintf(cause, n, "%s: unknown option '%s': it takes no options (usage: %s)", title, w,
                 u);
        return;
    }
    /* "--start=fixed": an option of the form written with '=' (edit
     * distance found '--lyap' for '--lyap=1' but nothing for a longer
     * value); its value, if it takes one, is the next word. */
    const char *eq = strchr(w, '=');
    char name[64];
    if (eq != NULL && eq > w && (size_t)(eq - w) < sizeof name) {
        snprintf(name, sizeof name, "%.*s", (int)(eq - w), w);
        const struct cmd_opt *o = form_opt(e, sub, name);
        if (o != NULL && o->kind == OPT_FLAG) {
            snprintf(cause, n, "%s: unknown option '%s': %s takes no value", title, w, name);
            return;
        }
        if (o != NULL) {
            snprintf(cause, n, "%s: unknown option '%s'; did you mean '%s %s'? (an option's "
                     "value is the next word)", title, w, name, eq + 1);
            return;
        }
    }
    if (cmd_nearest(all, w, near, sizeof near) == 0)
        snprintf(hint, sizeof hint, "; did you mean '%s'?", near);
    snprintf(cause, n, "%s: unknown option '%s'%s (options: %s)", title, w, hint, list);
}

/* 1 when option o (k in opts) excludes one already given: `stiffness
 * --both --coupled` asks for two things at once. */
static int
opt_excluded(const struct cmd_entry *e, const struct cmd_opt *opts, const struct cmd_args *a,
             const struct cmd_opt *o, int k, char *cause, size_t n)
{
    if (o->group <= 0)
        return 0;
    for (int j = 0; opts[j].name != NULL; j++)
        if (j != k && opts[j].group == o->group && a->val[j] != NULL) {
            if (cause != NULL)
                snprintf(cause, n, "%s: %s and %s exclude each other: give one", e->name,
                         opts[j].name, o->name);
            return 1;
        }
    return 0;
}

/* An option at the end of the line without its value. */
static void
opt_missing_value(const struct cmd_entry *e, const struct cmd_sub *sub, const struct cmd_opt *o,
                  char *cause, size_t n)
{
    char what[200], title[64];
    switch (o->kind) {
    case OPT_INT: snprintf(what, sizeof what, "an integer"); break;
    case OPT_NUMBER: snprintf(what, sizeof what, "a number"); break;
    case OPT_FILE: snprintf(what, sizeof what, "a file name"); break;
    case OPT_WORD: alts_words(o->arg, what, sizeof what); break;
    case OPT_LIST: snprintf(what, sizeof what, "a comma-separated list"); break;
    default: snprintf(what, sizeof what, "%s", o->arg); break;
    }
    /* The form's name ("sweep transitions: --refine needs ..."). */
    snprintf(cause, n, "%s: %s needs %s", form_title(e, sub, title, sizeof title), o->name, what);
}

/* Option o's value v checked for its kind: an integer in range, a
 * decimal number, a list without empty items, one of the words (*out then
 * the whole word, held in a); -1 with the reason in cause (NULL: none
 * wanted). */
static int
opt_value(const struct cmd_entry *e, const struct cmd_opt *o, const char *v, struct cmd_args *a,
          int k, const char **out, char *cause, size_t n)
{
    if (o->kind == OPT_INT) {
        char *end;
        errno = 0;
        long x = strtol(v, &end, 10);
        if (end == v || *end != '\0' || errno == ERANGE || x < o->lo || x > o->hi) {
            if (cause != NULL)
                snprintf(cause, n, "%s: %s must be an integer in [%ld, %ld], got '%s'", e->name,
                         o->name, o->lo, o->hi, v);
            return -1;
        }
        return 0;
    }
    if (o->kind == OPT_NUMBER) {
        double x;
        if (params_parse_decimal(v, &x) != 0) {
            if (cause != NULL)
                snprintf(cause, n, "%s: %s must be a decimal number, got '%s'", e->name,
                         o->name, v);
            return -1;
        }
        return 0;
    }
    if (o->kind == OPT_LIST) {
        /* "1,,2", ",1" and "1," hold an empty item: not a list of values. */
        size_t len = strlen(v);
        if (len == 0 || v[0] == ',' || v[len - 1] == ',' || strstr(v, ",,") != NULL) {
            if (cause != NULL)
                snprintf(cause, n, "%s: %s has an empty item in '%s' (a comma-separated list "
                         "of values)", e->name, o->name, v);
            return -1;
        }
        return 0;
    }
    if (o->kind == OPT_WORD) {
        char whole[64];
        if (word_of(o->arg, v, whole, sizeof whole) != 0) {
            if (cause != NULL) {
                char what[200], near[64], hint[100] = "";
                alts_words(o->arg, what, sizeof what);
                if (cmd_nearest(o->arg, v, near, sizeof near) == 0)
                    snprintf(hint, sizeof hint, "; did you mean '%s'?", near);
                snprintf(cause, n, "%s: %s must be %s, got '%s'%s", e->name, o->name, what, v,
                         hint);
            }
            return -1;
        }
        free(a->held[k]);
        a->held[k] = xstrdup(whole);
        *out = a->held[k];
    }
    return 0;
}

/* The form's argument count (options and the form's name left out):
 * which word is one too many, or that one is missing. */
static int
form_count(const struct cmd_entry *e, const struct cmd_sub *sub, const struct cmd_args *a,
           int named, char *cause, size_t n)
{
    int lo = sub != NULL ? sub->min_args : e->min_args;
    int hi = sub != NULL ? sub->max_args : e->max_args;
    int nargs = a->argc - 1 - named;
    if (nargs >= lo && (hi < 0 || nargs <= hi))
        return 0;
    if (cause != NULL) {
        char title[64], u[1200];
        form_title(e, sub, title, sizeof title);
        cmd_usage_text(e, sub, u, sizeof u);
        if (nargs < lo)
            snprintf(cause, n, "%s: missing argument%s (usage: %s)", title,
                     lo - nargs > 1 ? "s" : "", u);
        else
            snprintf(cause, n, "%s: unexpected argument '%s' (usage: %s)", title,
                     a->argv[1 + named + hi], u);
    }
    return -1;
}

/* Parse against one form (opts, argument counts). */
static int
parse_form(const struct cmd_entry *e, const struct cmd_sub *sub, int argc, char **argv,
           struct cmd_args *a, char *cause, size_t n)
{
    const struct cmd_opt *opts = sub != NULL ? sub->opts : e->opts;
    int named = sub != NULL && sub->name[0] != '\0';
    memset(a, 0, sizeof *a);
    a->entry = e;
    a->sub = sub;
    a->opts = opts;
    a->argv = xcalloc((size_t)argc + 1, sizeof *a->argv);
    a->argv[a->argc++] = argv[0];
    int i = 1;
    if (named)
        a->argv[a->argc++] = argv[i++];
    for (; i < argc; i++) {
        const char *w = argv[i];
        int k;
        const struct cmd_opt *o = cmd_find_opt(opts, w, &k);
        if (o == NULL && !is_option(e, opts, w)) {
            a->argv[a->argc++] = argv[i];
            continue;
        }
        if (o == NULL) {
            if (cause != NULL)
                opt_unknown(e, sub, w, cause, n);
            goto fail;
        }
        if (opt_excluded(e, opts, a, o, k, cause, n))
            goto fail;
        if (o->kind == OPT_FLAG) {
            a->val[k] = "";
            continue;
        }
        if (i + 1 >= argc) {
            if (cause != NULL)
                opt_missing_value(e, sub, o, cause, n);
            goto fail;
        }
        const char *v = argv[++i];
        /* Another option of the form where the value should be ("plot
         * phase --title --size 900x700" took --size as the title and then
         * blamed 900x700): the value is missing. */
        if (v[0] == '-' && v[1] == '-' && form_opt(e, sub, v) != NULL) {
            if (cause != NULL) {
                char title[64];
                snprintf(cause, n, "%s: %s needs a value before the option %s",
                         form_title(e, sub, title, sizeof title), o->name, v);
            }
            goto fail;
        }
        if (opt_value(e, o, v, a, k, &v, cause, n) != 0)
            goto fail;
        a->val[k] = v;
    }
    a->argv[a->argc] = NULL;
    if (form_count(e, sub, a, named, cause, n) != 0)
        goto fail;
    return 0;
fail:
    cmd_args_free(a);
    return -1;
}

/* Can word w start an unnamed form of e: an option, a number, a
 * parameter (exactly or by a unique prefix) where a form takes a PARAM, or
 * the literal first word of a form ("x" of `basins x FROM TO ...`)? */
static int
unnamed_word(const struct cmd_entry *e, const char *w)
{
    double x;
    if (w[0] == '-' || params_parse_decimal(w, &x) == 0)
        return 1;
    for (const struct cmd_sub *f = e->subs; f->name != NULL; f++) {
        if (f->name[0] != '\0' || f->args[0] == '\0')
            continue;
        size_t n = strcspn(f->args, " ");
        char first[64];
        snprintf(first, sizeof first, "%.*s", (int)n, f->args);
        if (strcmp(first, w) == 0)
            return 1;
        /* A PARAM (P1) takes a parameter's name; any other placeholder
         * ("[NAME]" of `reading`) any word. */
        int param = strcmp(first, "PARAM") == 0 || strcmp(first, "P1") == 0;
        if (param && params_lookup(w, NULL) != NULL)
            return 1;
        if (!param && (first[0] == '[' || (first[0] >= 'A' && first[0] <= 'Z')))
            return 1;
    }
    return 0;
}

/* The one subcommand name of e that w begins (w shorter), into out:
 * 0, or -1 for none or several.  Only for a hint: a prefix is never taken
 * as the subcommand (`sweep tab` could be a parameter's prefix). */
static int
sub_prefix(const struct cmd_entry *e, const char *w, char *out, size_t n)
{
    size_t wl = strlen(w);
    int found = 0;
    for (const struct cmd_sub *f = e->subs; wl > 0 && f->name != NULL; f++)
        for (const char *c = f->name; *c;) {
            size_t len = strcspn(c, "|");
            if (len > wl && strncmp(c, w, wl) == 0) {
                if (found++ == 0)
                    snprintf(out, n, "%.*s", (int)len, c);
            }
            c += len + (c[len] == '|');
        }
    return found == 1 ? 0 : -1;
}

/* "sweep: unknown subcommand 'tabel'; did you mean 'table'? (subcommands:
 * table, ... or sweep PARAM FROM TO N)" (w NULL: none given). */
static void
unknown_sub(const struct cmd_entry *e, const char *w, char *cause, size_t n)
{
    char names[400] = "", list[500], near[64], hint[100] = "", forms[700] = "";
    for (const struct cmd_sub *f = e->subs; f->name != NULL; f++) {
        if (f->name[0] != '\0') {
            for (const char *c = f->name; *c;) {
                size_t len = strcspn(c, "|");
                char one[64];
                snprintf(one, sizeof one, "%.*s", (int)len, c);
                alts_add(names, sizeof names, one);
                c += len + (c[len] == '|');
            }
        } else if (f->args[0] != '\0') {
            size_t len = strlen(forms);
            snprintf(forms + len, sizeof forms - len, "%s%s %s", len ? " | " : "", e->name,
                     f->args);
        }
    }
    alts_words(names, list, sizeof list);
    if (w != NULL && (cmd_nearest(names, w, near, sizeof near) == 0
                      || sub_prefix(e, w, near, sizeof near) == 0))
        snprintf(hint, sizeof hint, "; did you mean '%s'?", near);
    if (w != NULL)
        snprintf(cause, n, "%s: unknown subcommand '%s'%s (subcommands: %s%s%s)", e->name, w,
                 hint, list, forms[0] ? "; or " : "", forms);
    else
        snprintf(cause, n, "%s: missing subcommand (subcommands: %s%s%s)", e->name, list,
                 forms[0] ? "; or " : "", forms);
}

int
cmd_parse(const struct cmd_entry *e, int argc, char **argv, struct cmd_args *a, char *cause,
          size_t n)
{
    if (e->subs == NULL)
        return parse_form(e, NULL, argc, argv, a, cause, n);
    if (argc > 1)
        for (const struct cmd_sub *f = e->subs; f->name != NULL; f++)
            if (f->name[0] != '\0' && in_alts(f->name, argv[1]))
                return parse_form(e, f, argc, argv, a, cause, n);
    /* The unnamed forms: the first that fits, else the last one's error. */
    const struct cmd_sub *last = NULL;
    for (const struct cmd_sub *f = e->subs; f->name != NULL; f++)
        if (f->name[0] == '\0') {
            if (parse_form(e, f, argc, argv, a, NULL, 0) == 0)
                return 0;
            last = f;
        }
    /* A word that begins one subcommand's name and fits no unnamed form
     * ("sweep tab", read as a parameter's prefix: "missing arguments") is
     * answered as a mistyped subcommand, with that name. */
    char pre[64];
    if (last == NULL || (argc > 1 && !unnamed_word(e, argv[1]))
        || (argc > 1 && sub_prefix(e, argv[1], pre, sizeof pre) == 0)) {
        if (cause != NULL)
            unknown_sub(e, argc > 1 ? argv[1] : NULL, cause, n);
        return -1;
    }
    return parse_form(e, last, argc, argv, a, cause, n);
}

/* ===================== Completion ===================== */

struct cands {
    char **v;
    size_t n, cap;
    const char *text;
    const struct cmd_entry *const *tab;   /* the command table */
};

static void
cand_add(struct cands *c, const char *w, size_t wlen)
{
    size_t tl = strlen(c->text);
    if (wlen < tl || strncmp(w, c->text, tl) != 0)
        return;
    for (size_t i = 0; i < c->n; i++)
        if (strlen(c->v[i]) == wlen && strncmp(c->v[i], w, wlen) == 0)
            return;
    if (c->n + 2 > c->cap) {
        c->cap = c->cap ? 2 * c->cap : 16;
        c->v = xrealloc(c->v, c->cap * sizeof *c->v);
    }
    char *copy = xmalloc(wlen + 1);
    memcpy(copy, w, wlen);
    copy[wlen] = '\0';
    c->v[c->n++] = copy;
    c->v[c->n] = NULL;
}

static void
cand_alts(struct cands *c, const char *list)
{
    for (const char *p = list; *p;) {
        const char *bar = strchr(p, '|');
        size_t n = bar != NULL ? (size_t)(bar - p) : strlen(p);
        cand_add(c, p, n);
        p += n + (bar != NULL);
    }
}

static void
cand_list(struct cands *c, const char *const *words)
{
    for (int i = 0; words != NULL && words[i] != NULL; i++)
        cand_add(c, words[i], strlen(words[i]));
}

static void
cand_opts(struct cands *c, const struct cmd_opt *opts)
{
    for (int i = 0; opts != NULL && opts[i].name != NULL; i++)
        cand_add(c, opts[i].name, strlen(opts[i].name));
}

/* The arguments of one form at argument position pos (1 = first). */
static void
cand_args(struct cands *c, const struct cmd_entry *e, int complete, const char *const *words,
          int pos, char **args, int *files)
{
    switch (complete) {
    case CMPL_PARAM:
        cand_list(c, words);
        for (size_t i = 0; i < params_count; i++)
            cand_add(c, params_table[i].name, strlen(params_table[i].name));
        if (strcmp(e->name, "help") == 0)
            for (int i = 0; c->tab[i] != NULL; i++)
                cand_add(c, c->tab[i]->name, strlen(c->tab[i]->name));
        break;
    case CMPL_PARAM_VALUE: {
        const param_desc *d = NULL;
        if (pos % 2 == 0 && strchr(c->text, '=') == NULL)
            d = params_lookup(args[pos - 1], NULL);
        if (d != NULL)
            cand_list(c, d->words);
        else if (strchr(c->text, '=') == NULL)
            for (size_t i = 0; i < params_count; i++)
                cand_add(c, params_table[i].name, strlen(params_table[i].name));
        break;
    }
    case CMPL_PARAM_FIRST:
        for (size_t i = 0; pos == 1 && i < params_count; i++)
            cand_add(c, params_table[i].name, strlen(params_table[i].name));
        break;
    case CMPL_FILE:
        *files = 1;
        break;
    case CMPL_WORDS:
        if (pos == 1)
            cand_list(c, words);
        else
            *files = 1;
        break;
    case CMPL_RESULT:
        if (pos == 1) {
            for (int i = 0; c->tab[i] != NULL; i++)
                for (const char *p = c->tab[i]->results; p != NULL && *p;) {
                    p += strspn(p, " ");
                    size_t len = strcspn(p, " ");
                    if (len > 0)
                        cand_add(c, p, len);
                    p += len;
                }
            cand_list(c, plot_words(c->tab));
        } else
            *files = 1;
        break;
    case CMPL_READING:
        if (pos == 1)
            cand_list(c, words);
        if (pos == 1 || (pos == 2 && strcmp(args[1], "show") == 0))
            for (size_t i = 0; i < reading_count; i++)
                cand_add(c, reading_table[i].name, strlen(reading_table[i].name));
        break;
    default:
        break;
    }
}

char **
cmd_candidates(const struct cmd_entry *const *tab, const char *head, const char *text, int *files)
{
    struct cands c = {NULL, 0, 0, text, tab};
    char **argv;
    int argc = cmd_tokenize(head, &argv);
    int first = 0;
    for (int i = 0; i < argc; i++)
        if (argv[i] == NULL)
            first = i + 1;
    int nw = argc < 0 ? 0 : argc - first;
    *files = 0;
    c.v = xcalloc(1, sizeof *c.v);
    c.cap = 1;
    const struct cmd_entry *e = nw > 0 ? cmd_find(tab, argv[first], NULL, 0) : NULL;
    if (nw <= 0) {
        for (int i = 0; tab[i] != NULL; i++)
            cand_add(&c, tab[i]->name, strlen(tab[i]->name));
    } else if (e != NULL && !(e->flags & CMD_FREE_WORDS && e->opts == NULL)) {
        char **w = argv + first;
        /* The form: a named one from the first argument, else the unnamed. */
        const struct cmd_sub *sub = NULL;
        if (e->subs != NULL && nw > 1)
            for (const struct cmd_sub *f = e->subs; f->name != NULL; f++)
                if (f->name[0] != '\0' && in_alts(f->name, w[1]))
                    sub = f;
        const struct cmd_opt *opts = e->opts;
        /* The arguments typed so far, options and their values taken out. */
        char **args = xcalloc((size_t)nw + 1, sizeof *args);
        int na = 0, valued = -1;
        args[na++] = w[0];
        for (int i = 1; i < nw; i++) {
            int k;
            const struct cmd_opt *o = NULL;
            if (e->subs == NULL)
                o = cmd_find_opt(opts, w[i], &k);
            else if (sub != NULL)
                o = cmd_find_opt(sub->opts, w[i], &k);
            else
                for (const struct cmd_sub *f = e->subs; o == NULL && f->name != NULL; f++)
                    if (f->name[0] == '\0')
                        o = cmd_find_opt(f->opts, w[i], &k);
            if (o != NULL && o->kind != OPT_FLAG) {
                if (i + 1 == nw)
                    valued = i;  /* the word typed is this option's value */
                i++;
            } else if (o == NULL)
                args[na++] = w[i];
        }
        int pos = na;         /* the argument being typed, 1 = first */
        if (valued >= 0) {
            int k;
            const struct cmd_opt *o = NULL;
            if (e->subs == NULL)
                o = cmd_find_opt(opts, w[valued], &k);
            else if (sub != NULL)
                o = cmd_find_opt(sub->opts, w[valued], &k);
            else
                for (const struct cmd_sub *f = e->subs; o == NULL && f->name != NULL; f++)
                    if (f->name[0] == '\0')
                        o = cmd_find_opt(f->opts, w[valued], &k);
            if (o->kind == OPT_WORD)
                cand_alts(&c, o->arg);
            else if (o->kind == OPT_FILE)
                *files = 1;
        } else if (e->subs == NULL) {
            /* Options after '-', and where no argument word fits (with the
             * file names of a FILE argument); `export <Tab>` lists the
             * result names alone. */
            size_t before = c.n;
            if (text[0] != '-')
                cand_args(&c, e, e->complete, e->words, pos, args, files);
            if (text[0] == '-' || (e->opts != NULL && c.n == before))
                cand_opts(&c, opts);
        } else if (sub == NULL) {
            /* The first word: a form's name, else the unnamed forms. */
            for (const struct cmd_sub *f = e->subs; f->name != NULL; f++) {
                if (f->name[0] != '\0' && pos == 1)
                    cand_alts(&c, f->name);
                if (f->name[0] == '\0') {
                    cand_opts(&c, f->opts);
                    if (text[0] != '-')
                        cand_args(&c, e, f->complete, f->words, pos, args, files);
                }
            }
        } else {
            cand_opts(&c, sub->opts);
            if (text[0] != '-')
                cand_args(&c, e, sub->complete, sub->words, pos - 1, args + 1, files);
        }
        free(args);
    }
    cmd_free_words(argc, argv);
    return c.v;
}

void
cmd_free_list(char **list)
{
    for (size_t i = 0; list != NULL && list[i] != NULL; i++)
        free(list[i]);
    free(list);
}

