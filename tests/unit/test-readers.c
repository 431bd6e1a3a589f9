/* test-readers.c - what readers of files and numbers do with hostile input
 * (issue 12): the bounded line reader, the invisible-byte check, stored
 * parameter values that name no word or do not fit an int, numbers the
 * parser must refuse, and a sweep file whose base holds such a value.
 * Run under the ASan+UBSan build of .ci/run, every case here that once
 * crashed or overflowed must also be silent there. */
#include <config.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/params.h"
#include "core/sweep.h"
#include "tap.h"

static const param_desc *
find(const char *name)
{
    return params_lookup(name, NULL);
}

/* A stream holding the n bytes of text. */
static FILE *
stream_of(const char *text, size_t n)
{
    FILE *f = tmpfile();
    if (f != NULL) {
        fwrite(text, 1, n, f);
        rewind(f);
    }
    return f;
}

static void
test_getline(void)
{
    char *buf = NULL;
    size_t cap = 0;
    static const char text[] = "one\ntwo\0half\n\nlast";
    FILE *f = stream_of(text, sizeof text - 1);
    ok(f != NULL, "temporary stream");
    if (f == NULL)
        return;
    long n = sd_getline(f, &buf, &cap, SD_LINE_MAX);
    ok(n == 3 && strcmp(buf, "one") == 0, "a line without its newline");
    n = sd_getline(f, &buf, &cap, SD_LINE_MAX);
    ok(n == 8 && strlen(buf) == 3 && memcmp(buf + 4, "half", 4) == 0,
       "a NUL inside a line is kept and counted (length %ld)", n);
    n = sd_getline(f, &buf, &cap, SD_LINE_MAX);
    ok(n == 0 && buf[0] == '\0', "an empty line");
    n = sd_getline(f, &buf, &cap, SD_LINE_MAX);
    ok(n == 4 && strcmp(buf, "last") == 0, "a last line without a newline");
    ok(sd_getline(f, &buf, &cap, SD_LINE_MAX) == SD_LINE_EOF, "then end of file");
    fclose(f);

    /* A line over the limit: refused after max + 1 bytes, the rest unread. */
    static const char lng[] = "abcdefghij\nnext\n";
    f = stream_of(lng, sizeof lng - 1);
    ok(sd_getline(f, &buf, &cap, 4) == SD_LINE_LONG, "a line over max is SD_LINE_LONG");
    ok(ftell(f) == 5, "only max + 1 bytes consumed (%ld)", ftell(f));
    fclose(f);

    /* /dev/zero is one endless line: bounded in time and memory. */
    f = fopen("/dev/zero", "r");
    if (f != NULL) {
        ok(sd_getline(f, &buf, &cap, SD_LINE_MAX) == SD_LINE_LONG && cap <= SD_LINE_MAX + 1,
           "/dev/zero: refused with a buffer of at most SD_LINE_MAX + 1 (%zu)", cap);
        fclose(f);
    } else
        skip("no /dev/zero here", "/dev/zero: refused with a bounded buffer");

    /* A directory opens for reading on Linux; the read fails (EISDIR). */
    f = fopen(".", "r");
    if (f != NULL) {
        errno = 0;
        ok(sd_getline(f, &buf, &cap, SD_LINE_MAX) == SD_LINE_ERROR && errno == EISDIR,
           "a directory is a read error, not an empty file");
        fclose(f);
    } else
        skip("a directory cannot be opened here", "a directory is a read error");
    free(buf);
}

