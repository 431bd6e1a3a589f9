/* sweepui-file.c - the files of sweeps, maps and basins grids read,
 * written and merged alike (sweepui-int.h); sweep files' load, save and
 * compare, the same for the session's map or grid, and `spurdyn merge`,
 * which joins shard files (see sweepui.h). */
#include <config.h>
#include <sys/stat.h>
#include "sweepui.h"
#include "sweepui-int.h"

#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "session.h"
#include "util.h"

/* ===================== Files of every kind ===================== */

void *
sweepui_read_kind(const sd_study_kind *k, const char *path, char *msg, size_t n)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        snprintf(msg, n, "cannot read %s: %s", path, strerror(errno));
        return NULL;
    }
    /* A directory opens for reading on Linux and fails at the first read:
     * say so, not "line 1: read error". */
    struct stat st;
    if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
        fclose(f);
        snprintf(msg, n, "cannot read %s: %s", path, strerror(EISDIR));
        return NULL;
    }
    void *obj = xcalloc(1, k->size);
    sd_err e;
    int rc = k->read(f, obj, &e);
    fclose(f);
    if (rc != SD_OK) {
        snprintf(msg, n, "%s: %s", path, e.msg);
        free(obj);
        return NULL;
    }
    return obj;
}

void
sweepui_free_kind(const sd_study_kind *k, void *obj)
{
    if (obj == NULL)
        return;
    k->free(obj);
    free(obj);
}

int
sweepui_out_check(struct session *s, const char *who, const char *out)
{
    char msg[400];
    if (out == NULL || out_probe(out, msg, sizeof msg) == 0)
        return 0;
    sess_error(s, "%s: --out: %s; nothing run", who, msg);
    return -1;
}

int
sweepui_write_kind(struct session *s, const sd_study_kind *k, const void *obj,
                   const char *path)
{
    afile a;
    char msg[400];
    sd_err e;
    if (afile_open(&a, path, msg, sizeof msg) != 0) {
        sess_error(s, "%s: %s", k->name, msg);
        return -1;
    }
    if (k->write(a.f, obj, &e) != SD_OK) {
        afile_abort(&a);
        sess_error(s, "%s: cannot write %s: %s", k->name, path, e.msg);
        return -1;
    }
    if (afile_commit(&a, msg, sizeof msg) != 0) {
        sess_error(s, "%s: %s", k->name, msg);
        return -1;
    }
    return 0;
}

/* 1 when path starts with the magic of k. */
static int
is_kind_file(const sd_study_kind *k, const char *path)
{
    FILE *f = fopen(path, "r");
    char head[32] = "";
    size_t len = strlen(k->magic);
    if (f == NULL)
        return 0;
    size_t got = fread(head, 1, len, f);
    fclose(f);
    return got == len && memcmp(head, k->magic, len) == 0;
}

/* ===================== A session's current map or grid ===================== */

int
sweepui_no_result(struct session *s, const struct sweepui_result *r, const char *what)
{
    if (r->current(s) != NULL)
        return 0;
    sess_error(s, "%s: %s", what, r->none);
    return -1;
}

/* The cells present in obj, and of how many. */
static long
result_count(const struct sweepui_result *r, const void *obj, long *total)
{
    const map *mp = r->kind->cells(obj);
    if (total != NULL)
        *total = (long)mp->spec.row.n * mp->nrows;
    return map_count(mp, SWEEP_PT_OK) + map_count(mp, SWEEP_PT_FAILED);
}

int
sweepui_load_result(struct session *s, const struct sweepui_result *r, const char *path)
{
    if (sweepui_ready(s) != 0)
        return -1;
    char msg[600];
    void *obj = sweepui_read_kind(r->kind, path, msg, sizeof msg);
    if (obj == NULL) {
        sess_error(s, "%s load: %s", r->kind->name, msg);
        return -1;
    }
    sd_err e;
    if (map_cache_put_all(s->sweeps.cache, r->kind->cells(obj), &e) != SD_OK) {
        sweepui_free_kind(r->kind, obj);
        sess_error(s, "%s load: %s", r->kind->name, e.msg);
        return -1;
    }
    long total, have = result_count(r, obj, &total);
    fprintf(s->out, "loaded %s: %ld of %ld cells%s\n", path, have, total,
            r->kind->cells(obj)->shard_n > 0 ? " (a shard)" : "");
    r->keep(s, obj);
    return 0;
}

