/* dispatch.c - running a line of commands (see dispatch.h): each command
 * looked up in the session's table, parsed against its declaration, run
 * (timed under `timer on`) and recorded for `save`; `CMD > FILE`
 * redirections and `!CMD` shell lines. */
#include <config.h>
#include "dispatch.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "cmd.h"
#include "interrupt.h"
#include "mpiui.h"
#include "session.h"
#include "util.h"

static enum cmd_retval
run_one(struct session *s, int argc, char **argv)
{
    char cause[512];
    const struct cmd_entry *e = cmd_find(s->cmds, argv[0], cause, sizeof cause);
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
    char why[4096];
    if (cmd_parse(e, argc, argv, &a, why, sizeof why) != 0) {
        sess_error(s, "%s", why);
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
    const struct cmd_entry *e = cmd_find(s->cmds, argv[0], NULL, 0);
    if (e != NULL && strcmp(e->name, "output") == 0) {
        sess_error(s, "output: not with '> FILE' (`output FILE` is the redirection)");
        return CMD_ERROR;
    }
    afile f;
    char msg[400];
    fflush(s->out);
    if (afile_open(&f, file, msg, sizeof msg) != 0) {
        sess_error(s, "%s: %s", e != NULL ? e->name : argv[0], msg);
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
        sess_error(s, "%s: %s", e != NULL ? e->name : argv[0], msg);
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
