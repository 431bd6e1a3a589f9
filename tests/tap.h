/*
 * tap.h - a minimal TAP producer for the unit tests (header only).
 *   ok(cond, fmt, ...)            one test point
 *   is_rel(got, want, rtol, ...)  |got - want| <= rtol |want|
 *   is_abs(got, want, atol, ...)  |got - want| <= atol
 *   skip(reason, fmt, ...)        a point this build cannot check (# SKIP reason)
 *   w = tap_worst(w, err)         a running worst error that keeps a NaN
 *   return tap_done();            prints the plan, exit status 1 on failure
 * A failure prints "# got %.17g want %.17g".
 */
#ifndef SD_TAP_H
#define SD_TAP_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

static int tap_n = 0, tap_failed = 0;

static void
tap_vreport(int pass, const char *fmt, va_list ap)
{
    tap_n++;
    if (!pass)
        tap_failed++;
    printf("%s %d - ", pass ? "ok" : "not ok", tap_n);
    vprintf(fmt, ap);
    printf("\n");
    fflush(stdout);
}

#ifdef __GNUC__
__attribute__((format(printf, 2, 3), unused))
#endif
static int
ok(int pass, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    tap_vreport(pass, fmt, ap);
    va_end(ap);
    return pass;
}

#ifdef __GNUC__
__attribute__((format(printf, 2, 3), unused))
#endif
static void
skip(const char *reason, const char *fmt, ...)
{
    va_list ap;
    tap_n++;
    printf("ok %d - ", tap_n);
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    printf(" # SKIP %s\n", reason);
    fflush(stdout);
}

#ifdef __GNUC__
__attribute__((format(printf, 4, 5), unused))
#endif
static int
is_rel(double got, double want, double rtol, const char *fmt, ...)
{
    va_list ap;
    int pass = isfinite(got) && fabs(got - want) <= rtol * fabs(want);
    va_start(ap, fmt);
    tap_vreport(pass, fmt, ap);
    va_end(ap);
    if (!pass)
        printf("# got %.17g want %.17g (rtol %g)\n", got, want, rtol);
    return pass;
}

#ifdef __GNUC__
__attribute__((format(printf, 4, 5), unused))
#endif
static int
is_abs(double got, double want, double atol, const char *fmt, ...)
{
    va_list ap;
    int pass = isfinite(got) && fabs(got - want) <= atol;
    va_start(ap, fmt);
    tap_vreport(pass, fmt, ap);
    va_end(ap);
    if (!pass)
        printf("# got %.17g want %.17g (atol %g)\n", got, want, atol);
    return pass;
}

/* The larger of a running worst error w and a new one d, NaN as soon as
 * either is NaN: fmax(w, NaN) is w, so a worst error kept with fmax
 * dropped every NaN it met and a test of it passed whatever the code gave. */
#ifdef __GNUC__
__attribute__((unused))
#endif
static double
tap_worst(double w, double d)
{
    return isnan(w) || isnan(d) ? NAN : d > w ? d : w;
}

#ifdef __GNUC__
__attribute__((unused))
#endif
static int
tap_done(void)
{
    printf("1..%d\n", tap_n);
    if (tap_failed)
        printf("# %d of %d failed\n", tap_failed, tap_n);
    return tap_failed != 0;
}

#endif /* SD_TAP_H */
