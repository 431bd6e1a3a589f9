/* session.c - session state and error reporting (see session.h). */
#include <config.h>
#include "session.h"
#include "core/map.h"
#include "core/basins.h"
#include "core/operating.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include "contui.h"
#include "table.h"
#include "util.h"


void
sess_init(struct session *s)
{
    sess_init_tables(s, NULL);
}

void
sess_init_tables(struct session *s, sd_pipeline *tables)
{
    memset(s, 0, sizeof *s);
    s->lanes = SWEEP_LANES;
    params_default(&s->params);
    /* The built-in reference pair always passes the checks; its geometry
     * and tables are built once at start-up (about 10 ms) and then reused.
     * Tables handed over are brought up to date the same way (nothing to
     * do when they are the defaults'). */
    if (tables != NULL) {
        s->pipe = *tables;
        pipe_init(tables);
    } else {
        pipe_init(&s->pipe);
    }
    pipe_update(&s->pipe, &s->params, NULL);
    model_init(&s->mdl);
    traj_init(&s->tr);
    pipe_init(&s->sweeps.pipe);
    s->sweeps.tr_tol = -1.0;
    s->out = stdout;
    s->out_base = stdout;
    s->hist = xcalloc(SESS_HISTORY_MAX, sizeof *s->hist);
}

/* The sweeps, their cache and transitions, the view's pane buffers. */
static void
sweeps_free(struct sess_sweeps *w)
{
    if (w->cur != NULL)
        sweep_free(w->cur);
    free(w->cur);
    free(w->tr);
    if (w->map != NULL)
        map_free(w->map);
    free(w->map);
    free(w->map_val);
    free(w->xs);
    if (w->basins != NULL)
        basins_free(w->basins);
    free(w->basins);
    sweep_cache_free(w->cache);
    pipe_free(&w->pipe);
    free(w->pane_x);
    free(w->pane_y);
    memset(w, 0, sizeof *w);
}

void
sess_free_tables(struct session *s, sd_pipeline *tables)
{
    *tables = s->pipe;
    pipe_init(&s->pipe);
    sess_free(s);
}

void
sess_free(struct session *s)
{
    sess_output_abort(s);     /* main ends an `output FILE` first (cmd_output_end) */
    sweeps_free(&s->sweeps);
    contui_free(s);
    traj_free(&s->tr);
    model_free(&s->mdl);
    pipe_free(&s->pipe);
    for (size_t i = 0; i < SESS_HISTORY_MAX; i++)
        free(s->hist[i]);
    free(s->hist);
    s->hist = NULL;
    for (int i = 0; i < SESS_MAX_TABLES; i++) {
        table_free(s->tables[i]);
        s->tables[i] = NULL;
    }
    for (size_t i = 0; i < s->nreplay; i++)
        free(s->replay[i]);
    free(s->replay);
    s->replay = NULL;
    s->nreplay = s->cap_replay = 0;
}

void
sess_output_abort(struct session *s)
{
    if (s->output == NULL)
        return;
    afile_abort(s->output);
    free(s->output);
    s->output = NULL;
    s->out = s->out_base;
}

const geom_pair *
sess_geom(const struct session *s)
{
    return &s->pipe.geom;
}

int
sess_model(struct session *s)
{
    /* The model's key from the registry's tags (params.h), and the stage
     * keys of the tables it borrows from the pipeline. */
    uint64_t key = params_stage_key(&s->params, SD_ST_MODEL);
    for (int i = 0; i < PIPE_NSTAGES; i++)
        key = sd_hash_bytes(key, &pipe_stage_get(&s->pipe, i)->key, sizeof(uint64_t));
    if (key == 0)
        key = 1;
    if (key == s->mdl_key)
        return 0;
    sd_err err;
    if (model_build(&s->mdl, &s->params, sess_geom(s), &s->pipe.mesh, &err) != SD_OK) {
        sess_error(s, "model: %s", err.msg);
        return -1;
    }
    s->mdl_key = key;
    s->mdl_builds++;
    return 0;
}

