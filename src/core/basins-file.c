/* basins-file.c - basins of attraction: the file format, merge and exact
 * comparison (see basins.h). */
#include <config.h>
#include "basins.h"
#include "basins-internal.h"
#include "sweep-internal.h"

#include <errno.h>
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

/* ===================== Files ===================== */

/* A cell's plain key (bs_set_keys without the references): the map file
 * holds those, its reader checks them. */
static uint64_t
plain_key(const sweep *row, const sweep_point *p, const void *ctx)
{
    (void)ctx;
    return sw_point_key(row, p->value, SWEEP_UP, 0);
}

int
basins_write(FILE *f, const basins *b, sd_err *err)
{
    char desc[800];
    basins_describe(b, desc, sizeof desc);
    if (fprintf(f, "spurdyn-basins %d\n# %s\nkey %016" PRIx64 "\nstride %d\nearly %d\n"
                "refs %d %016" PRIx64 "\n", BASINS_FORMAT, desc, b->key, b->spec.stride,
                b->spec.early, b->nref, b->ref_hash) < 0)
        return sd_err_set(err, SD_EIO, "%s", strerror(errno));   /* the caller names the file */
    /* The map file holds the plain point keys (its reader checks them);
     * the second pass's keys follow from the refs line. */
    int rc = sw_map_write_keyed(f, &b->mp, plain_key, NULL, err);
    if (rc != SD_OK)
        return rc;
    if (fprintf(f, "end-basins\n") < 0 || ferror(f))
        return sd_err_set(err, SD_EIO, "%s", strerror(errno));   /* the caller names the file */
    return SD_OK;
}

/* A basins grid over the cells of m (moved out of m) with the header's
 * stride, early exit and reference hash. */
static int
adopt(basins *b, map *m, int stride, int early, int nref, uint64_t ref_hash, sd_err *err)
{
    const map_spec *ms = &m->spec;
    if (strcmp(ms->row.param, "x0") != 0 || strcmp(ms->param2, "v0") != 0
        || ms->row.start != SWEEP_START_FIXED || ms->row.dirs != SWEEP_UP || ms->row.lyap)
        return sd_err_set(err, SD_EINVAL, "the map inside is not a basins grid (x0 by v0, "
                          "start fixed, up)");
    basins_spec s;
    memset(&s, 0, sizeof s);
    s.x_from = ms->row.from;
    s.x_to = ms->row.to;
    s.nx = ms->row.n;
    s.v_from = ms->from2;
    s.v_to = ms->to2;
    s.nv = ms->n2;
    s.transient = ms->row.transient;
    s.keep = ms->row.keep;
    s.chunk = ms->row.chunk;
    s.tables = ms->row.tables;
    s.stride = stride;
    s.early = early;
    int rc = basins_init(b, &s, &m->base, err);
    if (rc != SD_OK)
        return rc;
    if (b->mp.key != m->key) {
        basins_free(b);
        return sd_err_set(err, SD_EINVAL, "the map inside is not the grid its header names");
    }
    for (int j = 0; j < s.nv; j++)
        for (int i = 0; i < s.nx; i++) {
            sweep_point *p = bs_cell_rw(b, i, j), *q = &m->rows[j].pts[0][i];
            *p = *q;
            q->x = q->v = NULL;
            q->npc = 0;
            q->status = SWEEP_PT_MISSING;
        }
    b->mp.shard_i = m->shard_i;
    b->mp.shard_n = m->shard_n;
    for (int j = 0; j < s.nv; j++) {
        b->mp.rows[j].shard_i = m->shard_i;
        b->mp.rows[j].shard_n = m->shard_n;
    }
    /* A computed cell has its Poincare points, a whole period of them at
     * least: the attractors are told apart, and the early exit's
     * references built, from its first period (fuzz-basins: a period of
     * 2^31 - 1 over 4 points asked bs_make_refs for 32 GB, and would have
     * read past the points). */
    for (int j = 0; j < s.nv; j++)
        for (int i = 0; i < s.nx; i++) {
            const sweep_point *p = basins_cell(b, i, j);
            if (p->status == SWEEP_PT_OK && (p->npc < 1 || p->period > p->npc)) {
                const int per = p->period, npc = p->npc;
                basins_free(b);
                return sd_err_set(err, SD_EINVAL, "cell %d of row %d: period %d with %d "
                                  "Poincare points: edited, or another version", i + 1, j + 1,
                                  per, npc);
            }
        }
    /* Early-exited cells only where the second pass had references: never
     * in the first pass, nor in a grid without early exit. */
    for (int j = 0; j < s.nv; j++)
        for (int i = 0; i < s.nx; i++)
            if (basins_is_early(b, i, j) && (basins_is_coarse(b, i, j) || !early || nref == 0)) {
                basins_free(b);
                return sd_err_set(err, SD_EINVAL, "cell %d of row %d stopped early where no "
                                  "early exit was possible: edited, or another version",
                                  i + 1, j + 1);
            }
    /* A whole grid with its first pass complete: the references follow
     * from its coarse cells. */
    if (m->shard_n == 0 && bs_all_coarse(b)) {
        if ((rc = bs_make_refs(b, err)) != SD_OK) {
            basins_free(b);
            return rc;
        }
        if (b->nref != nref || b->ref_hash != ref_hash) {
            const int mine = b->nref;
            const uint64_t mine_hash = b->ref_hash;
            basins_free(b);
            return sd_err_set(err, SD_EINVAL, "the references (%d, %016" PRIx64 ") do not "
                              "follow from the coarse cells (%d, %016" PRIx64 "): edited, or "
                              "another version", nref, ref_hash, mine, mine_hash);
        }
    } else {
        b->nref = nref;
        b->ref_hash = ref_hash;
    }
    bs_set_keys(b);
    if ((rc = basins_identify(b, err)) != SD_OK)
        basins_free(b);
    return rc;
}

