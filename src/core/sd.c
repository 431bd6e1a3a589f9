/* sd.c - status codes and error records (see sd.h). */
#include <config.h>
#include "sd.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int
sd_err_set(sd_err *err, int code, const char *fmt, ...)
{
    if (err != NULL) {
        va_list ap;
        err->code = code;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
    }
    return code;
}

unsigned long long
sd_hash_bytes(unsigned long long h, const void *data, size_t n)
{
    const unsigned char *c = data;
    for (size_t i = 0; i < n; i++) {
        h ^= c[i];
        h *= 1099511628211ull;
    }
    return h;
}

/* Room for extra more bytes and the NUL; 0, or -1 (b->bad set). */
static int
buf_reserve(sd_buf *b, size_t extra)
{
    if (b->bad)
        return -1;
    if (b->n + extra + 1 <= b->cap)
        return 0;
    size_t cap = (b->cap + extra + 64) * 2;
    char *s = realloc(b->s, cap);
    if (s == NULL) {
        b->bad = 1;
        return -1;
    }
    b->s = s;
    b->cap = cap;
    return 0;
}

void
sd_buf_put(sd_buf *b, const char *str, size_t len)
{
    if (buf_reserve(b, len) != 0)
        return;
    memcpy(b->s + b->n, str, len);
    b->n += len;
    b->s[b->n] = '\0';
}

void
sd_buf_printf(sd_buf *b, const char *fmt, ...)
{
    va_list ap;
    if (b->bad)
        return;
    /* Straight into the free room when the text fits, else grow and again. */
    size_t room = b->cap - b->n;
    va_start(ap, fmt);
    int k = vsnprintf(b->s != NULL ? b->s + b->n : NULL, room, fmt, ap);
    va_end(ap);
    if (k < 0) {
        b->bad = 1;
        return;
    }
    if ((size_t)k >= room) {
        if (buf_reserve(b, (size_t)k) != 0)
            return;
        va_start(ap, fmt);
        vsnprintf(b->s + b->n, (size_t)k + 1, fmt, ap);
        va_end(ap);
    }
    b->n += (size_t)k;
}

void
sd_err_clear(sd_err *err)
{
    if (err != NULL) {
        err->code = 0;
        err->msg[0] = '\0';
    }
}

const char *
sd_strerror(int code)
{
    switch (code) {
    case SD_OK: return "success";
    case SD_EINTR: return "interrupted";
    case SD_ENOCONV: return "integration failed";
    case SD_ERUNAWAY: return "state out of bounds";
    case SD_EGEOM: return "gear pair refused";
    case SD_EIO: return "input/output error";
    case SD_EAMBIG: return "ambiguous name";
    case SD_ENOTFOUND: return "unknown name";
    case SD_EVENT: return "event";
    default: return gsl_strerror(code);
    }
}
