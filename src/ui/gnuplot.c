/* gnuplot.c - a pipe to gnuplot, or a gnuplot script (see gnuplot.h). */
#include <config.h>
#include "gnuplot.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#include "core/params.h"
#include "mpiui.h"
#include "session.h"
#include "tempname.h"
#include "util.h"

/* What a handle writes into. */
enum gp_kind {
    GP_PIPE,                  /* a gnuplot process */
    GP_SCRIPT,                /* a script file, through afile */
    GP_STREAM,                /* the caller's stream (script to stdout) */
    GP_NULL                   /* a pipe on an MPI rank but the first: /dev/null (mpiui.h) */
};

struct gp {
    int kind;                 /* enum gp_kind */
    FILE *f;                  /* commands and data; owned unless GP_STREAM */
    struct gp_target t;       /* the figure (t.path belongs to the caller) */
    char *tmp;                /* GP_PIPE regular-file target: its temporary's name, owned */
    char *real;               /* GP_PIPE file target: the path with links followed, owned */
    int stream;               /* GP_PIPE: the target is a device or FIFO */
    int fig;                  /* GP_PIPE file target: the figure's file (the temporary,
                                 or an unlinked one for a stream), open; else -1 */
    int byfd;                 /* gnuplot writes the figure to its fd 3 (= fig) */
    unsigned mode;            /* regular file: the permission bits it gets */
    pid_t pid;                /* GP_PIPE: the gnuplot process, 0 once reaped */
    FILE *log;                /* GP_PIPE: gnuplot's stdout and stderr (unlinked), owned */
    afile af;                 /* GP_SCRIPT: the script being written */
    int werr;                 /* errno of the first failed write, 0 if none */
    int wrote_output;         /* gp_output has run */
};

/* How much of gnuplot's messages goes into an error report. */
#define GP_LOG_MAX 2000

/* ===================== Targets ===================== */

static const char *
ext_of(const char *path)
{
    const char *dot = strrchr(path, '.');
    const char *slash = strrchr(path, '/');
    return (dot != NULL && (slash == NULL || dot > slash)) ? dot + 1 : "";
}

/* Parse "WxH" (also "W,H") into two numbers within the allowed range. */
static int
parse_size(const char *size, double *w, double *h, const char *unit, char *msg, size_t n)
{
    /* Split at the separator first, then read two decimals: strtod took
     * "0x0" for the hexadecimal 0 and refused it as not WIDTHxHEIGHT. */
    size_t cut = strcspn(size, "xX,");
    if (cut == 0 || size[cut] == '\0' || cut >= 64)
        goto bad;
    char first[64];
    memcpy(first, size, cut);
    first[cut] = '\0';
    double a, b;
    if (params_parse_decimal(first, &a) != 0 || params_parse_decimal(size + cut + 1, &b) != 0)
        goto bad;
    if (!(a >= GP_SIZE_MIN && a <= GP_SIZE_MAX && b >= GP_SIZE_MIN && b <= GP_SIZE_MAX)) {
        snprintf(msg, n, "--size %s: width and height must be in [%d, %d] %s", size,
                 GP_SIZE_MIN, GP_SIZE_MAX, unit);
        return -1;
    }
    *w = a;
    *h = b;
    return 0;
bad:
    snprintf(msg, n, "--size must be WIDTHxHEIGHT in %s (e.g. 800x600), got '%s'", unit, size);
    return -1;
}

int
gp_target_init(struct gp_target *t, const char *path, const char *size, char *msg, size_t n)
{
    memset(t, 0, sizeof *t);
    if (path == NULL) {
        if (size != NULL) {
            snprintf(msg, n, "--size applies to a figure file: give `to FILE.png|FILE.svg|"
                             "FILE.pdf`");
            return -1;
        }
        t->term = GP_TERM_SCREEN;
        return 0;
    }
    if (path[0] == '\0') {
        snprintf(msg, n, "cannot write '': the file name is empty");
        return -1;
    }
    const char *ext = ext_of(path);
    if (strcmp(ext, "png") == 0)
        t->term = GP_TERM_PNG;
    else if (strcmp(ext, "svg") == 0)
        t->term = GP_TERM_SVG;
    else if (strcmp(ext, "pdf") == 0)
        t->term = GP_TERM_PDF;
    else {
        snprintf(msg, n, "cannot tell the figure format of '%s': use .png, .svg or .pdf", path);
        return -1;
    }
    t->path = path;
    int pdf = t->term == GP_TERM_PDF;
    t->width = pdf ? GP_POINTS_W : GP_PIXELS_W;
    t->height = pdf ? GP_POINTS_H : GP_PIXELS_H;
    if (size != NULL)
        return parse_size(size, &t->width, &t->height, pdf ? "points" : "pixels", msg, n);
    return 0;
}

