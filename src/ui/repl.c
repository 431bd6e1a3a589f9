/* repl.c - input sources, readline, completion, signals (see repl.h). */
#include <config.h>
#include "repl.h"

#include <errno.h>
#include <signal.h>
#include <sys/select.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#ifdef HAVE_READLINE
#include <readline/readline.h>
#include <readline/history.h>
#endif
#include "cmd.h"
#include "session.h"
#include "util.h"

#define PROMPT "spurdyn> "
#define PROMPT_CONT "    ...> "

/* ===================== Signals ===================== */

static void
on_sigint(int sig)
{
    (void)sig;
    /* Only a flag: the core polls it between steps (Lua's laction). */
    sd_interrupted = 1;
}

void
repl_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;          /* no SA_RESTART: a blocked read returns EINTR */
    sigaction(SIGINT, &sa, NULL);
    signal(SIGPIPE, SIG_IGN); /* a dead gnuplot or a closed pipe is an EPIPE */
}

/* ===================== Streams ===================== */

/* Read one logical line (joining '\' continuations) from f into *buf.
 * *lineno advances by the physical lines read; returns the first line's
 * number, or 0 at end of file. */
static int
read_logical(FILE *f, char **buf, size_t *cap, int *lineno)
{
    size_t len = 0;
    int first = 0;
    char *part = NULL;
    size_t pcap = 0;

    for (;;) {
        errno = 0;
        ssize_t n = getline(&part, &pcap, f);
        if (n < 0) {
            if (errno == EINTR && !feof(f)) {
                clearerr(f);
                continue;
            }
            break;
        }
        (*lineno)++;
        if (first == 0)
            first = *lineno;
        while (n > 0 && (part[n - 1] == '\n' || part[n - 1] == '\r'))
            part[--n] = '\0';
        int cont = n > 0 && part[n - 1] == '\\';
        if (cont)
            part[--n] = ' ';
        if (len + (size_t)n + 2 > *cap) {
            *cap = len + (size_t)n + 64;
            *buf = xrealloc(*buf, *cap);
        }
        memcpy(*buf + len, part, (size_t)n);
        len += (size_t)n;
        (*buf)[len] = '\0';
        if (!cont)
            break;
    }
    free(part);
    if (first != 0 && len == 0 && *cap == 0) {
        *buf = xrealloc(*buf, 1);
        **buf = '\0';
    }
    return first;
}

int
repl_run_stream(struct session *s, FILE *f, const char *name)
{
    char *buf = NULL;
    size_t cap = 0;
    int lineno = 0, first;
    struct sess_input saved = s->in;
    int stopped = 0;

    while ((first = read_logical(f, &buf, &cap, &lineno)) != 0) {
        s->in.name = name;
        s->in.line = first;
        if (s->depth == 0 && buf[strspn(buf, " \t")] != '\0')
            sess_history_add(s, buf);
        enum cmd_retval rc = cmd_execute_line(s, buf);
        if (rc == CMD_EXIT || s->quit) {
            stopped = 1;
            break;
        }
        if (rc == CMD_ERROR && s->bail) {
            stopped = 1;
            break;
        }
        /* Ctrl-C stops a batch session, and at the prompt the file being
         * sourced (every file up to the prompt), not only its command. */
        if (sd_interrupted && (!s->interactive || s->depth > 0)) {
            if (s->interactive)
                sess_warn(s, "interrupted: the rest of %s is not run", name);
            stopped = 1;
            break;
        }
    }
    free(buf);
    s->in = saved;
    return stopped ? -1 : 0;
}

int
repl_run_file(struct session *s, const char *path)
{
    if (s->depth >= SESS_MAX_NESTING) {
        sess_error(s, "source: nesting deeper than %d files (a file sources itself?)",
                   SESS_MAX_NESTING);
        s->nerr++;
        return -1;
    }
    FILE *f = strcmp(path, "-") == 0 ? stdin : fopen(path, "r");
    if (f == NULL) {
        sess_error(s, "cannot open %s: %s", path, strerror(errno));
        s->nerr++;
        return -1;
    }
    int before = s->nerr;
    s->depth++;
    int rc = repl_run_stream(s, f, path);
    s->depth--;
    if (f != stdin)
        fclose(f);
    if (rc < 0)
        return -1;
    return s->nerr > before ? 1 : 0;
}

int
repl_run_string(struct session *s, const char *cmds, int index)
{
    struct sess_input saved = s->in;
    s->in.name = "-c";
    s->in.line = index;
    enum cmd_retval rc = cmd_execute_line(s, cmds);
    s->in = saved;
    if (rc == CMD_EXIT || s->quit || (rc == CMD_ERROR && s->bail))
        return -1;
    return 0;
}

/* ===================== Interactive ===================== */

static char *
history_path(void)
{
    const char *e = getenv("SPURDYN_HISTORY");
    if (e != NULL)
        return e[0] ? xstrdup(e) : NULL;
    e = getenv("XDG_STATE_HOME");
    if (e != NULL && e[0] == '/')
        return xasprintf("%s/spurdyn/history", e);
    e = getenv("HOME");
    if (e != NULL && e[0] != '\0')
        return xasprintf("%s/.local/state/spurdyn/history", e);
    return NULL;
}

static void
banner(struct session *s)
{
    fprintf(s->out,
            "spurdyn %s -- nonlinear dynamics of spur gear pairs\n"
            "Reference pair %d/%d, module %g mm. Type 'help' for commands, 'quit' to leave.\n",
            PACKAGE_VERSION, s->params.z1, s->params.z2, s->params.module * 1e3);
}

