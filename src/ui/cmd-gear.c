/* cmd-gear.c - gear load|save: `name = value` gear files. */
#include <config.h>
#include <ctype.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "cmd.h"
#include "session.h"
#include "util.h"

/* From Makefile.am: the installed data, the source tree's data, and the
 * program as built in the build tree. */
#ifndef SD_DATADIR
#define SD_DATADIR "/usr/local/share/spurdyn"
#endif
#ifndef SD_SRCDATADIR
#define SD_SRCDATADIR ""
#endif
#ifndef SD_BUILDBIN
#define SD_BUILDBIN ""
#endif

static char *
trim(char *c)
{
    while (isspace((unsigned char)*c))
        c++;
    char *e = c + strlen(c);
    while (e > c && isspace((unsigned char)e[-1]))
        *--e = '\0';
    return c;
}

/* Is this process the program of the build tree rather than an installed
 * copy?  1 yes, 0 no, -1 cannot tell (no /proc/self/exe).  readlink, not
 * stat, of /proc/self/exe: valgrind answers it with the program it runs. */
static int
in_build_tree(void)
{
    char self[4096];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0)
        return -1;
    self[n] = '\0';
    struct stat a, b;
    if (stat(self, &a) != 0)
        return -1;
    return SD_BUILDBIN[0] != '\0' && stat(SD_BUILDBIN, &b) == 0 && a.st_dev == b.st_dev
           && a.st_ino == b.st_ino;
}

/* The data directories in search order: $SPURDYN_DATA; then the build
 * tree's program reads the source tree's data before the installed data
 * (tests and `make reproduce` read the files beside the code), an installed
 * program its installed data only; when it cannot tell, the installed data
 * comes first and the source tree's last.  Returns the count (<= 3). */
static int
data_dirs(const char *dirs[3])
{
    int n = 0, built = in_build_tree();
    const char *env = getenv("SPURDYN_DATA");
    if (env != NULL && env[0] != '\0')
        dirs[n++] = env;
    if (built == 1 && SD_SRCDATADIR[0] != '\0')
        dirs[n++] = SD_SRCDATADIR;
    dirs[n++] = SD_DATADIR;
    if (built < 0 && SD_SRCDATADIR[0] != '\0')
        dirs[n++] = SD_SRCDATADIR;
    return n;
}

/* A bare name also looks for DIR/gears/NAME in the data directories, with
 * ".gear" added when missing.  When none is readable it returns the name
 * itself and *where lists the directories looked in (the caller frees it). */
static char *
find_gear(const char *name, char **where)
{
    *where = NULL;
    if (access(name, R_OK) == 0 || strchr(name, '/') != NULL)
        return xstrdup(name);
    const char *dirs[3];
    int nd = data_dirs(dirs);
    const char *ext = strstr(name, ".gear") ? "" : ".gear";
    for (int i = 0; i < nd; i++) {
        char *p = xasprintf("%s/gears/%s%s", dirs[i], name, ext);
        if (access(p, R_OK) == 0)
            return p;
        free(p);
    }
    char *w = xasprintf("also looked for %s%s in", name, ext);
    for (int i = 0; i < nd; i++) {
        char *t = xasprintf("%s%s %s/gears", w, i > 0 ? "," : "", dirs[i]);
        free(w);
        w = t;
    }
    *where = w;
    return xstrdup(name);
}

