/*
 * cmd.h - the command table, lookup, the tokenizer, and dispatch.
 *
 * One file per command (cmd-NAME.c) exports one const struct cmd_entry; the
 * table in cmd.c lists them alphabetically.  Lines are tokenized once here:
 * double quotes group words, '#' outside quotes starts a comment, ';'
 * outside quotes separates commands (a trailing '\' continuation is joined
 * by the reader before this).  Names match exactly, by alias, or by unique
 * prefix; an ambiguous prefix lists the candidates, an unknown name suggests
 * the nearest.  Argument counts are checked against the entry before exec.
 * Tokens are valid only during exec.
 */
#ifndef SD_CMD_H
#define SD_CMD_H

#include <stddef.h>

struct session;

enum cmd_retval { CMD_ERROR = -1, CMD_OK = 0, CMD_EXIT = 1 };

/* What the arguments complete to (readline completion). */
enum cmd_complete {
    CMPL_NONE,                /* nothing */
    CMPL_PARAM,               /* parameter names (show, reset, help) */
    CMPL_PARAM_VALUE,         /* name value pairs (set) */
    CMPL_FILE,                /* file names */
    CMPL_WORDS,               /* the entry's words, then file names */
    CMPL_READING              /* the entry's words and reading names, then reading names */
};

enum {
    CMD_SLOW = 1 << 0,        /* may run long: polls the cancel flag */
    CMD_NEEDS_TTY = 1 << 1,   /* interactive only (full-screen view) */
    CMD_STATE = 1 << 2        /* changes the state or builds a result: `save` replays it */
};

struct cmd_entry {
    const char *name;         /* "geometry" */
    const char *alias;        /* short alias or NULL */
    const char *usage;        /* "geometry" (arguments after the name) */
    const char *help;         /* one line, shown by `help` */
    const char *longhelp;     /* paragraphs for `help NAME`, or NULL */
    int min_args, max_args;   /* excluding the name; -1 = unbounded */
    int flags;                /* CMD_* */
    int complete;             /* enum cmd_complete */
    const char *const *words; /* CMPL_WORDS: subcommands / flags */
    enum cmd_retval (*exec)(struct session *, int argc, char **argv);
};

/* NULL-terminated, sorted by name. */
extern const struct cmd_entry *const cmd_table[];

/* Find a command; on failure NULL, and cause (causelen bytes; may be NULL)
 * says why. */
const struct cmd_entry *cmd_find(const char *name, char *cause, size_t causelen);

/* Tokenize and run one logical line (may hold several ';'-separated
 * commands).  Returns CMD_EXIT when `quit` ran, CMD_ERROR if any command
 * failed (counted in s->nerr), else CMD_OK.  With -e a failure stops the
 * rest of the line. */
enum cmd_retval cmd_execute_line(struct session *s, const char *line);

/* Split line into words (quotes removed, comment dropped); ';' becomes the
 * token ";" when it separates commands.  Returns the count, -1 on an
 * unterminated quote.  *argv is allocated (free with cmd_free_words). */
int cmd_tokenize(const char *line, char ***argv);
void cmd_free_words(int argc, char **argv);

/* Print "usage: NAME USAGE" as an error. */
enum cmd_retval cmd_usage(struct session *s, const struct cmd_entry *e);

/* Report an unknown option of command name, with its usage line. */
enum cmd_retval cmd_bad_option(struct session *s, const char *name, const char *opt);

/* Parse the options argv[first..] as [--periods N] (anything else is an
 * unknown option of command name); 0, or -1 after reporting. */
int cmd_periods_option(struct session *s, const char *name, int argc, char **argv, int first,
                       long *periods);

/* Parse a number argument; reports its own error naming what. */
int cmd_arg_double(struct session *s, const char *text, const char *what, double *v);
int cmd_arg_int(struct session *s, const char *text, const char *what, long lo, long hi,
                long *v);

#endif /* SD_CMD_H */
