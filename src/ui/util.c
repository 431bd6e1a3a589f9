/* util.c - allocation, strings, atomic files (see util.h). */
#define _GNU_SOURCE 1         /* fopencookie */
#include <config.h>
#include "util.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "mpiui.h"
#include "tempname.h"

static void
oom(size_t n)
{
    fprintf(stderr, "spurdyn: out of memory (%zu bytes)\n", n);
    exit(1);
}

void *
xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    if (p == NULL)
        oom(n);
    return p;
}

void *
xcalloc(size_t nmemb, size_t n)
{
    void *p = calloc(nmemb ? nmemb : 1, n ? n : 1);
    if (p == NULL)
        oom(nmemb * n);
    return p;
}

void *
xrealloc(void *p, size_t n)
{
    void *q = realloc(p, n ? n : 1);
    if (q == NULL)
        oom(n);
    return q;
}

char *
xstrdup(const char *s)
{
    size_t n = strlen(s) + 1;
    return memcpy(xmalloc(n), s, n);
}

char *
xasprintf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    char *s = xmalloc((size_t)n + 1);
    va_start(ap, fmt);
    vsnprintf(s, (size_t)n + 1, fmt, ap);
    va_end(ap);
    return s;
}

/* The most symbolic links followed for one path (as the kernel's ELOOP). */
#define OUT_MAX_LINKS 40

int
out_resolve(const char *path, char **real, int *kind, char *errbuf, size_t n)
{
    *real = NULL;
    if (path[0] == '\0') {
        /* lstat("") fails as a missing file would, and the temporary went
         * to the working directory, to fail only at the rename: `output ""`
         * then took every later command's text with it. */
        snprintf(errbuf, n, "cannot write '': the file name is empty");
        return -1;
    }
    if (strcmp(path, "-") == 0) {
        *kind = OUT_STDOUT;
        *real = xstrdup(path);
        return 0;
    }
    char *p = xstrdup(path);
    for (int links = 0;; links++) {
        struct stat st;
        if (lstat(p, &st) != 0) {
            /* Not there (or not reachable): a new regular file, and a
             * failing open will say why. */
            *kind = OUT_FILE;
            break;
        }
        if (S_ISLNK(st.st_mode)) {
            if (links == OUT_MAX_LINKS) {
                snprintf(errbuf, n, "cannot write %s: %s", path, strerror(ELOOP));
                free(p);
                return -1;
            }
            char *to = xmalloc((size_t)st.st_size + 2);
            ssize_t len = readlink(p, to, (size_t)st.st_size + 1);
            if (len < 0 || len > st.st_size) {
                snprintf(errbuf, n, "cannot write %s: %s", path,
                         len < 0 ? strerror(errno) : "link changed while read");
                free(to);
                free(p);
                return -1;
            }
            to[len] = '\0';
            char *slash = strrchr(p, '/');
            char *next = to[0] == '/' || slash == NULL
                             ? xstrdup(to)
                             : xasprintf("%.*s/%s", (int)(slash - p), p, to);
            free(to);
            free(p);
            p = next;
            continue;
        }
        if (S_ISDIR(st.st_mode)) {
            snprintf(errbuf, n, "cannot write %s: %s", path, strerror(EISDIR));
            free(p);
            return -1;
        }
        *kind = S_ISREG(st.st_mode) ? OUT_FILE : OUT_STREAM;
        break;
    }
    *real = p;
    return 0;
}

/* ===================== Atomic files ===================== */

/* The stream of a file or device we write: each write(2) checked, the
 * errno of the first that failed kept, the bytes that reached it counted.
 * A stdio stream keeps only its error flag after a failed write, and a
 * later fflush of an empty buffer sets no errno, so a full disk used to
 * read "Input/output error". */
struct afile_sink {
    int fd;
    int err;                  /* errno of the first failed write, or 0 */
    long long bytes;          /* written */
};

static ssize_t
sink_write(void *cookie, const char *buf, size_t len)
{
    struct afile_sink *k = cookie;
    size_t done = 0;
    while (done < len) {
        ssize_t w = write(k->fd, buf + done, len - done);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0) {
            if (k->err == 0)
                k->err = w < 0 ? errno : EIO;
            return done > 0 ? (ssize_t)done : -1;
        }
        done += (size_t)w;
        k->bytes += w;
    }
    return (ssize_t)done;
}

static int
sink_close(void *cookie)
{
    struct afile_sink *k = cookie;
    int rc = 0;
    if (k->fd >= 0 && close(k->fd) != 0) {
        if (k->err == 0)
            k->err = errno;
        rc = -1;
    }
    k->fd = -1;
    return rc;
}

