/*
 * sd.h - project-wide status codes and the error detail record.
 *
 * Every core function returns an int status: 0 (SD_OK) on success, a GSL
 * error value for the meanings GSL already names, or a project code above
 * 1024.  Details go into an optional caller-owned sd_err (NULL allowed); its
 * fixed buffer means the error path never allocates.  Positive codes below
 * 1024 that are not GSL errors are informational (SD_EVENT).
 */
#ifndef SD_SD_H
#define SD_SD_H

#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <gsl/gsl_errno.h>

enum {
    SD_OK = 0,
    SD_EINVAL = GSL_EINVAL,     /* invalid argument or parameter value */
    SD_ENOMEM = GSL_ENOMEM,     /* allocation failed */
    SD_EMAXITER = GSL_EMAXITER, /* iteration limit reached */
    SD_EFAILED = GSL_EFAILED,   /* generic numerical failure */
    SD_EINTR = 1025,            /* interrupted through the cancel flag */
    SD_ENOCONV = 1026,          /* integration failed (non-finite state) */
    SD_ERUNAWAY = 1027,         /* state left the admissible bound */
    SD_EGEOM = 1028,            /* gear pair refused by a geometry check */
    SD_EIO = 1029,              /* file could not be read or written */
    SD_EAMBIG = 1030,           /* ambiguous name */
    SD_ENOTFOUND = 1031,        /* unknown name */
    SD_EPOINT = 1032,           /* an operating point the model cannot take (op_resolve) */
    SD_EVENT = 1100             /* informational: an event ended the step */
};

typedef struct sd_err {
    int code;                   /* SD_* status, 0 when unset */
    size_t item;                /* the failing item, 1-based, when the message is about one
                                   of several the caller passed (a file of a merge); 0: none */
    char msg[256];              /* human-readable reason, no trailing newline */
} sd_err;

/* Record code and a printf-style message in err (if not NULL); return code. */
int sd_err_set(sd_err *err, int code, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* sd_err_set about item `item` (1-based) of what the caller passed, so that
 * the caller can name it without reading the message. */
int sd_err_at(sd_err *err, int code, size_t item, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 4, 5)))
#endif
    ;
/* Put a context in front of err's message ("CONTEXT: message"), keeping
 * its code (if not NULL); a message cut at the buffer's end keeps its
 * start. */
void sd_err_prefix(sd_err *err, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Clear err (if not NULL). */
void sd_err_clear(sd_err *err);
/* A short description of a status code. */
const char *sd_strerror(int code);

/* FNV-1a (64 bits): continue hash h over n bytes, starting from
 * SD_HASH_INIT, the FNV-1a offset basis.  The one hash of the project's
 * cache keys and sweep files (a change of it changes every key, so the
 * sweep-file format version goes with it). */
#define SD_HASH_INIT 14695981039346656037ull
unsigned long long sd_hash_bytes(unsigned long long h, const void *data, size_t n);

/* A growable text buffer.  Start from {0}; s holds n characters and a
 * terminating NUL once something was added (NULL before); bad is set when
 * an allocation or a format failed, and later appends do nothing.  The
 * owner frees s. */
typedef struct sd_buf {
    char *s;                    /* text, owned */
    size_t n, cap;              /* length, allocated */
    int bad;                    /* 1 after a failure */
} sd_buf;

/* Append len bytes of str. */
void sd_buf_put(sd_buf *b, const char *str, size_t len);
/* Append printf-style text. */
void sd_buf_printf(sd_buf *b, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Cancellation flag type: long core routines poll *cancel when not NULL. */
typedef volatile sig_atomic_t sd_cancel;
#define SD_CANCELLED(c) ((c) != NULL && *(c) != 0)

/* Progress counters: a long core routine advances done as it finishes
 * units of work (periods, points), atomically, and a caller may read them
 * from another thread with __atomic_load_n while it runs (a progress
 * line).  The caller sets total; the core only adds to done. */
typedef struct sd_progress {
    long total;               /* units the caller expects */
    long done;                /* finished so far (updated atomically) */
    int active;               /* 1 while the call runs (sweeps) */
} sd_progress;
/* Count k more finished units (p may be NULL). */
void sd_progress_add(sd_progress *p, long k);

/* Every reader of lines (command files, standard input, gear files, sweep
 * files) refuses a line longer than this many bytes (without its newline). */
#define SD_LINE_MAX ((size_t)1 << 20)

/* What sd_getline returns instead of a length. */
enum {
    SD_LINE_EOF = -1,         /* end of file before any byte of a line */
    SD_LINE_ERROR = -2,       /* read error: errno says which (EISDIR for a directory) */
    SD_LINE_LONG = -3,        /* more than max bytes before the newline */
    SD_LINE_NOMEM = -4        /* the buffer could not grow */
};
/* Read one line of f into *buf (allocated with malloc and grown as needed,
 * *cap its size), without the newline and NUL-terminated.  Returns the
 * line's length in bytes: NUL bytes in the line are kept and counted, so a
 * length above strlen(*buf) tells of one.  A last line without a newline is
 * a line.  Reads interrupted by a signal (EINTR) are resumed.  On
 * SD_LINE_LONG exactly max + 1 bytes of the line were consumed (nothing more
 * is read, so /dev/zero cannot hold the reader); the caller gives up on the
 * stream. */
long sd_getline(FILE *f, char **buf, size_t *cap, size_t max);

/* 0 when the n bytes of s hold only printable text, tabs, and UTF-8;
 * otherwise SD_EINVAL with err naming the first invisible byte or character
 * and its column (1-based byte): NUL, other control characters (C0 but tab,
 * DEL, C1), a byte-order mark, zero-width characters and the no-break
 * space, which would otherwise pass as part of a word. */
int sd_line_check(const char *s, size_t n, sd_err *err);

/* Length of a UTF-8 byte-order mark at the start of s (3), else 0. */
size_t sd_bom_len(const char *s, size_t n);

#endif /* SD_SD_H */
