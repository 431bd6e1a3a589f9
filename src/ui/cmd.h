/*
 * cmd.h - the command table, lookup, the tokenizer, and dispatch.
 *
 * One file per command (cmd-NAME.c) exports one const struct cmd_entry; the
 * table in commands.c lists them alphabetically, and the session holds it
 * (s->cmds) for whoever looks a name up.  The files are layers: cmd.c (the
 * tokenizer, lookup, replay record, argument helpers) at the bottom,
 * cmdopt.c (parsing, usage, completion) on it, the cmd-*.c commands on
 * both, dispatch.c (running a line) and commands.c (the table) on top.
 * Lines are tokenized once here:
 * double quotes group words, '#' outside quotes starts a comment, ';'
 * outside quotes separates commands (a trailing '\' continuation is joined
 * by the reader before this).  Names match exactly, by alias, or by unique
 * prefix; an ambiguous prefix lists the candidates, an unknown name suggests
 * the nearest.  Each entry declares its options and subcommands (like
 * tmux's argument templates): the line is parsed once here against that
 * declaration (an undeclared option or subcommand is refused naming the
 * nearest and the ones there are, a wrong count naming the word, values
 * are checked by kind, argument counts by form), and usage, completion and
 * the option list of `help NAME` are generated from it.  Tokens are valid
 * only during exec.
 */
#ifndef SD_CMD_H
#define SD_CMD_H

#include <stddef.h>
#include <stdio.h>

struct session;
struct cmd_args;

enum cmd_retval { CMD_ERROR = -1, CMD_OK = 0, CMD_EXIT = 1 };

/* What the arguments complete to (readline completion). */
enum cmd_complete {
    CMPL_NONE,                /* nothing */
    CMPL_PARAM,               /* parameter names (show, reset, help) */
    CMPL_PARAM_VALUE,         /* name value pairs (set) */
    CMPL_FILE,                /* file names */
    CMPL_WORDS,               /* the entry's words, then file names */
    CMPL_READING,             /* the entry's words and reading names, then reading names */
    CMPL_PARAM_FIRST,         /* a parameter name as the first argument, nothing after */
    CMPL_RESULT               /* a result name (every entry's results) as the first
                                 argument, then file names (export) */
};

enum {
    CMD_SLOW = 1 << 0,        /* may run long: polls the cancel flag */
    CMD_NEEDS_TTY = 1 << 1,   /* interactive only (full-screen view) */
    CMD_STATE = 1 << 2,       /* changes the state or builds a result: `save` replays it */
    CMD_WRITES = 1 << 3,      /* writes a file: `save` never replays it */
    CMD_FREE_WORDS = 1 << 4   /* words starting with "--" that are not declared options
                                 are arguments (echo TEXT, help WORD), not refused */
};

/* What the value of an option is (for parsing, completion and help). */
enum cmd_opt_kind {
    OPT_FLAG,                 /* no value */
    OPT_INT,                  /* an integer in [lo, hi], checked by the parser */
    OPT_NUMBER,               /* a number (the command checks its range and unit) */
    OPT_FILE,                 /* a file name (completes file names) */
    OPT_WORD,                 /* one of the words of arg ("drive|back"); a unique prefix
                                 is taken for the whole word */
    OPT_LIST,                 /* a comma-separated list, no item empty (the command
                                 reads the items) */
    OPT_TEXT                  /* other text, read by the command ("WxH") */
};

/* One option.  Its name is usually "--name"; a declared name without
 * dashes ("to FILE") works the same way.  Lists end with a zero entry. */
struct cmd_opt {
    const char *name;         /* "--rows" */
    int kind;                 /* enum cmd_opt_kind */
    const char *arg;          /* the value in usage ("N"); OPT_WORD: the words, '|' apart */
    const char *help;         /* one line, shown by `help NAME` */
    long lo, hi;              /* OPT_INT: the range */
    int group;                /* > 0: flags of one group exclude each other (two of
                                 them are refused) and show as [--a|--b] in usage */
};

/* One form of a command: a subcommand ("sweep load FILE") or, with an
 * empty name, the form without one ("sweep PARAM FROM TO N").  A name may
 * list alternatives ("x|v|force"); the word typed stays argv[1].  Lists end
 * with a zero entry; unnamed forms are tried in order, the first whose
 * options and argument count fit is taken. */
