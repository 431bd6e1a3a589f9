/*
 * main.c - spurdyn: command-line options, start-up order, exit status.
 *
 * Start-up (sqlite3 shell): pass 1 over argv; the init file (--init FILE,
 * else $XDG_CONFIG_HOME/spurdyn/init; --no-init skips it); -c commands in
 * and script operands in the order given; then stdin (the prompt when interactive) unless
 * -c or scripts were given without -i.  Exit status: 0 all commands
 * succeeded, 1 a command failed, 2 bad usage.  `spurdyn merge FILE...` is
 * a mode of its own: it joins sweep shard files and exits.
 */
#include <config.h>

#include <errno.h>
#include <getopt.h>
#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <gsl/gsl_errno.h>
#include "core/integrate.h"
#include "core/params.h"
#include "core/sweep.h"
#include "cmd.h"
#include "commands.h"
#include "dispatch.h"
#include "mpiui.h"
#include "repl.h"
#include "session.h"
#include "sweepui.h"
#include "interrupt.h"
#include "util.h"

static void
usage(int status)
{
    if (status != 0) {
        fprintf(stderr, "Try 'spurdyn --help' for more information.\n");
        exit(status);
    }
    printf("Usage: spurdyn [OPTION]... [SCRIPT]...\n"
           "  or:  spurdyn merge [-o FILE] SHARD...   (join shards of a sweep or a map)\n"
           "Nonlinear dynamics of spur gear pairs with backlash and tooth impacts:\n"
           "a command shell (REPL) that also runs command files.\n"
           "\n"
           "  -b, --batch          no banner, prompt or full-screen view; plots as text;\n"
           "                       errors are \"FILE:LINE: message\"\n"
           "  -c, --command=CMDS   run CMDS (';' separates commands), then exit; -c and\n"
           "                       SCRIPT run in the order given\n"
           "  -i, --interactive    stay at the prompt after scripts and -c\n"
           "  -e, --bail           stop at the first failing command\n"
           "  -x, --echo           echo each command before its output\n"
           "  -j, --jobs=N         threads for sweeps (default: all cores)\n"
           "      --lanes=N        points each thread of a sweep, map or basins run\n"
           "                       integrates in lock-step (default 8; 0: one at a\n"
           "                       time); the results do not depend on it\n"
           "      --shard=I/N      compute only shard I of N of every sweep\n"
           "      --allow-shell    let `!CMD` and `system CMD` run shell commands in\n"
           "                       scripts, -c and piped input (the prompt always may)\n"
           "      --init=FILE      start-up file (default $XDG_CONFIG_HOME/spurdyn/init)\n"
           "      --no-init        do not read a start-up file\n"
           "  -h, --help           display this help and exit\n"
           "  -V, --version        output version information and exit\n"
           "\n"
           "With no SCRIPT and no -c, commands are read from standard input: at a\n"
           "prompt when it is a terminal. Type 'help' at the prompt for the commands.\n"
           "\n"
           "Exit status: 0 if all commands succeeded, 1 if a command failed,\n"
           "2 for bad usage.\n"
           "\n"
           "Documentation: man spurdyn, README.md.\n");
    exit(0);
}

/* The optional parts this binary was built with, from the same conditionals
 * that compile them in; the tests read this line to know what to skip. */
static const char *const features_line = "Features:"
#ifdef HAVE_READLINE
    " +readline"
#else
    " -readline"
#endif
#ifdef HAVE_NCURSES
    " +ncurses"
#else
    " -ncurses"
#endif
#ifdef _OPENMP
    " +openmp"
#else
    " -openmp"
#endif
#ifdef HAVE_MPI
    " +mpi"
#else
    " -mpi"
#endif
    ;