int
basins_read(FILE *f, basins *b, sd_err *err)
{
    char line[200];
    int ver = 0, stride = 0, early = -1, nref = -1;
    uint64_t key = 0, ref = 0;
    memset(b, 0, sizeof *b);
    if (fgets(line, sizeof line, f) == NULL || sscanf(line, "spurdyn-basins %d", &ver) != 1)
        return sd_err_set(err, SD_EINVAL, "not a spurdyn basins file");
    if (ver != BASINS_FORMAT)
        return sd_err_set(err, SD_EINVAL, "basins file format %d; this program reads %d", ver,
                          BASINS_FORMAT);
    int got = 0, no = 1;
    while (got != 15) {
        if (fgets(line, sizeof line, f) == NULL)
            return sd_err_set(err, SD_EINVAL, "line %d: unexpected end of the basins header",
                              no + 1);
        no++;
        char *end;
        if (line[0] == '#' || strchr(line, '\n') == NULL) {
            if (line[0] != '#')
                return sd_err_set(err, SD_EINVAL, "line %d: too long, or cut short", no);
            /* A comment longer than the buffer: skip the rest. */
            int c;
            if (strchr(line, '\n') == NULL)
                while ((c = fgetc(f)) != EOF && c != '\n')
                    ;
            continue;
        }
        line[strcspn(line, "\r\n")] = '\0';
        if (sscanf(line, "key %" SCNx64, &key) == 1 && strlen(line) == 20) {
            got |= 1;
        } else if (strncmp(line, "stride ", 7) == 0) {
            long v = strtol(line + 7, &end, 10);
            if (*end != '\0' || v < 1 || v > 1000)
                goto bad;
            stride = (int)v;
            got |= 2;
        } else if (strncmp(line, "early ", 6) == 0) {
            long v = strtol(line + 6, &end, 10);
            if (*end != '\0' || (v != 0 && v != 1))
                goto bad;
            early = (int)v;
            got |= 4;
        } else if (strncmp(line, "refs ", 5) == 0) {
            long v = strtol(line + 5, &end, 10);
            if (end == line + 5 || *end != ' ' || v < 0 || v > MAP_MAX_CELLS
                || strlen(end + 1) != 16 || sscanf(end + 1, "%" SCNx64, &ref) != 1
                || (v == 0) != (ref == 0))
                goto bad;
            nref = (int)v;
            got |= 8;
        } else {
            goto bad;
        }
    }
    map m;
    int rc = map_read(f, &m, err);
    if (rc != SD_OK) {
        char msg[sizeof err->msg];
        snprintf(msg, sizeof msg, "%s", err != NULL ? err->msg : "");
        return sd_err_set(err, rc, "the grid: %s", msg);
    }
    int endok = fgets(line, sizeof line, f) != NULL;
    if (endok)
        line[strcspn(line, "\r\n")] = '\0';
    if (!endok || strcmp(line, "end-basins") != 0) {
        map_free(&m);
        return sd_err_set(err, SD_EINVAL, "no 'end-basins' line after the grid: truncated?");
    }
    rc = adopt(b, &m, stride, early, nref, ref, err);
    map_free(&m);
    if (rc == SD_OK && b->key != key) {
        const uint64_t mine = b->key;
        basins_free(b);
        return sd_err_set(err, SD_EINVAL, "the basins key %016" PRIx64 " does not match its "
                          "contents (%016" PRIx64 "): edited, or written by another version",
                          key, mine);
    }
    return rc;

bad:
    return sd_err_set(err, SD_EINVAL, "line %d: bad basins header line '%.60s'", no, line);
}