static enum cmd_retval
gear_load(struct session *s, const char *arg)
{
    char *where;
    char *path = find_gear(arg, &where);
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        sess_error(s, "gear load: cannot open %s: %s%s%s%s", path, strerror(errno),
                   where != NULL ? " (" : "", where != NULL ? where : "",
                   where != NULL ? ")" : "");
        free(path);
        free(where);
        return CMD_ERROR;
    }
    free(where);
    sd_params p = s->params;
    sd_err err;
    char *line = NULL;
    size_t cap = 0;
    int lineno = 0, bad = 0, nset = 0;
    long n;
    while (!bad && (n = sd_getline(f, &line, &cap, SD_LINE_MAX)) != SD_LINE_EOF) {
        if (n < 0) {
            if (n == SD_LINE_ERROR)
                sess_error(s, "%s:%d: cannot read: %s", path, lineno + 1, strerror(errno));
            else if (n == SD_LINE_LONG)
                sess_error(s, "%s:%d: line longer than %zu bytes", path, lineno + 1,
                           SD_LINE_MAX);
            else
                sess_error(s, "%s:%d: out of memory", path, lineno + 1);
            bad = 1;
            break;
        }
        size_t len = (size_t)n;
        if (lineno == 0) {
            size_t b = sd_bom_len(line, len);
            memmove(line, line + b, len - b + 1);
            len -= b;
        }
        lineno++;
        while (len > 0 && line[len - 1] == '\r')
            line[--len] = '\0';
        if (sd_line_check(line, len, &err) != SD_OK) {
            sess_error(s, "%s:%d: %s", path, lineno, err.msg);
            bad = 1;
            break;
        }
        char *hash = strchr(line, '#');
        if (hash != NULL)
            *hash = '\0';
        char *c = trim(line);
        if (*c == '\0')
            continue;
        char *eq = strchr(c, '=');
        if (eq == NULL) {
            sess_error(s, "%s:%d: expected 'name = value', got '%s'", path, lineno, c);
            bad = 1;
            break;
        }
        *eq = '\0';
        char *name = trim(c), *value = trim(eq + 1);
        const param_desc *d = params_lookup(name, &err);
        if (d == NULL || strcmp(d->name, name) != 0) {
            sess_error(s, "%s:%d: %s", path, lineno,
                       d == NULL ? err.msg : "gear files need full parameter names");
            bad = 1;
            break;
        }
        if (strcmp(d->group, "gear") != 0) {
            sess_error(s, "%s:%d: %s is %s %s parameter: a gear file holds only the gear "
                       "group (`show gear`); `source` runs command files", path, lineno,
                       d->name, strchr("aeiou", d->group[0]) != NULL ? "an" : "a", d->group);
            bad = 1;
            break;
        }
        param_value v;
        if (params_parse(d, value, &v, &err) != SD_OK) {
            sess_error(s, "%s:%d: %s", path, lineno, err.msg);
            bad = 1;
            break;
        }
        params_store(&p, d, &v);
        nset++;
    }
    free(line);
    fclose(f);
    if (!bad && nset == 0) {
        sess_error(s, "%s: no 'name = value' line: not a gear file", path);
        bad = 1;
    }
    sd_params before = s->params;
    if (!bad && sess_commit_params(s, &p, &err) != SD_OK) {
        sess_error(s, "%s: gear pair refused: %s", path, err.msg);
        bad = 1;
    }
    if (bad) {
        sess_error(s, "gear load: %s not loaded; nothing changed", path);
    } else {
        /* `save` replays the values, not the file (which may change or go):
         * the file's name as a comment, then what it changed. */
        char *note = xasprintf("# gear load %s", path);
        sess_replay_line(s, note);
        free(note);
        sess_replay_params(s, &before);
    }
    free(path);
    return bad ? CMD_ERROR : CMD_OK;
}

static enum cmd_retval
gear_save(struct session *s, const char *path)
{
    afile a;
    char msg[300];
    if (afile_open(&a, path, msg, sizeof msg) != 0) {
        sess_error(s, "gear save: %s", msg);
        return CMD_ERROR;
    }
    fprintf(a.f, "# spurdyn %s gear file: name = value [unit], '#' comments\n",
            PACKAGE_VERSION);
    for (size_t i = 0; i < params_count; i++) {
        const param_desc *d = &params_table[i];
        if (strcmp(d->group, "gear") != 0)
            continue;
        char val[48];
        params_format(&s->params, d, val, sizeof val);
        int is_word = d->words != NULL && (val[0] < '0' || val[0] > '9') && val[0] != '-';
        const char *unit = (d->dim != SD_DIM_NONE && !is_word) ? d->unit : "";
        fprintf(a.f, "%-15s = %s%s%s\t# %s\n", d->name, val, unit[0] ? " " : "", unit,
                d->help);
    }
    if (afile_commit(&a, msg, sizeof msg) != 0) {
        sess_error(s, "gear save: %s", msg);
        return CMD_ERROR;
    }
    return CMD_OK;
}

static enum cmd_retval
cmd_gear_exec(struct session *s, const struct cmd_args *a)
{
    char **argv = a->argv;
    if (strcmp(argv[1], "load") == 0)
        return gear_load(s, argv[2]);
    return gear_save(s, argv[2]);   /* the parser took only load and save */
}

static const struct cmd_sub gear_subs[] = {
    /* Not CMD_STATE: gear_load records the values it set for `save`. */
    {"load", "FILE", "apply the name = value lines of FILE (all or nothing)", 1, 1, 0,
     CMPL_FILE, NULL, NULL, NULL},
    {"save", "FILE", "write the gear parameters to FILE", 1, 1, CMD_WRITES, CMPL_FILE, NULL,
     NULL, NULL},
    {NULL, NULL, NULL, 0, 0, 0, 0, NULL, NULL, NULL}
};

const struct cmd_entry cmd_gear_entry = {
    .name = "gear",
    .help = "read or write a gear file (name = value lines)",
    .longhelp =
        "`gear load FILE` applies the `name = value` lines of FILE ('#' starts\n"
        "a comment; values may carry units) and checks the pair; any bad line\n"
        "is reported as FILE:LINE and nothing changes. A bare name such as\n"
        "`reference` is also looked up in the data directory (data/gears).\n"
        "`gear save FILE` writes the gear parameters (written to a temporary\n"
        "file, then renamed, so an old file survives a failed write).",
    .subs = gear_subs,
    .exec = cmd_gear_exec
};
