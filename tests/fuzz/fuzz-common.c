/* fuzz-common.c - what the fuzz harnesses share (see fuzz.h). */
#define _GNU_SOURCE
#include <config.h>
#include "fuzz.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include "commands.h"
#include "session.h"

static char scratch[256];
static struct timespec scratch_mtime;

static void
remove_entries(void)
{
    DIR *d = opendir(scratch);
    if (d == NULL)
        return;
    struct dirent *e;
    char path[600];
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        snprintf(path, sizeof path, "%s/%s", scratch, e->d_name);
        if (unlink(path) != 0)
            rmdir(path);
    }
    closedir(d);
}

static void
remove_scratch(void)
{
    if (scratch[0] == '\0')
        return;
    remove_entries();
    if (chdir("/") == 0)
        rmdir(scratch);
}

void
fuzz_clean_dir(void)
{
    struct stat st;
    if (scratch[0] == '\0' || stat(scratch, &st) != 0)
        return;
    if (st.st_mtim.tv_sec == scratch_mtime.tv_sec && st.st_mtim.tv_nsec == scratch_mtime.tv_nsec)
        return;
    remove_entries();
    if (stat(scratch, &st) == 0)
        scratch_mtime = st.st_mtim;
}

/* path made absolute against the starting directory cwd (malloc'd). */
static char *
absolute(const char *cwd, const char *prefix, const char *path)
{
    size_t n = strlen(cwd) + strlen(prefix) + strlen(path) + 3;
    char *a = malloc(n);
    if (a == NULL)
        abort();
    if (path[0] == '/' || path[0] == '\0')
        snprintf(a, n, "%s%s", prefix, path);
    else
        snprintf(a, n, "%s%s/%s", prefix, cwd, path);
    return a;
}

void
fuzz_setup(int *argc, char ***argv)
{
    static int done;
    if (done)
        return;
    done = 1;
    /* libFuzzer reads its arguments after LLVMFuzzerInitialize: the
     * relative paths among them (corpus directories, input files, -dict,
     * -artifact_prefix, -exact_artifact_path) are made absolute here, since
     * the harness then works in its scratch directory.  The copies live as
     * long as the process. */
    char cwd[4096];
    if (argc != NULL && argv != NULL && getcwd(cwd, sizeof cwd) != NULL) {
        static const char *const path_flags[] = {"-dict=", "-artifact_prefix=",
                                                 "-exact_artifact_path=", NULL};
        static char **a;      /* static: reachable to the end, for LeakSanitizer */
        a = calloc((size_t)*argc + 1, sizeof *a);
        if (a == NULL)
            abort();
        for (int i = 0; i < *argc; i++) {
            const char *w = (*argv)[i];
            a[i] = (*argv)[i];
            if (i == 0)
                continue;
            if (w[0] != '-') {
                a[i] = absolute(cwd, "", w);
                continue;
            }
            for (int k = 0; path_flags[k] != NULL; k++)
                if (strncmp(w, path_flags[k], strlen(path_flags[k])) == 0)
                    a[i] = absolute(cwd, path_flags[k], w + strlen(path_flags[k]));
        }
        *argv = a;
    }
    if (getenv("SPURDYN_FUZZ_VERBOSE") == NULL) {
        int fd = open("/dev/null", O_WRONLY);
        if (fd >= 0) {
            dup2(fd, STDOUT_FILENO);
            close(fd);
        }
    }
    /* `plot ... to FILE` runs gnuplot: here it cannot start, and reports so. */
    setenv("GNUPLOT", "/nonexistent/spurdyn-fuzz-no-gnuplot", 1);
    unsetenv("DISPLAY");
    setenv("SPURDYN_HISTORY", "", 1);
    const char *tmp = getenv("TMPDIR");
    snprintf(scratch, sizeof scratch, "%s/spurdyn-fuzz.XXXXXX",
             tmp != NULL && tmp[0] == '/' ? tmp : "/tmp");
    if (mkdtemp(scratch) == NULL || chdir(scratch) != 0) {
        fprintf(stderr, "fuzz: cannot make a scratch directory %s: %s\n", scratch,
                strerror(errno));
        abort();
    }
    struct stat st;
    if (stat(scratch, &st) == 0)
        scratch_mtime = st.st_mtim;
    atexit(remove_scratch);
}

int
fuzz_strict(void)
{
    const char *e = getenv("SPURDYN_FUZZ_STRICT");
    return e != NULL && e[0] != '\0';
}

/* The harnesses' LLVMFuzzerInitialize unless one defines its own (weak):
 * fuzz_setup alone. */
__attribute__((weak)) int
LLVMFuzzerInitialize(int *argc, char ***argv)
{
    fuzz_setup(argc, argv);
    return 0;
}

/* ===================== Sessions ===================== */

static sd_pipeline tables;
static int have_tables;
static FILE *devnull;

