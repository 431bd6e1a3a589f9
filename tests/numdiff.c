/*
 * numdiff.c - compare two text files token by token; numeric tokens may
 * differ by rtol (relative) plus atol (absolute), other tokens must match.
 *   numdiff [-r RTOL] [-a ATOL] EXPECTED GOT
 * Exit 0 when they agree, 1 with the first difference on stdout, 2 on usage.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *
slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    if (b == NULL || fread(b, 1, (size_t)n, f) != (size_t)n) {
        fclose(f);
        free(b);
        return NULL;
    }
    b[n] = '\0';
    fclose(f);
    return b;
}

/* Next whitespace-separated token; *line counts newlines passed. */
static char *
next_tok(char **p, int *line)
{
    char *c = *p;
    while (*c == ' ' || *c == '\t' || *c == '\n' || *c == '\r') {
        if (*c == '\n')
            (*line)++;
        c++;
    }
    if (*c == '\0')
        return NULL;
    char *t = c;
    while (*c && *c != ' ' && *c != '\t' && *c != '\n' && *c != '\r')
        c++;
    if (*c) {
        if (*c == '\n') {
            *c = '\0';
            *p = c + 1;
            (*line)++;
            return t;
        }
        *c++ = '\0';
    }
    *p = c;
    return t;
}

static int
number(const char *t, double *x)
{
    char *end;
    *x = strtod(t, &end);
    return end != t && *end == '\0';
}

static int
compare(char *pa, char *pb, double rtol, double atol)
{
    int la = 1, lb = 1;
    for (;;) {
        int ta_line = la, tb_line = lb;
        char *ta = next_tok(&pa, &la), *tb = next_tok(&pb, &lb);
        if (ta == NULL && tb == NULL)
            return 0;
        if (ta == NULL || tb == NULL) {
            printf("line %d/%d: expected '%s', got '%s'\n", ta_line, tb_line,
                   ta ? ta : "(end)", tb ? tb : "(end)");
            return 1;
        }
        double xa, xb;
        if (number(ta, &xa) && number(tb, &xb)) {
            double tol = rtol * fmax(fabs(xa), fabs(xb)) + atol;
            if (!(fabs(xa - xb) <= tol) && !(xa == xb)) {
                printf("line %d/%d: expected %s, got %s (rtol %g, atol %g)\n", ta_line,
                       tb_line, ta, tb, rtol, atol);
                return 1;
            }
        } else if (strcmp(ta, tb) != 0) {
            printf("line %d/%d: expected '%s', got '%s'\n", ta_line, tb_line, ta, tb);
            return 1;
        }
    }
}

int
main(int argc, char **argv)
{
    double rtol = 1e-9, atol = 1e-12;
    int i = 1;
    for (; i + 1 < argc && argv[i][0] == '-'; i += 2) {
        if (strcmp(argv[i], "-r") == 0)
            rtol = atof(argv[i + 1]);
        else if (strcmp(argv[i], "-a") == 0)
            atol = atof(argv[i + 1]);
        else
            return 2;
    }
    if (argc - i != 2)
        return 2;
    char *a = slurp(argv[i]), *b = slurp(argv[i + 1]);
    if (a == NULL || b == NULL) {
        printf("numdiff: cannot read %s\n", a == NULL ? argv[i] : argv[i + 1]);
        free(a);
        free(b);
        return 2;
    }
    int rc = compare(a, b, rtol, atol);
    free(a);
    free(b);
    return rc;
}
