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

/* Atomic output: write to PATH.tmp.PID, then rename over PATH on commit, so a
 * failing command never leaves a half-written file nor loses an old one. */
typedef struct afile {
    FILE *f;                  /* stream to write to */
    char *path;               /* final path, owned */
    char *tmp;                /* temporary path, owned */
} afile;
int afile_open(afile *a, const char *path, char *errbuf, size_t n);
/* Close and rename; on any write error remove the temporary and return -1. */
int afile_commit(afile *a, char *errbuf, size_t n);
/* Close and remove the temporary (the old file, if any, stays). */
void afile_abort(afile *a);

/* Make the directories of a path (mkdir -p of its dirname); 0 on success. */
int mkdir_parents(const char *path);

#endif /* SD_UTIL_H */