static void
version(void)
{
    int width;
    const char *isa = integ_batch_isa(&width);
    printf("spurdyn %s\n"
           "%s\n"
           "Lanes: %s vector code, %d doubles a vector; %d points per thread by default\n"
           "Copyright (C) 2026 the spurdyn authors.\n"
           "License GPLv3+: GNU GPL version 3 or later <https://gnu.org/licenses/gpl.html>.\n"
           "This is free software: you are free to change and redistribute it.\n"
           "There is NO WARRANTY, to the extent permitted by law.\n",
           PACKAGE_VERSION, features_line, isa, width, SWEEP_LANES);
    exit(0);
}

/* Write errors on stdout become exit status 1 (coreutils close_stdout). */
static int
close_stdout(void)
{
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "spurdyn: write error: %s\n", strerror(errno));
        return 1;
    }
    return 0;
}

static char *
init_path(void)
{
    const char *e = getenv("XDG_CONFIG_HOME");
    if (e != NULL && e[0] == '/')
        return xasprintf("%s/spurdyn/init", e);
    e = getenv("HOME");
    if (e != NULL && e[0] != '\0')
        return xasprintf("%s/.config/spurdyn/init", e);
    return NULL;
}

/* An unknown option, or one without its value (needs_arg): the word, the
 * nearest long option, and exit status 2. */
static void
bad_option(const char *arg, const struct option *longopts, int needs_arg)
{
    /* A short option is named alone, not with the cluster it came in (-bZ). */
    char shortopt[3] = {'-', (char)optopt, '\0'};
    const char *word = strncmp(arg, "--", 2) != 0 && optopt > ' ' && optopt < 127
                       ? shortopt : arg;
    if (needs_arg) {
        fprintf(stderr, "spurdyn: option '%s' needs a value\n", word);
        usage(2);
    }
    const char *w = word;
    while (*w == '-')
        w++;
    size_t len = strcspn(w, "=");
    char name[64];
    snprintf(name, sizeof name, "%.*s", (int)(len < 63 ? len : 63), w);
    for (int i = 0; w[len] == '=' && longopts[i].name != NULL; i++)
        if (strcmp(name, longopts[i].name) == 0 && longopts[i].has_arg == no_argument) {
            fprintf(stderr, "spurdyn: option '--%s' takes no value\n", name);
            usage(2);
        }
    const char *best = NULL;
    int limit = (int)(strlen(name) / 3 + 1), bestd = limit + 1;
    for (int i = 0; word[1] == '-' && longopts[i].name != NULL; i++) {
        int d = sd_edit_distance_max(name, longopts[i].name, limit);
        if (d < bestd) {
            bestd = d;
            best = longopts[i].name;
        }
    }
    if (best != NULL)
        fprintf(stderr, "spurdyn: unknown option '%s'; did you mean '--%s'?\n", word, best);
    else
        fprintf(stderr, "spurdyn: unknown option '%s' (options: -b, -c, -i, -e, -x, -j, "
                "--lanes, --shard, --allow-shell, --init, --no-init, -h, -V)\n", word);
    usage(2);
}

enum { OPT_SHARD = 256, OPT_INIT, OPT_NOINIT, OPT_LANES, OPT_ALLOW_SHELL };

/* What the command line asked for: the options, then the -c commands and
 * SCRIPT operands in the order given (kinds[i] 'c' or 'f'). */
struct cli {
    int batch, force_interactive, bail, echo, jobs, noinit, shard_i, shard_n, lanes;
    int allow_shell;
    const char *init;
    char **cmds;
    char *kinds;
    int ncmds;
};

/* An integer option's value in [lo, hi], or usage(2) with the message. */
static int
int_option(const char *name, const char *arg, long lo, long hi)
{
    char *end;
    long n = strtol(arg, &end, 10);
    if (end == arg || *end != '\0' || n < lo || n > hi) {
        fprintf(stderr, "spurdyn: --%s must be an integer in [%ld, %ld], got '%s'\n", name, lo,
                hi, arg);
        usage(2);
    }
    return (int)n;
}

/* --shard I/N: strtol, not sscanf's %d (undefined past int), and nothing
 * after N. */