struct cmd_sub {
    const char *name;         /* "load", "x|v", or "" */
    const char *args;         /* the arguments after it in usage ("FILE"), or "" */
    const char *help;         /* one line, shown by `help NAME` */
    int min_args, max_args;   /* arguments after the name, options excluded; -1: unbounded */
    int flags;                /* CMD_STATE, CMD_WRITES (the entry's CMD_SLOW etc. stay) */
    int complete;             /* enum cmd_complete of the arguments */
    const char *const *words; /* CMPL_WORDS: the words the arguments complete to */
    const struct cmd_opt *opts; /* its options, or NULL */
    /* The form's own command, or NULL: the entry's exec (which then tells
     * the forms apart by a->sub). */
    enum cmd_retval (*exec)(struct session *s, const struct cmd_args *a);
};

struct cmd_entry {
    const char *name;         /* "geometry" */
    const char *alias;        /* short alias or NULL */
    const char *args;         /* the arguments in usage, options excluded ("[N]") */
    const char *help;         /* one line, shown by `help` */
    const char *longhelp;     /* paragraphs for `help NAME`, or NULL */
    int min_args, max_args;   /* arguments excluding the name and the options; -1 = unbounded */
    int flags;                /* CMD_* */
    int complete;             /* enum cmd_complete of the arguments */
    const char *const *words; /* CMPL_WORDS / CMPL_PARAM / CMPL_READING: the argument words */
    const struct cmd_opt *opts; /* options (commands without subs), or NULL */
    const struct cmd_sub *subs; /* forms (then opts, args and the counts are unused), or NULL */
    const char *results;      /* the names of the results it keeps, space separated
                                 ("meshforce meshforce-events"), or NULL: what `export`
                                 completes, accepts and lists */
    enum cmd_retval (*exec)(struct session *, const struct cmd_args *);
};

/* The most options one form may declare. */
#define CMD_MAX_OPTS 16

/* A command line after parsing: the arguments in order (options and their
 * values taken out) and the options given. */
struct cmd_args {
    int argc;                 /* arguments, argv[0] (the full command name) included */
    char **argv;              /* argv[1] is the subcommand word when the form has a name */
    const struct cmd_entry *entry;
    const struct cmd_sub *sub; /* the form taken, or NULL (a command without forms) */
    const struct cmd_opt *opts; /* the options of that form (NULL: none) */
    const char *val[CMD_MAX_OPTS]; /* per declared option: NULL not given, "" a flag given,
                                      else its (last) value; OPT_WORD: the whole word */
    char *held[CMD_MAX_OPTS]; /* the whole words of OPT_WORD values, owned */
};

/* The option called name in the list opts (index set), or NULL. */
const struct cmd_opt *cmd_find_opt(const struct cmd_opt *opts, const char *name, int *index);
/* The value of option name of a (NULL: not given; "" for a given flag). */
const char *cmd_opt(const struct cmd_args *a, const char *name);
/* 1 when flag (or valued option) name was given. */
int cmd_flag(const struct cmd_args *a, const char *name);
/* The value of the OPT_INT option name, or dflt when not given. */
long cmd_opt_long(const struct cmd_args *a, const char *name, long dflt);

/* "NAME ARGS [OPTIONS]" of e (of one form when sub is not NULL; every
 * form, '|' apart, when e has forms and sub is NULL), into buf. */
void cmd_usage_text(const struct cmd_entry *e, const struct cmd_sub *sub, char *buf, size_t n);
/* The option list of `help NAME` (every form's), on f. */
void cmd_help_options(FILE *f, const struct cmd_entry *e);

/* The entry of the table tab (the session's s->cmds) whose results
 * declare name, or NULL (not a result). */
const struct cmd_entry *cmd_result_entry(const struct cmd_entry *const *tab, const char *name);
/* Every result name tab declares, and plot's names, sorted, as "a, b or
 * c", into buf. */
void cmd_results_text(const struct cmd_entry *const *tab, char *buf, size_t n);
/* The nearest of the '|'-separated words of list to w (at most a third of
 * w in edits, and at least one, but fewer than w has letters; an option's
 * dashes do not count) into
 * buf: 0, or -1 when none is that close. */
