/*
 * fuzz-files.c - what the file harnesses share beyond fuzz-common.c: the
 * keys of a sweep, map or basins file made whole (fuzz_fix_file), and a
 * mutator that edits such a file field by field (fuzz_mutate_fields).
 *
 * Why: every reader checks the keys that tie a file's points to its header
 * before it looks at a point, so a byte-level mutation of a valid file is
 * refused at the first check and the code behind it is never reached.  A
 * file mutated in its fields and then given the keys its contents imply
 * gets past that check, and the reader's own range and consistency checks
 * are what it meets.
 *
 * Keys are made whole without a key function of our own: a sweep's through
 * fuzz_sweep_fix_keys (the reader computes them from the header), each row
 * of a map or basins file the same way, and the outer keys (a map's, a
 * basins file's key and references) from the computed value the reader
 * names in its refusal, as many rounds as there are keys.
 */
#include <config.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/basins.h"
#include "core/map.h"
#include "core/sweep.h"
#include "dispatch.h"
#include "fuzz.h"
#include "session.h"

/* libFuzzer's own mutator: present in the fuzz-NAME programs, absent (NULL)
 * in regress-NAME, where the field edits alone run. */
size_t LLVMFuzzerMutate(uint8_t *data, size_t size, size_t max) __attribute__((weak));

/* ===================== Lines ===================== */

struct lines {
    char **l;
    int n, cap;
};

static void
lines_free(struct lines *L)
{
    for (int i = 0; i < L->n; i++)
        free(L->l[i]);
    free(L->l);
    L->l = NULL;
    L->n = L->cap = 0;
}

static void
lines_insert(struct lines *L, int at, const char *s, size_t len)
{
    if (L->n == L->cap) {
        int c = L->cap ? 2 * L->cap : 64;
        char **b = realloc(L->l, (size_t)c * sizeof *b);
        if (b == NULL)
            abort();
        L->l = b;
        L->cap = c;
    }
    char *t = malloc(len + 1);
    if (t == NULL)
        abort();
    memcpy(t, s, len);
    t[len] = '\0';
    memmove(L->l + at + 1, L->l + at, (size_t)(L->n - at) * sizeof *L->l);
    L->l[at] = t;
    L->n++;
}

static void
lines_delete(struct lines *L, int at)
{
    free(L->l[at]);
    memmove(L->l + at, L->l + at + 1, (size_t)(L->n - at - 1) * sizeof *L->l);
    L->n--;
}

static void
lines_split(struct lines *L, const char *text, size_t size)
{
    const char *p = text, *end = text + size;
    memset(L, 0, sizeof *L);
    while (p < end) {
        const char *q = memchr(p, '\n', (size_t)(end - p));
        size_t k = q != NULL ? (size_t)(q - p) : (size_t)(end - p);
        lines_insert(L, L->n, p, k);
        p += k + 1;
    }
}

/* The lines joined with a newline after each; malloc'd, length in *n. */
static char *
lines_join(const struct lines *L, size_t *n)
{
    size_t len = 0;
    for (int i = 0; i < L->n; i++)
        len += strlen(L->l[i]) + 1;
    char *t = malloc(len + 1), *p = t;
    if (t == NULL)
        abort();
    for (int i = 0; i < L->n; i++) {
        size_t k = strlen(L->l[i]);
        memcpy(p, L->l[i], k);
        p[k] = '\n';
        p += k + 1;
    }
    *p = '\0';
    *n = len;
    return t;
}

/* ===================== Keys ===================== */

int
fuzz_file_kind(const char *text, size_t size)
{
    static const char *const magic[] = {"spurdyn-sweep", "spurdyn-map", "spurdyn-basins"};
    for (int k = 0; k < 3; k++) {
        size_t m = strlen(magic[k]);
        if (size > m && memcmp(text, magic[k], m) == 0 && (text[m] == ' ' || text[m] == '\n'))
            return k;
    }
    return -1;
}

