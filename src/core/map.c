/* map.c - two-parameter maps: rows of sweeps over one team of threads, their files, merge
 * and comparison (see map.h). */
#include <config.h>
#include "map.h"
#include "sweep-internal.h"

#include <errno.h>
#include <inttypes.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

/* An error of the second parameter's axis (built as a sweep) named so:
 * "Fm (the second parameter): N must be ...". */
static int
axis_error(sd_err *err, int rc, const char *name)
{
    sd_err_prefix(err, "%s (the second parameter)", name);
    return rc;
}

int
map_init(map *mp, const map_spec *spec, const sd_params *base, sd_err *err)
{
    memset(mp, 0, sizeof *mp);
    map_spec s = *spec;
    s.param2[sizeof s.param2 - 1] = '\0';
    s.row.param[sizeof s.row.param - 1] = '\0';
    if (strcmp(s.row.param, s.param2) == 0)
        return sd_err_set(err, SD_EINVAL, "the two parameters must differ (both are %s)",
                          s.param2);
    if (s.row.dirs != SWEEP_UP && s.row.dirs != SWEEP_DOWN)
        return sd_err_set(err, SD_EINVAL, "a map runs its rows in one direction (up "
                          "or down), not both");
    if (s.n2 < 2 || s.row.n < 2 || (long)s.n2 * s.row.n > MAP_MAX_CELLS)
        return sd_err_set(err, SD_EINVAL, "N1 and N2 must be >= 2 with N1 N2 at most "
                          "%d cells, got %d x %d", MAP_MAX_CELLS, s.row.n, s.n2);
    /* A second parameter that is no number is named as such before its
     * range is read (its FROM and TO were never parsed: "got 0 and 0"). */
    const param_desc *d2 = sw_find_param(s.param2, err);
    if (d2 == NULL)
        return axis_error(err, SD_ENOTFOUND, s.param2);
    if (d2->type != SD_PT_INT && d2->type != SD_PT_REAL && d2->type != SD_PT_REALENUM)
        return sd_err_set(err, SD_EINVAL, "%s (the second parameter) is not a number (a map "
                          "needs a scalar parameter)", d2->name);
    if (!(s.from2 < s.to2))
        return sd_err_set(err, SD_EINVAL, "%s (the second parameter): FROM must be "
                          "below TO, got %g and %g", s.param2, s.from2, s.to2);
    /* The P2 grid, validated as a sweep of P2 would be. */
    sweep_spec ax = s.row;
    snprintf(ax.param, sizeof ax.param, "%s", s.param2);
    ax.from = s.from2;
    ax.to = s.to2;
    ax.n = s.n2;
    ax.dirs = SWEEP_UP;
    int rc = sweep_init(&mp->axis, &ax, base, err);
    if (rc != SD_OK)
        return axis_error(err, rc, s.param2);
    mp->pd2 = mp->axis.pd;
    mp->base = *base;
    mp->nrows = s.n2;
    mp->rows = calloc((size_t)s.n2, sizeof *mp->rows);
    if (mp->rows == NULL) {
        map_free(mp);
        return sd_err_set(err, SD_ENOMEM, "out of memory for %d rows", s.n2);
    }
    int p2_tables = (mp->pd2->stages & SWEEP_TABLE_STAGES) != 0;
    for (int j = 0; j < s.n2; j++) {
        sd_params b = *base;
        param_value v = params_number(mp->pd2, sweep_value(&mp->axis, j));
        params_store(&b, mp->pd2, &v);
        if ((rc = sweep_init(&mp->rows[j], &s.row, &b, err)) != SD_OK) {
            mp->nrows = j;
            map_free(mp);
            return rc;
        }
        /* A P2 that feeds the tables: each row builds its own. */
        mp->rows[j].own_tables |= p2_tables;
    }
    mp->pd1 = mp->rows[0].pd;
    s.row = mp->rows[0].spec;     /* chunk resolved */
    mp->spec = s;
    uint64_t h = sw_hash_i(SD_HASH_INIT, MAP_FORMAT);
    h = sd_hash_bytes(h, mp->pd2->name, strlen(mp->pd2->name));
    h = sw_hash_d(h, mp->axis.grid.h);
    h = sw_hash_d(h, mp->axis.grid.off);
    h = sw_hash_i(h, mp->axis.grid.k0);
    h = sw_hash_i(h, s.n2);
    for (int j = 0; j < s.n2; j++)
        h = sd_hash_bytes(h, &mp->rows[j].key, sizeof mp->rows[j].key);
    mp->key = h;
    return SD_OK;
}