void
sess_keep_table(struct session *s, struct table *t)
{
    int slot = -1;
    for (int i = 0; i < SESS_MAX_TABLES; i++)
        if (s->tables[i] != NULL && strcmp(s->tables[i]->name, t->name) == 0)
            slot = i;
    for (int i = 0; slot < 0 && i < SESS_MAX_TABLES; i++)
        if (s->tables[i] == NULL)
            slot = i;
    if (slot < 0)
        slot = 0;             /* full: the first is dropped */
    table_free(s->tables[slot]);
    s->tables[slot] = t;
}

struct table *
sess_find_table(struct session *s, const char *name)
{
    for (int i = 0; i < SESS_MAX_TABLES; i++)
        if (s->tables[i] != NULL && strcmp(s->tables[i]->name, name) == 0)
            return s->tables[i];
    return NULL;
}

static void
report(struct session *s, const char *kind, const char *fmt, va_list ap)
{
    fflush(s->out);
    if (s->in.name != NULL)
        fprintf(stderr, "%s:%d: ", s->in.name, s->in.line);
    fprintf(stderr, "%s: ", kind);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    fflush(stderr);
}

void
sess_error(struct session *s, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    report(s, "error", fmt, ap);
    va_end(ap);

}

void
sess_warn(struct session *s, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    report(s, "warning", fmt, ap);
    va_end(ap);
}

int
sess_commit_params(struct session *s, const sd_params *p, sd_err *err)
{
    /* The pipeline checks the pair first (its geometry stage) and commits
     * all its stages or none, leaving the old ones on error. */
    int rc = pipe_update(&s->pipe, p, err);
    if (rc != SD_OK)
        return rc;
    /* Under mapping operating omega, Fm and eps follow from the operating
     * point and the new tables (MODEL.md 6.7); if they cannot, the old
     * tables come back with the old parameters. */
    sd_params q = *p;
    if ((rc = op_resolve(&q, &s->pipe.geom, &s->pipe.mesh, err)) != SD_OK) {
        sd_err e2;
        pipe_update(&s->pipe, &s->params, &e2);
        return rc;
    }
    s->params = q;
    return SD_OK;
}

static void
replay_push(struct session *s, char *line)
{
    if (s->nreplay == s->cap_replay) {
        s->cap_replay = s->cap_replay ? 2 * s->cap_replay : 32;
        s->replay = xrealloc(s->replay, s->cap_replay * sizeof *s->replay);
    }
    s->replay[s->nreplay++] = line;
}

void
sess_replay_line(struct session *s, const char *line)
{
    replay_push(s, xstrdup(line));
}

void
sess_replay_add(struct session *s, int argc, char **argv)
{
    if (strcmp(argv[0], "reset") == 0 && (argc == 1 || strcmp(argv[1], "all") == 0)) {
        for (size_t i = 0; i < s->nreplay; i++)
            free(s->replay[i]);
        s->nreplay = 0;
    }
    size_t len = 1;
    for (int i = 0; i < argc; i++)
        len += strlen(argv[i]) * 2 + 3;
    char *line = xmalloc(len), *c = line;
    for (int i = 0; i < argc; i++) {
        /* Quote words that the tokenizer would split. */
        int q = argv[i][0] == '\0' || strpbrk(argv[i], " \t;#\"") != NULL;
        if (i)
            *c++ = ' ';
        if (q)
            *c++ = '"';
        for (const char *a = argv[i]; *a; a++) {
            if (q && (*a == '"' || *a == '\\'))
                *c++ = '\\';
            *c++ = *a;
        }
        if (q)
            *c++ = '"';
    }
    *c = '\0';
    replay_push(s, line);
}

