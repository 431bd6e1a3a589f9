/*
 * fuzz-cmd.c - libFuzzer harness: one command line in a batch session.
 *
 * The input's first line (up to a newline) is read by the batch reader
 * (repl_run_stream: the bounded line reader, the invisible-byte check, ';'
 * separators) of a fresh session.  To keep executions short the session
 * starts with transient 4, keep 8, steps 64 and mem_limit 64 instead of
 * the defaults (an input may set them back), and a command still running
 * after the budget (FUZZ_CMD_BUDGET_MS, 100 ms unless the environment
 * variable of that name gives 1 to 10000) is stopped through
 * sd_interrupted, as Ctrl-C would stop it.  Any budget reaches the
 * interrupt paths; a smaller one stops more commands before they finish
 * and makes a run faster (most of the time of a run at 100 ms goes to the
 * inputs that reach the budget).  Files: the working directory is a scratch directory
 * emptied after every input that wrote to it; a line naming an absolute
 * path or '..' is not run (it could overwrite anything).
 */
#include <config.h>
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "fuzz.h"
#include "repl.h"
#include "session.h"

#define FUZZ_CMD_BUDGET_MS 100
#define FUZZ_CMD_MAX 4096     /* bytes of the line */

static long budget_ms = FUZZ_CMD_BUDGET_MS;

int
LLVMFuzzerInitialize(int *argc, char ***argv)
{
    fuzz_setup(argc, argv);
    budget_ms = fuzz_env_ms("fuzz-cmd", "FUZZ_CMD_BUDGET_MS", budget_ms);
    return 0;
}

/* 1 when a word of the line could name a file outside the scratch
 * directory: a '/' that starts a path (first, or after a character that is
 * not a letter or digit, as in "--out=/x"; units like N/m pass), "..", or
 * a leading '~'. */
static int
escapes(const char *line)
{
    char **argv;
    int argc = cmd_tokenize(line, &argv), bad = 0;
    if (argc < 0)
        return 0;             /* refused by the tokenizer itself */
    for (int i = 0; i < argc && !bad; i++) {
        const char *w = argv[i];
        if (w == NULL)
            continue;
        if (w[0] == '~' || strstr(w, "..") != NULL)
            bad = 1;
        for (const char *c = w; *c && !bad; c++)
            if (*c == '/' && (c == w || !isalnum((unsigned char)c[-1])))
                bad = 1;
    }
    cmd_free_words(argc, argv);
    return bad;
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > FUZZ_CMD_MAX)
        return 0;
    const uint8_t *nl = memchr(data, '\n', size);
    size_t n = nl != NULL ? (size_t)(nl - data) : size;
    char *line = malloc(n + 2);
    if (line == NULL)
        return 0;
    memcpy(line, data, n);
    line[n] = '\0';
    /* The tokenizer sees the line up to a NUL; the reader refuses a NUL. */
    if (escapes(line)) {
        free(line);
        return 0;
    }
    line[n] = '\n';
    line[n + 1] = '\0';

    struct session s;
    fuzz_session_begin(&s);
    fuzz_session_small(&s);
    FILE *f = fmemopen(line, n + 1, "r");
    if (f != NULL) {
        fuzz_budget_start(budget_ms);
        repl_run_stream(&s, f, "fuzz");
        fuzz_budget_stop();
        fclose(f);
    }
    fuzz_session_end(&s);
    fuzz_clean_dir();
    free(line);
    return 0;
}