static void
shard_option(const char *arg, struct cli *o)
{
    char *end = NULL, *mid;
    errno = 0;
    long a = strtol(arg, &mid, 10), b = -1;
    if (mid != arg && *mid == '/')
        b = strtol(mid + 1, &end, 10);
    if (b < 0 || end == mid + 1 || *end != '\0' || errno == ERANGE || b > 1000000 || a < 1
        || a > b) {
        fprintf(stderr, "spurdyn: --shard must be I/N with 1 <= I <= N, got '%s'\n", arg);
        usage(2);
    }
    o->shard_i = (int)a;
    o->shard_n = (int)b;
}

/* Pass 1 over the command line: options only; nothing runs before the
 * init file.  The leading '-' keeps -c and the SCRIPT operands in the
 * order given (getopt returns each operand as 1); ':' lets us word the
 * errors.  Bad usage exits 2 (usage). */
static void
parse_cli(int argc, char **argv, struct cli *o)
{
    static const struct option longopts[] = {
        {"batch", no_argument, NULL, 'b'},
        {"command", required_argument, NULL, 'c'},
        {"interactive", no_argument, NULL, 'i'},
        {"bail", no_argument, NULL, 'e'},
        {"echo", no_argument, NULL, 'x'},
        {"jobs", required_argument, NULL, 'j'},
        {"shard", required_argument, NULL, OPT_SHARD},
        {"lanes", required_argument, NULL, OPT_LANES},
        {"init", required_argument, NULL, OPT_INIT},
        {"no-init", no_argument, NULL, OPT_NOINIT},
        {"allow-shell", no_argument, NULL, OPT_ALLOW_SHELL},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, 'V'},
        {NULL, 0, NULL, 0}
    };
    int c;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "-:bc:iexj:hV", longopts, NULL)) != -1) {
        switch (c) {
        case 1: o->cmds[o->ncmds] = optarg; o->kinds[o->ncmds++] = 'f'; break;
        case 'b': o->batch = 1; break;
        case 'c': o->cmds[o->ncmds] = optarg; o->kinds[o->ncmds++] = 'c'; break;
        case ':': bad_option(argv[optind - 1], longopts, 1); break;
        case '?': bad_option(argv[optind - 1], longopts, 0); break;
        case 'i': o->force_interactive = 1; break;
        case 'e': o->bail = 1; break;
        case 'x': o->echo = 1; break;
        case 'j': o->jobs = int_option("jobs", optarg, 1, 1024); break;
        case OPT_LANES: o->lanes = int_option("lanes", optarg, 0, SWEEP_LANES_MAX); break;
        case OPT_SHARD: shard_option(optarg, o); break;
        case OPT_INIT: o->init = optarg; break;
        case OPT_NOINIT: o->noinit = 1; break;
        case OPT_ALLOW_SHELL: o->allow_shell = 1; break;
        case 'h': usage(0); break;
        case 'V': version(); break;
        default: usage(2);
        }
    }
    /* After "--" every word is a SCRIPT. */
    for (; optind < argc; optind++) {
        o->cmds[o->ncmds] = argv[optind];
        o->kinds[o->ncmds++] = 'f';
    }
}

/* The session's run: the init file, then -c and SCRIPT in the order given
 * (as gnuplot runs -e and files; the Nth -c is "-c:N" in messages), then
 * standard input (the prompt when interactive). */
static void
run_session(struct session *s, const struct cli *o, int read_stdin)
{
    int stop = 0;
    if (!o->noinit) {
        char *path = o->init != NULL ? xstrdup(o->init) : init_path();
        if (path != NULL && (o->init != NULL || access(path, R_OK) == 0))
            stop = repl_run_file(s, path) < 0 && (s->quit || s->bail);
        free(path);
    }
    for (int i = 0, nc = 0; !stop && i < o->ncmds; i++) {
        if (o->kinds[i] == 'c')
            stop = repl_run_string(s, o->cmds[i], ++nc) < 0;
        else
            stop = repl_run_file(s, o->cmds[i]) < 0 && (s->quit || s->bail || sd_interrupted);
    }
    if (!stop && read_stdin) {
        if (s->interactive)
            repl_interactive(s);
        else
            repl_run_stream(s, stdin, "<stdin>");
    }
}