int
sweepui_save_result(struct session *s, const struct sweepui_result *r, const char *path)
{
    char what[64];
    snprintf(what, sizeof what, "%s save", r->kind->name);
    if (sweepui_no_result(s, r, what) != 0)
        return -1;
    return sweepui_write_kind(s, r->kind, r->current(s), path);
}

int
sweepui_compare_result(struct session *s, const struct sweepui_result *r, const char *path)
{
    const char *name = r->kind->name, *noun = r->noun;
    char what[64];
    snprintf(what, sizeof what, "%s compare", name);
    if (sweepui_no_result(s, r, what) != 0)
        return -1;
    char msg[600];
    void *other = sweepui_read_kind(r->kind, path, msg, sizeof msg);
    if (other == NULL) {
        sess_error(s, "%s compare: %s", name, msg);
        return -1;
    }
    const void *cur = r->current(s);
    int nd, rc = 0;
    if (r->kind->equal(cur, other, &nd)) {
        fprintf(s->out, "%s compare: %s is identical to the current %s, bit for bit (%ld "
                "cells)\n", name, path, noun, result_count(r, other, NULL));
    } else if (nd < 0) {
        char a[800], b[800];
        r->kind->describe(cur, a, sizeof a);
        r->kind->describe(other, b, sizeof b);
        sess_error(s, "%s compare: %s is another %s: %s%s (the current one: %s)", name, path,
                   noun, b, strcmp(a, b) == 0 ? ", with other parameters" : "", a);
        rc = -1;
    } else {
        sess_error(s, "%s compare: %s differs from the current %s at %d cell%s", name, path,
                   noun, nd, nd == 1 ? "" : "s");
        rc = -1;
    }
    sweepui_free_kind(r->kind, other);
    return rc;
}

int
sweepui_run_status(struct session *s, const struct sweepui_result *r, int rc,
                   const sd_err *e, long have, long total, long computed)
{
    if (rc == SD_EINTR) {
        sess_error(s, "%s: interrupted: kept %ld of %ld cells, %ld of them computed now "
                   "(cached: the same %s again computes only the rest)", r->kind->name, have,
                   total, computed, r->noun);
        return -1;
    }
    if (rc != SD_OK) {
        sess_error(s, "%s: %s", r->kind->name, e->msg);
        return -1;
    }
    return 0;
}

int
sweepui_write_run(struct session *s, const sd_study_kind *k, const void *obj,
                  const char *out, char *name, long have, long total)
{
    int w = 0;
    if (s->shard_n > 0) {
        const char *to = out != NULL ? out : name;
        w = sweepui_write_kind(s, k, obj, to);
        if (w == 0)
            fprintf(s->out, "shard %d/%d: %ld of %ld cells, written to %s\n", s->shard_i,
                    s->shard_n, have, total, to);
    } else if (out != NULL) {
        w = sweepui_write_kind(s, k, obj, out);
    }
    free(name);
    return w;
}

/* ===================== Sweep files ===================== */

static sweep *
read_file(const char *path, char *msg, size_t n)
{
    return sweepui_read_kind(&sd_study_sweep, path, msg, n);
}

