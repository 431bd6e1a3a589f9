/* fuzz-filemut.c - the custom mutator of the file harnesses (sweep, map,
 * basins, merge): their inputs mutated field by field (fuzz_mutate_fields,
 * fuzz-files.c).  Linked into those harnesses only: the command and gear
 * harnesses keep libFuzzer's own mutations and cross-over. */
#include <config.h>
#include "fuzz.h"

size_t LLVMFuzzerCustomMutator(uint8_t *data, size_t size, size_t max, unsigned seed);

size_t
LLVMFuzzerCustomMutator(uint8_t *data, size_t size, size_t max, unsigned seed)
{
    return fuzz_mutate_fields(data, size, max, seed);
}
