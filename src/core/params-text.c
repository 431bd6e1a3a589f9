/* params-text.c - parameter values as text: formatting with display units and
 * parsing of typed values with units and ranges (see params.h). */
#include <config.h>
#include "params.h"
#include "params-internal.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ===================== Formatting ===================== */

static double
display_factor(const param_desc *d)
{
    double f = 1.0;
    if (d->dim != SD_DIM_NONE && d->unit[0] != '\0')
        params_unit_factor(d->dim, d->unit, &f);
    return f;
}

static void
fmt_num(double x, char *buf, size_t n)
{
    /* Round-off from unit conversion (0.4e-6/1e-6) must not show. */
    snprintf(buf, n, "%.10g", x);
}

void
params_format_value(const param_desc *d, const param_value *v, char *buf, size_t n)
{
    switch (d->type) {
    case SD_PT_INT:
        snprintf(buf, n, "%d", (int)v->x);
        break;
    case SD_PT_REAL:
        fmt_num(v->x / display_factor(d), buf, n);
        break;
    case SD_PT_ENUM:
    case SD_PT_REALENUM:
        /* A mode that names no word (never stored by params_store, but a
         * caller may fill sd_params itself) is shown, not used as an index. */
        if (v->mode < 0 || v->mode > pr_nwords(d->words)
            || (d->type == SD_PT_ENUM && v->mode == pr_nwords(d->words)))
            snprintf(buf, n, "(invalid mode %d)", v->mode);
        else if (d->type == SD_PT_REALENUM && pr_realenum_is_value(d, v->mode))
            fmt_num(v->x / display_factor(d), buf, n);
        else
            snprintf(buf, n, "%s", d->words[v->mode]);
        break;
    }
}

void
params_format(const sd_params *p, const param_desc *d, char *buf, size_t n)
{
    param_value v;
    params_load(p, d, &v);
    params_format_value(d, &v, buf, n);
}

void
params_format_default(const param_desc *d, char *buf, size_t n)
{
    param_value v;
    pr_default_value(d, &v);
    params_format_value(d, &v, buf, n);
}

static void
join_words(const char *const *w, const char *sep, char *buf, size_t n)
{
    buf[0] = '\0';
    for (int i = 0; w != NULL && w[i] != NULL; i++) {
        if (i > 0)
            strncat(buf, sep, n - strlen(buf) - 1);
        strncat(buf, w[i], n - strlen(buf) - 1);
    }
}

static void
unit_note(const param_desc *d, char *buf, size_t n)
{
    if (d->unit[0] != '\0')
        snprintf(buf, n, " (%s)", d->unit);
    else
        buf[0] = '\0';
}

void
params_format_range(const param_desc *d, char *buf, size_t n)
{
    char lo[32], hi[32], note[40], words[160];
    double f = display_factor(d);
    unit_note(d, note, sizeof note);
    switch (d->type) {
    case SD_PT_INT:
        snprintf(buf, n, "an integer in [%d, %d]%s", (int)d->lo, (int)d->hi, note);
        break;
    case SD_PT_REAL:
        fmt_num(d->lo / f, lo, sizeof lo);
        fmt_num(d->hi / f, hi, sizeof hi);
        snprintf(buf, n, "a number in [%s, %s]%s", lo, hi, note);
        break;
    case SD_PT_ENUM:
        join_words(d->words, "|", words, sizeof words);
        snprintf(buf, n, "one of %s", words);
        break;
    case SD_PT_REALENUM:
        fmt_num(d->lo / f, lo, sizeof lo);
        fmt_num(d->hi / f, hi, sizeof hi);
        join_words(d->words, "|", words, sizeof words);
        snprintf(buf, n, "%s or a number in [%s, %s]%s", words, lo, hi, note);
        break;
    }
}

/* ===================== Parsing ===================== */

/* strtod also reads C99 hexadecimal ("0x15", "0x1p-20"), which would then
 * take a unit factor meant for decimals: only decimal numbers are numbers. */
static int
is_hex(const char *text)
{
    const char *c = text + strspn(text, " \t");
    if (*c == '+' || *c == '-')
        c++;
    return c[0] == '0' && (c[1] == 'x' || c[1] == 'X');
}

