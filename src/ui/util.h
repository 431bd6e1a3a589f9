/*
 * util.h - UI helpers: allocation that dies loudly (the UI's OOM policy; the
 * core returns SD_ENOMEM instead), strings, and atomic file writes.
 */
#ifndef SD_UTIL_H
#define SD_UTIL_H

#include <stddef.h>
#include <stdio.h>

void *xmalloc(size_t n);
void *xcalloc(size_t nmemb, size_t n);
void *xrealloc(void *p, size_t n);
char *xstrdup(const char *s);
char *xasprintf(const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 1, 2)))
#endif
    ;

/* Output files.  A path given for writing names one of three things:
 * "-", standard output; an existing file that is not a regular file (a
 * device node, a FIFO, a socket), which is written in place and never
 * replaced; or a regular file, existing or not, reached after following
 * symbolic links.  A regular file is written atomically: to a temporary
 * TARGET.sd~XXXXXX beside the link's target, created 0600 and never
 * through a link (tempname.h), which gets the old file's permission bits
 * (a new file's: 0666 less the umask) when it is complete and is renamed
 * over the target on commit, so a link stays a link, a failing command
 * never leaves half a file, and an old file is never lost.  Every write
 * is checked (the errno of the first failure is the one reported). */
enum out_kind {
    OUT_FILE,                 /* a regular file: temporary, then rename */
    OUT_STREAM,               /* a device, FIFO or socket: written in place */
    OUT_STDOUT                /* "-": standard output (flushed, not closed) */
};
/* Where path writes to: *real (owned) is path with its symbolic links
 * followed (a dangling link gives the file it would create), *kind what
 * it names.  0, or -1 with a message (a directory, a loop of links). */
int out_resolve(const char *path, char **real, int *kind, char *errbuf, size_t n);
/* The permission bits a regular file written to real gets: the old
 * file's, else a new file's (0666 less the umask). */
unsigned out_mode(const char *real);
/* The message of a temporary for real (path as the user wrote it) that
 * could not be created, errno e: when real exists, it says that the
 * failure was the temporary's in that directory (a file that can be
 * written in a directory that cannot is refused, and the errno alone, as
 * the kernel's ENOENT in /proc, named the wrong cause). */
void out_temp_error(char *errbuf, size_t n, const char *path, const char *real, int e);
/* Can path be written, as afile_open would write it?  A regular file's
 * temporary is created beside it and removed again; a device or FIFO
 * must be writable (access(2)), and is not opened (a FIFO would wait for
 * its reader).  For the --out of a study, checked before hours of work
 * rather than after.  0, or -1 with afile_open's message. */
int out_probe(const char *path, char *errbuf, size_t n);
/* A complete temporary tmp open on fd made ready to be renamed: synced,
 * given mode, and still the entry tmp names (else EEXIST: someone put
 * another there).  0 or an errno value. */
int temp_finish(int fd, const char *tmp, unsigned mode);
/* Copy the file open on from, from its start, to the device or FIFO real,
 * every write checked: 0 or the errno of the first failure; *bytes the
 * bytes that reached it. */
int copy_to_stream(int from, const char *real, long long *bytes);

typedef struct afile {
    FILE *f;                  /* stream to write to */
    char *path;               /* the path as given (for messages), owned */
    char *real;               /* where the data goes (links followed), owned */
    char *tmp;                /* OUT_FILE: the temporary path, owned; else NULL */
    struct afile_sink *sink;  /* the checked writes under f (util.c), owned */
    unsigned mode;            /* OUT_FILE: the permission bits it gets on commit */
    int kind;                 /* enum out_kind */
    int quiet;                /* an MPI rank but the first: written to /dev/null (mpiui.h) */
} afile;
int afile_open(afile *a, const char *path, char *errbuf, size_t n);
/* Flush, sync (regular files) and close, then rename; on any failed write,
 * flush, sync or close remove the temporary and return -1 with the reason.
 * Under MPI (mpiui.h) both are collective: rank 0 writes, the other ranks
 * write to /dev/null and return what rank 0 returned. */
int afile_commit(afile *a, char *errbuf, size_t n);
/* Close and remove the temporary (the old file, if any, stays; what went
 * to a stream is gone). */
void afile_abort(afile *a);

/* Make the directories of a path (mkdir -p of its dirname); 0 on success. */
int mkdir_parents(const char *path);

#endif /* SD_UTIL_H */
