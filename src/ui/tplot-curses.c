/* tplot-curses.c - the curses lifecycle and plot painting (see tplot-curses.h). */
#include <config.h>
#include "tplot-curses.h"

#ifdef HAVE_NCURSES

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

/* ===================== State ===================== */

/* There is one terminal, so the screen state is process-wide by nature (not
 * in the session); only this file touches it. */
static SCREEN *scr;           /* the curses screen, created on the first begin */
static int active;            /* 1 while curses owns the terminal */
static int registered;        /* 1 once the exit handler is registered */
static FILE *cap;             /* capture file that stderr points to while active */
static int saved_err = -1;    /* the real stderr, duplicated, while captured */
static off_t cap_off;         /* bytes of the capture already handed out */
static struct sigaction old_winch; /* SIGWINCH action before begin */
static volatile sig_atomic_t winched; /* set by the SIGWINCH handler */

/* Only a flag: tplot_curses_resized asks the terminal for its size. */
static void
on_winch(int sig)
{
    (void)sig;
    winched = 1;
}

/* At exit: give the terminal back if an exit path skipped it, then free
 * the screen. */
static void
at_exit(void)
{
    tplot_curses_end();
    if (scr != NULL) {
        delscreen(scr);
        scr = NULL;
    }
}

/* ===================== stderr capture ===================== */

static void
capture_start(void)
{
    fflush(stderr);
    cap = tmpfile();
    if (cap == NULL)
        return;               /* no capture: reports may smear the screen, nothing worse */
    saved_err = dup(STDERR_FILENO);
    if (saved_err < 0 || dup2(fileno(cap), STDERR_FILENO) < 0) {
        if (saved_err >= 0)
            close(saved_err);
        saved_err = -1;
        fclose(cap);
        cap = NULL;
        return;
    }
    cap_off = 0;
}

static void
capture_stop(void)
{
    if (cap == NULL)
        return;
    fflush(stderr);
    dup2(saved_err, STDERR_FILENO);
    close(saved_err);
    saved_err = -1;
    fclose(cap);
    cap = NULL;
    clearerr(stderr);
}

int
tplot_curses_message(char *buf, size_t n)
{
    if (cap == NULL || n == 0)
        return 0;
    fflush(stderr);
    struct stat st;
    if (fstat(fileno(cap), &st) != 0 || st.st_size <= cap_off)
        return 0;
    char tail[1024];
    off_t from = st.st_size - cap_off > (off_t)(sizeof tail - 1)
                 ? st.st_size - (off_t)(sizeof tail - 1) : cap_off;
    ssize_t got = pread(fileno(cap), tail, (size_t)(st.st_size - from), from);
    cap_off = st.st_size;
    if (got <= 0)
        return 0;
    tail[got] = '\0';
    /* The last line that holds more than blanks. */
    char *end = tail + got;
    while (end > tail && (end[-1] == '\n' || end[-1] == ' ' || end[-1] == '\r'))
        end--;
    if (end == tail)
        return 0;
    *end = '\0';
    char *start = strrchr(tail, '\n');
    start = start != NULL ? start + 1 : tail;
    snprintf(buf, n, "%s", start);
    return 1;
}

/* ===================== Lifecycle ===================== */

int
tplot_curses_begin(sd_err *err)
{
    if (active)
        return 0;
    if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
        sd_err_set(err, SD_EINVAL, "standard input and output must be a terminal");
        return -1;
    }
    if (!registered) {
        atexit(at_exit);
        registered = 1;
    }
    fflush(stdout);
    if (scr == NULL) {
        scr = newterm(NULL, stdout, stdin);
        if (scr == NULL) {
            const char *term = getenv("TERM");
            sd_err_set(err, SD_EINVAL, "cannot drive terminal type '%s'",
                       term != NULL ? term : "(TERM unset)");
            return -1;
        }
        set_term(scr);
    } else {
        /* Back after an endwin: the next refresh resumes the screen. */
        set_term(scr);
        clearok(curscr, TRUE);
    }
    /* The window may have been resized at the prompt, when no curses
     * handler saw it, and newterm takes LINES and COLUMNS from the
     * environment before the terminal: ask the terminal. */
    struct winsize ws;
    if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_row > 0 && ws.ws_col > 0
        && (ws.ws_row != LINES || ws.ws_col != COLS)) {
        resizeterm(ws.ws_row, ws.ws_col);
        clearok(curscr, TRUE);
    }
    cbreak();                 /* keys at once; Ctrl-C still raises SIGINT */
    noecho();
    intrflush(stdscr, FALSE);
    keypad(stdscr, TRUE);
#ifdef NCURSES_VERSION
    set_escdelay(25);
#endif
    curs_set(0);
    refresh();
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_winch;
    sigemptyset(&sa.sa_mask);
    winched = 0;
    sigaction(SIGWINCH, &sa, &old_winch);
    capture_start();
    active = 1;
    return 0;
}

void
tplot_curses_end(void)
{
    if (!active)
        return;
    active = 0;
    curs_set(1);
    endwin();
    fflush(stdout);
    sigaction(SIGWINCH, &old_winch, NULL);
    capture_stop();
}

int
tplot_curses_resized(void)
{
    if (!active || !winched)
        return 0;
    winched = 0;
    struct winsize ws;
    if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) != 0 || ws.ws_row == 0 || ws.ws_col == 0)
        return 0;
    resizeterm(ws.ws_row, ws.ws_col);
    clearok(curscr, TRUE);
    return 1;
}

int
tplot_curses_active(void)
{
    return active;
}

/* ===================== Painting ===================== */

void
tplot_curses_paint(WINDOW *w, int y, int x, int h, int wd, const char *text)
{
    const char *p = text;
    for (int r = 0; r < h && *p != '\0'; r++) {
        const char *eol = strchr(p, '\n');
        size_t len = eol != NULL ? (size_t)(eol - p) : strlen(p);
        /* Cut at wd characters: a UTF-8 character starts at every byte
         * that is not a continuation byte (10xxxxxx). */
        size_t nb = 0;
        int cols = 0;
        while (nb < len) {
            size_t k = 1;
            while (nb + k < len && ((unsigned char)p[nb + k] & 0xc0) == 0x80)
                k++;
            if (cols + 1 > wd)
                break;
            cols++;
            nb += k;
        }
        if (nb > 0)
            mvwaddnstr(w, y + r, x, p, (int)nb);
        p += len;
        if (*p == '\n')
            p++;
    }
}

#endif /* HAVE_NCURSES */
