/*
 * numdiff.c - compare a golden text file with a program's output: numbers
 * within a tolerance, everything else - words, punctuation, line breaks and
 * the blanks between fields - exactly.
 *   numdiff [-r RTOL] [-a ATOL] EXPECTED GOT
 * Exit 0 when they agree, 1 with the first difference on stdout, 2 on usage
 * or an unreadable file.
 *
 * The rule.
 *
 * Lines.  Both files must have the same number of lines ('\n' ends a line),
 * and either both or neither end in a newline.  Lines are compared in order.
 *
 * Fields.  A line is a leading run of whitespace, then fields (maximal runs
 * of non-whitespace) separated by runs of whitespace, then a trailing run
 * (possibly empty).  Both lines must have the same number of fields.
 *
 * Numbers inside fields.  A field is read as alternating text and numbers.
 * A number is [+-]? (D+ [.D*] | .D+) ([eE][+-]?D+)? (decimal only: no hex,
 * inf or nan), standing on its own: the character before it is not a
 * letter, digit or '_' (a sign also may not follow a '.'), and the character
 * after it is not a letter, digit or '_'.  So "1.5," "(0.3)" "2.1e-5;" "12%"
 * "x=-4" "[0," "0.5+" and "1..3" hold numbers followed or preceded by
 * punctuation, while "rk4" "x1y2" "5mm" "2pi" and hash strings are words
 * and compared as text.  Two fields agree when they split into the same
 * sequence of pieces, text pieces are identical, and each pair of numbers x,
 * y has |x - y| <= rtol * max(|x|, |y|) + atol (or identical spelling).
 *
 * Whitespace.  A number may legitimately print with a different width when
 * it differs within tolerance ("-0.000000" for "0.000000", "1e-05" for
 * "9.99999e-06", "%g" dropping a trailing digit).  Each field therefore has
 * a width change d = width(got) - width(expected), zero unless a number in
 * it changed spelling.  A whitespace run must be byte-identical in both
 * files, except that a run of spaces only may shrink (or grow) by the width
 * change of an adjacent field, which then counts as padded on that side:
 *   - the run before a field absorbs its change (right-aligned column: the
 *     field's right edge stays put),
 *   - the run after a field absorbs its change (left-aligned column: the
 *     left edge of the next field stays put),
 *   - or neither run absorbs it (free text: the rest of the line shifts).
 * A field absorbs on one side at most, a run may absorb both neighbours
 * (a left-aligned column followed by a right-aligned one), and an interior
 * run keeps at least one blank.  With all widths unchanged this is exact
 * layout: a column moved by one blank, a tab for spaces, a wrapped line or
 * a text plot whose marks moved all fail.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *
slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = n < 0 ? NULL : malloc((size_t)n + 1);
    if (b == NULL || fread(b, 1, (size_t)n, f) != (size_t)n) {
        fclose(f);
        free(b);
        return NULL;
    }
    b[n] = '\0';
    *len = (size_t)n;
    fclose(f);
    return b;
}

/* Whitespace inside a line ('\n' ends lines and is never inside one). */
static int
is_ws(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

static int
is_digit(char c)
{
    return c >= '0' && c <= '9';
}

static int
is_word(char c)
{
    return is_digit(c) || c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

/* A stretch of a line (a line without its '\n', a field, a run): n bytes at s. */
typedef struct span {
    const char *s;
    size_t n;
} span;

/*
 * Length of the number starting at f[i] of the field f[0..n), or 0 when none
 * starts there (see the rule at the top).
 */
static size_t
num_at(const char *f, size_t n, size_t i)
{
    if (i > 0 && is_word(f[i - 1]))
        return 0;
    size_t j = i;
    if (j < n && (f[j] == '+' || f[j] == '-')) {
        if (i > 0 && f[i - 1] == '.')
            return 0;
        j++;
    }
    size_t digits = 0;
    while (j < n && is_digit(f[j]))
        j++, digits++;
    if (j < n && f[j] == '.') {
        if (digits == 0 && i > 0 && f[i - 1] == '.')
            return 0; /* the second dot of "1..3" is not ".3" */
        j++;
        while (j < n && is_digit(f[j]))
            j++, digits++;
    }
    if (digits == 0)
        return 0;
    if (j < n && (f[j] == 'e' || f[j] == 'E')) {
        size_t k = j + 1;
        if (k < n && (f[k] == '+' || f[k] == '-'))
            k++;
        if (k < n && is_digit(f[k])) {
            while (k < n && is_digit(f[k]))
                k++;
            j = k;
        }
    }
    if (j < n && is_word(f[j]))
        return 0; /* "5mm", "2pi", "1e": part of a word */
    return j - i;
}

/*
 * The next piece of field f[0..n) from *pos: sets *len and returns 1 for a
 * number, 0 for text (text runs up to the next number or the field's end).
 */
static int
piece(const char *f, size_t n, size_t pos, size_t *len)
{
    size_t k = num_at(f, n, pos);
    if (k > 0) {
        *len = k;
        return 1;
    }
    size_t j = pos + 1;
    while (j < n && num_at(f, n, j) == 0)
        j++;
    *len = j - pos;
    return 0;
}

static double
to_double(const char *s, size_t n)
{
    char buf[128];
    if (n >= sizeof buf)
        n = sizeof buf - 1;
    memcpy(buf, s, n);
    buf[n] = '\0';
    return strtod(buf, NULL);
}

/* The tolerances, -r and -a: by default formatted output only rounds. */
static double rel_tol = 1e-9, abs_tol = 1e-12;

/*
 * Compare field a[0..na) (expected) with b[0..nb) (got).  Returns 0 when they
 * agree, else 1 after printing the difference for line `line`, field `k`.
 */
static int
cmp_field(const char *a, size_t na, const char *b, size_t nb, int line, int k)
{
    size_t i = 0, j = 0;
    while (i < na && j < nb) {
        size_t la, lb;
        int xa = piece(a, na, i, &la), xb = piece(b, nb, j, &lb);
        int same = la == lb && memcmp(a + i, b + j, la) == 0;
        if (xa != xb || (!xa && !same))
            break;
        if (xa && !same) {
            double va = to_double(a + i, la), vb = to_double(b + j, lb);
            double tol = rel_tol * fmax(fabs(va), fabs(vb)) + abs_tol;
            if (!(fabs(va - vb) <= tol) && !(va == vb)) {
                printf("line %d, field %d: expected %.*s, got %.*s in '%.*s' (rtol %g, atol %g)\n",
                       line, k, (int)la, a + i, (int)lb, b + j, (int)nb, b, rel_tol, abs_tol);
                return 1;
            }
        }
        i += la;
        j += lb;
    }
    if (i == na && j == nb)
        return 0;
    printf("line %d, field %d: expected '%.*s', got '%.*s'\n", line, k, (int)na, a, (int)nb, b);
    return 1;
}

/* The runs and fields of one line (arrays grown as needed). */
typedef struct fields {
    int n, cap;               /* fields, room */
    span *run;                /* run[i] precedes field i; run[n] trails */
    span *fld;
} fields;

static void
grow(fields *fs)
{
    int cap = fs->cap ? 2 * fs->cap : 64;
    span *run = realloc(fs->run, ((size_t)cap + 1) * sizeof *run);
    if (run != NULL)
        fs->run = run;
    span *fld = realloc(fs->fld, (size_t)cap * sizeof *fld);
    if (run == NULL || fld == NULL) {
        printf("numdiff: out of memory\n");
        exit(2);
    }
    fs->fld = fld;
    fs->cap = cap;
}

static void
split(span l, fields *fs)
{
    size_t i = 0;
    fs->n = 0;
    for (;;) {
        if (fs->n == fs->cap)
            grow(fs);
        size_t r = i;
        while (i < l.n && is_ws(l.s[i]))
            i++;
        fs->run[fs->n] = (span){ l.s + r, i - r };
        if (i == l.n)
            return;
        size_t f = i;
        while (i < l.n && !is_ws(l.s[i]))
            i++;
        fs->fld[fs->n++] = (span){ l.s + f, i - f };
    }
}

static int
spaces_only(span r)
{
    for (size_t i = 0; i < r.n; i++)
        if (r.s[i] != ' ')
            return 0;
    return 1;
}

/*
 * The whitespace of two lines with matching fields (see the rule at the top).
 * reach[s]: some way of placing the width changes of the fields so far fits
 * the runs so far, with the last field absorbed on its left (s = 1) or not
 * (s = 0).  Returns 0 when the layouts agree, else 1 after printing where
 * they part.
 */
static int
cmp_layout(const fields *a, const fields *b, int line)
{
    int n = a->n, reach[2] = { 1, 0 };
    for (int i = 0; i <= n; i++) {
        span ra = a->run[i], rb = b->run[i];
        long dl = i > 0 ? (long)b->fld[i - 1].n - (long)a->fld[i - 1].n : 0;
        long dr = i < n ? (long)b->fld[i].n - (long)a->fld[i].n : 0;
        int same = ra.n == rb.n && memcmp(ra.s, rb.s, ra.n) == 0;
        int blanks = spaces_only(ra) && spaces_only(rb);
        int next[2] = { 0, 0 };
        for (int s = 0; s < 2; s++) {
            if (!reach[s])
                continue;
            for (int al = 0; al < 2; al++) {      /* field i-1 pads to its right */
                if (al && (dl == 0 || s))
                    continue;
                for (int ar = 0; ar < 2; ar++) {  /* field i pads to its left */
                    if (ar && dr == 0)
                        continue;
                    long want = (long)ra.n - (al ? dl : 0) - (ar ? dr : 0);
                    int fits = (!al && !ar) ? same
                                            : blanks && (long)rb.n == want
                                                  && (want > 0 || i == 0 || i == n);
                    if (fits)
                        next[ar] = 1;
                }
            }
        }
        if (!next[0] && !next[1]) {
            if (i == n && n > 0)
                printf("line %d: after field %d '%.*s': expected %zu blank(s), got %zu\n",
                       line, n, (int)b->fld[n - 1].n, b->fld[n - 1].s, ra.n, rb.n);
            else if (i < n)
                printf("line %d: before field %d '%.*s': expected %zu blank(s), got %zu%s\n",
                       line, i + 1, (int)b->fld[i].n, b->fld[i].s, ra.n, rb.n,
                       ra.n == rb.n ? " (other whitespace)" : "");
            else
                printf("line %d: blank line: expected %zu blank(s), got %zu\n", line, ra.n, rb.n);
            return 1;
        }
        reach[0] = next[0];
        reach[1] = next[1];
    }
    return 0;
}

static fields fa, fb; /* the lines being compared */

static int
cmp_line(span la, span lb, int line)
{
    split(la, &fa);
    split(lb, &fb);
    for (int k = 0; k < fa.n && k < fb.n; k++)
        if (cmp_field(fa.fld[k].s, fa.fld[k].n, fb.fld[k].s, fb.fld[k].n, line, k + 1))
            return 1;
    if (fa.n != fb.n) {
        printf("line %d: expected %d fields, got %d: '%.*s'\n", line, fa.n, fb.n, (int)lb.n,
               lb.s);
        return 1;
    }
    return cmp_layout(&fa, &fb, line);
}

/* The line starting at *p in buf[0..n) (advancing *p past its '\n'). */
static int
next_line(const char *buf, size_t n, size_t *p, span *l)
{
    if (*p >= n)
        return 0;
    const char *nl = memchr(buf + *p, '\n', n - *p);
    size_t e = nl ? (size_t)(nl - buf) : n;
    *l = (span){ buf + *p, e - *p };
    *p = nl ? e + 1 : n;
    return 1;
}

static int
compare(const char *a, size_t na, const char *b, size_t nb)
{
    size_t pa = 0, pb = 0;
    for (int line = 1;; line++) {
        span la = {0}, lb = {0}; /* set by next_line; zeroed for -Wmaybe-uninitialized at -O2 */
        int ha = next_line(a, na, &pa, &la), hb = next_line(b, nb, &pb, &lb);
        if (!ha && !hb)
            break;
        if (!ha || !hb) {
            printf("line %d: expected %s, got %s\n", line, ha ? "a line" : "the end of file",
                   hb ? "a line" : "the end of file");
            return 1;
        }
        if (cmp_line(la, lb, line))
            return 1;
    }
    int ea = na > 0 && a[na - 1] == '\n', eb = nb > 0 && b[nb - 1] == '\n';
    if (ea != eb) {
        printf("last line: expected %s final newline, got %s\n", ea ? "a" : "no",
               eb ? "one" : "none");
        return 1;
    }
    return 0;
}

static int
tolerance(const char *s, double *x)
{
    char *end;
    *x = strtod(s, &end);
    return end != s && *end == '\0' && *x >= 0;
}

int
main(int argc, char **argv)
{
    int i = 1;
    for (; i + 1 < argc && argv[i][0] == '-'; i += 2) {
        if (strcmp(argv[i], "-r") == 0 && tolerance(argv[i + 1], &rel_tol))
            continue;
        if (strcmp(argv[i], "-a") == 0 && tolerance(argv[i + 1], &abs_tol))
            continue;
        printf("numdiff: bad option %s %s\n", argv[i], argv[i + 1]);
        return 2;
    }
    if (argc - i != 2) {
        printf("usage: numdiff [-r RTOL] [-a ATOL] EXPECTED GOT\n");
        return 2;
    }
    size_t na = 0, nb = 0;
    char *a = slurp(argv[i], &na), *b = slurp(argv[i + 1], &nb);
    if (a == NULL || b == NULL) {
        printf("numdiff: cannot read %s\n", a == NULL ? argv[i] : argv[i + 1]);
        free(a);
        free(b);
        return 2;
    }
    int rc = compare(a, na, b, nb);
    free(fa.run);
    free(fa.fld);
    free(fb.run);
    free(fb.fld);
    free(a);
    free(b);
    return rc;
}