const char *
gp_program(void)
{
    const char *p = getenv("GNUPLOT");
    return p != NULL && p[0] != '\0' ? p : GNUPLOT_DEFAULT;
}

int
gp_have_display(void)
{
    const char *d = getenv("DISPLAY");
    return d != NULL && d[0] != '\0';
}

/* ===================== Writing ===================== */

FILE *
gp_file(struct gp *g)
{
    return g->f;
}

void
gp_printf(struct gp *g, const char *fmt, ...)
{
    if (ferror(g->f))
        return;
    va_list ap;
    va_start(ap, fmt);
    errno = 0;
    if (vfprintf(g->f, fmt, ap) < 0 && g->werr == 0)
        g->werr = errno != 0 ? errno : EIO;
    va_end(ap);
}

void
gp_quote(struct gp *g, const char *s)
{
    char *q = xmalloc(2 * strlen(s) + 3), *p = q;
    *p++ = '"';
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') {
            *p++ = '\\';
            *p++ = (char)c;
        } else if (c == '\n') {
            *p++ = '\\';
            *p++ = 'n';
        } else if (c >= 0x20 && c != 0x7f) {
            *p++ = (char)c;
        }
    }
    *p++ = '"';
    *p = '\0';
    gp_printf(g, "%s", q);
    free(q);
}

/* Enhanced-text markup characters, escaped by gp_text. */
#define GP_MARKUP "^_@&~{}"

void
gp_text(struct gp *g, const char *s)
{
    char *q = xmalloc(3 * strlen(s) + 3), *p = q;
    *p++ = '"';
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') {
            *p++ = '\\';
            *p++ = (char)c;
        } else if (strchr(GP_MARKUP, c) != NULL) {
            /* "\\_" in a double-quoted string is "\_" to the enhanced
             * text parser: a literal underscore. */
            *p++ = '\\';
            *p++ = '\\';
            *p++ = (char)c;
        } else if (c == '\n') {
            *p++ = '\\';
            *p++ = 'n';
        } else if (c >= 0x20 && c != 0x7f) {
            *p++ = (char)c;
        }
    }
    *p++ = '"';
    *p = '\0';
    gp_printf(g, "%s", q);
    free(q);
}

/* The Okabe-Ito palette, black first for the main curve, the yellow left
 * out (it vanishes on white).  With it go point shapes and dash patterns
 * that differ from line type to line type, so that the figure also reads
 * in grey. */
static const char *const gp_palette[] = {
    "#000000", "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9"
};
static const int gp_shapes[] = {7, 5, 9, 11, 13, 15, 4};

/* How the house style's text and lines follow the target.
 *   paper: a figure printed one column wide (85 mm = 240.9 points) has
 *   8-point text and half-point thin lines, so both are that fraction of
 *   the width: text 8/240.9 of it (26.6 pixels at 800), lines 0.5/240.9.
 *   pngcairo draws a point as 4/3 pixel (measured: DejaVu's capital H at
 *   100 points is 98 pixels, cap height 0.73 em), svg a font size in
 *   pixels, pdfcairo in points (with fontscale 1).
 *   screen: the sizes gnuplot's own default reads well at in a window. */
#define GP_COLUMN_POINTS 240.9
#define GP_PAPER_EM 8.0
#define GP_PAPER_LINE 0.5