void
map_free(map *mp)
{
    if (mp == NULL)
        return;
    if (mp->rows != NULL)
        for (int j = 0; j < mp->nrows; j++)
            sweep_free(&mp->rows[j]);
    free(mp->rows);
    mp->rows = NULL;
    sweep_free(&mp->axis);
}

double
map_value1(const map *mp, int i)
{
    return sweep_value(&mp->rows[0], i);
}

double
map_value2(const map *mp, int j)
{
    return sweep_value(&mp->axis, j);
}

const sweep_point *
map_cell(const map *mp, int i, int j)
{
    return &mp->rows[j].pts[0][i];
}

int
map_ntasks(const map *mp)
{
    return mp->nrows * sweep_ntasks(&mp->rows[0]);
}

int
map_task_of(const map *mp, int i, int j)
{
    return j * sweep_ntasks(&mp->rows[0]) + sweep_task_of(&mp->rows[j], 0, i);
}

long
map_count(const map *mp, int status)
{
    long c = 0;
    for (int j = 0; j < mp->nrows; j++)
        c += sweep_count(&mp->rows[j], 0, status);
    return c;
}

void
map_describe(const map *mp, char *buf, size_t n)
{
    char a[40], b[40], row[400];
    param_value v = params_number(mp->pd2, map_value2(mp, 0));
    params_format_value(mp->pd2, &v, a, sizeof a);
    v.x = map_value2(mp, mp->nrows - 1);
    params_format_value(mp->pd2, &v, b, sizeof b);
    /* The row's description from its second field on: "omega 0.8..1.6, 9 points
     * (step 0.1), up, ..." becomes "omega 0.8..1.6 (9) x Fm 0.05..0.15 (5), up, ...". */
    sweep_describe(&mp->rows[0], row, sizeof row);
    const char *comma = strchr(row, ',');
    const char *rest = comma != NULL ? strchr(comma + 1, ',') : NULL;
    size_t head = comma != NULL ? (size_t)(comma - row) : strlen(row);
    const char *u = mp->pd2->unit;
    int unit = mp->pd2->dim != SD_DIM_NONE && u[0];
    snprintf(buf, n, "%.*s (%d) x %s %s..%s%s%s (%d)%s", (int)head, row, mp->spec.row.n,
             mp->pd2->name, a, b, unit ? " " : "", unit ? u : "", mp->nrows,
             rest != NULL ? rest : "");
}

int
map_run(map *mp, const sweep_env *env, sd_err *err)
{
    sweep **rows = malloc((size_t)mp->nrows * sizeof *rows);
    if (rows == NULL)
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    for (int j = 0; j < mp->nrows; j++)
        rows[j] = &mp->rows[j];
    int rc = sw_run_rows(rows, mp->nrows, env, err);
    free(rows);
    mp->computed = mp->reused = mp->lyap_added = mp->missing = 0;
    mp->steps = 0;
    for (int j = 0; j < mp->nrows; j++) {
        const sweep *sw = &mp->rows[j];
        mp->computed += sw->computed;
        mp->reused += sw->reused;
        mp->lyap_added += sw->lyap_added;
        mp->missing += sw->missing;
        mp->steps += sw->steps;
    }
    mp->threads = mp->rows[0].threads;
    if (rc == SD_OK || rc == SD_EINTR || rc == SD_ENOMEM) {
        mp->shard_i = env->shard_n > 0 ? env->shard_i : 0;
        mp->shard_n = env->shard_n > 0 ? env->shard_n : 0;
    }
    return rc;
}

int
map_cache_put_all(sweep_cache *c, const map *mp, sd_err *err)
{
    for (int j = 0; j < mp->nrows; j++)
        if (sweep_cache_put_all(c, &mp->rows[j], err) != SD_OK)
            return SD_ENOMEM;
    return SD_OK;
}

/* ===================== Files ===================== */

int
map_write(FILE *f, const map *mp, sd_err *err)
{
    return sw_map_write_keyed(f, mp, NULL, NULL, err);
}