int
main(int argc, char **argv)
{
    struct cli o = {0};
    o.lanes = SWEEP_LANES;
    /* -c commands and SCRIPT operands, in the order given. */
    o.cmds = xcalloc((size_t)argc + 1, sizeof *o.cmds);
    o.kinds = xcalloc((size_t)argc + 1, 1);

    gsl_set_error_handler_off();
    /* getopt names the program by argv[0]: `spurdyn`, whatever path ran it. */
    static char progname[] = "spurdyn", mergename[] = "spurdyn merge";
    argv[0] = progname;
    /* `spurdyn merge FILE...` joins sweep shards and exits (sweepui.c). */
    if (argc > 1 && strcmp(argv[1], "merge") == 0) {
        free(o.cmds);
        free(o.kinds);
        argv[1] = mergename;
        return sweepui_merge_main(argc - 1, argv + 1);
    }
    /* The locale decides braille text plots and readline's character set;
     * numbers are always read and written with a '.' (LC_NUMERIC "C"). */
    setlocale(LC_ALL, "");
    setlocale(LC_NUMERIC, "C");
    parse_cli(argc, argv, &o);

    /* Under an MPI launcher every rank runs the same commands (mpiui.h): they
     * must come from files or -c, since standard input reaches rank 0 only. */
#ifdef HAVE_MPI
    if (sdmpi_start() != 0)
        return 2;
    if (sdmpi_size() > 1 && (o.ncmds == 0 || o.force_interactive)) {
        if (sdmpi_rank() == 0)
            fprintf(stderr, "spurdyn: with %d MPI ranks the commands come from script files or "
                    "-c, not from standard input (it reaches rank 0 only)\n", sdmpi_size());
        sdmpi_finish();
        free(o.cmds);
        free(o.kinds);
        return 2;
    }
#endif
    struct session s;
    sess_init(&s);
    s.cmds = cmd_table;
    s.batch = o.batch;
    s.bail = o.bail;
    s.echo = o.echo;
    s.jobs = o.jobs;
    s.lanes = o.lanes;
    s.shard_i = o.shard_i;
    s.shard_n = o.shard_n;
    s.allow_shell = o.allow_shell;
    int stdin_tty = isatty(STDIN_FILENO) && isatty(STDOUT_FILENO);
    int read_stdin = o.ncmds == 0 || o.force_interactive;
    s.interactive = !o.batch && stdin_tty && read_stdin;
    repl_signals();
    run_session(&s, &o, read_stdin);

    /* A file of `output FILE` still open is complete now: renamed into
     * place; unless Ctrl-C ended the script, which leaves it unfinished:
     * the old file stays and the temporary goes, as on SIGTERM. */
    if (sd_interrupted && !s.interactive && s.output != NULL) {
        sess_error(&s, "output: %s not written: interrupted", s.output->path);
        sess_output_abort(&s);
    } else if (cmd_output_end(&s) != 0) {
        s.nerr++;
    }
    int status = s.quit ? s.quit_status : (s.nerr > 0 ? 1 : 0);
    /* `quit 0` is the status asked for, whatever failed before it (as
     * `quit 5` is); a failure after it (the output file's rename at the
     * end) still makes the exit 1. */
    if (s.quit && s.quit_status == 0 && !s.interactive
        && (s.quit_given ? s.nerr > s.quit_nerr : s.nerr > 0))
        status = 1;
    sess_free(&s);
    free(o.cmds);
    free(o.kinds);
    if (close_stdout() != 0 && status == 0)
        status = 1;
#ifdef HAVE_MPI
    sdmpi_finish();
#endif
    return status;
}