int
params_parse_decimal(const char *text, double *x)
{
    char *end;
    if (is_hex(text))
        return -1;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !isfinite(v))
        return -1;
    *x = v;
    return 0;
}

/* Split "40um" into 40 and "um"; returns 0 when a number was found. */
static int
split_number(const char *text, double *x, const char **unit)
{
    char *end;
    if (is_hex(text))
        return -1;
    errno = 0;
    *x = strtod(text, &end);
    if (end == text || errno == ERANGE || !isfinite(*x))
        return -1;
    while (*end == ' ')
        end++;
    *unit = end;
    return 0;
}

/* x (parsed from the n characters of text) times the unit factor f.  For a
 * power-of-ten factor the decimal exponent is shifted in the text and the
 * result read again, so "0.21 kgmm2" gives exactly the double nearest to
 * 0.21e-6 (what the default literal is), not 0.21 * 1e-6 rounded twice. */
static double
scale_decimal(const char *text, size_t n, double x, double f)
{
    double e = log10(f);
    double re = floor(e + 0.5);
    if (f == 1.0 || fabs(e - re) > 1e-12 || n > 60)
        return x * f;
    char buf[96];
    memcpy(buf, text, n);
    buf[n] = '\0';
    char *ex = strpbrk(buf, "eE");
    long k = (long)re;
    if (ex != NULL) {
        errno = 0;
        long e10 = strtol(ex + 1, NULL, 10);
        /* A finite x with a huge exponent is 0 ("0e99999999999"): the sum
         * must not overflow, and the product is then exact anyway. */
        if (errno == ERANGE || e10 > 100000 || e10 < -100000)
            return x * f;
        k += e10;
        *ex = '\0';
    }
    snprintf(buf + strlen(buf), sizeof buf - strlen(buf), "e%ld", k);
    return strtod(buf, NULL);
}

static int
range_error(const param_desc *d, const char *text, double si, sd_err *err)
{
    char range[200], lim[32], note[40];
    double f = display_factor(d);
    unit_note(d, note, sizeof note);
    const char *what = d->type == SD_PT_INT ? "an integer" : "a number";
    /* An empty value is shown as '' (it read "got " and nothing). */
    if (text[0] == '\0')
        text = "''";
    /* si is NaN when the text was not a number of the right kind: then the
     * whole range is the useful answer. */
    if (d->type != SD_PT_REALENUM && !isnan(si) && si < d->lo) {
        if (d->type == SD_PT_INT)
            snprintf(lim, sizeof lim, "%d", (int)d->lo);
        else
            fmt_num(d->lo / f, lim, sizeof lim);
        return sd_err_set(err, SD_EINVAL, "%s must be %s >= %s%s, got %s", d->name, what,
                          lim, note, text);
    }
    if (d->type != SD_PT_REALENUM && !isnan(si) && si > d->hi) {
        if (d->type == SD_PT_INT)
            snprintf(lim, sizeof lim, "%d", (int)d->hi);
        else
            fmt_num(d->hi / f, lim, sizeof lim);
        return sd_err_set(err, SD_EINVAL, "%s must be %s <= %s%s, got %s", d->name, what,
                          lim, note, text);
    }
    params_format_range(d, range, sizeof range);
    /* A word near one of the allowed ones (at most a third of it in edits,
     * as for command names) is named: "boundry" is "boundary" mistyped. */
    char hint[96] = "";
    size_t len = strlen(text);
    int limit = len / 3 + 1 < 63 ? (int)(len / 3 + 1) : 63, best = limit + 1;
    for (int i = 0; d->words != NULL && d->words[i] != NULL && len > 0; i++) {
        int dist = sd_edit_distance_max(text, d->words[i], limit);
        if (dist < best && dist < (int)len) {
            best = dist;
            snprintf(hint, sizeof hint, "; did you mean '%s'?", d->words[i]);
        }
    }
    return sd_err_set(err, SD_EINVAL, "%s must be %s, got %s%s", d->name, range, text,
                      best <= limit ? hint : "");
}

/* What follows a number but cannot begin a unit ("1,3", "1.3.4", "2-3"):
 * the text was a malformed number, not a number with a unit. */