static void
test_line_check(void)
{
    sd_err e;
    static const struct { const char *text; size_t n; int bad; const char *what; } cases[] = {
        {"set omega 1.2\t# tab is fine", 27, 0, ""},
        {"module = 5 \xc2\xb5m", 14, 0, ""},
        {"echo a\x7f" "b", 8, 1, "DEL (0x7f) at column 7"},
        {"echo a\0b", 8, 1, "NUL byte at column 7"},
        {"\xef\xbb\xbf" "echo", 7, 1, "byte-order mark"},
        {"set\xc2\xa0z1 25", 11, 1, "no-break space"},
        {"set z1\xe2\x80\x8b 25", 12, 1, "U+200B"},
        {"echo \x1b[31m", 10, 1, "0x1b at column 6"},
        {"echo \xc2\x85", 7, 1, "U+0085"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int rc = sd_line_check(cases[i].text, cases[i].n, &e);
        ok(cases[i].bad ? rc == SD_EINVAL && strstr(e.msg, cases[i].what) != NULL
                        : rc == SD_OK,
           "line check case %zu: %s", i, cases[i].bad ? cases[i].what : "accepted");
    }
    ok(sd_bom_len("\xef\xbb\xbfz1", 5) == 3 && sd_bom_len("z1", 2) == 0, "BOM length");
}

static void
test_store(void)
{
    sd_params p;
    params_default(&p);
    sd_params before = p;
    param_value v = {0.0, 100000};
    ok(params_store(&p, find("impacts"), &v) == SD_EINVAL, "ENUM mode 100000 refused");
    v.mode = -1;
    ok(params_store(&p, find("tip_radius"), &v) == SD_EINVAL, "REALENUM mode -1 refused");
    v.mode = 2;               /* tip_radius has one word: mode 1 is a value, 2 nothing */
    ok(params_store(&p, find("tip_radius"), &v) == SD_EINVAL, "REALENUM mode 2 refused");
    v.x = 1e300;
    v.mode = 0;
    ok(params_store(&p, find("steps"), &v) == SD_EINVAL, "INT 1e300 refused");
    v.x = NAN;
    ok(params_store(&p, find("z1"), &v) == SD_EINVAL, "INT NaN refused");
    v.x = (double)INT_MAX + 1.0;
    ok(params_store(&p, find("transient"), &v) == SD_EINVAL, "INT 2^31 refused");
    ok(memcmp(&p, &before, sizeof p) == 0, "refused stores changed nothing");
    v.x = 25;
    ok(params_store(&p, find("z1"), &v) == SD_OK && p.z1 == 25, "a valid INT is stored");
    v.x = 0.3e-3;
    v.mode = 1;
    ok(params_store(&p, find("tip_radius"), &v) == SD_OK && p.tip_mode == 1,
       "a REALENUM value mode is stored");

    /* Formatting a mode nobody may store (a struct filled by hand) shows it. */
    char buf[64];
    param_value bad = {0.0, 100000};
    params_format_value(find("impacts"), &bad, buf, sizeof buf);
    ok(strcmp(buf, "(invalid mode 100000)") == 0, "format of a bad ENUM mode: %s", buf);
    bad.mode = -3;
    params_format_value(find("tip_radius"), &bad, buf, sizeof buf);
    ok(strcmp(buf, "(invalid mode -3)") == 0, "format of a bad REALENUM mode: %s", buf);

    /* params_check_value: the whole rule for stored values. */
    sd_err e;
    param_value c = {0.0, 3};
    ok(params_check_value(find("impacts"), &c, &e) == SD_EINVAL
       && strstr(e.msg, "impacts") != NULL, "check: ENUM index 3 of 3 words (%s)", e.msg);
    c.mode = 2;
    ok(params_check_value(find("impacts"), &c, NULL) == SD_OK, "check: ENUM index 2");
    c.x = 20.5;
    ok(params_check_value(find("z1"), &c, NULL) == SD_EINVAL, "check: INT 20.5");
    c.x = 401;
    ok(params_check_value(find("z1"), &c, NULL) == SD_EINVAL, "check: INT above its range");
    c.x = NAN;
    ok(params_check_value(find("omega"), &c, NULL) == SD_EINVAL, "check: REAL NaN");
    c.x = 1.2;
    ok(params_check_value(find("omega"), &c, NULL) == SD_OK, "check: REAL in range");
    c.mode = 0;
    c.x = 99.0;               /* the word mode ignores the number */
    ok(params_check_value(find("tip_radius"), &c, NULL) == SD_OK, "check: REALENUM word");
    c.mode = 1;
    ok(params_check_value(find("tip_radius"), &c, NULL) == SD_EINVAL,
       "check: REALENUM value out of range");
}

static void
test_numbers(void)
{
    sd_err e;
    param_value v;
    static const struct { const char *name, *text, *msg; } bad[] = {
        {"z1", "0x15", "hexadecimal"},
        {"backlash", "0x1p-20", "hexadecimal"},
        {"module", "0x1p2", "hexadecimal"},
        {"module", "-0X1", "hexadecimal"},
        {"omega", "1,3", "not a number (the decimal point is '.')"},
        {"omega", "1.3.4", "'1.3.4' is not a number"},
        {"z1", "2,1", "not a number"},
        {"module", "4-5mm", "not a number"},
        /* The exponent once overflowed a long in scale_decimal (UBSan). */
        {"E1", "0e99999999999999999999", "must be a number >= 1"},
        {"E1", "0e-99999999999999999999", "must be a number >= 1"},
        {"steps", "99999999999999999999", "must be an integer <= "},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        const param_desc *d = find(bad[i].name);
        int rc = params_parse(d, bad[i].text, &v, &e);
        ok(rc == SD_EINVAL && strstr(e.msg, bad[i].msg) != NULL, "%s %s refused: %s",
           bad[i].name, bad[i].text, rc == SD_OK ? "(accepted)" : e.msg);
    }
    /* What stays accepted: units, with and without a space, exponents. */
    ok(params_parse(find("module"), "4 mm", &v, &e) == SD_OK && v.x == 4e-3, "4 mm");
    ok(params_parse(find("backlash"), "40 \xc2\xb5m", &v, &e) == SD_OK && v.x == 40e-6,
       "40 um (micro sign)");
    ok(params_parse(find("E1"), "2.06e2 GPa", &v, &e) == SD_OK && v.x == 206e9, "2.06e2 GPa");
    ok(params_parse(find("z1"), "25", &v, &e) == SD_OK && v.x == 25, "z1 25");
}

/* A sweep whose base holds a word index beyond the words (what a file with
 * 'par impacts 100000 0' and a recomputed key gave the reader): reading it
 * back and merging two such sweeps once indexed the word table with it. */
static void
test_sweep_bad_base(void)
{
    sd_params base;
    params_default(&base);
    base.impacts = 100000;    /* set by hand: params_store would refuse it */
    sweep_spec sp;
    memset(&sp, 0, sizeof sp);
    snprintf(sp.param, sizeof sp.param, "omega");
    sp.from = 1.1;
    sp.to = 1.3;
    sp.n = 3;
    sp.dirs = SWEEP_UP;
    sp.start = SWEEP_START_CONTINUE;
    sp.transient = 2;
    sp.keep = 2;
    sweep a, b, m, r;
    sd_err e;
    ok(sweep_init(&a, &sp, &base, &e) == SD_OK, "a sweep over a bad base can be made");
    char desc[400];
    sweep_describe(&a, desc, sizeof desc);
    ok(strstr(desc, "omega") != NULL, "described, naming its parameter: %.60s...", desc);

    /* Written with its key, read back: the reader must refuse it. */
    FILE *f = tmpfile();
    ok(f != NULL && sweep_write(f, &a, &e) == SD_OK, "written");
    if (f != NULL) {
        rewind(f);
        int rc = sweep_read(f, &r, &e);
        ok(rc != SD_OK, "read back: refused (%s)", rc == SD_OK ? "accepted" : e.msg);
        if (rc == SD_OK)
            sweep_free(&r);
        fclose(f);
    }

    /* Two shards of sweeps over bases that differ only in that mode: the
     * merge names the difference (param_diff) without indexing with it. */
    sd_params base2 = base;
    base2.impacts = SD_IMPACTS_FULL;
    ok(sweep_init(&b, &sp, &base2, &e) == SD_OK, "a second sweep");
    a.shard_i = 1;
    a.shard_n = 2;
    b.shard_i = 2;
    b.shard_n = 2;
    const sweep *parts[2] = {&a, &b};
    int rc = sweep_merge(&m, parts, 2, &e);
    ok(rc == SD_EINVAL && strstr(e.msg, "another sweep") != NULL,
       "merge refuses: %s", rc == SD_OK ? "(merged)" : e.msg);
    if (rc == SD_OK)
        sweep_free(&m);
    sweep_free(&a);
    sweep_free(&b);
}

int
main(void)
{
    gsl_set_error_handler_off();
    test_getline();
    test_line_check();
    test_store();
    test_numbers();
    test_sweep_bad_base();
    return tap_done();
}
