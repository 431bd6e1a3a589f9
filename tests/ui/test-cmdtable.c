/*
 * test-cmdtable.c - the command table's declarations are the one truth:
 * every declared option of every command (and of every form) is offered by
 * completion, appears in the usage line and in `help NAME`, and parses with
 * a valid value; an undeclared option, a bad integer and a word outside an
 * option's list are refused with the usage line and change nothing; `save`
 * replays the forms that change the state and never those that write a
 * file.  Links the UI library (src/ui without main.c).  TAP output.
 */
#include <config.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "tap.h"
#include "cmd.h"
#include "commands.h"
#include "dispatch.h"
#include "session.h"
#include "table.h"

/* Output of one command run through the parser and exec, and its
 * stderr (sess_error writes there), each in a temporary file. */
struct capture {
    FILE *out, *err;
    int saved_err;
};

static void
capture_begin(struct session *s, struct capture *c)
{
    c->out = tmpfile();
    c->err = tmpfile();
    fflush(stderr);
    c->saved_err = dup(STDERR_FILENO);
    dup2(fileno(c->err), STDERR_FILENO);
    s->out = c->out;
}

/* The captured stdout and stderr as strings (owned by the caller). */
static void
capture_end(struct session *s, struct capture *c, char **out, char **err)
{
    FILE *f[2] = {c->out, c->err};
    char **dst[2] = {out, err};
    fflush(stderr);
    dup2(c->saved_err, STDERR_FILENO);
    close(c->saved_err);
    s->out = stdout;
    for (int k = 0; k < 2; k++) {
        fflush(f[k]);
        long n = ftell(f[k]);
        rewind(f[k]);
        *dst[k] = calloc((size_t)n + 1, 1);
        if (n > 0 && fread(*dst[k], 1, (size_t)n, f[k]) != (size_t)n)
            (*dst[k])[0] = '\0';
        fclose(f[k]);
    }
}

/* Run line; its stdout and stderr. */
static enum cmd_retval
run(struct session *s, const char *line, char **out, char **err)
{
    struct capture c;
    capture_begin(s, &c);
    enum cmd_retval rc = cmd_execute_line(s, line);
    capture_end(s, &c, out, err);
    return rc;
}

/* Does the candidate list hold word? */
static int
offers(char **list, const char *word)
{
    for (size_t i = 0; list[i] != NULL; i++)
        if (strcmp(list[i], word) == 0)
            return 1;
    return 0;
}

/* The first alternative of a form's name ("x|v" -> "x"), into buf. */
static const char *
first_alt(const char *name, char *buf, size_t n)
{
    size_t len = strcspn(name, "|");
    snprintf(buf, n, "%.*s", (int)len, name);
    return buf;
}

/* A value the option's kind accepts. */
static const char *
good_value(const struct cmd_opt *o, char *buf, size_t n)
{
    switch (o->kind) {
    case OPT_INT: snprintf(buf, n, "%ld", o->lo); break;
    case OPT_WORD: first_alt(o->arg, buf, n); break;
    case OPT_FILE: snprintf(buf, n, "x.png"); break;
    default: snprintf(buf, n, "1"); break;
    }
    return buf;
}

/* Words of "NAME [FORM] ARG..." with the form's least count of arguments
 * (each "1"), then extra words; argv points into store. */
static int
words_of(const struct cmd_entry *e, const struct cmd_sub *f, const char *const *extra,
         char store[][64], char **argv)
{
    int argc = 0, lo = f != NULL ? f->min_args : e->min_args;
    snprintf(store[argc], 64, "%s", e->name);
    argv[argc] = store[argc];
    argc++;
    if (f != NULL && f->name[0] != '\0') {
        first_alt(f->name, store[argc], 64);
        argv[argc] = store[argc];
        argc++;
    }
    for (int i = 0; i < lo; i++) {
        /* sweep PARAM FROM TO N needs a parameter first; others take "1". */
        snprintf(store[argc], 64, "%s", i == 0 && f != NULL && f->complete == CMPL_PARAM_FIRST
                                            ? "omega" : i == 0 && e->complete == CMPL_WORDS
                                            && e->words != NULL ? e->words[0] : "2");
        argv[argc] = store[argc];
        argc++;
    }
    for (int i = 0; extra != NULL && extra[i] != NULL; i++) {
        snprintf(store[argc], 64, "%s", extra[i]);
        argv[argc] = store[argc];
        argc++;
    }
    argv[argc] = NULL;
    return argc;
}

