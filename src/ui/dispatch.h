/*
 * dispatch.h - running a line of commands: each command looked up in the
 * session's table (s->cmds), parsed against its declaration (cmd.h), run,
 * and recorded for `save` when it changes the state.
 */
#ifndef SD_DISPATCH_H
#define SD_DISPATCH_H

#include "cmd.h"

struct session;

/* Tokenize and run one logical line (may hold several ';'-separated
 * commands).  Returns CMD_EXIT when `quit` ran, CMD_ERROR if any command
 * failed (counted in s->nerr), else CMD_OK.  With -e a failure stops the
 * rest of the line.  `CMD > FILE` sends one command's text output to
 * FILE (written to a temporary, renamed when the command succeeds); a
 * command starting with '!' runs the rest of the line in the shell. */
enum cmd_retval cmd_execute_line(struct session *s, const char *line);

#endif /* SD_DISPATCH_H */