void
fuzz_session_begin(struct session *s)
{
    if (!have_tables) {
        pipe_init(&tables);
        have_tables = 1;
    }
    if (devnull == NULL && (devnull = fopen("/dev/null", "w")) == NULL)
        abort();
    sess_init_tables(s, &tables);
    s->cmds = cmd_table;
    s->batch = 1;
    s->interactive = 0;
    s->jobs = 1;
    s->out = devnull;
    sd_interrupted = 0;
}

void
fuzz_session_small(struct session *s)
{
    s->params.transient = 4;
    s->params.keep = 8;
    s->params.steps = 64;
    s->params.mem_limit = 64;
}

void
fuzz_session_end(struct session *s)
{
    sess_free_tables(s, &tables);
    sd_interrupted = 0;
    clearerr(devnull);
}

/* ===================== The time budget ===================== */

long
fuzz_env_ms(const char *prog, const char *name, long dflt)
{
    const char *env = getenv(name);
    if (env == NULL || *env == '\0')
        return dflt;
    char *end;
    long ms = strtol(env, &end, 10);
    if (*end != '\0' || ms < 1 || ms > 10000) {
        fprintf(stderr, "%s: %s '%s': expected milliseconds from 1 to 10000\n", prog, name,
                env);
        exit(2);
    }
    return ms;
}

static timer_t budget_timer;
static int have_timer;

static void
on_budget(int sig)
{
    (void)sig;
    sd_interrupted = 1;
}

void
fuzz_budget_start(long ms)
{
    if (!have_timer) {
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_budget;
        sa.sa_flags = SA_RESTART;
        sigemptyset(&sa.sa_mask);
        /* SIGVTALRM: neither libFuzzer (SIGALRM for -timeout) nor the
         * sanitizers use it. */
        struct sigevent ev;
        memset(&ev, 0, sizeof ev);
        ev.sigev_notify = SIGEV_SIGNAL;
        ev.sigev_signo = SIGVTALRM;
        if (sigaction(SIGVTALRM, &sa, NULL) != 0
            || timer_create(CLOCK_MONOTONIC, &ev, &budget_timer) != 0) {
            perror("fuzz: timer");
            abort();
        }
        have_timer = 1;
    }
    struct itimerspec it = {{0, 1000000L}, {ms / 1000, (ms % 1000) * 1000000L}};
    timer_settime(budget_timer, 0, &it, NULL);
}

void
fuzz_budget_stop(void)
{
    if (!have_timer)
        return;
    struct itimerspec it;
    memset(&it, 0, sizeof it);
    timer_settime(budget_timer, 0, &it, NULL);
    sd_interrupted = 0;
}

/* ===================== Files in memory ===================== */

const char *
fuzz_file(int k, const void *data, size_t size)
{
    static int fd[FUZZ_MAX_FILES];
    static char path[FUZZ_MAX_FILES][40];
    if (k < 0 || k >= FUZZ_MAX_FILES)
        abort();
    if (path[k][0] == '\0') {
        fd[k] = memfd_create("spurdyn-fuzz", 0);
        if (fd[k] < 0) {
            perror("fuzz: memfd_create");
            abort();
        }
        snprintf(path[k], sizeof path[k], "/proc/self/fd/%d", fd[k]);
    }
    if (ftruncate(fd[k], 0) != 0
        || (size > 0 && pwrite(fd[k], data, size, 0) != (ssize_t)size)) {
        perror("fuzz: memfd write");
        abort();
    }
    return path[k];
}

/* ===================== Sweep-file keys ===================== */

/* Read text as a sweep file; SD_OK with *sw to free, or the error. */
static int
read_text(const char *text, size_t n, sweep *sw, sd_err *err)
{
    FILE *f = fmemopen((void *)text, n, "r");
    if (f == NULL)
        return sd_err_set(err, SD_ENOMEM, "fmemopen");
    int rc = sweep_read(f, sw, err);
    fclose(f);
    return rc;
}

/* The line of text that starts at p (length up to, without, its '\n'). */
static size_t
line_len(const char *p, const char *end)
{
    const char *q = memchr(p, '\n', (size_t)(end - p));
    return q != NULL ? (size_t)(q - p) : (size_t)(end - p);
}

static void
append(char **buf, size_t *len, size_t *cap, const char *s, size_t n)
{
    if (*len + n + 1 > *cap) {
        size_t c = *cap ? *cap : 256;
        while (c < *len + n + 1)
            c *= 2;
        char *b = realloc(*buf, c);
        if (b == NULL)
            abort();
        *buf = b;
        *cap = c;
    }
    memcpy(*buf + *len, s, n);
    *len += n;
    (*buf)[*len] = '\0';
}

/* The header of text (every line before the first "points " line, with
 * "key" lines dropped), then a "key K" line after the first (none when key
 * is NULL) and an empty point list. */
