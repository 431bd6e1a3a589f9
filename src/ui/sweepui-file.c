/* sweepui-file.c - sweep files: load, save and compare for the session,
 * and `spurdyn merge`, which joins shard files (see sweepui.h). */
#include <config.h>
#include "sweepui.h"
#include "sweepui-int.h"

#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "mapui.h"
#include "basinsui.h"
#include "session.h"
#include "util.h"

static sweep *
read_file(const char *path, char *msg, size_t n)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        snprintf(msg, n, "cannot read %s: %s", path, strerror(errno));
        return NULL;
    }
    sweep *sw = xcalloc(1, sizeof *sw);
    sd_err e;
    int rc = sweep_read(f, sw, &e);
    fclose(f);
    if (rc != SD_OK) {
        snprintf(msg, n, "%s: %s", path, e.msg);
        free(sw);
        return NULL;
    }
    return sw;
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
    afile a;
    char msg[400];
    sd_err e;
    if (afile_open(&a, path, msg, sizeof msg) != 0) {
        sess_error(s, "sweep: %s", msg);
        return -1;
    }
    if (sweep_write(a.f, sw, &e) != SD_OK) {
        afile_abort(&a);
        sess_error(s, "sweep: %s: %s", path, e.msg);
        return -1;
    }
    if (afile_commit(&a, msg, sizeof msg) != 0) {
        sess_error(s, "sweep: %s", msg);
        return -1;
    }
    return 0;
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
 * file it is about (core messages start "file K"), else the merged result
 * is written to out (a file, atomically) or to standard output.  0 or 1. */
int
sweepui_merge_finish(int rc, const sd_err *e, char *const *files, size_t n, const char *out,
                     int (*write)(FILE *, const void *, sd_err *), const void *merged)
{
    char msg[512];
    sd_err we;
    if (rc != SD_OK) {
        size_t k = 0;
        fprintf(stderr, "spurdyn merge: refused: %s", e->msg);
        if (sscanf(e->msg, "file %zu", &k) == 1 && k >= 1 && k <= n)
            fprintf(stderr, " (file %zu is %s)", k, files[k - 1]);
        fprintf(stderr, "\n");
        return 1;
    }
    if (out == NULL) {
        if (write(stdout, merged, &we) != SD_OK || fflush(stdout) != 0) {
            fprintf(stderr, "spurdyn merge: standard output: %s\n", we.msg);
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
        fprintf(stderr, "spurdyn merge: %s: %s\n", out, we.msg);
        return 1;
    }
    if (afile_commit(&a, msg, sizeof msg) != 0) {
        fprintf(stderr, "spurdyn merge: %s\n", msg);
        return 1;
    }
    return 0;
}

static int
write_sweep(FILE *f, const void *sw, sd_err *err)
{
    return sweep_write(f, sw, err);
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
    while ((c = getopt_long(argc, argv, "o:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'o': out = optarg; break;
        case 'h': merge_usage(stdout); return 0;
        default:
            fprintf(stderr, "Try 'spurdyn merge --help' for more information.\n");
            return 2;
        }
    }
    int n = argc - optind;
    if (n < 1) {
        fprintf(stderr, "spurdyn merge: no shard files given\n"
                        "Try 'spurdyn merge --help' for more information.\n");
        return 2;
    }
    /* Shards of a map: the map's merge (the same rules). */
    if (mapui_is_map_file(argv[optind]))
        return mapui_merge_files(out, argv + optind, n);
    if (basinsui_is_basins_file(argv[optind]))
        return basinsui_merge_files(out, argv + optind, n);
    sweep **parts = xcalloc((size_t)n, sizeof *parts);
    int status = 0;
    char msg[600];
    for (int k = 0; k < n && status == 0; k++) {
        parts[k] = read_file(argv[optind + k], msg, sizeof msg);
        if (parts[k] == NULL) {
            fprintf(stderr, "spurdyn merge: %s\n", msg);
            status = 1;
        }
    }
    sweep merged;
    sd_err e;
    if (status == 0) {
        int rc = sweep_merge(&merged, (const sweep *const *)parts, (size_t)n, &e);
        status = sweepui_merge_finish(rc, &e, argv + optind, (size_t)n, out, write_sweep,
                                      &merged);
        if (rc == SD_OK)
            sweep_free(&merged);
    }
    for (int k = 0; k < n; k++)
        if (parts[k] != NULL) {
            sweep_free(parts[k]);
            free(parts[k]);
        }
    free(parts);
    return status;
}