double
gp_font_points(const struct gp_target *t)
{
    if (t->font_size > 0)
        return t->font_size;
    double w = t->width > 0 ? t->width : GP_PIXELS_W;
    double px_per_pt = t->term == GP_TERM_PNG ? 4.0 / 3.0 : 1.0;
    if (t->style == GP_STYLE_SCREEN || t->term == GP_TERM_SCREEN || t->term == GP_TERM_NONE)
        return t->term == GP_TERM_SVG ? 14.0 : 11.0;
    return floor(2.0 * w * GP_PAPER_EM / GP_COLUMN_POINTS / px_per_pt + 0.5) / 2.0;
}

/* gnuplot's svg terminal cannot measure text: it takes a character as
 * 0.7 em wide and a line as 1.5 em high (ascent 0.9, descent 0.25, leading
 * 0.35: svg.trm), where pngcairo and pdfcairo measure the font, about
 * 0.6 em a character and 1.25 / 1.1 em a line at the key's spacing 1.1.
 * The viewer then draws the text in its font, but gnuplot has placed it
 * by those sizes: on svg a key's box and the room left of a y axis's tick
 * labels for its label are that much larger than the layouts (measured
 * on pngcairo) expect.  Centred text (a title, x tick labels) is not:
 * only its centre is placed. */
void
gp_text_scale(const struct gp_target *t, double *hs, double *vs)
{
    const int svg = t->term == GP_TERM_SVG;
    *hs = svg ? 0.7 / 0.6 : 1.0;
    *vs = svg ? 1.5 / (1.25 / 1.1) : 1.0;
}

double
gp_line_scale(const struct gp_target *t)
{
    if (t->style == GP_STYLE_SCREEN || t->term == GP_TERM_SCREEN || t->term == GP_TERM_NONE)
        return 1.0;
    double s = t->width * GP_PAPER_LINE / GP_COLUMN_POINTS;
    return s < 1.0 ? 1.0 : floor(100.0 * s + 0.5) / 100.0;
}

int
gp_target_style(struct gp_target *t, int style, const char *font, char *msg, size_t n)
{
    t->style = style;
    t->font[0] = '\0';
    t->font_size = 0;
    if (font == NULL)
        return 0;
    const char *comma = strchr(font, ',');
    size_t len = comma != NULL ? (size_t)(comma - font) : strlen(font);
    if (len >= sizeof t->font || strpbrk(font, "\"'\\") != NULL
        || (len == 0 && comma == NULL)) {
        snprintf(msg, n, "--font is NAME, NAME,SIZE or ,SIZE (a family of at most %d "
                         "characters, no quotes), got '%s'", GP_FONT_NAME_MAX - 1, font);
        return -1;
    }
    if (comma != NULL) {
        char *end;
        errno = 0;
        double sz = strtod(comma + 1, &end);
        if (end == comma + 1 || *end != '\0' || errno != 0 || !(sz >= 4 && sz <= 100)) {
            snprintf(msg, n, "--font %s: the size after the comma is points, 4 to 100", font);
            return -1;
        }
        t->font_size = sz;
    }
    memcpy(t->font, font, len);
    t->font[len] = '\0';
    return 0;
}

/* The house style after the terminal (see gnuplot.h). */
static void
gp_house_style(struct gp *g)
{
    size_t np = sizeof gp_palette / sizeof gp_palette[0];
    /* The labels are UTF-8, which the cairo and svg terminals take as it
     * is.  No `set encoding utf8`: under the C locale (as in the tests)
     * gnuplot warns that iconv cannot convert its degree sign. */
    for (size_t i = 0; i < np; i++)
        gp_printf(g, "set linetype %zu lc rgb \"%s\" lw 1.5 pt %d dt %zu\n", i + 1,
                  gp_palette[i], gp_shapes[i], i % 5 + 1);
    gp_printf(g, "set linetype cycle %zu\n", np);
    gp_printf(g, "set border 3 lw 1\n"
                 "set tics out nomirror scale 0.75\n"
                 "set mxtics\nset mytics\n"
                 "set grid lt 0 lw 0.5 lc rgb \"#b0b0b0\"\n"
                 "set key inside top right noopaque nobox samplen 2 spacing 1.1\n");
}

