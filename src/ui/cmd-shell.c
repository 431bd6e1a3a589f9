/* cmd-shell.c - the conveniences of a shell (gnuplot, sqlite3): output
 * (sqlite3's .output: the text of the following commands to a file),
 * timer, cd, pwd and system (`!CMD`).  `cd` and the shell escapes run at
 * the prompt, elsewhere only with --allow-shell, so a command file cannot
 * run shell commands or move where files are written unexpectedly. */
#include <config.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>
#include "cmd.h"
#include "mpiui.h"
#include "session.h"
#include "util.h"

/* ===================== output ===================== */

int
cmd_output_end(struct session *s)
{
    if (s->output == NULL)
        return 0;
    char msg[400];
    afile *a = s->output;
    s->output = NULL;
    s->out = s->out_base;
    int rc = afile_commit(a, msg, sizeof msg);
    free(a);
    if (rc != 0)
        sess_error(s, "output: %s", msg);
    return rc;
}

static enum cmd_retval
cmd_output_exec(struct session *s, const struct cmd_args *a)
{
    /* The file before is complete first, whatever comes next. */
    if (cmd_output_end(s) != 0)
        return CMD_ERROR;
    if (a->argc == 1)
        return CMD_OK;
    afile *f = xcalloc(1, sizeof *f);
    char msg[400];
    fflush(s->out);
    if (afile_open(f, a->argv[1], msg, sizeof msg) != 0) {
        free(f);
        sess_error(s, "output: %s", msg);
        return CMD_ERROR;
    }
    s->out_base = s->out;
    s->output = f;
    s->out = f->f;
    return CMD_OK;
}

const struct cmd_entry cmd_output_entry = {
    .name = "output",
    .args = "[FILE|-]",
    .help = "send the text output of the following commands to FILE (none: back)",
    .longhelp =
        "`output FILE` sends what the following commands print (results, not\n"
        "errors, warnings or progress, which stay on standard error) to FILE,\n"
        "like sqlite3's .output; `output` alone (or `output -`) sends it back\n"
        "to standard output. For one command, `CMD > FILE` does the same. A\n"
        "regular file is written to a temporary name beside it and renamed\n"
        "when it is complete: at the next `output`, or when spurdyn ends; a\n"
        "device or FIFO is written in place. It is a command of its own, not\n"
        "a parameter of `set`, so it can never be mistaken for one.",
    .min_args = 0, .max_args = 1,
    .complete = CMPL_FILE,
    .exec = cmd_output_exec
};

/* ===================== timer ===================== */

static const char *const timer_words[] = {"on", "off", NULL};

static enum cmd_retval
cmd_timer_exec(struct session *s, const struct cmd_args *a)
{
    if (a->argc == 1) {
        fprintf(s->out, "timer %s\n", s->timer ? "on" : "off");
        return CMD_OK;
    }
    const char *w = a->argv[1];
    if (strcmp(w, "on") != 0 && strcmp(w, "off") != 0) {
        char near[16], hint[40] = "";
        if (cmd_nearest("on|off", w, near, sizeof near) == 0)
            snprintf(hint, sizeof hint, "; did you mean '%s'?", near);
        sess_error(s, "timer: unknown word '%s'%s (choose on or off)", w, hint);
        return CMD_ERROR;
    }
    s->timer = strcmp(w, "on") == 0;
    return CMD_OK;
}

const struct cmd_entry cmd_timer_entry = {
    .name = "timer",
    .args = "[on|off]",
    .help = "after each command, its real and CPU time on standard error",
    .longhelp =
        "`timer on` prints after each command `time: real R s, cpu C s` on\n"
        "standard error (so it never enters the output or its files), as\n"
        "sqlite3's .timer does; cpu is the time of every thread. `timer off`\n"
        "stops it; `timer` says which.",
    .min_args = 0, .max_args = 1,
    .complete = CMPL_WORDS,
    .words = timer_words,
    .exec = cmd_timer_exec
};

/* ===================== cd, pwd ===================== */

static int
cmd_shell_allowed(struct session *s, const char *what)
{
    if (s->interactive || s->allow_shell)
        return 1;
    sess_error(s, "%s: refused outside the interactive prompt (start spurdyn with "
                  "--allow-shell to allow it in scripts, -c and piped input)", what);
    return 0;
}

static enum cmd_retval
cmd_cd_exec(struct session *s, const struct cmd_args *a)
{
    if (!cmd_shell_allowed(s, "cd"))
        return CMD_ERROR;
    const char *dir = a->argc > 1 ? a->argv[1] : getenv("HOME");
    if (dir == NULL || dir[0] == '\0') {
        sess_error(s, "cd: no directory given and HOME is not set");
        return CMD_ERROR;
    }
    if (chdir(dir) != 0) {
        sess_error(s, "cd: %s: %s", dir, strerror(errno));
        return CMD_ERROR;
    }
    return CMD_OK;
}