/* Every option of one form (f NULL: the command without forms). */
static void
check_form(struct session *s, const struct cmd_entry *e, const struct cmd_sub *f,
           const char *helptext)
{
    const struct cmd_opt *opts = f != NULL ? f->opts : e->opts;
    char fname[64] = "", usage[1200];
    if (f != NULL && f->name[0] != '\0')
        first_alt(f->name, fname, sizeof fname);
    cmd_usage_text(e, NULL, usage, sizeof usage);
    for (int i = 0; opts != NULL && opts[i].name != NULL; i++) {
        const struct cmd_opt *o = &opts[i];
        char head[200], text[64], val[64];
        int files;
        /* Completion of a real prefix of the option after the command (and
         * the form's name). */
        snprintf(head, sizeof head, "%s %s%s", e->name, fname, fname[0] ? " " : "");
        snprintf(text, sizeof text, "%.*s", (int)strlen(o->name) - 1, o->name);
        char **c = cmd_candidates(cmd_table, head, text, &files);
        ok(offers(c, o->name), "%s%s%s: completion of '%s' offers %s", e->name,
           fname[0] ? " " : "", fname, text, o->name);
        cmd_free_list(c);
        /* The words of a word option complete after it. */
        if (o->kind == OPT_WORD) {
            char h2[300];
            snprintf(h2, sizeof h2, "%s%s ", head, o->name);
            c = cmd_candidates(cmd_table, h2, "", &files);
            int all = 1;
            for (const char *w = o->arg; *w;) {
                size_t n = strcspn(w, "|");
                char one[64];
                snprintf(one, sizeof one, "%.*s", (int)n, w);
                all &= offers(c, one);
                w += n + (w[n] == '|');
            }
            ok(all, "%s %s: the words %s complete", e->name, o->name, o->arg);
            cmd_free_list(c);
        } else if (o->kind == OPT_FILE) {
            char h2[300];
            snprintf(h2, sizeof h2, "%s%s ", head, o->name);
            cmd_free_list(cmd_candidates(cmd_table, h2, "", &files));
            ok(files == 1, "%s %s: file names complete after it", e->name, o->name);
        }
        ok(strstr(usage, o->name) != NULL, "%s: usage names %s", e->name, o->name);
        ok(strstr(helptext, o->name) != NULL && strstr(helptext, o->help) != NULL,
           "%s: help lists %s with its help line", e->name, o->name);
        /* It parses with a valid value. */
        const char *extra[3] = {o->name, o->kind != OPT_FLAG ? good_value(o, val, sizeof val)
                                                           : NULL, NULL};
        char store[16][64], *argv[17];
        int argc = words_of(e, f, extra, store, argv);
        struct cmd_args a;
        int rc = cmd_parse(e, argc, argv, &a, NULL, 0);
        ok(rc == 0 && cmd_flag(&a, o->name), "%s%s%s %s: parsed", e->name, fname[0] ? " " : "",
           fname, o->name);
        if (rc == 0)
            cmd_args_free(&a);
        /* Bad values are refused. */
        if (o->kind == OPT_INT || o->kind == OPT_WORD) {
            char bad[64];
            snprintf(bad, sizeof bad, "%s", o->kind == OPT_INT ? "1e99x" : "no-such-word");
            const char *bx[3] = {o->name, bad, NULL};
            argc = words_of(e, f, bx, store, argv);
            ok(cmd_parse(e, argc, argv, &a, NULL, 0) != 0, "%s %s %s: refused", e->name, o->name,
               bad);
        }
        if (o->kind == OPT_INT && o->lo > -1000000000L) {
            char bad[64];
            snprintf(bad, sizeof bad, "%ld", o->lo - 1);
            const char *bx[3] = {o->name, bad, NULL};
            argc = words_of(e, f, bx, store, argv);
            ok(cmd_parse(e, argc, argv, &a, NULL, 0) != 0, "%s %s %s: below the range, refused",
               e->name, o->name, bad);
        }
    }
    /* An undeclared option is refused, by name, with the options there are
     * (or, when there are none, the usage line): never a bare usage line. */
    if (!(e->flags & CMD_FREE_WORDS)) {
        const char *bx[2] = {"--no-such-option", NULL};
        char store[16][64], *argv[17];
        int argc = words_of(e, f, bx, store, argv);
        struct cmd_args a;
        struct capture cap;
        char *out, *err;
        capture_begin(s, &cap);
        char why[4096];
        int rc = cmd_parse(e, argc, argv, &a, why, sizeof why);
        if (rc != 0)
            sess_error(s, "%s", why);
        capture_end(s, &cap, &out, &err);
        char want[200], title[100];
        /* A named form names itself ("sweep load: ..."), unless it has
         * alternatives ("history x|v|..."). */
        int alts = f != NULL && strchr(f->name, '|') != NULL;
        snprintf(title, sizeof title, "%s%s%s", e->name, fname[0] && !alts ? " " : "",
                 alts ? "" : fname);
        snprintf(want, sizeof want, "%s: unknown option '--no-such-option'", title);
        const char *tail = strstr(err, want) != NULL ? strstr(err, want) + strlen(want) : NULL;
        int has_opts = tail != NULL && strncmp(tail, " (options: ", 11) == 0;
        char bare[200];
        snprintf(bare, sizeof bare, ": it takes no options (usage: %s", e->name);
        int no_opts = tail != NULL && strncmp(tail, bare, strlen(bare)) == 0;
        ok(rc != 0 && (has_opts || no_opts), "%s%s%s --no-such-option: refused, with its options",
           e->name, fname[0] ? " " : "", fname);
        if (rc != 0 && !has_opts && !no_opts)
            printf("# stderr: %s", err);
        free(out);
        free(err);
    }
}