void
gp_output(struct gp *g)
{
    const struct gp_target *t = &g->t;
    if (g->wrote_output)
        return;
    g->wrote_output = 1;
    char font[GP_FONT_NAME_MAX + 96];
    snprintf(font, sizeof font, "font \"%s,%.4g\" linewidth %.4g",
             t->font[0] ? t->font : GP_FONT_DEFAULT, gp_font_points(t), gp_line_scale(t));
    switch (t->term) {
    case GP_TERM_PNG:
        gp_printf(g, "set terminal pngcairo size %.0f,%.0f enhanced %s\n", t->width, t->height,
                  font);
        break;
    case GP_TERM_SVG:
        gp_printf(g, "set terminal svg size %.0f,%.0f fixed background \"white\" enhanced %s\n",
                  t->width, t->height, font);
        break;
    case GP_TERM_PDF:
        /* pdfcairo measures in inches; the user's size is in points.  Its
         * default fontscale is 0.5: the font size given is the printed one. */
        gp_printf(g, "set terminal pdfcairo size %.6gin,%.6gin enhanced fontscale 1 %s\n",
                  t->width / 72.0, t->height / 72.0, font);
        break;
    default:
        gp_printf(g, "set termoption enhanced\n");
        gp_house_style(g);
        return;
    }
    gp_printf(g, "set output ");
    /* gnuplot writes the figure into the file we opened (its fd 3), so no
     * name is looked up again; without /dev/fd, to the temporary's name,
     * or to the device itself. */
    gp_quote(g, g->kind != GP_PIPE ? t->path
                : g->byfd         ? "/dev/fd/3"
                : g->tmp != NULL  ? g->tmp
                                  : g->real);
    gp_printf(g, "\n");
    gp_house_style(g);
}

void
gp_data_begin(struct gp *g, const char *name)
{
    gp_printf(g, "$%s << EOD\n", name);
}

void
gp_data_row(struct gp *g, const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (isfinite(v[i]))
            gp_printf(g, "%s%.10g", i ? " " : "", v[i]);
        else
            gp_printf(g, "%sNaN", i ? " " : "");
    }
    gp_printf(g, "\n");
}

void
gp_data_break(struct gp *g)
{
    gp_printf(g, "\n");
}

void
gp_data_end(struct gp *g)
{
    gp_printf(g, "EOD\n");
}

/* ===================== Opening ===================== */

static struct gp *
gp_new(int kind, const struct gp_target *t)
{
    struct gp *g = xcalloc(1, sizeof *g);
    g->kind = kind;
    g->t = *t;
    g->fig = -1;
    return g;
}

struct gp *
gp_open_stream(FILE *out, const struct gp_target *t)
{
    struct gp *g = gp_new(GP_STREAM, t);
    g->f = out;
    return g;
}

struct gp *
gp_open_script(const char *path, const struct gp_target *t, char *msg, size_t n)
{
    struct gp *g = gp_new(GP_SCRIPT, t);
    if (afile_open(&g->af, path, msg, n) != 0) {
        free(g);
        return NULL;
    }
    g->f = g->af.f;
    return g;
}

static void
set_cloexec(int fd)
{
    int fl = fcntl(fd, F_GETFD);
    if (fl >= 0)
        fcntl(fd, F_SETFD, fl | FD_CLOEXEC);
}

/* Wait for the child; Ctrl-C while waiting terminates it.  Returns the
 * wait status. */
static int
reap(pid_t pid)
{
    int status = 0, killed = 0;
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR)
            return 0;
        if (sd_interrupted && !killed) {
            kill(pid, SIGTERM);
            killed = 1;
        }
    }
    return status;
}

/*
 * The child: stdin from the pipe, stdout and stderr into the log, its own
 * process group, default SIGPIPE (an ignored signal stays ignored across
 * exec).  If exec fails, errno goes back through the close-on-exec pipe
 * report, which a successful exec closes with nothing written.
 *
 * gnuplot reads a terminal-less standard input one byte per read(2) call,
 * which makes a trajectory of 10^5 points take seconds; named as the file
 * /dev/stdin, the same pipe is read through buffered stdio, ten times
 * faster.  Where /dev/stdin does not exist, plain standard input works too.
 */