#ifdef HAVE_READLINE

/* Completion candidates (from cmd_candidates) handed out one by one.
 * Readline calls the generator with no user pointer, so its state is
 * process-wide by nature (one prompt per process), not in the session. */
static char **cand;
static size_t cand_idx;

static char *
gen(const char *text, int state)
{
    (void)text;               /* cmd_candidates matched it already */
    if (state == 0)
        cand_idx = 0;
    if (cand == NULL || cand[cand_idx] == NULL)
        return NULL;
    return xstrdup(cand[cand_idx++]);
}

static char **
complete(const char *text, int start, int end)
{
    (void)end;
    /* The words of the line before the one being completed. */
    char *head = xmalloc((size_t)start + 1);
    memcpy(head, rl_line_buffer, (size_t)start);
    head[start] = '\0';
    int files;
    cand = cmd_candidates(head, text, &files);
    free(head);
    rl_attempted_completion_over = !files;
    char **matches = cand[0] != NULL ? rl_completion_matches(text, gen) : NULL;
    cmd_free_list(cand);
    cand = NULL;
    return matches;
}

static void
rl_setup(struct session *s)
{
    (void)s;
    rl_readline_name = "spurdyn";
    rl_attempted_completion_function = complete;
    rl_catch_signals = 0;     /* our handler only sets the flag; see read_prompt */
    rl_basic_word_break_characters = " \t\n\";";
}

#endif /* HAVE_READLINE */

#ifdef HAVE_READLINE
/* Readline's callback interface passes no user pointer either: the line it
 * hands over is process-wide by nature. */
static char *cb_line;         /* the line handed over by readline */
static int cb_done;           /* 1 once readline has a line (or EOF) */

static void
on_line(char *line)
{
    cb_line = line;
    cb_done = 1;
    rl_callback_handler_remove();
}

/* Readline's callback interface, so that a Ctrl-C at the prompt can discard
 * the line at once: SIGINT stays blocked except inside pselect, which then
 * returns EINTR with no race against the flag. */
static char *
read_prompt(const char *prompt)
{
    sigset_t block, orig;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigprocmask(SIG_BLOCK, &block, &orig);
    cb_done = 0;
    cb_line = NULL;
    rl_callback_handler_install(prompt, on_line);
    while (!cb_done) {
        if (sd_interrupted) {
            sd_interrupted = 0;
            rl_free_line_state();
            rl_callback_sigcleanup();
            rl_replace_line("", 0);
            rl_point = rl_end = 0;
            fputs("^C", stdout);
            rl_crlf();
            rl_on_new_line();
            rl_redisplay();
            continue;
        }
        fd_set fds;
        FD_ZERO(&fds);
        FD_SET(STDIN_FILENO, &fds);
        int r = pselect(STDIN_FILENO + 1, &fds, NULL, NULL, NULL, &orig);
        if (r < 0) {
            if (errno == EINTR)
                continue;
            rl_callback_handler_remove();
            break;
        }
        rl_callback_read_char();
    }
    sigprocmask(SIG_SETMASK, &orig, NULL);
    return cb_line;
}
#else
static char *
read_prompt(const char *prompt)
{
    fputs(prompt, stdout);
    fflush(stdout);
    char *line = NULL;
    size_t cap = 0;
    for (;;) {
        errno = 0;
        ssize_t n = getline(&line, &cap, stdin);
        if (n >= 0) {
            if (n > 0 && line[n - 1] == '\n')
                line[n - 1] = '\0';
            return line;
        }
        if (errno == EINTR && !feof(stdin)) {
            clearerr(stdin);
            sd_interrupted = 0;
            fputs("^C\n", stdout);
            fputs(prompt, stdout);
            fflush(stdout);
            continue;
        }
        free(line);
        return NULL;
    }
}
#endif

void
repl_interactive(struct session *s)
{
    char *hpath = history_path();
#ifdef HAVE_READLINE
    rl_setup(s);
    stifle_history(SESS_HISTORY_MAX);
    if (hpath != NULL)
        read_history(hpath);
#endif
    if (!s->batch)
        banner(s);

    char *acc = NULL;         /* a logical line being continued */
    for (;;) {
        char *line = read_prompt(acc != NULL ? PROMPT_CONT : PROMPT);
        if (line == NULL) {   /* Ctrl-D */
            fputc('\n', s->out);
            break;
        }
        size_t n = strlen(line);
        int cont = n > 0 && line[n - 1] == '\\';
        if (cont)
            line[n - 1] = ' ';
        char *joined = acc != NULL ? xasprintf("%s%s", acc, line) : xstrdup(line);
        free(acc);
        acc = NULL;
        free(line);
        if (cont) {
            acc = joined;
            continue;
        }
        if (joined[strspn(joined, " \t")] != '\0') {
#ifdef HAVE_READLINE
            add_history(joined);
#endif
            sess_history_add(s, joined);
            s->in.name = NULL;
            s->in.line = 0;
            enum cmd_retval rc = cmd_execute_line(s, joined);
            if (sd_interrupted) {
                sd_interrupted = 0;
            }
            if (rc == CMD_EXIT || s->quit) {
                free(joined);
                break;
            }
        }
        free(joined);
    }
    free(acc);
#ifdef HAVE_READLINE
    if (hpath != NULL && mkdir_parents(hpath) == 0) {
        write_history(hpath);
        history_truncate_file(hpath, SESS_HISTORY_MAX);
    }
#endif
    free(hpath);
}
