/*
 * fuzz.h - what the libFuzzer harnesses of tests/fuzz share: a scratch
 * working directory, sessions that reuse one set of mesh tables, a time
 * budget that stops long commands through sd_interrupted (the flag Ctrl-C
 * sets), input files in memory, and the recomputation of the keys of a
 * sweep file, so that mutated files reach the parser instead of stopping
 * at the key check.
 *
 * Each harness defines LLVMFuzzerTestOneInput; built with
 * -fsanitize=fuzzer (./configure --enable-fuzz) libFuzzer drives it, and
 * in every build tests/fuzz/regress-main.c feeds it the inputs under
 * tests/fuzz/regress/ and tests/fuzz/seeds/ (make check).
 */
#ifndef SD_FUZZ_H
#define SD_FUZZ_H

#include <stddef.h>
#include <stdint.h>

struct session;

/* fuzz-common.c defines LLVMFuzzerInitialize (fuzz_setup) for the harnesses
 * that need no more; fuzz-filemut.c the file harnesses' custom mutator. */
int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Once per process, from LLVMFuzzerInitialize: stdout to /dev/null,
 * gnuplot unreachable (GNUPLOT names no program), and a fresh scratch
 * directory as the working directory (removed at exit), so that files the
 * inputs write stay there; the relative paths among libFuzzer's arguments
 * are made absolute first (argc, argv may be NULL). */
void fuzz_setup(int *argc, char ***argv);
/* Empty the scratch directory when an input wrote to it (one stat when it
 * did not), so that every input starts from the same files. */
void fuzz_clean_dir(void);

/* 1 when SPURDYN_FUZZ_STRICT is set and not empty: an input the harness
 * expects to be accepted (a seed) must be. */
int fuzz_strict(void);

/* A batch session (no prompt, one sweep thread, output to /dev/null) on the
 * tables kept from the previous one; fuzz_session_end frees it and keeps
 * its tables (updated to the defaults at the next begin). */
void fuzz_session_begin(struct session *s);
/* Short runs for the command harnesses: transient 4, keep 8, steps 64 and
 * mem_limit 64 instead of the defaults (an input may set them back). */
void fuzz_session_small(struct session *s);
void fuzz_session_end(struct session *s);

/* The milliseconds of the environment's NAME (1 to 10000), or dflt when it
 * is unset or empty; a value outside that exits 2 with a message naming
 * prog and NAME (a harness's LLVMFuzzerInitialize reads its budget so). */
long fuzz_env_ms(const char *prog, const char *name, long dflt);

/* From fuzz_budget_start on, once ms milliseconds of wall time have passed,
 * sd_interrupted is set and then set again every millisecond (a command
 * clears it when it starts), until fuzz_budget_stop. */
void fuzz_budget_start(long ms);
void fuzz_budget_stop(void);

/* Input file k (0..FUZZ_MAX_FILES-1) with the given bytes: a path that
 * fopen reads them from (a memfd under /proc/self/fd). */
#define FUZZ_MAX_FILES 8
const char *fuzz_file(int k, const void *data, size_t size);

/* The text of a sweep file with its "key" line and the keys of its "pt"
 * lines replaced by what the reader computes from the header (the header
 * read by the reader itself); a malloc'd copy of size *n, NUL-terminated.
 * The text is returned unchanged (a copy) when its header does not parse;
 * NULL (skip the input) when its range declares more than
 * FUZZ_MAX_SWEEP_POINTS points: the reader allocates every point of the
 * grid, and a million-point header would only measure calloc. */
#define FUZZ_MAX_SWEEP_POINTS 20000
char *fuzz_sweep_fix_keys(const char *text, size_t size, size_t *n);

/* ===== fuzz-files.c: sweep, map and basins files ===== */

enum { FUZZ_SWEEP, FUZZ_MAP, FUZZ_BASINS };
/* The kind a file's first line names, -1 for none. */
int fuzz_file_kind(const char *text, size_t size);
/* fuzz_sweep_fix_keys for any kind: a map's or basins file's rows each
 * as a sweep, then its outer keys (the map's; the basins file's grid key,
 * references and key) from what its reader computes.  NULL: skip it. */
char *fuzz_fix_file(const char *text, size_t size, size_t *n);
/* The harnesses' LLVMFuzzerCustomMutator: one to three edits of the lines
 * and fields of a file (a field set to an edge value, another word of the
 * file or a near number, in every row's header alike half of the time; a
 * line deleted, repeated, swapped, moved; the file cut short; a word
 * dropped or added; libFuzzer's byte mutations on one line), or, one time
 * in ten and for what is not such a file, libFuzzer's own mutation.  The
 * harness makes the keys whole before it loads the result. */
size_t fuzz_mutate_fields(uint8_t *data, size_t size, size_t max, unsigned seed);
/* Make the keys of a file whole, write it to a file of the scratch
 * directory's memory and run `cmds` (';'-separated) with every %s replaced
 * by its path in a fresh session.  Returns 1 when the first command (the load)
 * succeeded; counts those in fuzz_loaded.  With SPURDYN_FUZZ_STRICT set, a
 * load that fails aborts, named by `who`. */
int fuzz_load_file(const uint8_t *data, size_t size, const char *cmds, const char *who);
extern long fuzz_loaded;

#endif /* SD_FUZZ_H */