int cmd_nearest(const char *list, const char *w, char *buf, size_t bufn);
/* The name export takes nearest to w (a misspelling) into buf: 0, or -1
 * when none is close. */
int cmd_result_nearest(const struct cmd_entry *const *tab, const char *w, char *buf, size_t n);

/* The result table plot draws for `plot what` (exact names: "phase" is
 * "trajectory"), or NULL; export takes the same names for the same data.
 * cmd_plot_words: plot's names, NULL-terminated. */
const char *cmd_plot_table(const char *what);
/* What makes the figure WHAT's data ("run", or "sweep` with a backlash
 * under ..."), for the message of a result not there yet; NULL if none. */
const char *cmd_plot_command(const char *what);
extern const char *const cmd_plot_words[];

/* Completion: the candidates for the word being typed (text) after the
 * words of head (the line before it), from the commands of tab.  Returns a NULL-terminated array of
 * allocated strings (free with cmd_free_list) and sets *files to 1 when
 * file names should be offered as well. */
char **cmd_candidates(const struct cmd_entry *const *tab, const char *head, const char *text,
                      int *files);
void cmd_free_list(char **list);

/* A command table (commands.h has the program's, which the session
 * holds as s->cmds) is NULL-terminated and sorted by name.  Find a
 * command in tab: by name, alias or unique prefix; on failure NULL, and
 * cause (causelen bytes; may be NULL) says why. */
const struct cmd_entry *cmd_find(const struct cmd_entry *const *tab, const char *name,
                                 char *cause, size_t causelen);
/* The command name of tab nearest name (as cmd_find's message suggests
 * it), or NULL when none is near. */
const char *cmd_nearest_name(const struct cmd_entry *const *tab, const char *name);

/* Split line into words (quotes removed, comment dropped); ';' becomes the
 * token ";" when it separates commands.  Returns the count, -1 on an
 * unterminated quote.  *argv is allocated (free with cmd_free_words). */
int cmd_tokenize(const char *line, char ***argv);
void cmd_free_words(int argc, char **argv);
/* The word an unquoted ">" becomes (compare the pointer): `CMD > FILE`
 * (or `CMD >FILE`, split in two) sends that command's text output to
 * FILE; a quoted ">" is a word. */
extern char *const cmd_redirect_word;

/* Print "usage: NAME USAGE" as an error (of the form sub, or every form). */
enum cmd_retval cmd_usage(struct session *s, const struct cmd_entry *e,
                          const struct cmd_sub *sub);

/* Parse the words argv[0..argc) (argv[0] the command's name) against the
 * declaration of e into a; *a owns only its argv array (free with
 * cmd_args_free).  0, or -1 with the reason in cause (n bytes; NULL: not
 * wanted), as tmux's args_parse gives its cause: an undeclared option or
 * subcommand (naming the nearest and the ones there are), a missing or
 * bad value, or a wrong argument count.  The caller reports it. */
int cmd_parse(const struct cmd_entry *e, int argc, char **argv, struct cmd_args *a, char *cause,
              size_t n);
void cmd_args_free(struct cmd_args *a);

/* Record the command a (parsed, run) for `save`: its arguments and the
 * options given by their declared names, file options (--out FILE) left
 * out.  run_one does this for the forms flagged CMD_STATE that succeed; a
 * command that keeps a partial result (an interrupted sweep) calls it
 * itself. */
void cmd_replay(struct session *s, const struct cmd_args *a);

/* `output FILE` ended: the file committed (renamed into place) and the
 * text output back where it was; 0, or -1 after reporting.  A session
 * freed without ending it removes the temporary (sess_output_abort). */
int cmd_output_end(struct session *s);
/* Run a shell command line (`system CMD`, `!CMD`), its output to s->out;
 * refused unless interactive or --allow-shell. */
enum cmd_retval cmd_system(struct session *s, const char *command);

/* Parse a number argument; reports its own error naming what. */
int cmd_arg_double(struct session *s, const char *text, const char *what, double *v);
/* text as a value of the real parameter NAME: its range and units, the
 * error "WHO: NAME must be ..." (ic's X and V are x0's and v0's). */
int cmd_arg_param(struct session *s, const char *who, const char *name, const char *text,
                  double *v);
int cmd_arg_int(struct session *s, const char *text, const char *what, long lo, long hi,
                long *v);

#endif /* SD_CMD_H */