int
sweepui_load(struct session *s, const char *path)
{
    if (sweepui_ready(s) != 0)
        return -1;
    char msg[400];
    sweep *sw = read_file(path, msg, sizeof msg);
    if (sw == NULL) {
        sess_error(s, "sweep load: %s", msg);
        return -1;
    }
    sd_err e;
    if (sweep_cache_put_all(s->sweeps.cache, sw, &e) != SD_OK) {
        sweep_free(sw);
        free(sw);
        sess_error(s, "sweep load: %s", e.msg);
        return -1;
    }
    sweepui_set_current(s, sw, sw->grid.h / 32.0);
    sweepui_keep_tables(s, sw);
    int have = 0;
    for (int d = 0; d < sw->ndir; d++)
        have += sweep_count(sw, d, SWEEP_PT_OK) + sweep_count(sw, d, SWEEP_PT_FAILED);
    fprintf(s->out, "loaded %s: %d of %d points%s\n", path, have, sw->spec.n * sw->ndir,
            sw->shard_n > 0 ? " (a shard)" : "");
    sweepui_print_summary(s, sw);
    return 0;
}

int
sweepui_save(struct session *s, const char *path)
{
    if (s->sweeps.cur == NULL) {
        sess_error(s, "sweep save: no sweep yet: run `sweep PARAM FROM TO N` first");
        return -1;
    }
    return sweepui_write_file(s, s->sweeps.cur, path);
}

int
sweepui_compare(struct session *s, const char *path)
{
    if (s->sweeps.cur == NULL) {
        sess_error(s, "sweep compare: no sweep yet: run or load one first");
        return -1;
    }
    char msg[400];
    sweep *other = read_file(path, msg, sizeof msg);
    if (other == NULL) {
        sess_error(s, "sweep compare: %s", msg);
        return -1;
    }
    int nd, nm, rc = 0;
    if (other->key != s->sweeps.cur->key) {
        char a[400], b[400];
        sweep_describe(s->sweeps.cur, a, sizeof a);
        sweep_describe(other, b, sizeof b);
        sess_error(s, "sweep compare: %s is another sweep: %s%s (the current one: %s)", path, b,
                   strcmp(a, b) == 0 ? ", with other parameters" : "", a);
        rc = -1;
    } else if (sweep_equal(s->sweeps.cur, other, &nd, &nm)) {
        int have = 0;
        for (int d = 0; d < other->ndir; d++)
            have += sweep_count(other, d, SWEEP_PT_OK) + sweep_count(other, d, SWEEP_PT_FAILED);
        fprintf(s->out, "sweep compare: %s is identical to the current sweep, bit for bit "
                "(%d points)\n", path, have);
    } else {
        sess_error(s, "sweep compare: %s differs from the current sweep at %d point%s (%d in "
                   "the motion type)", path, nd, nd == 1 ? "" : "s", nm);
        rc = -1;
    }
    sweep_free(other);
    free(other);
    return rc;
}


int
sweepui_write_file(struct session *s, const sweep *sw, const char *path)
{
    return sweepui_write_kind(s, &sd_study_sweep, sw, path);
}


/* ===================== spurdyn merge ===================== */

static void
merge_usage(FILE *f)
{
    fprintf(f, "Usage: spurdyn merge [-o FILE] SHARD...\n"
               "Join the shard files of one sweep, map or basins grid (written by `spurdyn\n"
               "--shard I/N`) into one file, which `sweep load FILE` (`map load FILE`,\n"
               "`basins load FILE`) reads.  Shards of different sweeps, maps or grids, a\n"
               "repeated shard or a missing one are refused.\n"
               "\n"
               "  -o, --output=FILE    write the merged sweep to FILE (default: stdout)\n"
               "  -h, --help           display this help and exit\n"
               "\n"
               "Exit status: 0 merged, 1 refused or an I/O error, 2 bad usage.\n");
}

/* The end of `spurdyn merge` for sweeps and maps alike: a refusal names the
 * file it is about (the error's item), else the merged result is written
 * to out (a file, atomically) or to standard output.  0 or 1. */