/* Read text as a file of its kind: SD_OK or the reader's error in *err. */
static int
read_kind(int kind, const char *text, size_t n, sd_err *err)
{
    FILE *f = fmemopen((void *)text, n, "r");
    if (f == NULL)
        return sd_err_set(err, SD_ENOMEM, "fmemopen");
    int rc;
    if (kind == FUZZ_SWEEP) {
        sweep sw;
        if ((rc = sweep_read(f, &sw, err)) == SD_OK)
            sweep_free(&sw);
    } else if (kind == FUZZ_MAP) {
        map mp;
        if ((rc = map_read(f, &mp, err)) == SD_OK)
            map_free(&mp);
    } else {
        basins b;
        if ((rc = basins_read(f, &b, err)) == SD_OK)
            basins_free(&b);
    }
    fclose(f);
    return rc;
}

/* Replace the line that is exactly `from` by `to`; 1 when one was. */
static int
replace_line(struct lines *L, const char *from, const char *to)
{
    for (int i = 0; i < L->n; i++)
        if (strcmp(L->l[i], from) == 0) {
            free(L->l[i]);
            L->l[i] = strdup(to);
            if (L->l[i] == NULL)
                abort();
            return 1;
        }
    return 0;
}

/* One outer key from the reader's message: "key STORED does not match its
 * contents (COMPUTED)" or "references (N, H) do not follow from the coarse
 * cells (M, G)".  1 when a line was changed. */
static int
fix_from_message(struct lines *L, const char *msg)
{
    const char *m = strstr(msg, "key ");
    char a[17], b[17], from[64], to[64];
    for (; m != NULL; m = strstr(m + 1, "key "))
        if (sscanf(m, "key %16[0-9a-f] does not match its contents (%16[0-9a-f])", a, b) == 2) {
            snprintf(from, sizeof from, "key %s", a);
            snprintf(to, sizeof to, "key %s", b);
            return replace_line(L, from, to);
        }
    int n1, n2;
    if ((m = strstr(msg, "references (")) != NULL
        && sscanf(m, "references (%d, %16[0-9a-f]) do not follow from the coarse cells "
                  "(%d, %16[0-9a-f])", &n1, a, &n2, b) == 4) {
        snprintf(from, sizeof from, "refs %d %s", n1, a);
        snprintf(to, sizeof to, "refs %d %s", n2, b);
        return replace_line(L, from, to);
    }
    return 0;
}

char *
fuzz_fix_file(const char *text, size_t size, size_t *n)
{
    const int kind = fuzz_file_kind(text, size);
    if (kind == FUZZ_SWEEP || kind < 0)
        return fuzz_sweep_fix_keys(text, size, n);
    /* Each row (a sweep file inside) on its own, from its first line to the
     * next row's. */
    char *out = NULL;
    size_t len = 0;
    const char *p = text, *end = text + size;
    static const char mark[] = "\nspurdyn-sweep";
    for (;;) {
        const char *q = NULL;
        for (const char *s = p; s < end; s++) {
            s = memchr(s, '\n', (size_t)(end - s));
            if (s == NULL)
                break;
            if ((size_t)(end - s) >= sizeof mark - 1 && memcmp(s, mark, sizeof mark - 1) == 0) {
                q = s + 1;
                break;
            }
        }
        if (q == NULL)
            q = end;
        size_t k;
        char *part;
        if (fuzz_file_kind(p, (size_t)(q - p)) == FUZZ_SWEEP) {
            if ((part = fuzz_sweep_fix_keys(p, (size_t)(q - p), &k)) == NULL) {
                free(out);
                return NULL;
            }
        } else {
            k = (size_t)(q - p);
            if ((part = malloc(k + 1)) == NULL)
                abort();
            memcpy(part, p, k);
        }
        char *o = realloc(out, len + k + 1);
        if (o == NULL)
            abort();
        out = o;
        memcpy(out + len, part, k);
        len += k;
        out[len] = '\0';
        free(part);
        if (q == end)
            break;
        p = q;
    }
    /* Then the outer keys, one per round (a basins file: its grid's key,
     * its references, its own key). */
    struct lines L;
    lines_split(&L, out, len);
    int tail_nl = len > 0 && out[len - 1] == '\n';
    for (int round = 0; round < 6; round++) {
        sd_err e;
        if (read_kind(kind, out, len, &e) == SD_OK || !fix_from_message(&L, e.msg))
            break;
        free(out);
        out = lines_join(&L, &len);
        if (!tail_nl && len > 0)
            out[--len] = '\0';
    }
    lines_free(&L);
    *n = len;
    return out;
}

