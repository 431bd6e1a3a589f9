/* sd.c - status codes and error records (see sd.h). */
#include <config.h>
#include "sd.h"

#include <stdarg.h>
#include <stdio.h>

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
