/* cmd-gear.c - gear load|save: `name = value` gear files. */
#include <config.h>
#include <ctype.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "cmd.h"
#include "session.h"
#include "util.h"

#ifndef SD_DATADIR
#define SD_DATADIR "/usr/local/share/spurdyn"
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

/* A bare name also looks in $SPURDYN_DATA/gears, the source tree's data
 * and the installed data directory, with ".gear" added when missing. */
static char *
find_gear(const char *name)
{
    if (access(name, R_OK) == 0 || strchr(name, '/') != NULL)
        return xstrdup(name);
    const char *dirs[3] = {getenv("SPURDYN_DATA"), SD_SRCDATADIR, SD_DATADIR};
    const char *ext = strstr(name, ".gear") ? "" : ".gear";
    for (int i = 0; i < 3; i++) {
        if (dirs[i] == NULL || dirs[i][0] == '\0')
            continue;
        char *p = xasprintf("%s/gears/%s%s", dirs[i], name, ext);
        if (access(p, R_OK) == 0)
            return p;
        free(p);
    }
    return xstrdup(name);
}

static enum cmd_retval
gear_load(struct session *s, const char *arg)
{
    char *path = find_gear(arg);
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        sess_error(s, "gear load: cannot open %s: %s", path, strerror(errno));
        free(path);
        return CMD_ERROR;
    }
    sd_params p = s->params;
    sd_err err;
    char *line = NULL;
    size_t cap = 0;
    int lineno = 0, bad = 0;
    while (!bad && getline(&line, &cap, f) >= 0) {
        lineno++;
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
        param_value v;
        if (params_parse(d, value, &v, &err) != SD_OK) {
            sess_error(s, "%s:%d: %s", path, lineno, err.msg);
            bad = 1;
            break;
        }
        params_store(&p, d, &v);
    }
    free(line);
    fclose(f);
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
     CMPL_FILE, NULL, NULL},
    {"save", "FILE", "write the gear parameters to FILE", 1, 1, CMD_WRITES, CMPL_FILE, NULL,
     NULL},
    {NULL, NULL, NULL, 0, 0, 0, 0, NULL, NULL}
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