/* ===================== The field mutator ===================== */

static uint64_t mut_state;

static uint64_t
mrand(void)
{
    mut_state ^= mut_state >> 12;
    mut_state ^= mut_state << 25;
    mut_state ^= mut_state >> 27;
    return mut_state * 2685821657736338717ull;
}

static int
mpick(int n)
{
    return n > 0 ? (int)(mrand() % (uint64_t)n) : 0;
}

/* The words of a line (pointers into a copy), at most 64. */
static int
words(char *s, char **w)
{
    int n = 0;
    for (char *t = strtok(s, " "); t != NULL && n < 64; t = strtok(NULL, " "))
        w[n++] = t;
    return n;
}

/* A value for a field that held `old`: the edges of what readers take. */
static void
new_value(const char *old, const struct lines *L, char *buf, size_t n)
{
    static const char *const edge[] = {
        "0", "1", "-1", "2", "3", "nan", "-nan", "inf", "-inf", "1e308", "-1e308", "1e309",
        "4.9406564584124654e-324", "2.2250738585072014e-308", "2147483647", "2147483648",
        "-2147483648", "-2147483649", "4294967296", "9223372036854775807",
        "18446744073709551616", "0x10", "1e-300", "", "+", "-", "-0", "0.5", "1e6", "1e9",
        "65", "64", "1000001", "0000000000000000", "ffffffffffffffff", "01", "1.", ".5",
        "1e", "1,5", "100000000000000000000"};
    char *end;
    double v = strtod(old, &end);
    int numeric = end != old && *end == '\0';
    int r = mpick(numeric ? 16 : 10);
    if (r < 5) {
        snprintf(buf, n, "%s", edge[mpick((int)(sizeof edge / sizeof edge[0]))]);
    } else if (r < 7 && L->n > 0) {
        /* Another word of the file. */
        char tmp[512], *w[64];
        snprintf(tmp, sizeof tmp, "%s", L->l[mpick(L->n)]);
        int nw = words(tmp, w);
        snprintf(buf, n, "%s", nw > 0 ? w[mpick(nw)] : "");
    } else if (!numeric) {
        snprintf(buf, n, "%s%s", old, mpick(2) ? "x" : "");
        if (buf[0] != '\0' && mpick(2))
            buf[mpick((int)strlen(buf))] ^= (char)(1 << mpick(7));
    } else {
        switch (r) {
        case 7: v *= 2.0; break;
        case 8: v *= 0.5; break;
        case 9: v = -v; break;
        case 10: v += 1.0; break;
        case 11: v -= 1.0; break;
        case 12: v = nextafter(v, INFINITY); break;
        case 13: v *= 1e10; break;
        case 14: v = floor(v); break;
        default: v += (double)(mpick(21) - 10); break;
        }
        if (v == floor(v) && fabs(v) < 1e15)
            snprintf(buf, n, "%.0f", v);
        else
            snprintf(buf, n, "%.17g", v);
    }
}

/* The header lines of the sweep (row) that holds line i: the row's first
 * line's index in *r0, -1 when line i is not in a row's header. */
static int
row_header_offset(const struct lines *L, int i, int *r0)
{
    for (int k = i; k >= 0; k--) {
        if (strncmp(L->l[k], "points ", 7) == 0 || strncmp(L->l[k], "pt ", 3) == 0)
            return -1;
        if (strncmp(L->l[k], "spurdyn-sweep", 13) == 0) {
            *r0 = k;
            return i - k;
        }
    }
    return -1;
}

