/*
 * fuzz-map.c - libFuzzer harness: the map and map-shard file reader, through
 * `map load FILE` (then `map` under each of its `show` choices, `map compare
 * FILE`, `export map` and `map save`, which use what was loaded) in a fresh
 * batch session.  The keys of its rows and its own are first recomputed
 * (fuzz_fix_file), so that a mutated field reaches the point lines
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
                   "map load %s; map; map show lyap; map show impacts; map show force; "
                   "map show contacts; map compare %s; export map m.csv; map save m2.map",
                   "fuzz-map");
    return 0;
}
