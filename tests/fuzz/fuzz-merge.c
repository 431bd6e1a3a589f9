/*
 * fuzz-merge.c - libFuzzer harness: `spurdyn merge` (sweepui_merge_main).
 *
 * The input is one or more shard files one after the other, sweeps, maps
 * or basins grids (the first line names the kind; each part starts at a
 * line that names it again, at most FUZZ_MAX_FILES of them); each gets its
 * keys recomputed (fuzz_fix_file) and becomes a file, and the merged file
 * is written to standard output (/dev/null here).  libFuzzer mutates the
 * parts field by field (fuzz_mutate_fields) as well as byte by byte.  With
 * SPURDYN_FUZZ_STRICT set, a merge that fails aborts (make check replays
 * the seeds, which are shard sets that merge, that way).
 */
#include <config.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fuzz.h"
#include "sweepui.h"

/* The start of the next part after p: a line that starts with mark. */
static const char *
next_part(const char *p, const char *end, const char *mark)
{
    size_t m = strlen(mark);
    for (const char *q = p; q + m <= end; q++) {
        q = memchr(q, '\n', (size_t)(end - q));
        if (q == NULL || q + m > end)
            break;
        if (memcmp(q, mark, m) == 0)
            return q + 1;
    }
    return end;
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *p = (const char *)data, *end = p + size;
    static const char *const marks[] = {"\nspurdyn-sweep", "\nspurdyn-map", "\nspurdyn-basins"};
    const int kind = fuzz_file_kind(p, size);
    const char *mark = marks[kind < 0 ? 0 : kind];
    static char merge[] = "merge";
    char *argv[FUZZ_MAX_FILES + 2];
    int argc = 0;
    argv[argc++] = merge;
    while (p < end && argc < FUZZ_MAX_FILES + 1) {
        const char *q = argc == FUZZ_MAX_FILES ? end : next_part(p, end, mark);
        size_t n;
        char *text = fuzz_fix_file(p, (size_t)(q - p), &n);
        if (text == NULL)
            return 0;
        argv[argc] = (char *)fuzz_file(argc - 1, text, n);
        argc++;
        free(text);
        p = q;
    }
    argv[argc] = NULL;
    if (argc == 1)
        return 0;
    int rc = sweepui_merge_main(argc, argv);
    if (rc == 0)
        fuzz_loaded++;
    if (rc != 0 && fuzz_strict()) {
        fprintf(stderr, "fuzz-merge: a seed did not merge (SPURDYN_FUZZ_STRICT)\n");
        abort();
    }
    return 0;
}
