/* cmd.c - command table, lookup, tokenizer and dispatch (see cmd.h); the
 * declarations are parsed, shown and completed by cmdopt.c. */
#include <config.h>
#include "cmd.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "mpiui.h"
#include "session.h"
#include "util.h"

extern const struct cmd_entry cmd_bifurcation_entry;
extern const struct cmd_entry cmd_echo_entry;
extern const struct cmd_entry cmd_save_entry;
extern const struct cmd_entry cmd_spectrum_entry;
extern const struct cmd_entry cmd_poincare_entry;
extern const struct cmd_entry cmd_phase_entry;
extern const struct cmd_entry cmd_transient_entry;
extern const struct cmd_entry cmd_state_entry;
extern const struct cmd_entry cmd_start_entry;
extern const struct cmd_entry cmd_run_entry;
extern const struct cmd_entry cmd_period_entry;
extern const struct cmd_entry cmd_lyap_entry;
extern const struct cmd_entry cmd_orbit_entry;
extern const struct cmd_entry cmd_continue_entry;
extern const struct cmd_entry cmd_continue2_entry;
extern const struct cmd_entry cmd_branches_entry;
extern const struct cmd_entry cmd_impacts_entry;
extern const struct cmd_entry cmd_ic_entry;
extern const struct cmd_entry cmd_export_entry;
extern const struct cmd_entry cmd_friction_entry;
extern const struct cmd_entry cmd_gear_entry;
extern const struct cmd_entry cmd_geometry_entry;
extern const struct cmd_entry cmd_help_entry;
extern const struct cmd_entry cmd_history_entry;
extern const struct cmd_entry cmd_impact_entry;
extern const struct cmd_entry cmd_loadshare_entry;
extern const struct cmd_entry cmd_map_entry;
extern const struct cmd_entry cmd_basins_entry;
extern const struct cmd_entry cmd_meshforce_entry;
extern const struct cmd_entry cmd_pause_entry;
extern const struct cmd_entry cmd_plot_entry;
extern const struct cmd_entry cmd_quit_entry;
extern const struct cmd_entry cmd_reading_entry;
extern const struct cmd_entry cmd_reset_entry;
extern const struct cmd_entry cmd_set_entry;
extern const struct cmd_entry cmd_show_entry;
extern const struct cmd_entry cmd_source_entry;
extern const struct cmd_entry cmd_stiffness_entry;
extern const struct cmd_entry cmd_sweep_entry;
extern const struct cmd_entry cmd_view_entry;
extern const struct cmd_entry cmd_cd_entry;
extern const struct cmd_entry cmd_output_entry;
extern const struct cmd_entry cmd_pwd_entry;
extern const struct cmd_entry cmd_system_entry;
extern const struct cmd_entry cmd_timer_entry;

const struct cmd_entry *const cmd_table[] = {
    &cmd_basins_entry,
    &cmd_bifurcation_entry,
    &cmd_branches_entry,
    &cmd_cd_entry,
    &cmd_continue_entry,
    &cmd_continue2_entry,
    &cmd_echo_entry,
    &cmd_export_entry,
    &cmd_friction_entry,
    &cmd_gear_entry,
    &cmd_geometry_entry,
    &cmd_help_entry,
    &cmd_history_entry,
    &cmd_ic_entry,
    &cmd_impact_entry,
    &cmd_impacts_entry,
    &cmd_loadshare_entry,
    &cmd_lyap_entry,
    &cmd_map_entry,
    &cmd_meshforce_entry,
    &cmd_orbit_entry,
    &cmd_output_entry,
    &cmd_pause_entry,
    &cmd_period_entry,
    &cmd_phase_entry,
    &cmd_plot_entry,
    &cmd_poincare_entry,
    &cmd_pwd_entry,
    &cmd_quit_entry,
    &cmd_reading_entry,
    &cmd_reset_entry,
    &cmd_run_entry,
    &cmd_save_entry,
    &cmd_set_entry,
    &cmd_show_entry,
    &cmd_source_entry,
    &cmd_spectrum_entry,
    &cmd_start_entry,
    &cmd_state_entry,
    &cmd_stiffness_entry,
    &cmd_sweep_entry,
    &cmd_system_entry,
    &cmd_timer_entry,
    &cmd_transient_entry,
    &cmd_view_entry,
    NULL
};

/* ===================== Lookup ===================== */