static void
child_exec(const char *prog, int screen, int in, int logfd, int report, int fig)
{
    char *argv[4];
    int argc = 0;
    argv[argc++] = (char *)prog;
    if (screen)
        argv[argc++] = (char *)"-persist";
    setpgid(0, 0);
    signal(SIGPIPE, SIG_DFL);
    signal(SIGINT, SIG_DFL);
    /* A blocked signal stays blocked across exec (under MPI the UI blocks
     * SIGINT and SIGTERM): gnuplot gets none blocked. */
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, NULL);
    if (dup2(in, 0) < 0 || dup2(logfd, 1) < 0 || dup2(logfd, 2) < 0)
        _exit(127);
    close(in);
    /* The figure's file as fd 3, kept open across exec (the report pipe
     * moved off 3 first, should it be there). */
    if (fig >= 0 && report == 3 && (report = fcntl(3, F_DUPFD_CLOEXEC, 4)) < 0)
        _exit(127);
    if (fig >= 0 && (fig == 3 ? fcntl(3, F_SETFD, 0) : dup2(fig, 3)) < 0)
        _exit(127);
    if (access("/dev/stdin", R_OK) == 0)
        argv[argc++] = (char *)"/dev/stdin";
    argv[argc] = NULL;
    execvp(prog, argv);
    int e = errno;
    ssize_t w = write(report, &e, sizeof e);
    (void)w;
    _exit(127);
}

static struct gp *
open_pipe_here(const struct gp_target *t, char *msg, size_t n)
{
    const char *prog = gp_program();
    struct gp *g = gp_new(GP_PIPE, t);
    int in[2] = {-1, -1}, rep[2] = {-1, -1};

    /* Create the figure's file first, so an unwritable directory is
     * reported before any process starts: for a regular file its
     * temporary beside the target of a symbolic link (tempname.h), for a
     * device or a FIFO an unlinked file that is copied into it when
     * gnuplot is done, every write checked (gnuplot reports no failed
     * write of its own). */
    if (t->path != NULL) {
        int kind;
        if (out_resolve(t->path, &g->real, &kind, msg, n) != 0)
            goto fail;
        g->stream = kind != OUT_FILE;
        g->byfd = access("/dev/fd", F_OK) == 0;
        int e = 0;
        if (!g->stream) {
            g->mode = out_mode(g->real);
            e = tempname_create(g->real, &g->tmp, &g->fig);
        } else if (g->byfd) {
            FILE *tf = tmpfile();
            g->fig = tf != NULL ? dup(fileno(tf)) : -1;
            e = g->fig < 0 ? errno : 0;
            if (tf != NULL)
                fclose(tf);
        }
        if (e != 0) {
            if (!g->stream)
                out_temp_error(msg, n, t->path, g->real, e);
            else
                snprintf(msg, n, "cannot write %s: %s", t->path, strerror(e));
            goto fail;
        }
        if (g->fig >= 0)
            set_cloexec(g->fig);
    }
    g->log = tmpfile();
    if (g->log == NULL || pipe(in) != 0 || pipe(rep) != 0) {
        snprintf(msg, n, "cannot start gnuplot: %s", strerror(errno));
        goto fail;
    }
    /* Only the child's ends survive exec: gnuplot must see end of input
     * when we close the write end. */
    set_cloexec(in[1]);
    set_cloexec(rep[0]);
    set_cloexec(rep[1]);
    set_cloexec(fileno(g->log));
    fflush(NULL);
    g->pid = fork();
    if (g->pid < 0) {
        g->pid = 0;
        snprintf(msg, n, "cannot start gnuplot: %s", strerror(errno));
        goto fail;
    }
    if (g->pid == 0)
        child_exec(prog, t->term == GP_TERM_SCREEN, in[0], fileno(g->log), rep[1],
                   g->byfd ? g->fig : -1);
    close(in[0]);
    close(rep[1]);
    in[0] = rep[1] = -1;

    int e = 0;
    ssize_t got;
    while ((got = read(rep[0], &e, sizeof e)) < 0 && errno == EINTR)
        continue;
    close(rep[0]);
    rep[0] = -1;
    if (got > 0) {
        reap(g->pid);
        g->pid = 0;
        snprintf(msg, n, "cannot run gnuplot '%s': %s (install gnuplot, or set GNUPLOT to "
                         "its path)", prog, strerror(e));
        goto fail;
    }
    g->f = fdopen(in[1], "w");
    if (g->f == NULL) {
        snprintf(msg, n, "cannot start gnuplot: %s", strerror(errno));
        goto fail;
    }
    return g;

fail:
    for (int i = 0; i < 2; i++) {
        if (in[i] >= 0)
            close(in[i]);
        if (rep[i] >= 0)
            close(rep[i]);
    }
    gp_abort(g);
    return NULL;
}

