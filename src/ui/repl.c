/* repl.c - input sources, readline, completion, signals (see repl.h). */
#include <config.h>
#include "repl.h"

#include <errno.h>
#include <signal.h>
#include <sys/select.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#ifdef HAVE_READLINE
#include <readline/readline.h>
#include <readline/history.h>
#endif
#include "cmd.h"
#include "dispatch.h"
#include "mpiui.h"
#include "session.h"
#include "tempname.h"
#include "util.h"

#define PROMPT "spurdyn> "
#define PROMPT_CONT "    ...> "

/* ===================== Signals ===================== */

void
repl_signals(void)
{
    sd_interrupt_install();
    tempname_signals();       /* SIGTERM, SIGHUP: no temporary left behind */
}

/* ===================== Streams ===================== */

/* A logical line read by read_logical. */
struct lline {
    char *buf;                /* the text, owned (NUL-terminated) */
    size_t cap;               /* allocated for it */
    size_t len;               /* its length: NUL bytes inside are counted */
    int lineno;               /* physical lines read so far */
};

enum { LL_EOF = 0, LL_ERROR = -1 };

/* Read one logical line (joining '\' continuations) from f into l.
 * Returns the first physical line's number, LL_EOF at end of file, or
 * LL_ERROR after reporting a read error or a line over SD_LINE_MAX bytes
 * (the stream is not read further: /dev/zero or a directory cannot hold
 * it).  A UTF-8 byte-order mark before the first line is dropped. */
static int
read_logical(struct session *s, FILE *f, const char *name, struct lline *l)
{
    char *part = NULL;
    size_t pcap = 0;
    int first = 0;

    l->len = 0;
    for (;;) {
        long n = sd_getline(f, &part, &pcap, SD_LINE_MAX - l->len);
        if (n == SD_LINE_EOF)
            break;
        if (n < 0) {
            s->in.name = name;
            s->in.line = l->lineno + 1;
            if (n == SD_LINE_ERROR)
                sess_error(s, "cannot read %s: %s", name, strerror(errno));
            else if (n == SD_LINE_LONG)
                sess_error(s, "line longer than %zu bytes (the limit of every reader); "
                           "%s not read further", SD_LINE_MAX, name);
            else
                sess_error(s, "out of memory reading %s", name);
            s->nerr++;
            free(part);
            return LL_ERROR;
        }
        size_t k = (size_t)n;
        if (l->lineno == 0) {
            size_t b = sd_bom_len(part, k);
            memmove(part, part + b, k - b + 1);
            k -= b;
        }
        l->lineno++;
        if (first == 0)
            first = l->lineno;
        while (k > 0 && part[k - 1] == '\r')
            part[--k] = '\0';
        int cont = k > 0 && part[k - 1] == '\\';
        if (cont)
            part[--k] = ' ';
        if (l->len + k + 2 > l->cap) {
            l->cap = l->len + k + 64;
            l->buf = xrealloc(l->buf, l->cap);
        }
        memcpy(l->buf + l->len, part, k);
        l->len += k;
        l->buf[l->len] = '\0';
        if (s->depth >= 2)
            s->src_lines++;
        if (!cont)
            break;
    }
    free(part);
    if (first != 0 && l->cap == 0) {
        l->buf = xrealloc(l->buf, 1);
        l->buf[0] = '\0';
    }
    return first;
}

/* 0 when line (n bytes) may run; else reports why not (counted). */
static int
line_ok(struct session *s, const char *line, size_t n)
{
    sd_err err;
    if (sd_line_check(line, n, &err) == SD_OK)
        return 0;
    sess_error(s, "%s; the line was not run", err.msg);
    s->nerr++;
    return -1;
}

int
repl_run_stream(struct session *s, FILE *f, const char *name)
{
    struct lline l = {NULL, 0, 0, 0};
    int first;
    struct sess_input saved = s->in;
    int stopped = 0;

    while ((first = read_logical(s, f, name, &l)) != LL_EOF) {
        if (first == LL_ERROR) {
            stopped = s->bail;    /* -e: a file that cannot be read stops every file */
            break;
        }
        s->in.name = name;
        s->in.line = first;
        if (s->src_lines > SESS_MAX_SOURCED_LINES && !s->src_over) {
            sess_error(s, "source: more than %d lines read from nested command files "
                       "(a file that sources itself?); every file stopped",
                       SESS_MAX_SOURCED_LINES);
            s->nerr++;
            s->src_over = 1;
        }
        if (s->src_over) {
            stopped = 1;
            break;
        }
        if (line_ok(s, l.buf, l.len) != 0) {
            if (s->bail) {
                stopped = 1;
                break;
            }
            continue;
        }
        if (s->depth == 0 && l.buf[strspn(l.buf, " \t")] != '\0')
            sess_history_add(s, l.buf);
        enum cmd_retval rc = cmd_execute_line(s, l.buf);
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
        if (s->src_over) {
            stopped = 1;
            break;
        }
    }
    free(l.buf);
    s->in = saved;
    return stopped ? -1 : 0;
}

