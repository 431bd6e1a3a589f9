/*
 * commands.h - the program's command table: every command's entry
 * (cmd-*.c), NULL-terminated and sorted by name.  main hands it to the
 * session (s->cmds); nothing else in src/ui names it.
 */
#ifndef SD_COMMANDS_H
#define SD_COMMANDS_H

#include "cmd.h"

extern const struct cmd_entry *const cmd_table[];

#endif /* SD_COMMANDS_H */
