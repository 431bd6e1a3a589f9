/*
 * fuzz-gear.c - libFuzzer harness: the gear-file reader (`gear load FILE`)
 * of a fresh batch session, the input being the file.
 */
#include <config.h>
#include <stdio.h>
#include <string.h>
#include "cmd.h"
#include "commands.h"
#include "dispatch.h"
#include "fuzz.h"
#include "session.h"

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char line[80];
    snprintf(line, sizeof line, "gear load %s", fuzz_file(0, data, size));
    struct session s;
    fuzz_session_begin(&s);
    cmd_execute_line(&s, line);
    fuzz_session_end(&s);
    return 0;
}
