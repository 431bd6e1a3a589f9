/*
 * fuzz-basins.c - libFuzzer harness: the basins and basins-shard file
 * reader, through `basins load FILE` (then `basins`, `basins compare FILE`,
 * `export basins` and `basins save`, which use what was loaded) in a fresh
 * batch session.  The keys of its rows, its grid and its references and its
 * own are first recomputed (fuzz_fix_file), so that a mutated field reaches
 * the cells instead of stopping at the key check, and libFuzzer mutates the
 * file field by field (fuzz_mutate_fields) as well as byte by byte.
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
                   "basins load %s; basins; basins compare %s; export basins b.csv; "
                   "basins save b2.basins",
                   "fuzz-basins");
    return 0;
}