int
sw_map_write_keyed(FILE *f, const map *mp, sw_key_fn key, const void *ctx, sd_err *err)
{
    char desc[600];
    map_describe(mp, desc, sizeof desc);
    if (fprintf(f, "spurdyn-map %d\n# %s\nkey %016" PRIx64 "\nparam2 %s\nrange2 %.17g %.17g %d\n"
                "shard %d %d\nrows %d\n", MAP_FORMAT, desc, mp->key, mp->pd2->name,
                mp->spec.from2, mp->spec.to2, mp->nrows, mp->shard_i, mp->shard_n,
                mp->nrows) < 0)
        return sd_err_set(err, SD_EIO, "%s", strerror(errno));   /* the caller names the file */
    for (int j = 0; j < mp->nrows; j++) {
        int rc = sw_write_keyed(f, &mp->rows[j], key, ctx, err);
        if (rc != SD_OK)
            return rc;
    }
    if (fprintf(f, "end-map\n") < 0 || ferror(f))
        return sd_err_set(err, SD_EIO, "%s", strerror(errno));   /* the caller names the file */
    return SD_OK;
}

/* The next header line that is neither empty nor a comment into *line;
 * -1 at the end of the file or on a bad line (err set). */
static int
header_line(FILE *f, char **line, size_t *cap, long *no, sd_err *err)
{
    for (;;) {
        long k = sd_getline(f, line, cap, SD_LINE_MAX);
        if (k < 0) {
            sd_err_set(err, k == SD_LINE_ERROR ? SD_EIO : SD_EINVAL, "line %ld: %s", *no + 1,
                       k == SD_LINE_EOF ? "unexpected end of file in the map header"
                       : k == SD_LINE_LONG ? "line too long" : k == SD_LINE_NOMEM
                       ? "out of memory" : "read error");
            return -1;
        }
        ++*no;
        while (k > 0 && (*line)[k - 1] == '\r')
            (*line)[--k] = '\0';
        sd_err e;
        if (sd_line_check(*line, (size_t)k, &e) != SD_OK) {
            sd_err_set(err, SD_EINVAL, "line %ld: %s", *no, e.msg);
            return -1;
        }
        if ((*line)[0] != '#' && (*line)[0] != '\0')
            return 0;
    }
}

/* What a map file's header says. */
struct map_header {
    char name[40], key[17];
    double from2, to2;
    int n2, si, sn, nrows;
};

/* The header: the format line, then key, param2, range2, shard and rows
 * (each once, in any order); -1 with err set. */
static int
map_read_header(FILE *f, struct map_header *h, sd_err *err)
{
    char *line = NULL;
    size_t cap = 0;
    long no = 0;
    int ver = 0, got = 0, used = 0;
    memset(h, 0, sizeof *h);
    h->si = h->sn = h->nrows = -1;
    if (header_line(f, &line, &cap, &no, err) != 0) {
        free(line);
        return -1;
    }
    if (sscanf(line, "spurdyn-map %d", &ver) != 1) {
        free(line);
        sd_err_set(err, SD_EINVAL, "not a spurdyn map file");
        return -1;
    }
    if (ver != MAP_FORMAT) {
        free(line);
        sd_err_set(err, SD_EINVAL, "map file format %d; this program reads %d", ver,
                   MAP_FORMAT);
        return -1;
    }
    while (got != 0x1f) {
        if (header_line(f, &line, &cap, &no, err) != 0) {
            free(line);
            return -1;
        }
        char *end;
        int ok = 1, had = got;
        if (strncmp(line, "key ", 4) == 0 && strlen(line + 4) == 16) {
            snprintf(h->key, sizeof h->key, "%s", line + 4);
            got |= 1;
        } else if (sscanf(line, "param2 %39s", h->name) == 1) {
            got |= 2;
            /* Named with its line (it was refused later, with none). */
            if (sw_find_param(h->name, NULL) == NULL) {
                sd_err_set(err, SD_EINVAL, "line %ld: unknown parameter '%s'", no, h->name);
                free(line);
                return -1;
            }
        } else if (sscanf(line, "range2 %lf %lf %n", &h->from2, &h->to2, &used) == 2
                   && used > 0) {
            errno = 0;
            long v = strtol(line + used, &end, 10);
            ok = !(end == line + used || *end != '\0' || errno != 0 || v < 2
                   || v > MAP_MAX_CELLS / 2);
            h->n2 = (int)v;
            got |= 4;
        } else if (strncmp(line, "shard ", 6) == 0) {
            long a = strtol(line + 6, &end, 10), b = strtol(end, &end, 10);
            ok = !(*end != '\0' || a < 0 || b < 0 || a > b || b > 1000000 || (b > 0 && a < 1));
            h->si = (int)a;
            h->sn = (int)b;
            got |= 8;
        } else if (strncmp(line, "rows ", 5) == 0) {
            errno = 0;
            long v = strtol(line + 5, &end, 10);
            /* Checked against range2 below: the lines come in any order. */
            ok = !(end == line + 5 || *end != '\0' || errno != 0 || v < 2
                   || v > MAP_MAX_CELLS / 2);
            h->nrows = (int)v;
            got |= 16;
        } else {
            ok = 0;
        }
        /* Each line once: a second one would be read over the first. */
        if (ok && got == had)
            ok = 0;
        if (!ok) {
            sd_err_set(err, SD_EINVAL, "line %ld: bad map header line '%.60s'", no, line);
            free(line);
            return -1;
        }
    }
    free(line);
    if (h->nrows != h->n2) {
        sd_err_set(err, SD_EINVAL, "line %ld: the header's rows (%d) are not range2's %d",
                   no, h->nrows, h->n2);
        return -1;
    }
    return 0;
}