int
repl_run_file(struct session *s, const char *path)
{
    if (s->depth >= SESS_MAX_NESTING) {
        sess_error(s, "source: nesting deeper than %d files (a file sources itself?); "
                   "every file stopped", SESS_MAX_NESTING);
        s->nerr++;
        s->src_over = 1;      /* unwind every open file, not only this level */
        return -1;
    }
    if (strcmp(path, "-") == 0 && sdmpi_size() > 1) {
        /* Every rank must read the same commands. */
        sess_error(s, "cannot read commands from standard input with %d MPI ranks (it "
                   "reaches rank 0 only)", sdmpi_size());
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
    if (s->depth == 0) {
        /* A new budget of nested lines for each top-level file. */
        s->src_lines = 0;
        s->src_over = 0;
    }
    s->depth++;
    int rc = repl_run_stream(s, f, path);
    s->depth--;
    if (s->depth == 0)
        s->src_over = 0;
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
    if (line_ok(s, cmds, strlen(cmds)) != 0) {
        s->in = saved;
        return s->bail ? -1 : 0;
    }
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
static const struct cmd_entry *const *cand_tab;   /* the session's command table */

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
    cand = cmd_candidates(cand_tab, head, text, &files);
    free(head);
    rl_attempted_completion_over = !files;
    char **matches = cand[0] != NULL ? rl_completion_matches(text, gen) : NULL;
    cmd_free_list(cand);
    cand = NULL;
    return matches;
}

/* Set by SIGWINCH: the window changed size (read_prompt tells readline).
 * A signal handler's flag, process-wide by nature like sd_interrupted. */
static volatile sig_atomic_t winched;

static void
on_winch(int sig)
{
    (void)sig;
    winched = 1;
}

static void
rl_setup(struct session *s)
{
    cand_tab = s->cmds;
    rl_readline_name = "spurdyn";
    rl_attempted_completion_function = complete;
    rl_catch_signals = 0;     /* our handler only sets the flag; see read_prompt */
    rl_basic_word_break_characters = " \t\n\";";
    /* Readline exports LINES and COLUMNS whenever it measures the terminal
     * (its completion lists are laid out to COLUMNS), so they are right
     * only if it measures after every resize: on_winch and read_prompt
     * see to that.  Text plots and the view ask the terminal themselves. */
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_winch;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART; /* a resize during a command interrupts no read */
    sigaction(SIGWINCH, &sa, NULL);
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
 * the line at once: SIGINT and SIGWINCH stay blocked except inside pselect,
 * which then returns EINTR with no race against the flags. */
static char *
read_prompt(const char *prompt)
{
    sigset_t block, orig;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGWINCH);
    sigprocmask(SIG_BLOCK, &block, &orig);
    /* Measure again before the prompt is drawn: the window may have been
     * resized while a command ran.  (rl_instream is set once readline has
     * been initialised, by the first prompt, which measures for itself.) */
    winched = 0;
    if (rl_instream != NULL)
        rl_reset_screen_size();
    cb_done = 0;
    cb_line = NULL;
    rl_callback_handler_install(prompt, on_line);
    while (!cb_done) {
        if (winched) {
            /* Resized at the prompt (SIGWINCH arrives only inside pselect,
             * where readline has no handler of its own installed): the new
             * width for line wrapping, and the line redrawn. */
            winched = 0;
            rl_resize_terminal();
            continue;
        }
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
        /* Only at a terminal (s->interactive): its line discipline bounds a
         * line; repl_interactive refuses one over SD_LINE_MAX. */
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
    struct stat hst;
    if (hpath != NULL && stat(hpath, &hst) == 0
        && (!S_ISREG(hst.st_mode) || hst.st_size > SESS_HISTORY_FILE_MAX)) {
        /* Readline loads the whole file: a device or a huge file is neither
         * read nor rewritten. */
        sess_warn(s, "history file %s is %s: not used", hpath,
                  S_ISREG(hst.st_mode) ? "larger than 16 MiB" : "not a regular file");
        free(hpath);
        hpath = NULL;
    }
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
        if (cont && strlen(joined) >= SD_LINE_MAX) {
            s->in.name = NULL;
            s->in.line = 0;
            sess_error(s, "continued line longer than %zu bytes (the limit of every reader); "
                       "dropped", SD_LINE_MAX);
            s->nerr++;
            free(joined);
            continue;
        }
        if (cont) {
            acc = joined;
            continue;
        }
        size_t jn = strlen(joined);
        s->in.name = NULL;
        s->in.line = 0;
        if (jn >= SD_LINE_MAX) {
            sess_error(s, "line longer than %zu bytes (the limit of every reader); not run",
                       SD_LINE_MAX);
            s->nerr++;
        } else if (line_ok(s, joined, jn) == 0 && joined[strspn(joined, " \t")] != '\0') {
#ifdef HAVE_READLINE
            add_history(joined);
#endif
            sess_history_add(s, joined);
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