/* Under MPI only rank 0 runs gnuplot; the others write to /dev/null and
 * take rank 0's outcome, here and in gp_close. */
struct gp *
gp_open_pipe(const struct gp_target *t, char *msg, size_t n)
{
    struct gp *g;
    if (sdmpi_quiet()) {
        g = gp_new(GP_NULL, t);
        g->f = sdmpi_devnull();
    } else {
        g = open_pipe_here(t, msg, n);
    }
    if (sdmpi_agree(g != NULL ? 0 : -1, msg, n) != 0) {
        gp_abort(g);
        return NULL;
    }
    return g;
}

/* ===================== Closing ===================== */

/* gnuplot's messages without blank lines, at most GP_LOG_MAX bytes (the
 * last ones: an error comes at the end).  Returns an allocated string. */
static char *
read_log(FILE *log)
{
    char *buf = xmalloc(GP_LOG_MAX + 1), line[512];
    size_t len = 0;
    buf[0] = '\0';
    if (log == NULL)
        return buf;
    fflush(log);
    rewind(log);
    while (fgets(line, sizeof line, log) != NULL) {
        size_t l = strlen(line);
        while (l > 0 && (line[l - 1] == '\n' || line[l - 1] == '\r' || line[l - 1] == ' '))
            line[--l] = '\0';
        if (strspn(line, " \t") == l)
            continue;
        if (len + l + 2 > GP_LOG_MAX) {
            /* Keep the tail: drop the oldest lines. */
            char *nl = strchr(buf, '\n');
            size_t cut = nl != NULL ? (size_t)(nl - buf) + 1 : len;
            memmove(buf, buf + cut, len - cut + 1);
            len -= cut;
            if (l + 2 > GP_LOG_MAX)
                continue;
        }
        if (len > 0)
            buf[len++] = '\n';
        memcpy(buf + len, line, l + 1);
        len += l;
    }
    return buf;
}

/* "what" followed by gnuplot's messages: on the same line when there is
 * one, else indented below. */
static void
with_log(char *msg, size_t n, const char *what, const char *log)
{
    if (log[0] == '\0') {
        snprintf(msg, n, "%s", what);
        return;
    }
    if (strchr(log, '\n') == NULL) {
        snprintf(msg, n, "%s: %s", what, log);
        return;
    }
    size_t len = (size_t)snprintf(msg, n, "%s; gnuplot said:", what);
    for (const char *p = log; *p && len + 1 < n;) {
        const char *e = strchr(p, '\n');
        size_t l = e != NULL ? (size_t)(e - p) : strlen(p);
        len += (size_t)snprintf(msg + len, n - len, "\n    %.*s", (int)l, p);
        p += l + (e != NULL);
    }
}

/* 1 when the file system of fd has no block left for this process (root
 * may use the reserved ones): gnuplot reports no failed write, so a
 * figure cut short is put down to a full disk only when the disk is. */
static int
fs_full(int fd)
{
    struct statvfs v;
    if (fstatvfs(fd, &v) != 0)
        return 0;
    return (geteuid() == 0 ? v.f_bfree : v.f_bavail) == 0;
}

/* Does the figure file end as a complete file of its format does?
 * gnuplot's terminals do not report a failed write (a full disk leaves a
 * truncated figure and exit status 0), so the end is checked: a PNG's
 * IEND chunk, an SVG's closing tag, a PDF's %%EOF marker.  0 when
 * complete, else -1 with the reason in what. */