const struct cmd_entry cmd_cd_entry = {
    .name = "cd",
    .args = "[DIR]",
    .help = "change the working directory (default: $HOME)",
    .longhelp =
        "Changes the directory that relative file names are read from and\n"
        "written to. At the prompt only, unless spurdyn was started with\n"
        "--allow-shell: a command file does not move where files go.",
    .min_args = 0, .max_args = 1,
    .complete = CMPL_FILE,
    .exec = cmd_cd_exec
};

static enum cmd_retval
cmd_pwd_exec(struct session *s, const struct cmd_args *a)
{
    (void)a;
    char *dir = getcwd(NULL, 0);
    if (dir == NULL) {
        sess_error(s, "pwd: %s", strerror(errno));
        return CMD_ERROR;
    }
    fprintf(s->out, "%s\n", dir);
    free(dir);
    return CMD_OK;
}

const struct cmd_entry cmd_pwd_entry = {
    .name = "pwd",
    .args = "",
    .help = "print the working directory",
    .longhelp = "Prints the directory that relative file names are taken from.",
    .min_args = 0, .max_args = 0,
    .exec = cmd_pwd_exec
};

/* ===================== system, !CMD ===================== */

/* Run command on this process, its output to out; 0, or -1 with why in msg. */
static int
run_shell(FILE *out, const char *command, char *msg, size_t n)
{
    int status;
    if (out == stdout) {
        /* Its own terminal: an editor or a pager works. */
        status = system(command);
    } else {
        /* The output goes where the text output goes (output FILE, > FILE). */
        FILE *p = popen(command, "r");
        if (p == NULL) {
            snprintf(msg, n, "system: cannot run '%s': %s", command, strerror(errno));
            return -1;
        }
        char buf[4096];
        size_t got;
        while ((got = fread(buf, 1, sizeof buf, p)) > 0)
            fwrite(buf, 1, got, out);   /* a failed write fails the file's commit */
        status = pclose(p);
    }
    if (status == -1)
        snprintf(msg, n, "system: cannot run '%s': %s", command, strerror(errno));
    else if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
        snprintf(msg, n, "system: '%s' exited with status %d", command, WEXITSTATUS(status));
    else if (WIFSIGNALED(status))
        snprintf(msg, n, "system: '%s' was killed by signal %d", command, WTERMSIG(status));
    else
        return 0;
    return -1;
}

enum cmd_retval
cmd_system(struct session *s, const char *command)
{
    if (!cmd_shell_allowed(s, "system"))
        return CMD_ERROR;
    command += strspn(command, " \t");
    if (command[0] == '\0') {
        sess_error(s, "system: no shell command given (usage: system CMD or !CMD)");
        return CMD_ERROR;
    }
    fflush(s->out);
    fflush(stdout);
    /* Under MPI the command runs once, on rank 0, and every rank goes on
     * with its outcome (mpiui.h). */
    char msg[600] = "";
    int rc = sdmpi_quiet() ? 0 : run_shell(s->out, command, msg, sizeof msg);
    if (sdmpi_agree(rc, msg, sizeof msg) != 0) {
        sess_error(s, "%s", msg);
        return CMD_ERROR;
    }
    return CMD_OK;
}

static enum cmd_retval
cmd_system_exec(struct session *s, const struct cmd_args *a)
{
    size_t len = 1;
    for (int i = 1; i < a->argc; i++)
        len += strlen(a->argv[i]) + 1;
    char *line = xmalloc(len);
    line[0] = '\0';
    for (int i = 1; i < a->argc; i++) {
        if (i > 1)
            strcat(line, " ");
        strcat(line, a->argv[i]);
    }
    enum cmd_retval rc = cmd_system(s, line);
    free(line);
    return rc;
}

const struct cmd_entry cmd_system_entry = {
    .name = "system",
    .args = "CMD...",
    .help = "run a shell command (also `!CMD`); at the prompt, or with --allow-shell",
    .longhelp =
        "Runs CMD with /bin/sh, as gnuplot's `!` and `system` and sqlite3's\n"
        ".system do; a command starting with '!' (at the start of a line or\n"
        "after ';') runs the rest of the line as it is, ';' and '#' included.\n"
        "Its output goes where the text output\n"
        "goes (see `output`); a non-zero exit status is an error. At the\n"
        "prompt only, unless spurdyn was started with --allow-shell: a command\n"
        "file cannot run shell commands unexpectedly.",
    .min_args = 1, .max_args = -1,
    .flags = CMD_FREE_WORDS,
    .complete = CMPL_FILE,
    .exec = cmd_system_exec
};