/* A stream on fd (owned from now on) through sink k, or NULL. */
static FILE *
sink_open(struct afile_sink *k, int fd)
{
    k->fd = fd;
    k->err = 0;
    k->bytes = 0;
#ifdef HAVE_FOPENCOOKIE
    cookie_io_functions_t io = {NULL, sink_write, NULL, sink_close};
    FILE *f = fopencookie(k, "w", io);
#else
    FILE *f = fdopen(fd, "w");
#endif
    if (f == NULL)
        close(fd);
    return f;
}

static void
afile_free(afile *a)
{
    if (a->tmp != NULL)
        tempname_forget(a->tmp);
    free(a->path);
    free(a->real);
    free(a->tmp);
    free(a->sink);
    a->f = NULL;
    a->path = a->real = a->tmp = NULL;
    a->sink = NULL;
}

/* The permission bits a new file gets (0666 less the umask), read
 * without changing it for longer than the call. */
static mode_t
new_file_mode(void)
{
    mode_t m = umask(0);
    umask(m);
    return 0666 & ~m;
}

unsigned
out_mode(const char *real)
{
    struct stat st;
    return stat(real, &st) == 0 ? (unsigned)(st.st_mode & 07777) : (unsigned)new_file_mode();
}

void
out_temp_error(char *errbuf, size_t n, const char *path, const char *real, int e)
{
    struct stat st;
    if (lstat(real, &st) != 0) {
        snprintf(errbuf, n, "cannot write %s: %s", path, strerror(e));
        return;
    }
    const char *slash = strrchr(real, '/');
    int dl = slash == NULL ? 1 : slash == real ? 1 : (int)(slash - real);
    snprintf(errbuf, n, "cannot write %s: cannot create a temporary file in %.*s: %s (a file "
             "is replaced by renaming a complete copy over it)", path, dl,
             slash == NULL ? "." : real, strerror(e));
}

int
out_probe(const char *path, char *errbuf, size_t n)
{
    char *real;
    int kind;
    if (out_resolve(path, &real, &kind, errbuf, n) != 0)
        return -1;
    int rc = 0;
    if (kind == OUT_FILE) {
        char *tmp;
        int fd, e = tempname_create(real, &tmp, &fd);
        if (e != 0) {
            out_temp_error(errbuf, n, path, real, e);
            rc = -1;
        } else {
            close(fd);
            tempname_remove(tmp);
            free(tmp);
        }
    } else if (kind == OUT_STREAM && access(real, W_OK) != 0) {
        snprintf(errbuf, n, "cannot write %s: %s", path, strerror(errno));
        rc = -1;
    }
    free(real);
    return rc;
}

/* 0 when the directory entry tmp is still the file open on fd (nobody
 * renamed it away and put something else there), else an errno value. */
static int
still_ours(const char *tmp, int fd)
{
    struct stat a, b;
    if (fstat(fd, &a) != 0 || lstat(tmp, &b) != 0)
        return errno;
    return a.st_dev == b.st_dev && a.st_ino == b.st_ino ? 0 : EEXIST;
}

int
temp_finish(int fd, const char *tmp, unsigned mode)
{
    if (fsync(fd) != 0 && errno != EINVAL && errno != ENOTSUP)
        return errno;
    if (fchmod(fd, (mode_t)mode) != 0)
        return errno;
    return still_ours(tmp, fd);
}

int
copy_to_stream(int from, const char *real, long long *bytes)
{
    *bytes = 0;
    if (lseek(from, 0, SEEK_SET) != 0)
        return errno;
    int to = open(real, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (to < 0)
        return errno;
    struct afile_sink k = {to, 0, 0};
    char buf[65536];
    int e = 0;
    for (;;) {
        ssize_t r = read(from, buf, sizeof buf);
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0) {
            e = errno;
            break;
        }
        if (r == 0 || sink_write(&k, buf, (size_t)r) != r)
            break;
    }
    if (e == 0)
        e = k.err;
    if (close(to) != 0 && e == 0)
        e = errno;
    *bytes = k.bytes;
    return e;
}

