/* sd.c - status codes and error records (see sd.h). */
#include <config.h>
#include "sd.h"

#include <errno.h>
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
        err->item = 0;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
    }
    return code;
}

int
sd_err_at(sd_err *err, int code, size_t item, const char *fmt, ...)
{
    if (err != NULL) {
        va_list ap;
        err->code = code;
        err->item = item;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
    }
    return code;
}

void
sd_err_prefix(sd_err *err, const char *fmt, ...)
{
    if (err == NULL)
        return;
    char ctx[sizeof err->msg], old[sizeof err->msg];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ctx, sizeof ctx, fmt, ap);
    va_end(ap);
    memcpy(old, err->msg, sizeof old);
    /* By hand rather than "%s: %s": the cut at the buffer's end is meant. */
    size_t n = strlen(ctx), cap = sizeof err->msg - 1;
    memcpy(err->msg, ctx, n);
    if (n + 2 <= cap) {
        memcpy(err->msg + n, ": ", 2);
        n += 2;
    }
    size_t k = strnlen(old, sizeof old);
    if (k > cap - n)
        k = cap - n;
    memcpy(err->msg + n, old, k);
    err->msg[n + k] = '\0';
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
    case SD_EPOINT: return "operating point out of the model's range";
    case SD_EVENT: return "event";
    default: return gsl_strerror(code);
    }
}

/* ===================== Bounded line reading ===================== */

long
sd_getline(FILE *f, char **buf, size_t *cap, size_t max)
{
    size_t len = 0;
    int any = 0;
    for (;;) {
        errno = 0;
        int c = getc_unlocked(f);
        if (c == EOF) {
            if (ferror(f)) {
                if (errno == EINTR) {
                    clearerr(f);
                    continue;
                }
                return SD_LINE_ERROR;
            }
            if (!any)
                return SD_LINE_EOF;
            break;
        }
        any = 1;
        if (c == '\n')
            break;
        if (len >= max)
            return SD_LINE_LONG;
        if (len + 2 > *cap) {
            size_t ncap = *cap < 128 ? 128 : 2 * *cap;
            if (ncap > max + 1)
                ncap = max + 1;
            if (ncap < len + 2)
                ncap = len + 2;
            char *nb = realloc(*buf, ncap);
            if (nb == NULL)
                return SD_LINE_NOMEM;
            *buf = nb;
            *cap = ncap;
        }
        (*buf)[len++] = (char)c;
    }
    if (*cap == 0) {
        char *nb = realloc(*buf, 1);
        if (nb == NULL)
            return SD_LINE_NOMEM;
        *buf = nb;
        *cap = 1;
    }
    (*buf)[len] = '\0';
    return (long)len;
}

size_t
sd_bom_len(const char *s, size_t n)
{
    return n >= 3 && memcmp(s, "\xef\xbb\xbf", 3) == 0 ? 3 : 0;
}

int
sd_line_check(const char *s, size_t n, sd_err *err)
{
    const unsigned char *u = (const unsigned char *)s;
    for (size_t i = 0; i < n; i++) {
        unsigned c = u[i], c1 = i + 1 < n ? u[i + 1] : 0, c2 = i + 2 < n ? u[i + 2] : 0;
        char what[64] = "";
        if (c == 0)
            snprintf(what, sizeof what, "a NUL byte");
        else if (c == 0x7f)
            snprintf(what, sizeof what, "the control character DEL (0x7f)");
        else if (c < 0x20 && c != '\t')
            snprintf(what, sizeof what, "the control character 0x%02x", c);
        else if (c == 0xc2 && c1 == 0xa0)
            snprintf(what, sizeof what, "a no-break space (U+00A0)");
        else if (c == 0xc2 && c1 >= 0x80 && c1 < 0xa0)
            snprintf(what, sizeof what, "the control character U+%04X", c1);
        else if (c == 0xef && c1 == 0xbb && c2 == 0xbf)
            snprintf(what, sizeof what, "a byte-order mark (U+FEFF)");
        else if (c == 0xe2 && c1 == 0x80 && c2 >= 0x8b && c2 <= 0x8f)
            snprintf(what, sizeof what, "the zero-width character U+%04X", 0x2000 + c2 - 0x80);
        else if (c == 0xe2 && c1 == 0x81 && c2 == 0xa0)
            snprintf(what, sizeof what, "a word joiner (U+2060)");
        if (what[0] != '\0')
            return sd_err_set(err, SD_EINVAL, "invisible character in the line: %s at column "
                              "%zu", what, i + 1);
    }
    return SD_OK;
}

void
sd_progress_add(sd_progress *p, long k)
{
    if (p != NULL)
        __atomic_fetch_add(&p->done, k, __ATOMIC_RELAXED);
}