static char *
header_text(const char *text, size_t size, const char *key, size_t *n)
{
    char *b = NULL;
    size_t len = 0, cap = 0;
    const char *p = text, *end = text + size;
    int first = 1;
    while (p < end) {
        size_t k = line_len(p, end);
        if (k >= 7 && memcmp(p, "points ", 7) == 0)
            break;
        if (!(k >= 4 && memcmp(p, "key ", 4) == 0)) {
            append(&b, &len, &cap, p, k);
            append(&b, &len, &cap, "\n", 1);
        }
        if (first && key != NULL) {
            append(&b, &len, &cap, "key ", 4);
            append(&b, &len, &cap, key, strlen(key));
            append(&b, &len, &cap, "\n", 1);
        }
        first = 0;
        p += k + 1;
    }
    append(&b, &len, &cap, "points 0\neof\n", 13);
    *n = len;
    return b;
}

/* The most grid points a "range" line of text declares (the reader takes
 * the last one), 0 when unclear. */
static long
declared_points(const char *text, size_t size)
{
    const char *p = text, *end = text + size;
    long most = 0;
    while (p < end) {
        size_t k = line_len(p, end);
        if (k >= 6 && memcmp(p, "range ", 6) == 0) {
            char tmp[200];
            long npts = 0;
            snprintf(tmp, sizeof tmp, "%.*s", (int)(k < 190 ? k : 190), p);
            if (sscanf(tmp, "range %*f %*f %ld", &npts) == 1 && npts > most)
                most = npts;
        }
        p += k + 1;
    }
    return most;
}

char *
fuzz_sweep_fix_keys(const char *text, size_t size, size_t *n)
{
    char key[17] = "";
    long npts = declared_points(text, size);
    if (npts > FUZZ_MAX_SWEEP_POINTS || npts < -FUZZ_MAX_SWEEP_POINTS)
        return NULL;
    sweep sw;
    sd_err e;
    size_t hn;
    char *h = header_text(text, size, NULL, &hn);
    int rc = read_text(h, hn, &sw, &e);
    free(h);
    /* The reader's message names the key it computed: "... does not match
     * its contents (K): ..."; without a key line the stored key is empty. */
    const char *m = rc != SD_OK ? strstr(e.msg, "does not match its contents (") : NULL;
    if (rc == SD_OK) {
        snprintf(key, sizeof key, "%016" PRIx64, sw.key);
        sweep_free(&sw);
    } else if (m != NULL) {
        snprintf(key, sizeof key, "%.16s", m + strlen("does not match its contents ("));
    }
    char *out = NULL;
    size_t len = 0, cap = 0;
    if (key[0] == '\0') {
        append(&out, &len, &cap, text, size);
        *n = len;
        return out;
    }
    h = header_text(text, size, key, &hn);
    rc = read_text(h, hn, &sw, &e);
    free(h);
    /* The whole text with the key line (added after the first line when
     * there is none) and every pt line's last word replaced. */
    const char *p = text, *end = text + size;
    int have_key = 0, first = 1;
    for (const char *q = text; q < end; q += line_len(q, end) + 1)
        if (line_len(q, end) >= 4 && memcmp(q, "key ", 4) == 0)
            have_key = 1;
    while (p < end) {
        size_t k = line_len(p, end);
        int nl = p + k < end;
        if (!have_key && !first) {
            append(&out, &len, &cap, "key ", 4);
            append(&out, &len, &cap, key, 16);
            append(&out, &len, &cap, "\n", 1);
            have_key = 1;
        }
        first = 0;
        if (k >= 4 && memcmp(p, "key ", 4) == 0) {
            append(&out, &len, &cap, "key ", 4);
            append(&out, &len, &cap, key, 16);
        } else if (rc == SD_OK && k >= 3 && memcmp(p, "pt ", 3) == 0) {
            char tmp[64];
            int d, i;
            size_t w = k;
            while (w > 0 && p[w - 1] != ' ')
                w--;
            snprintf(tmp, sizeof tmp, "%.*s", (int)(k < 60 ? k : 60), p);
            if (w > 3 && sscanf(tmp, "pt %d %d", &d, &i) == 2 && d >= 0 && d < sw.ndir
                && i >= 0 && i < sw.spec.n) {
                char kt[20];
                snprintf(kt, sizeof kt, "%016" PRIx64, sw.pts[d][i].key);
                append(&out, &len, &cap, p, w);
                append(&out, &len, &cap, kt, 16);
            } else {
                append(&out, &len, &cap, p, k);
            }
        } else {
            append(&out, &len, &cap, p, k);
        }
        if (nl)
            append(&out, &len, &cap, "\n", 1);
        p += k + 1;
    }
    if (rc == SD_OK)
        sweep_free(&sw);
    if (out == NULL)
        append(&out, &len, &cap, "", 0);
    *n = len;
    return out;
}