/* The rows, as sweep files; the array grows with the rows read, so a
 * header promising many rows costs nothing before they are there.
 * *nread rows are read (to free) whatever the outcome. */
static int
map_read_rows(FILE *f, int nrows, sweep **out, int *nread, sd_err *err)
{
    sweep *rows = NULL;
    int have = 0, rc = SD_OK;
    for (*nread = 0; *nread < nrows; (*nread)++) {
        if (*nread == have) {
            int more = have == 0 ? (nrows < 16 ? nrows : 16)
                       : have < nrows / 2 ? 2 * have : nrows;
            sweep *g = realloc(rows, (size_t)more * sizeof *rows);
            if (g == NULL) {
                rc = sd_err_set(err, SD_ENOMEM, "out of memory");
                break;
            }
            rows = g;
            have = more;
        }
        if ((rc = sweep_read(f, &rows[*nread], err)) != SD_OK) {
            sd_err_prefix(err, "row %d", *nread + 1);
            break;
        }
    }
    *out = rows;
    return rc;
}

/* The map the header and rows describe: made as map_init makes it, each
 * row's key checked against it and its points moved in, the map's key
 * checked, then the end line. */
static int
map_read_assemble(FILE *f, map *mp, const struct map_header *h, sweep *rows, sd_err *err)
{
    map_spec s;
    memset(&s, 0, sizeof s);
    s.row = rows[0].spec;
    snprintf(s.param2, sizeof s.param2, "%.*s", (int)sizeof s.param2 - 1, h->name);
    s.from2 = h->from2;
    s.to2 = h->to2;
    s.n2 = h->n2;
    int rc = map_init(mp, &s, &rows[0].base, err);
    for (int j = 0; rc == SD_OK && j < h->nrows; j++) {
        if (rows[j].key != mp->rows[j].key) {
            rc = sd_err_set(err, SD_EINVAL, "row %d is not the map's row %d (another sweep: "
                            "edited, or another map)", j + 1, j + 1);
            break;
        }
        for (int i = 0; i < mp->spec.row.n; i++) {
            sweep_point *p = &mp->rows[j].pts[0][i];
            *p = rows[j].pts[0][i];
            rows[j].pts[0][i].x = NULL;
        }
    }
    if (rc == SD_OK) {
        char mine[17];
        snprintf(mine, sizeof mine, "%016" PRIx64, mp->key);
        if (strcmp(mine, h->key) != 0)
            rc = sd_err_set(err, SD_EINVAL, "the map key %s does not match its contents (%s): "
                            "edited, or written by another version", h->key, mine);
    }
    if (rc == SD_OK) {
        /* The end line. */
        char *line = NULL;
        size_t cap = 0;
        long k = sd_getline(f, &line, &cap, 64);
        if (k < 0 || strcmp(line, "end-map") != 0)
            rc = sd_err_set(err, SD_EINVAL, "no 'end-map' line after the rows: truncated?");
        free(line);
    }
    return rc;
}