static int
not_a_unit(const char *unit)
{
    unsigned char c = (unsigned char)unit[0];
    /* "1.2e" and "1.2e+" are numbers cut short, not the unit "e". */
    if ((c == 'e' || c == 'E') && (unit[1] == '\0' || strchr("+-0123456789", unit[1]) != NULL))
        return 1;
    return c != '\0' && !isalpha(c) && c != 0xc2;   /* 0xc2: the first byte of "µ" */
}

static int
parse_enum(const param_desc *d, const char *text, int *mode)
{
    size_t len = strlen(text);
    int hit = -1, nhits = 0;
    for (int i = 0; d->words[i] != NULL; i++) {
        if (strcmp(d->words[i], text) == 0) {
            *mode = i;
            return 0;
        }
        if (len > 0 && strncmp(d->words[i], text, len) == 0) {
            hit = i;
            nhits++;
        }
    }
    if (nhits == 1) {
        *mode = hit;
        return 0;
    }
    return -1;
}

int
params_parse(const param_desc *d, const char *text, param_value *v, sd_err *err)
{
    double x, f = 1.0;
    const char *unit;

    v->x = 0.0;
    v->mode = 0;
    if (d->type == SD_PT_ENUM) {
        if (parse_enum(d, text, &v->mode) == 0)
            return SD_OK;
        return range_error(d, text, NAN, err);
    }
    if (d->type == SD_PT_REALENUM && parse_enum(d, text, &v->mode) == 0)
        return SD_OK;
    if (is_hex(text))
        return sd_err_set(err, SD_EINVAL, "%s: hexadecimal numbers are not accepted, got %s",
                          d->name, text);
    if (split_number(text, &x, &unit) != 0)
        return range_error(d, text, NAN, err);
    if (not_a_unit(unit))
        return sd_err_set(err, SD_EINVAL, "%s: '%s' is not a number%s", d->name, text,
                          *unit == ',' ? " (the decimal point is '.')" : "");
    if (d->type == SD_PT_INT) {
        if (*unit != '\0' || x != floor(x))
            return range_error(d, text, NAN, err);
        if (x < d->lo || x > d->hi)
            return range_error(d, text, x, err);
        v->x = x;
        return SD_OK;
    }
    const char *num_end = unit;
    while (num_end > text && num_end[-1] == ' ')
        num_end--;
    if (*unit != '\0') {
        if (d->dim == SD_DIM_NONE)
            return sd_err_set(err, SD_EINVAL, "%s is dimensionless: no unit allowed, got %s",
                              d->name, text);
        if (params_unit_factor(d->dim, unit, &f) != 0)
            return sd_err_set(err, SD_EINVAL, "%s: unknown unit '%s' (use %s)", d->name, unit,
                              params_units(d->dim));
    } else {
        /* A bare number is read in the display unit (`set module 5` is 5 mm). */
        f = display_factor(d);
    }
    x = scale_decimal(text, (size_t)(num_end - text), x, f);
    if (x < d->lo || x > d->hi) {
        if (d->type == SD_PT_REALENUM)
            return range_error(d, text, x, err);
        return range_error(d, text, x, err);
    }
    v->x = x;
    v->mode = d->type == SD_PT_REALENUM ? pr_nwords(d->words) : 0;
    return SD_OK;
}

int
params_check_value(const param_desc *d, const param_value *v, sd_err *err)
{
    int nw = pr_nwords(d->words);
    int value = 0;
    switch (d->type) {
    case SD_PT_INT:
    case SD_PT_REAL:
        value = 1;
        break;
    case SD_PT_ENUM:
        if (v->mode < 0 || v->mode >= nw)
            return sd_err_set(err, SD_EINVAL, "%s: word index %d out of range [0, %d]",
                              d->name, v->mode, nw - 1);
        break;
    case SD_PT_REALENUM:
        if (v->mode < 0 || v->mode > nw)
            return sd_err_set(err, SD_EINVAL, "%s: mode %d out of range [0, %d]", d->name,
                              v->mode, nw);
        value = v->mode == nw;
        break;
    }
    if (!value)
        return SD_OK;
    if (!isfinite(v->x) || v->x < d->lo || v->x > d->hi
        || (d->type == SD_PT_INT && v->x != floor(v->x))) {
        char range[200];
        params_format_range(d, range, sizeof range);
        return sd_err_set(err, SD_EINVAL, "%s: stored value %.17g is not %s", d->name, v->x,
                          range);
    }
    return SD_OK;
}
