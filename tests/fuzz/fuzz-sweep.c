/*
 * fuzz-sweep.c - libFuzzer harness: the sweep and shard file reader, through
 * `sweep load FILE` (then `sweep`, `sweep table`, `sweep compare FILE`, the
 * bifurcation diagrams, exports, `sweep save`, `sweep transitions` and a
 * figure, which use what was loaded) in a fresh batch session, each
 * command after the load stopped after 20 ms as Ctrl-C stops it.  The file's keys are first recomputed from its header
 * (fuzz_fix_file), so that a mutated parameter reaches the point lines
 * instead of stopping at the key check, and libFuzzer mutates the file
 * field by field (fuzz_mutate_fields) as well as byte by byte.
 *
 * With SPURDYN_FUZZ_STRICT set in the environment, an input that fails to
 * load aborts: make check replays the seeds that way, so a key fix that
 * stopped working (a changed message) cannot go unnoticed.
 */
#include <config.h>
#include "fuzz.h"

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_load_file(data, size,
                   "sweep load %s; sweep; sweep table; sweep compare %s; sweep cache; "
                   "bifurcation; bifurcation v --down; export sweep s.csv; "
                   "export bifurcation b.dat; sweep save s2.sweep; sweep transitions; "
                   "export transitions t.csv; plot bifurcation to b.png",
                   "fuzz-sweep");
    return 0;
}