int
map_read(FILE *f, map *mp, sd_err *err)
{
    struct map_header h;
    memset(mp, 0, sizeof *mp);
    if (map_read_header(f, &h, err) != 0)
        return SD_EINVAL;
    sweep *rows = NULL;
    int nread = 0;
    int rc = map_read_rows(f, h.nrows, &rows, &nread, err);
    if (rc == SD_OK)
        rc = map_read_assemble(f, mp, &h, rows, err);
    for (int j = 0; j < nread; j++)
        sweep_free(&rows[j]);
    free(rows);
    if (rc != SD_OK) {
        map_free(mp);
        return rc;
    }
    mp->shard_i = h.si;
    mp->shard_n = h.sn;
    for (int j = 0; j < mp->nrows; j++) {
        mp->rows[j].shard_i = h.si;
        mp->rows[j].shard_n = h.sn;
    }
    return SD_OK;
}

int
map_merge(map *out, const map *const *parts, size_t n, sd_err *err)
{
    memset(out, 0, sizeof *out);
    if (n == 0)
        return sd_err_set(err, SD_EINVAL, "nothing to merge");
    const map *p0 = parts[0];
    int N = p0->shard_n;
    for (size_t k = 0; k < n; k++) {
        const map *p = parts[k];
        if (p->key != p0->key) {
            char a[600], b[600];
            map_describe(p0, a, sizeof a);
            map_describe(p, b, sizeof b);
            return sd_err_at(err, SD_EINVAL, k + 1, "file %zu is another map: %s%s", k + 1, b,
                              strcmp(a, b) == 0 ? " with other parameters" : "");
        }
        if (p->shard_n <= 0)
            return sd_err_at(err, SD_EINVAL, k + 1, "file %zu is a whole map, not a shard: nothing "
                              "to merge", k + 1);
        if (p->shard_n != N)
            return sd_err_at(err, SD_EINVAL, k + 1,
                             "file %zu is a shard of %d, file 1 of %d", k + 1,
                              p->shard_n, N);
        for (size_t q = 0; q < k; q++)
            if (parts[q]->shard_i == p->shard_i)
                return sd_err_at(err, SD_EINVAL, k + 1, "file %zu repeats shard %d/%d of file %zu",
                                  k + 1, p->shard_i, N, q + 1);
    }
    if ((int)n != N) {
        /* Name the missing shards, as the merge of sweeps does. */
        int mrc = sw_shards_missing((const void *const *)parts, offsetof(map, shard_i), n, N,
                                    err);
        if (mrc != SD_OK)
            return mrc;
    }
    int rc = map_init(out, &p0->spec, &p0->base, err);
    if (rc != SD_OK)
        return rc;
    for (size_t k = 0; k < n; k++)
        for (int j = 0; j < out->nrows; j++)
            for (int i = 0; i < out->spec.row.n; i++) {
                const sweep_point *src = map_cell(parts[k], i, j);
                if (src->status == SWEEP_PT_MISSING)
                    continue;
                if (!sweep_task_in_shard(map_task_of(out, i, j), parts[k]->shard_i, N)) {
                    map_free(out);
                    return sd_err_at(err, SD_EINVAL, k + 1, "file %zu holds a cell outside its "
                                      "shard %d/%d", k + 1, parts[k]->shard_i, N);
                }
                if (sw_point_copy(&out->rows[j].pts[0][i], src) != SD_OK) {
                    map_free(out);
                    return sd_err_set(err, SD_ENOMEM, "out of memory");
                }
            }
    return SD_OK;
}

int
map_equal(const map *a, const map *b, int *ndiff)
{
    int nd = 0;
    if (a->key != b->key || a->nrows != b->nrows) {
        if (ndiff != NULL)
            *ndiff = -1;
        return 0;
    }
    for (int j = 0; j < a->nrows; j++) {
        int d;
        sweep_equal(&a->rows[j], &b->rows[j], &d, NULL);
        nd += d > 0 ? d : 0;
    }
    if (ndiff != NULL)
        *ndiff = nd;
    return nd == 0;
}
