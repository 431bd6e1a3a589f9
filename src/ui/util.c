/* util.c - allocation, strings, atomic files (see util.h). */
#include <config.h>
#include "util.h"

#include <errno.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "mpiui.h"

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

static void
afile_free(afile *a)
{
    free(a->path);
    free(a->real);
    free(a->tmp);
    a->f = NULL;
    a->path = a->real = a->tmp = NULL;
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
    if (a->kind == OUT_STREAM) {
        a->f = fopen(a->real, "w");
    } else {
        struct stat st;
        int had = stat(a->real, &st) == 0;
        a->tmp = xasprintf("%s.tmp.%ld", a->real, (long)getpid());
        a->f = fopen(a->tmp, "w");
        if (a->f != NULL && had)
            (void)fchmod(fileno(a->f), st.st_mode & 07777);   /* keep its permissions */
    }
    if (a->f == NULL) {
        snprintf(errbuf, n, "cannot write %s: %s", path, strerror(errno));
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
    /* After a failed buffered write the stream keeps only its error flag;
     * flushing again tries the rest and tells why (ENOSPC, EIO, ...). */
    int bad = ferror(a->f) != 0;
    errno = 0;
    if (fflush(a->f) != 0)
        bad = 1;
    int err = bad ? (errno != 0 ? errno : EIO) : 0;
    /* A regular file reaches the disk before it replaces the old one; a
     * device or FIFO may not sync (EINVAL), which is no error. */
    if (!bad && a->kind == OUT_FILE && fsync(fileno(a->f)) != 0 && errno != EINVAL
        && errno != ENOTSUP) {
        bad = 1;
        err = errno;
    }
    if (a->kind != OUT_STDOUT) {
        errno = 0;
        if (fclose(a->f) != 0 && !bad) {
            bad = 1;
            err = errno != 0 ? errno : EIO;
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
        else
            snprintf(errbuf, n, "cannot write %s: %s", a->path, strerror(err));
        if (a->tmp != NULL)
            remove(a->tmp);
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
        remove(a->tmp);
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