/* The storage unit of a dimension: its unit of factor 1 ("" if none). */
static void
storage_unit(int dim, char *buf, size_t n)
{
    const char *list = params_units(dim);
    buf[0] = '\0';
    for (const char *w = list; w != NULL && *w;) {
        size_t len = strcspn(w, " ");
        double f;
        if (len < n) {
            memcpy(buf, w, len);
            buf[len] = '\0';
            if (params_unit_factor(dim, buf, &f) == 0 && f == 1.0)
                return;
        }
        w += len;
        w += strspn(w, " ");
    }
    buf[0] = '\0';
}

static int
same_value(const param_desc *d, const param_value *a, const param_value *b)
{
    if (d->type == SD_PT_ENUM)
        return a->mode == b->mode;
    return a->mode == b->mode && a->x == b->x;
}

void
sess_param_text(const sd_params *p, const param_desc *d, char *buf, size_t n)
{
    param_value v, w;
    sd_err err;
    params_load(p, d, &v);
    params_format_value(d, &v, buf, n);
    if (d->type == SD_PT_ENUM || d->type == SD_PT_INT)
        return;
    for (int i = 0; d->words != NULL && d->words[i] != NULL; i++)
        if (strcmp(buf, d->words[i]) == 0)
            return;           /* a REALENUM's word (auto, ...) */
    double f = 1.0;
    const char *unit = "";
    if (d->dim != SD_DIM_NONE && d->unit[0] != '\0' && params_unit_factor(d->dim, d->unit, &f) == 0)
        unit = d->unit;
    static const int digits[] = {10, 15, 17};
    for (size_t k = 0; k < sizeof digits / sizeof digits[0]; k++) {
        snprintf(buf, n, "%.*g%s", digits[k], v.x / f, unit);
        if (params_parse(d, buf, &w, &err) == SD_OK && same_value(d, &v, &w))
            return;
    }
    char si[16];
    storage_unit(d->dim, si, sizeof si);
    snprintf(buf, n, "%.17g%s", v.x, si);
}

void
sess_replay_params(struct session *s, const sd_params *before)
{
    size_t cap = 256, len = 3;
    char *line = xmalloc(cap);
    memcpy(line, "set", 4);
    for (size_t i = 0; i < params_count; i++) {
        const param_desc *d = &params_table[i];
        param_value a, b;
        params_load(before, d, &a);
        params_load(&s->params, d, &b);
        if (same_value(d, &a, &b) || op_follows(&s->params, d))
            continue;             /* (under mapping operating omega, Fm, eps follow) */
        char val[64];
        sess_param_text(&s->params, d, val, sizeof val);
        size_t need = len + strlen(d->name) + strlen(val) + 3;
        if (need > cap) {
            cap = 2 * need;
            line = xrealloc(line, cap);
        }
        len += (size_t)sprintf(line + len, " %s=%s", d->name, val);
    }
    if (len > 3)
        replay_push(s, line);
    else
        free(line);
}

void
sess_replay_run(struct session *s, int64_t n, int from_rest)
{
    if (n > 0)
        replay_push(s, xasprintf("run%s %lld", from_rest ? " --from-rest" : "", (long long)n));
    else if (from_rest)
        replay_push(s, xasprintf("ic %.17g %.17g", s->mdl.x0, s->mdl.v0));
}

void
sess_history_add(struct session *s, const char *line)
{
    size_t slot = s->hist_total % SESS_HISTORY_MAX;
    free(s->hist[slot]);
    size_t n = strlen(line);
    if (n > SESS_HISTORY_LINE) {
        /* A long line (up to SD_LINE_MAX) is kept as its start: a thousand of
         * them must not hold a gigabyte. */
        n = SESS_HISTORY_LINE;
        while (n > 0 && ((unsigned char)line[n] & 0xc0) == 0x80)
            n--;          /* not inside a UTF-8 character */
        s->hist[slot] = xasprintf("%.*s...", (int)n, line);
    } else
        s->hist[slot] = xstrdup(line);
    s->hist_total++;
    if (s->hist_n < SESS_HISTORY_MAX)
        s->hist_n++;
}
