/*
 * regress-main.c - run a fuzz harness without libFuzzer: every FILE (or
 * every file in a DIRECTORY) named on the command line is one input to
 * LLVMFuzzerTestOneInput, in name order.  make check replays
 * tests/fuzz/regress/ and the seeds this way (tests/fuzz/regress.sh); a
 * crash or a sanitizer report fails the test.  Prints one line per input
 * on stderr and "N inputs, L loaded" at the end (L: the inputs a file
 * harness loaded).
 *
 * With SPURDYN_FUZZ_MUTATE=K in the environment, each input is then also
 * run K times more, mutated by the harness's LLVMFuzzerCustomMutator (seeds
 * 1..K, each from the input itself): the field mutator and the key repair
 * run in every make check, without libFuzzer.
 */
#include <config.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "fuzz.h"

size_t LLVMFuzzerCustomMutator(uint8_t *data, size_t size, size_t max, unsigned seed)
    __attribute__((weak));

static int mutations;

static int
run_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        perror(path);
        return -1;
    }
    size_t cap = 4096, n = 0, k;
    unsigned char *buf = malloc(cap);
    while (buf != NULL && (k = fread(buf + n, 1, cap - n, f)) > 0) {
        n += k;
        if (n == cap) {
            unsigned char *b = realloc(buf, cap * 2);
            if (b == NULL) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = b;
            cap *= 2;
        }
    }
    int bad = ferror(f) || buf == NULL;
    fclose(f);
    if (bad) {
        fprintf(stderr, "%s: cannot read\n", path);
        free(buf);
        return -1;
    }
    fprintf(stderr, "input %s (%zu bytes)\n", path, n);
    /* A copy of exactly n bytes, so that ASan sees a read past the end. */
    unsigned char *exact = malloc(n ? n : 1);
    if (exact == NULL) {
        free(buf);
        return -1;
    }
    memcpy(exact, buf, n);
    LLVMFuzzerTestOneInput(exact, n);
    free(exact);
    if (mutations > 0 && LLVMFuzzerCustomMutator != NULL) {
        size_t max = 2 * n + 65536;
        unsigned char *m = malloc(max);
        if (m == NULL) {
            free(buf);
            return -1;
        }
        for (int j = 1; j <= mutations; j++) {
            memcpy(m, buf, n);
            size_t len = LLVMFuzzerCustomMutator(m, n, max, (unsigned)j);
            if ((exact = malloc(len ? len : 1)) == NULL)
                break;
            memcpy(exact, m, len);
            LLVMFuzzerTestOneInput(exact, len);
            free(exact);
        }
        free(m);
    }
    free(buf);
    return 0;
}

static int
by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

int
main(int argc, char **argv)
{
    int count = 0, status = 0;
    /* Absolute paths first: the harness works in a scratch directory. */
    char **paths = calloc((size_t)argc, sizeof *paths);
    for (int i = 1; i < argc; i++)
        paths[i] = realpath(argv[i], NULL);
    const char *mu = getenv("SPURDYN_FUZZ_MUTATE");
    mutations = mu != NULL ? atoi(mu) : 0;
    LLVMFuzzerInitialize(&argc, &argv);
    for (int i = 1; i < argc; i++) {
        struct stat st;
        if (paths[i] == NULL || stat(paths[i], &st) != 0) {
            fprintf(stderr, "%s: not found\n", argv[i]);
            status = 1;
            continue;
        }
        if (!S_ISDIR(st.st_mode)) {
            status |= run_file(paths[i]) != 0;
            count++;
            continue;
        }
        DIR *d = opendir(paths[i]);
        struct dirent *e;
        char **names = NULL;
        size_t nn = 0;
        while (d != NULL && (e = readdir(d)) != NULL) {
            if (e->d_name[0] == '.')
                continue;
            names = realloc(names, (nn + 1) * sizeof *names);
            names[nn++] = strdup(e->d_name);
        }
        if (d != NULL)
            closedir(d);
        if (nn > 0)
            qsort(names, nn, sizeof *names, by_name);
        for (size_t k = 0; k < nn; k++) {
            char path[4096];
            snprintf(path, sizeof path, "%s/%s", paths[i], names[k]);
            status |= run_file(path) != 0;
            count++;
            free(names[k]);
        }
        free(names);
    }
    for (int i = 1; i < argc; i++)
        free(paths[i]);
    free(paths);
    fprintf(stderr, "%d inputs, %ld loaded\n", count, fuzz_loaded);
    return status;
}