int
sweepui_merge_finish(int rc, const sd_err *e, char *const *files, size_t n, const char *out,
                     int (*write)(FILE *, const void *, sd_err *), const void *merged)
{
    char msg[512];
    sd_err we;
    if (rc != SD_OK) {
        fprintf(stderr, "spurdyn merge: refused: %s", e->msg);
        if (e->item >= 1 && e->item <= n)
            fprintf(stderr, " (file %zu is %s)", e->item, files[e->item - 1]);
        fprintf(stderr, "\n");
        return 1;
    }
    if (out == NULL) {
        /* The write's own message, or the flush's errno: never a message
         * nothing set. */
        if (write(stdout, merged, &we) != SD_OK) {
            fprintf(stderr, "spurdyn merge: standard output: %s\n", we.msg);
            return 1;
        }
        if (fflush(stdout) != 0) {
            fprintf(stderr, "spurdyn merge: standard output: %s\n", strerror(errno));
            return 1;
        }
        return 0;
    }
    afile a;
    if (afile_open(&a, out, msg, sizeof msg) != 0) {
        fprintf(stderr, "spurdyn merge: %s\n", msg);
        return 1;
    }
    if (write(a.f, merged, &we) != SD_OK) {
        afile_abort(&a);
        fprintf(stderr, "spurdyn merge: cannot write %s: %s\n", out, we.msg);
        return 1;
    }
    if (afile_commit(&a, msg, sizeof msg) != 0) {
        fprintf(stderr, "spurdyn merge: %s\n", msg);
        return 1;
    }
    return 0;
}

int
sweepui_merge_kind(const sd_study_kind *k, const char *out, char *const *files, int n,
                   size_t msg_max)
{
    void **parts = xcalloc((size_t)n, sizeof *parts);
    int status = 0;
    char msg[800];
    for (int q = 0; q < n && status == 0; q++) {
        parts[q] = sweepui_read_kind(k, files[q], msg, msg_max < sizeof msg ? msg_max
                                     : sizeof msg);
        if (parts[q] == NULL) {
            fprintf(stderr, "spurdyn merge: %s\n", msg);
            status = 1;
        }
    }
    if (status == 0) {
        void *merged = xcalloc(1, k->size);
        sd_err e;
        int rc = k->merge(merged, (const void *const *)parts, (size_t)n, &e);
        status = sweepui_merge_finish(rc, &e, files, (size_t)n, out, k->write, merged);
        if (rc == SD_OK)
            k->free(merged);
        free(merged);
    }
    for (int q = 0; q < n; q++)
        sweepui_free_kind(k, parts[q]);
    free(parts);
    return status;
}

int
sweepui_merge_main(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"output", required_argument, NULL, 'o'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}
    };
    const char *out = NULL;
    int c;
    optind = 1;
    opterr = 0;   /* its own words, as the main program's (getopt said "unrecognized") */
    while ((c = getopt_long(argc, argv, ":o:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'o': out = optarg; break;
        case 'h': merge_usage(stdout); return 0;
        case ':':
            fprintf(stderr, "spurdyn merge: option '%s' needs a value (the output file)\n"
                            "Try 'spurdyn merge --help' for more information.\n",
                    argv[optind - 1]);
            return 2;
        default:
            fprintf(stderr, "spurdyn merge: unknown option '%s' (options: -o FILE, "
                            "--output=FILE, -h, --help)\n"
                            "Try 'spurdyn merge --help' for more information.\n",
                    optopt > ' ' && optopt < 127 && strncmp(argv[optind - 1], "--", 2) != 0
                        ? (char[]){'-', (char)optopt, '\0'} : argv[optind - 1]);
            return 2;
        }
    }
    int n = argc - optind;
    if (n < 1) {
        fprintf(stderr, "spurdyn merge: no shard files given\n"
                        "Try 'spurdyn merge --help' for more information.\n");
        return 2;
    }
    /* Shards of a map or a grid: their merge (the same rules); else a
     * sweep's. */
    if (is_kind_file(&sd_study_map, argv[optind]))
        return sweepui_merge_kind(&sd_study_map, out, argv + optind, n, 800);
    if (is_kind_file(&sd_study_basins, argv[optind]))
        return sweepui_merge_kind(&sd_study_basins, out, argv + optind, n, 800);
    return sweepui_merge_kind(&sd_study_sweep, out, argv + optind, n, 600);
}

