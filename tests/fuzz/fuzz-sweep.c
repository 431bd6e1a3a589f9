/*
 * fuzz-sweep.c - libFuzzer harness: the sweep and shard file reader, through
 * `sweep load FILE` (then `sweep` and `sweep table`, which print what was
 * loaded) in a fresh batch session.  The file's keys are first recomputed
 * from its header (fuzz_sweep_fix_keys), so that a mutated parameter
 * reaches the point lines instead of stopping at the key check.
 *
 * With SPURDYN_FUZZ_STRICT set in the environment, an input that fails to
 * load aborts: make check replays the seeds that way, so a key fix that
 * stopped working (a changed message) cannot go unnoticed.
 */
#include <config.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "commands.h"
#include "dispatch.h"
#include "fuzz.h"
#include "session.h"

int
LLVMFuzzerInitialize(int *argc, char ***argv)
{
    fuzz_setup(argc, argv);
    return 0;
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    size_t n;
    char *text = fuzz_sweep_fix_keys((const char *)data, size, &n);
    if (text == NULL)
        return 0;
    char line[120];
    snprintf(line, sizeof line, "sweep load %s; sweep; sweep table", fuzz_file(0, text, n));
    free(text);
    struct session s;
    fuzz_session_begin(&s);
    int nerr = s.nerr;
    cmd_execute_line(&s, line);
    if (s.nerr != nerr && fuzz_strict()) {
        fprintf(stderr, "fuzz-sweep: a seed did not load (SPURDYN_FUZZ_STRICT)\n");
        abort();
    }
    fuzz_session_end(&s);
    return 0;
}
