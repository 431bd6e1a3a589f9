/*
 * repl.h - where commands come from: the interactive prompt (GNU Readline
 * when built with it, else plain line input), command files (`source`,
 * script operands, the init file), piped stdin, and -c strings.  Lines ending
 * in '\' continue on the next line.  Errors in files report FILE:LINE.
 */
#ifndef SD_REPL_H
#define SD_REPL_H

#include <stdio.h>

struct session;

/* Install the SIGINT handler (sets sd_interrupted; never exits). */
void repl_signals(void);

/* Run every line of f as commands; name is used in error prefixes.
 * Returns -1 when the run stopped early (quit, -e bail, interrupt in batch),
 * else 0.  Errors are counted in s->nerr. */
int repl_run_stream(struct session *s, FILE *f, const char *name);
/* Open and run a command file (nesting checked); reports its own errors.
 * Returns 0 if every command succeeded, 1 if some failed, -1 if it could not
 * be opened or stopped early. */
int repl_run_file(struct session *s, const char *path);
/* Run a -c string ("cmd; cmd"); index numbers the -c option for errors. */
int repl_run_string(struct session *s, const char *cmds, int index);

/* The interactive loop: banner, prompt, history file, completion (the
 * candidates come from the command declarations, cmd_candidates). */
void repl_interactive(struct session *s);

#endif /* SD_REPL_H */