static int
afile_open_here(afile *a, const char *path, char *errbuf, size_t n)
{
    if (out_resolve(path, &a->real, &a->kind, errbuf, n) != 0)
        return -1;
    a->path = xstrdup(path);
    if (a->kind == OUT_STDOUT) {
        a->f = stdout;
        return 0;
    }
    int fd, e = 0;
    if (a->kind == OUT_STREAM) {
        fd = open(a->real, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
        e = fd < 0 ? errno : 0;
    } else {
        /* The old file's permission bits, else a new file's, given to the
         * temporary (created 0600) when it is complete. */
        a->mode = out_mode(a->real);
        e = tempname_create(a->real, &a->tmp, &fd);
        if (e == 0)
            (void)fcntl(fd, F_SETFD, FD_CLOEXEC);
    }
    if (e == 0) {
        a->sink = xmalloc(sizeof *a->sink);
        a->f = sink_open(a->sink, fd);
        e = a->f == NULL ? errno : 0;
    }
    if (e != 0) {
        if (a->kind == OUT_FILE && a->tmp == NULL)
            out_temp_error(errbuf, n, path, a->real, e);
        else
            snprintf(errbuf, n, "cannot write %s: %s", path, strerror(e));
        if (a->tmp != NULL)
            tempname_remove(a->tmp);
        afile_free(a);
        return -1;
    }
    return 0;
}

/* Under MPI every rank opens and commits, so that every rank goes on as
 * rank 0 does; only rank 0 writes (the others to /dev/null), and its
 * outcome, success or the reason of a failure, is every rank's. */
int
afile_open(afile *a, const char *path, char *errbuf, size_t n)
{
    memset(a, 0, sizeof *a);
    int rc;
    if (sdmpi_quiet()) {
        a->path = xstrdup(path);
        a->real = xstrdup("/dev/null");
        a->kind = OUT_STREAM;
        a->quiet = 1;
        a->f = sdmpi_devnull();
        rc = 0;
    } else {
        rc = afile_open_here(a, path, errbuf, n);
    }
    if (sdmpi_agree(rc, errbuf, n) != 0) {
        if (rc == 0)
            afile_abort(a);
        return -1;
    }
    return 0;
}

static int afile_commit_here(afile *a, char *errbuf, size_t n);

int
afile_commit(afile *a, char *errbuf, size_t n)
{
    int rc;
    if (a->quiet) {
        fclose(a->f);
        afile_free(a);
        rc = 0;
    } else {
        rc = afile_commit_here(a, errbuf, n);
    }
    return sdmpi_agree(rc, errbuf, n);
}

static int
afile_commit_here(afile *a, char *errbuf, size_t n)
{
    /* The first failed write's errno (the sink's), else the flush's. */
    int bad = ferror(a->f) != 0;
    errno = 0;
    if (fflush(a->f) != 0)
        bad = 1;
    int err = 0;
    if (bad)
        err = a->sink != NULL && a->sink->err != 0 ? a->sink->err : errno != 0 ? errno : EIO;
    if (!bad && a->kind == OUT_FILE) {
        /* A regular file reaches the disk, with its permission bits, before
         * it replaces the old one, and only if its name is still ours. */
        err = temp_finish(a->sink->fd, a->tmp, a->mode);
        bad = err != 0;
    }
    if (a->kind != OUT_STDOUT) {
        errno = 0;
        if (fclose(a->f) != 0 && !bad) {
            bad = 1;
            err = a->sink != NULL && a->sink->err != 0 ? a->sink->err
                  : errno != 0                          ? errno
                                                        : EIO;
        }
    }
    a->f = NULL;
    if (!bad && a->kind == OUT_FILE && rename(a->tmp, a->real) != 0) {
        bad = 1;
        err = errno;
    }
    if (bad) {
        if (a->kind == OUT_STDOUT)
            snprintf(errbuf, n, "cannot write to standard output: %s", strerror(err));
        else if (err == EEXIST && a->tmp != NULL)
            snprintf(errbuf, n, "cannot write %s: its temporary %s was replaced while it was "
                     "written", a->path, a->tmp);
        else
            snprintf(errbuf, n, "cannot write %s: %s", a->path, strerror(err));
        if (a->tmp != NULL && err != EEXIST)
            tempname_remove(a->tmp);
    }
    afile_free(a);
    return bad ? -1 : 0;
}

void
afile_abort(afile *a)
{
    if (a->f != NULL) {
        if (a->kind == OUT_STDOUT)
            fflush(a->f);
        else
            fclose(a->f);
    }
    if (a->tmp != NULL)
        tempname_remove(a->tmp);
    afile_free(a);
}

int
mkdir_parents(const char *path)
{
    char *p = xstrdup(path);
    for (char *c = p + 1; *c; c++) {
        if (*c != '/')
            continue;
        *c = '\0';
        if (mkdir(p, 0700) != 0 && errno != EEXIST) {
            free(p);
            return -1;
        }
        *c = '/';
    }
    free(p);
    return 0;
}