/* Word t of line i set to val; in every row's header too when `rows`. */
static void
set_word(struct lines *L, int i, int t, const char *val, int rows)
{
    int r0, off = rows ? row_header_offset(L, i, &r0) : -1;
    char first[64];
    {
        char tmp[512], *w[64];
        snprintf(tmp, sizeof tmp, "%s", L->l[i]);
        int nw = words(tmp, w);
        snprintf(first, sizeof first, "%s", nw > 0 ? w[0] : "");
    }
    for (int j = 0; j < L->n; j++) {
        if (j != i) {
            int rj;
            if (off < 0 || row_header_offset(L, j, &rj) != off)
                continue;
            if (strncmp(L->l[j], first, strlen(first)) != 0)
                continue;
        }
        char tmp[1024], *w[64], out[1200];
        snprintf(tmp, sizeof tmp, "%s", L->l[j]);
        int nw = words(tmp, w);
        if (t >= nw)
            continue;
        size_t len = 0;
        out[0] = '\0';
        for (int k = 0; k < nw && len < sizeof out - 1; k++)
            len += (size_t)snprintf(out + len, sizeof out - len, "%s%s", k ? " " : "",
                                    k == t ? val : w[k]);
        free(L->l[j]);
        if ((L->l[j] = strdup(out)) == NULL)
            abort();
    }
}

static void
edit(struct lines *L)
{
    if (L->n == 0)
        return;
    int i = mpick(L->n), r = mpick(20);
    if (r < 12) {
        /* A field: not the line's first word (its name) most of the time. */
        char tmp[1024], *w[64], val[128];
        snprintf(tmp, sizeof tmp, "%s", L->l[i]);
        int nw = words(tmp, w);
        if (nw == 0)
            return;
        int t = nw > 1 && mpick(8) != 0 ? 1 + mpick(nw - 1) : mpick(nw);
        new_value(w[t], L, val, sizeof val);
        set_word(L, i, t, val, mpick(2));
    } else if (r == 12) {
        lines_delete(L, i);
    } else if (r == 13) {
        lines_insert(L, i + 1, L->l[i], strlen(L->l[i]));
    } else if (r == 14 && i + 1 < L->n) {
        char *t = L->l[i];
        L->l[i] = L->l[i + 1];
        L->l[i + 1] = t;
    } else if (r == 15) {
        /* A line moved elsewhere. */
        char *t = strdup(L->l[i]);
        if (t == NULL)
            abort();
        lines_delete(L, i);
        lines_insert(L, mpick(L->n + 1), t, strlen(t));
        free(t);
    } else if (r == 16 && mpick(4) == 0) {
        /* Cut short. */
        while (L->n > i + 1)
            lines_delete(L, L->n - 1);
    } else if (r == 17) {
        /* A word dropped or added. */
        char tmp[1024], *w[64], out[1100];
        snprintf(tmp, sizeof tmp, "%s", L->l[i]);
        int nw = words(tmp, w), drop = mpick(2) && nw > 1, at = mpick(nw + 1);
        size_t len = 0;
        out[0] = '\0';
        for (int k = 0; k <= nw && len < sizeof out - 1; k++) {
            if (!drop && k == at)
                len += (size_t)snprintf(out + len, sizeof out - len, "%s%s", len ? " " : "",
                                        nw > 0 ? w[mpick(nw)] : "0");
            if (k < nw && !(drop && k == at))
                len += (size_t)snprintf(out + len, sizeof out - len, "%s%s", len ? " " : "",
                                        w[k]);
        }
        free(L->l[i]);
        if ((L->l[i] = strdup(out)) == NULL)
            abort();
    } else if (LLVMFuzzerMutate != NULL) {
        /* libFuzzer's byte mutations on this line alone. */
        size_t k = strlen(L->l[i]), max = k + 32;
        uint8_t *b = malloc(max + 1);
        if (b == NULL)
            abort();
        memcpy(b, L->l[i], k);
        k = LLVMFuzzerMutate(b, k, max);
        free(L->l[i]);
        L->l[i] = NULL;
        lines_delete(L, i);   /* frees NULL */
        lines_insert(L, i, (const char *)b, k);
        free(b);
    }
}