static int
figure_complete(int fd, const char *name, int term, char *what, size_t n)
{
    static const unsigned char iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D',
                                           0xae, 0x42, 0x60, 0x82};
    struct stat st;
    if (fstat(fd, &st) != 0) {
        snprintf(what, n, "%s: cannot read the figure gnuplot wrote: %s", name,
                 strerror(errno));
        return -1;
    }
    if (st.st_size == 0) {
        snprintf(what, n, "gnuplot wrote nothing to %s%s%s", name, fs_full(fd) ? ": " : "",
                 fs_full(fd) ? strerror(ENOSPC) : "");
        return -1;
    }
    unsigned char tail[64];
    long len = st.st_size < (off_t)sizeof tail ? (long)st.st_size : (long)sizeof tail;
    int ok = pread(fd, tail, (size_t)len, st.st_size - len) == (ssize_t)len;
    while (ok && len > 0 && (tail[len - 1] == '\n' || tail[len - 1] == '\r'
                             || tail[len - 1] == ' ' || tail[len - 1] == '\t'))
        len--;
    if (ok) {
        switch (term) {
        case GP_TERM_PNG:
            ok = len >= 12 && memcmp(tail + len - 12, iend, 12) == 0;
            break;
        case GP_TERM_SVG:
            ok = len >= 6 && memcmp(tail + len - 6, "</svg>", 6) == 0;
            break;
        case GP_TERM_PDF:
            ok = len >= 5 && memcmp(tail + len - 5, "%%EOF", 5) == 0;
            break;
        default:
            break;
        }
    }
    if (!ok) {
        if (fs_full(fd))
            snprintf(what, n, "%s: gnuplot's figure is incomplete (%lld bytes): %s", name,
                     (long long)st.st_size, strerror(ENOSPC));
        else
            snprintf(what, n, "%s: gnuplot's figure is incomplete (%lld bytes; is the disk "
                     "full?)", name, (long long)st.st_size);
        return -1;
    }
    return 0;
}

/* gnuplot's warnings that mean the figure it drew is broken: the plot
 * collapsed to a strip, or a plot with nothing in it.  gnuplot still
 * writes such a figure and exits 0; the command fails instead, with
 * gnuplot's message, and writes nothing. */
static const char *const gp_broken[] = {
    "Terminal canvas area too small",
    "Skipping data file with no valid points",
    "No data in plot",
    "No valid points in histogram",
};

/* The first of gp_broken in gnuplot's messages, or NULL. */
static const char *
broken_warning(const char *log)
{
    for (size_t i = 0; i < sizeof gp_broken / sizeof gp_broken[0]; i++)
        if (strstr(log, gp_broken[i]) != NULL)
            return gp_broken[i];
    return NULL;
}

/* The figure gnuplot wrote into g->fig, complete, to its target: the
 * temporary synced, given its mode and renamed over a regular file; or
 * copied into a device or FIFO.  0, or 1 with the reason in what. */
static int
figure_commit(struct gp *g, char *what, size_t n)
{
    if (figure_complete(g->fig, g->t.path, g->t.term, what, n) != 0)
        return 1;
    int e;
    if (g->stream) {
        long long bytes;
        e = copy_to_stream(g->fig, g->real, &bytes);
    } else {
        e = temp_finish(g->fig, g->tmp, g->mode);
        if (e == EEXIST) {
            snprintf(what, n, "cannot write %s: its temporary %s was replaced while gnuplot "
                     "wrote it", g->t.path, g->tmp);
            tempname_forget(g->tmp);   /* not ours to remove now */
            free(g->tmp);
            g->tmp = NULL;
            return 1;
        }
    }
    close(g->fig);
    g->fig = -1;
    if (e == 0 && !g->stream && rename(g->tmp, g->real) != 0)
        e = errno;
    if (e != 0) {
        snprintf(what, n, "cannot write %s: %s", g->t.path, strerror(e));
        return 1;
    }
    if (g->tmp != NULL) {
        tempname_forget(g->tmp);
        free(g->tmp);
        g->tmp = NULL;
    }
    return 0;
}