const char *
cmd_nearest_name(const char *name)
{
    /* Nearest name by edit distance, when it is close (at most a third of
     * the word, plus one: the distance is only computed that far). */
    size_t len = strlen(name);
    const char *best = NULL;
    int bestd = 1 << 30;
    int limit = len / 3 + 1 < 63 ? (int)(len / 3 + 1) : 63;
    for (int i = 0; cmd_table[i] != NULL; i++) {
        int d = sd_edit_distance_max(name, cmd_table[i]->name, limit);
        if (d < bestd) {
            bestd = d;
            best = cmd_table[i]->name;
        }
    }
    return best != NULL && bestd <= limit ? best : NULL;
}

const struct cmd_entry *
cmd_find(const char *name, char *cause, size_t causelen)
{
    size_t len = strlen(name);
    const struct cmd_entry *hit = NULL;
    int nhits = 0;
    char cands[400] = "";

    for (int i = 0; cmd_table[i] != NULL; i++)
        if (strcmp(cmd_table[i]->name, name) == 0)
            return cmd_table[i];
    for (int i = 0; cmd_table[i] != NULL; i++)
        if (cmd_table[i]->alias != NULL && strcmp(cmd_table[i]->alias, name) == 0)
            return cmd_table[i];
    for (int i = 0; len > 0 && cmd_table[i] != NULL; i++)
        if (strncmp(cmd_table[i]->name, name, len) == 0) {
            hit = cmd_table[i];
            if (nhits++ > 0)
                strncat(cands, ", ", sizeof cands - strlen(cands) - 1);
            strncat(cands, cmd_table[i]->name, sizeof cands - strlen(cands) - 1);
        }
    if (nhits == 1)
        return hit;
    if (nhits > 1) {
        if (cause != NULL)
            snprintf(cause, causelen, "ambiguous command '%s', could be: %s", name, cands);
        return NULL;
    }
    const char *best = cmd_nearest_name(name);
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

/* ===================== Dispatch ===================== */

enum cmd_retval
cmd_usage(struct session *s, const struct cmd_entry *e, const struct cmd_sub *sub)
{
    char u[1200];
    cmd_usage_text(e, sub, u, sizeof u);
    sess_error(s, "%s: wrong arguments (usage: %s)", e->name, u);
    return CMD_ERROR;
}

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

static enum cmd_retval
run_one(struct session *s, int argc, char **argv)
{
    char cause[512];
    const struct cmd_entry *e = cmd_find(argv[0], cause, sizeof cause);
    if (e == NULL) {
        sess_error(s, "%s", cause);
        return CMD_ERROR;
    }
    /* The full command name, so the replay file does not depend on prefixes. */
    char *typed = argv[0];
    argv[0] = (char *)e->name;
    if ((e->flags & CMD_NEEDS_TTY) && !s->interactive) {
        sess_error(s, "%s needs an interactive terminal (not with -b or a script)", e->name);
        argv[0] = typed;
        return CMD_ERROR;
    }
    if (s->echo) {
        fputs(e->name, s->out);
        for (int i = 1; i < argc; i++)
            fprintf(s->out, " %s", argv[i]);
        fputc('\n', s->out);
    }
    struct cmd_args a;
    if (cmd_parse(s, e, argc, argv, &a, 0) != 0) {
        argv[0] = typed;
        return CMD_ERROR;
    }
    sd_interrupted = 0;
    struct timespec t0, c0;
    int timing = s->timer && !sdmpi_quiet();  /* not `timer on` itself; rank 0 alone */
    if (timing) {
        clock_gettime(CLOCK_MONOTONIC, &t0);
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
    }
    sdmpi_exec_begin();       /* under MPI: signals reach the flag from here... */
    enum cmd_retval rc = (a.sub != NULL && a.sub->exec != NULL ? a.sub->exec : e->exec)(s, &a);
    sdmpi_exec_end();         /* ...to here, and every rank ends with the same flag */
    if (timing && s->timer) {
        /* On standard error: never in the output or its files (sqlite3's .timer). */
        struct timespec t1, c1;
        clock_gettime(CLOCK_MONOTONIC, &t1);
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
        fflush(s->out);
        fprintf(stderr, "time: real %.3f s, cpu %.3f s\n",
                (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec),
                (double)(c1.tv_sec - c0.tv_sec) + 1e-9 * (double)(c1.tv_nsec - c0.tv_nsec));
    }
    /* `save` replays what changes the state, never what writes a file: not
     * a form flagged CMD_WRITES, nor the file options (--out FILE) of a
     * state-changing form. */
    int flags = a.sub != NULL ? a.sub->flags : e->flags;
    if (rc == CMD_OK && (flags & CMD_STATE) && !(flags & CMD_WRITES))
        cmd_replay(s, &a);
    cmd_args_free(&a);
    argv[0] = typed;
    fflush(s->out);
    return rc;
}

/* Where a command starting with '!' begins in line (at its start or after
 * an unquoted ';'), or NULL: none before the end or a comment. */
static const char *
shell_start(const char *line)
{
    int quoted = 0, start = 1;
    for (const char *c = line; *c; c++) {
        if (start && (*c == ' ' || *c == '\t'))
            continue;
        if (start && *c == '!')
            return c;
        start = 0;
        if (quoted) {
            if (*c == '\\' && (c[1] == '"' || c[1] == '\\'))
                c++;
            else if (*c == '"')
                quoted = 0;
        } else if (*c == '"')
            quoted = 1;
        else if (*c == '#')
            return NULL;
        else if (*c == ';')
            start = 1;
    }
    return NULL;
}

/* One command with its text output sent to file (`CMD > FILE`): written
 * to a temporary and renamed when the command succeeds, removed when it
 * fails (an old file stays as it was). */
static enum cmd_retval
run_redirected(struct session *s, int argc, char **argv, const char *file)
{
    if (argc == 0) {
        sess_error(s, "'>' needs a command before it (CMD > FILE)");
        return CMD_ERROR;
    }
    const struct cmd_entry *e = cmd_find(argv[0], NULL, 0);
    if (e != NULL && strcmp(e->name, "output") == 0) {
        sess_error(s, "output: not with '> FILE' (`output FILE` is the redirection)");
        return CMD_ERROR;
    }
    afile f;
    char msg[400];
    fflush(s->out);
    if (afile_open(&f, file, msg, sizeof msg) != 0) {
        sess_error(s, "> %s", msg);
        return CMD_ERROR;
    }
    FILE *saved = s->out;
    s->out = f.f;
    enum cmd_retval rc = run_one(s, argc, argv);
    s->out = saved;
    if (rc == CMD_ERROR) {
        afile_abort(&f);
        return rc;
    }
    if (afile_commit(&f, msg, sizeof msg) != 0) {
        sess_error(s, "> %s", msg);
        return CMD_ERROR;
    }
    return rc;
}

/* One command of a line: argv[0..argc), a trailing unquoted "> FILE"
 * taken out. */
static enum cmd_retval
run_segment(struct session *s, int argc, char **argv)
{
    for (int i = 0; i < argc; i++)
        if (argv[i] == cmd_redirect_word) {
            if (i != argc - 2) {
                sess_error(s, "'>' takes one file name at the end of a command "
                              "(CMD > FILE)");
                return CMD_ERROR;
            }
            return run_redirected(s, i, argv, argv[i + 1]);
        }
    return run_one(s, argc, argv);
}

enum cmd_retval
cmd_execute_line(struct session *s, const char *line)
{
    /* A command starting with '!' is a shell command, the rest of the line
     * as it is (gnuplot's `!`): the commands before it run first. */
    const char *bang = shell_start(line);
    if (bang != NULL) {
        enum cmd_retval before = CMD_OK;
        if (bang > line) {
            char *head = xmalloc((size_t)(bang - line) + 1);
            memcpy(head, line, (size_t)(bang - line));
            head[bang - line] = '\0';
            before = cmd_execute_line(s, head);
            free(head);
            if (before == CMD_EXIT || (before == CMD_ERROR && s->bail)
                || (sd_interrupted && (!s->interactive || s->depth > 0)))
                return before;
        }
        if (s->echo)
            fprintf(s->out, "%s\n", bang);   /* -x, as run_one echoes */
        enum cmd_retval brc = cmd_system(s, bang + 1);
        if (brc == CMD_ERROR)
            s->nerr++;
        return brc == CMD_ERROR ? brc : before;
    }
    char **argv;
    int argc = cmd_tokenize(line, &argv);
    enum cmd_retval result = CMD_OK;

    if (argc < 0) {
        sess_error(s, "unterminated quote");
        s->nerr++;
        return CMD_ERROR;
    }
    for (int start = 0; start < argc;) {
        int end = start;
        while (end < argc && argv[end] != NULL)
            end++;
        if (end > start) {
            enum cmd_retval rc = run_segment(s, end - start, argv + start);
            if (rc == CMD_EXIT || s->quit) {
                result = CMD_EXIT;
                break;
            }
            if (rc == CMD_ERROR) {
                s->nerr++;
                result = CMD_ERROR;
                if (s->bail)
                    break;
            }
            if (sd_interrupted && (!s->interactive || s->depth > 0))
                break;        /* and the file being sourced stops too */
        }
        start = end + 1;
    }
    cmd_free_words(argc, argv);
    return result;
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