size_t
fuzz_mutate_fields(uint8_t *data, size_t size, size_t max, unsigned seed)
{
    mut_state = 0x9e3779b97f4a7c15ull ^ ((uint64_t)seed << 1 | 1u);
    mrand();
    if (size == 0 || fuzz_file_kind((const char *)data, size) < 0 || mpick(10) == 0)
        return LLVMFuzzerMutate != NULL ? LLVMFuzzerMutate(data, size, max) : size;
    struct lines L;
    lines_split(&L, (const char *)data, size);
    for (int k = 1 + mpick(3); k > 0; k--)
        edit(&L);
    size_t n;
    char *t = lines_join(&L, &n);
    lines_free(&L);
    if (n > max) {
        free(t);
        return LLVMFuzzerMutate != NULL ? LLVMFuzzerMutate(data, size, max) : size;
    }
    memcpy(data, t, n);
    free(t);
    return n;
}

/* ===================== Loading ===================== */

long fuzz_loaded;

/* The wall time of each command after the load: those that compute (the
 * transitions of a sweep whose numerics a mutation made slow) are stopped
 * as Ctrl-C stops them. */
#define FUZZ_FILE_BUDGET_MS 20

/* tmpl with every "%s" replaced by path, into out (n bytes). */
static void
subst(char *out, size_t n, const char *tmpl, size_t tn, const char *path)
{
    size_t len = 0;
    for (size_t i = 0; i < tn && len + 1 < n; i++) {
        if (tmpl[i] == '%' && i + 1 < tn && tmpl[i + 1] == 's') {
            len += (size_t)snprintf(out + len, n - len, "%s", path);
            if (len >= n)
                len = n - 1;
            i++;
        } else {
            out[len++] = tmpl[i];
        }
    }
    out[len] = '\0';
}

int
fuzz_load_file(const uint8_t *data, size_t size, const char *cmds, const char *who)
{
    size_t n;
    char *text = fuzz_fix_file((const char *)data, size, &n);
    if (text == NULL)
        return 0;
    const char *path = fuzz_file(0, text, n);
    /* SPURDYN_FUZZ_DUMP=FILE: the repaired file as loaded, to replay a
     * finding in spurdyn itself (`sweep load FILE; ...`). */
    const char *dump = getenv("SPURDYN_FUZZ_DUMP");
    FILE *df = dump != NULL ? fopen(dump, "wb") : NULL;
    if (df != NULL) {
        fwrite(text, 1, n, df);
        fclose(df);
    }
    free(text);
    /* The load alone first, so that its success is known, then the rest. */
    char line[1000];
    const char *semi = strchr(cmds, ';');
    size_t k = semi != NULL ? (size_t)(semi - cmds) : strlen(cmds);
    subst(line, sizeof line, cmds, k, path);
    struct session s;
    fuzz_session_begin(&s);
    int nerr = s.nerr;
    cmd_execute_line(&s, line);
    int ok = s.nerr == nerr;
    if (ok) {
        /* Then each of the others on its own line, so that one refused
         * (a direction the sweep lacks) does not stop the rest. */
        fuzz_loaded++;
        while (semi != NULL) {
            const char *c = semi + 1;
            semi = strchr(c, ';');
            subst(line, sizeof line, c, semi != NULL ? (size_t)(semi - c) : strlen(c), path);
            fuzz_budget_start(FUZZ_FILE_BUDGET_MS);
            cmd_execute_line(&s, line);
            fuzz_budget_stop();
        }
    }
    fuzz_session_end(&s);
    fuzz_clean_dir();
    if (!ok && fuzz_strict()) {
        fprintf(stderr, "%s: a seed did not load (SPURDYN_FUZZ_STRICT)\n", who);
        abort();
    }
    return ok;
}