static int
close_pipe(struct gp *g, char *msg, size_t n)
{
    /* Flush and close our end: gnuplot reads end of input and exits. */
    int werr = g->werr;
    if (ferror(g->f) && werr == 0)
        werr = EIO;
    errno = 0;
    if (fclose(g->f) != 0 && werr == 0)
        werr = errno != 0 ? errno : EIO;
    g->f = NULL;
    int status = reap(g->pid);
    g->pid = 0;
    char *log = read_log(g->log);
    char what[200];
    int bad = 1;
    if (WIFSIGNALED(status))
        snprintf(what, sizeof what, "gnuplot was killed by signal %d%s", WTERMSIG(status),
                 sd_interrupted ? " (interrupted)" : "");
    else if (WEXITSTATUS(status) != 0)
        snprintf(what, sizeof what, "gnuplot failed (exit status %d)", WEXITSTATUS(status));
    else if (werr == EPIPE)
        snprintf(what, sizeof what, "gnuplot exited before reading the whole plot");
    else if (werr != 0)
        snprintf(what, sizeof what, "writing to gnuplot: %s", strerror(werr));
    else if (broken_warning(log) != NULL && g->t.path != NULL && g->stream && g->fig < 0)
        /* A device or FIFO written in place (no /dev/fd): it has the figure. */
        snprintf(what, sizeof what, "gnuplot drew a broken figure into %s", g->t.path);
    else if (broken_warning(log) != NULL)
        snprintf(what, sizeof what, "gnuplot drew a broken figure%s%s%s",
                 g->t.path != NULL ? ", " : "", g->t.path != NULL ? g->t.path : "",
                 g->t.path != NULL ? " not written" : "");
    else
        bad = 0;
    if (!bad && g->fig >= 0)
        bad = figure_commit(g, what, sizeof what);
    if (bad)
        with_log(msg, n, what, log);
    else
        snprintf(msg, n, "%s", log);
    free(log);
    return bad ? -1 : 0;
}

int
gp_close(struct gp *g, char *msg, size_t n)
{
    int rc = 0;
    msg[0] = '\0';
    /* Closing the output makes the cairo terminals finish the file. */
    if (g->t.path != NULL)
        gp_printf(g, "unset output\n");
    switch (g->kind) {
    case GP_PIPE:
        rc = close_pipe(g, msg, n);
        break;
    case GP_SCRIPT:
        g->f = NULL;
        rc = afile_commit(&g->af, msg, n);
        break;
    case GP_NULL:
        fclose(g->f);
        g->f = NULL;
        break;
    default:
        if (fflush(g->f) != 0 || ferror(g->f)) {
            snprintf(msg, n, "writing the script: %s", strerror(errno));
            rc = -1;
        }
        g->f = NULL;
        break;
    }
    if (g->kind == GP_PIPE || g->kind == GP_NULL)
        rc = sdmpi_agree(rc, msg, n);
    gp_abort(g);
    return rc;
}

void
gp_abort(struct gp *g)
{
    if (g == NULL)
        return;
    if (g->kind == GP_PIPE) {
        if (g->f != NULL)
            fclose(g->f);
        if (g->pid > 0) {
            kill(g->pid, SIGTERM);
            reap(g->pid);
        }
        if (g->log != NULL)
            fclose(g->log);
        if (g->fig >= 0) {
            close(g->fig);
            /* Nothing goes into a device or FIFO; a FIFO's reader, if
             * there is one, gets end of file instead of waiting. */
            struct stat st;
            if (g->stream && stat(g->real, &st) == 0 && S_ISFIFO(st.st_mode)) {
                int fd = open(g->real, O_WRONLY | O_NONBLOCK | O_CLOEXEC);
                if (fd >= 0)
                    close(fd);
            }
        }
        if (g->tmp != NULL)
            tempname_remove(g->tmp);
    } else if (g->kind == GP_SCRIPT && g->f != NULL) {
        afile_abort(&g->af);
    } else if (g->kind == GP_NULL && g->f != NULL) {
        fclose(g->f);
    }
    free(g->tmp);
    free(g->real);
    free(g);
}