int
basins_merge(basins *out, const basins *const *parts, size_t n, sd_err *err)
{
    memset(out, 0, sizeof *out);
    if (n == 0)
        return sd_err_set(err, SD_EINVAL, "nothing to merge");
    const basins *p0 = parts[0];
    const map **maps = malloc(n * sizeof *maps);
    if (maps == NULL)
        return sd_err_set(err, SD_ENOMEM, "out of memory");
    for (size_t k = 0; k < n; k++) {
        const basins *p = parts[k];
        if (p->key != p0->key) {
            char a[800], d[800];
            basins_describe(p0, a, sizeof a);
            basins_describe(p, d, sizeof d);
            free(maps);
            return sd_err_at(err, SD_EINVAL, k + 1,
                             "file %zu is another basins grid: %s%s", k + 1, d,
                              strcmp(a, d) == 0 ? " with other parameters" : "");
        }
        if (p->mp.shard_n <= 0) {
            free(maps);
            return sd_err_at(err, SD_EINVAL, k + 1, "file %zu is a whole basins grid, not a shard: "
                              "nothing to merge", k + 1);
        }
        if (p->ref_hash != p0->ref_hash) {
            free(maps);
            return sd_err_at(err, SD_EINVAL, k + 1, "file %zu found other attractors in its first "
                              "pass than file 1 (another version?)", k + 1);
        }
        maps[k] = &p->mp;
    }
    map m;
    int rc = map_merge(&m, maps, n, err);
    free(maps);
    if (rc != SD_OK)
        return rc;
    m.shard_i = m.shard_n = 0;
    for (int j = 0; j < m.nrows; j++)
        m.rows[j].shard_i = m.rows[j].shard_n = 0;
    rc = adopt(out, &m, p0->spec.stride, p0->spec.early, p0->nref, p0->ref_hash, err);
    map_free(&m);
    return rc;
}

int
basins_equal(const basins *a, const basins *b, int *ndiff)
{
    if (a->key != b->key || a->ref_hash != b->ref_hash) {
        if (ndiff != NULL)
            *ndiff = -1;
        return 0;
    }
    return map_equal(&a->mp, &b->mp, ndiff);
}