int
main(void)
{
    struct session s;
    char tmpl[] = "/tmp/test-cmdtable-XXXXXX";
    if (mkdtemp(tmpl) == NULL || chdir(tmpl) != 0) {
        printf("1..0 # cannot make a scratch directory\n");
        return 99;
    }
    sess_init(&s);
    s.cmds = cmd_table;
    s.batch = 1;

    /* Every command, every form, every option. */
    for (int i = 0; cmd_table[i] != NULL; i++) {
        const struct cmd_entry *e = cmd_table[i];
        char line[80], *out, *err;
        snprintf(line, sizeof line, "help %s", e->name);
        ok(run(&s, line, &out, &err) == CMD_OK && strncmp(out, "usage: ", 7) == 0,
           "help %s prints the usage", e->name);
        if (e->subs == NULL) {
            check_form(&s, e, NULL, out);
            ok(e->exec != NULL, "%s: has an exec", e->name);
        }
        for (const struct cmd_sub *f = e->subs; f != NULL && f->name != NULL; f++) {
            check_form(&s, e, f, out);
            /* The dispatcher runs the form's exec, else the entry's. */
            ok(f->exec != NULL || e->exec != NULL, "%s %s: a form with an exec to run",
               e->name, f->name[0] ? f->name : f->args);
            if (f->name[0] != '\0') {
                /* A form's name completes after the command. */
                char head[80], one[64];
                int files;
                snprintf(head, sizeof head, "%s ", e->name);
                char **c = cmd_candidates(cmd_table, head, "", &files);
                ok(offers(c, first_alt(f->name, one, sizeof one)), "%s: form %s completes",
                   e->name, one);
                cmd_free_list(c);
                ok(strstr(out, f->help) != NULL, "help %s lists the form %s", e->name, one);
            }
        }
        free(out);
        free(err);
    }

    /* A refused option changes nothing: the parameters stay. */
    char *out, *err;
    sd_params before = s.params;
    ok(run(&s, "stiffness --rows 1", &out, &err) == CMD_ERROR
       && strstr(err, "stiffness: --rows must be an integer in [2, 4000], got '1'") != NULL,
       "stiffness --rows 1: the range named");
    free(out);
    free(err);
    ok(run(&s, "set Fm 0.3 --bogus", &out, &err) == CMD_ERROR
       && memcmp(&before, &s.params, sizeof before) == 0, "set with an undeclared option "
       "changes nothing");
    free(out);
    free(err);
    /* Free words stay words where the command says so. */
    ok(run(&s, "echo --not-an-option", &out, &err) == CMD_OK
       && strcmp(out, "--not-an-option\n") == 0, "echo prints words starting with --");
    free(out);
    free(err);

    /* `save` replays the state-changing forms only: a sweep (without its
     * --out file, the parameter and its options by their full names), gear
     * load (as the values it set, the file named in a comment) and set
     * (canonical NAME=VALUE); not sweep table, sweep save, gear save,
     * export. */
    static const char *const lines[] = {
        "set Fm 0.3",
        "sweep omeg 1 1.2 3 --keep 4 --transient 2 --out a.sweep --start fix",
        "sweep table",
        "sweep save b.sweep",
        "gear save g.gear",
        "set module 4",
        "gear load g.gear",
        "export sweep s.csv",
        NULL
    };
    for (int i = 0; lines[i] != NULL; i++) {
        enum cmd_retval rc = run(&s, lines[i], &out, &err);
        ok(rc == CMD_OK, "%s", lines[i]);
        if (rc != CMD_OK)
            printf("# %s", err);
        free(out);
        free(err);
    }
    static const char *const want[] = {
        "set Fm=0.3", "sweep omega 1 1.2 3 --start fixed --transient 2 --keep 4",
        "set module=4mm", "# gear load g.gear", "set module=5mm", NULL
    };
    int same = s.nreplay == 5;
    for (size_t i = 0; same && want[i] != NULL; i++)
        same = strcmp(s.replay[i], want[i]) == 0;
    ok(same, "save replays exactly: set, the sweep without --out, gear load's values");
    for (size_t i = 0; !same && i < s.nreplay; i++)
        printf("# replay %zu: %s\n", i, s.replay[i]);
    ok(access("a.sweep", F_OK) == 0 && access("b.sweep", F_OK) == 0
       && access("g.gear", F_OK) == 0, "the files were written");

    /* The results `export` completes, accepts and lists are the ones the
     * commands keep: after every computing command each kept table has a
     * declared name, and each declared name exports. */
    static const char *const computing[] = {
        "stiffness", "loadshare", "friction", "impact", "meshforce --plot", "run 50", "orbit 1",
        "continue omega 1.3 --max 3",
        "spectrum x", "sweep omega 1 1.2 3 --transient 2 --keep 4", "sweep transitions",
        /* kv: a speed sweep under mapping operating (solid blanks: 13000 rpm
         * is omega 1.17 on the reference pair). */
        "set inertia solid backlash 80um mapping operating speed 13000 torque 100Nm",
        "sweep speed 12000 13000 2 --transient 2 --keep 4",
        "set mapping dimensionless inertia given backlash unset",
        "map omega 1 1.2 2 Fm 0.1 0.2 2 --transient 2 --keep 4",
        "basins x -1 1 2 v -1 1 2 --transient 2 --keep 4",
        /* A locus needs a located bifurcation: the stand-in's P-1 doubles
         * at omega 0.6891 (continue.sd). */
        "set Fm 0.1 xi 0.15 eps 0.2 mesh_stiffness square omega 0.686", "run 300 --from-rest",
        "orbit 1",
        "continue omega 0.692", "continue2 pd Fm 0.1005 --max 3", NULL
    };
    int all_ok = 1;
    for (int i = 0; computing[i] != NULL; i++) {
        all_ok &= run(&s, computing[i], &out, &err) == CMD_OK;
        free(out);
        free(err);
    }
    ok(all_ok, "every computing command ran");
    int declared = 1;
    for (int i = 0; i < SESS_MAX_TABLES; i++)
        if (s.tables[i] != NULL && cmd_result_entry(cmd_table, s.tables[i]->name) == NULL) {
            printf("# kept table '%s' is in no entry's results\n", s.tables[i]->name);
            declared = 0;
        }
    ok(declared, "every kept table is a declared result");
    int nf;
    char **rc = cmd_candidates(cmd_table, "export ", "", &nf);
    int nres = 0, exported = 1, offered = 1;
    for (int i = 0; cmd_table[i] != NULL; i++)
        for (const char *p = cmd_table[i]->results; p != NULL && *p;) {
            char name[64], line[120];
            size_t len = strcspn(p, " ");
            snprintf(name, sizeof name, "%.*s", (int)len, p);
            p += len + strspn(p + len, " ");
            nres++;
            if (!offers(rc, name)) {
                printf("# export <Tab> does not offer %s\n", name);
                offered = 0;
            }
            snprintf(line, sizeof line, "export %s r.csv", name);
            if (run(&s, line, &out, &err) != CMD_OK || access("r.csv", F_OK) != 0) {
                printf("# %s: %s", line, err);
                exported = 0;
            }
            unlink("r.csv");
            free(out);
            free(err);
        }
    ok(nres >= 16 && offered && !nf, "export <Tab> offers the %d declared results, no files",
       nres);
    cmd_free_list(rc);
    ok(exported, "each declared result exports once computed");
    rc = cmd_candidates(cmd_table, "export ", "meshforce-", &nf);
    ok(offers(rc, "meshforce-events") && offers(rc, "meshforce-peaks") && !offers(rc, "meshforce"),
       "export meshforce-<Tab>: the two names with that prefix");
    cmd_free_list(rc);
    rc = cmd_candidates(cmd_table, "export poincare ", "", &nf);
    /* After the name: file names, and export's declared options. */
    ok(nf == 1 && offers(rc, "--format") && offers(rc, "--all") && rc[0] != NULL
       && rc[1] != NULL && rc[2] == NULL, "export poincare <Tab>: file names and the options");
    cmd_free_list(rc);
    ok(run(&s, "export phaze p.csv", &out, &err) == CMD_ERROR
       && strstr(err, "export: no 'phaze' result; did you mean 'phase'? (choose basins, "
                      "bifurcation, branch, episode, events, ") != NULL
       && strstr(err, " trajectory or transitions)\n") != NULL && access("p.csv", F_OK) != 0,
       "export of an unknown name: the nearest, the names, and nothing written");
    free(out);
    free(err);
    /* plot completes its figure names, and only the names, first. */
    rc = cmd_candidates(cmd_table, "plot ", "p", &nf);
    ok(offers(rc, "phase") && offers(rc, "poincare") && !offers(rc, "history") && !nf,
       "plot p<Tab>: phase and poincare");
    cmd_free_list(rc);

    sess_free(&s);
    static const char *const files[] = {"a.sweep", "b.sweep", "g.gear", "s.csv", NULL};
    for (int i = 0; files[i] != NULL; i++)
        unlink(files[i]);
    if (chdir("/") == 0)
        rmdir(tmpl);
    return tap_done();
}
