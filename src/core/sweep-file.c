/* sweep-file.c - sweeps: the sweep and shard file format, merge and exact comparison. */
#include <config.h>
#include <ctype.h>
#include "sweep-internal.h"

#include <errno.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include "reading.h"

/* The text of one point (without the "pt" line's slot and index), with
 * the key written. */
static void
point_text_key(sd_buf *b, const sweep_point *p, uint64_t key)
{
    const integ_state *s = &p->end;
    sd_buf_printf(b, "%d %d %d %d %.17g %d %.17g %u %u %" PRIu64 " %" PRIu64 " %" PRIu64 " %"
              PRIu64 " %" PRIu64 " %" PRIu64 " %d %d %.17g %.17g %d %d %.17g %.17g %.17g %"
              PRId64 " %d %016" PRIx64 "\n",
              p->status, p->err, p->cls, p->period, p->resid, p->have_lambda, p->lambda,
              p->modes, p->region, p->impacts[0][0], p->impacts[0][1], p->impacts[1][0],
              p->impacts[1][1], p->contacts[0], p->contacts[1], p->run_max[0], p->run_max[1],
              p->run_mean[0], p->run_mean[1], p->no_capture[0], p->no_capture[1],
              p->per_period[0], p->per_period[1], p->pmax, p->settle, p->npc, key);
    sd_buf_printf(b, "msg %s\n", p->msg[0] ? p->msg : "-");
    sd_buf_printf(b, "end %" PRId64 " %" PRId64 " %d %d %d %d %d %.17g %.17g %.17g %.17g %.17g "
              "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %" PRId64 "\n",
              s->m, s->m_org, s->mode, s->clamped, s->no_capture, s->zone_in, s->npulse,
              s->tau_org, s->T_org, s->x, s->v, s->lam, s->v_in, s->tau_in, s->phi_in,
              s->f_peak, s->d_max, s->h_ad, s->u_in, s->m_in);
    for (int k = 0; k < s->npulse && k < INTEG_MAX_PULSE; k++)
        sd_buf_printf(b, "pulse %.17g %.17g %.17g %.17g %.17g %d\n", s->pulse[k].d, s->pulse[k].dv,
                  s->pulse[k].k, s->pulse[k].lam, s->pulse[k].g, s->pulse[k].side);
    for (int k = 0; k < p->npc && p->x != NULL; k++)
        sd_buf_printf(b, "pc %.17g %.17g\n", p->x[k], p->v[k]);
}

void
sw_point_text(sd_buf *b, const sweep_point *p)
{
    point_text_key(b, p, p->key);
}

int
sweep_write(FILE *f, const sweep *sw, sd_err *err)
{
    return sw_write_keyed(f, sw, NULL, NULL, err);
}

int
sw_write_keyed(FILE *f, const sweep *sw, sw_key_fn key, const void *ctx, sd_err *err)
{
    sd_buf b = {0};
    const sweep_spec *s = &sw->spec;
    int count = 0;
    for (int d = 0; d < sw->ndir; d++)
        for (int i = 0; i < s->n; i++)
            count += sw->pts[d][i].status != SWEEP_PT_MISSING;
    char desc[400];
    sweep_describe(sw, desc, sizeof desc);
    char rd[200];
    reading_label(&sw->base, s->param, rd, sizeof rd);
    sd_buf_printf(&b, "spurdyn-sweep %d\n# %s\n", SWEEP_FORMAT, desc);
    /* For the reader only: the reading follows from the par lines below
     * (and the key hashes those), so sweep_read skips this line and reads
     * files without it. */
    sd_buf_printf(&b, "reading %s\n", rd);
    sd_buf_printf(&b, "key %016" PRIx64 "\nbase-key %016" PRIx64 "\nparam %s\n", sw->key,
              sw->base_key, s->param);
    sd_buf_printf(&b, "range %.17g %.17g %d\ngrid %.17g %.17g %" PRId64 "\n", s->from, s->to, s->n,
              sw->grid.h, sw->grid.off, sw->grid.k0);
    sd_buf_printf(&b, "dirs %s\nstart %s\ntransient %d\nkeep %d\nlyap %d\nchunk %d\ntables %d\n"
              "shard %d %d\n", sweep_dir_name(s->dirs), sweep_start_name(s->start),
              s->transient, s->keep, s->lyap, s->chunk, s->tables, sw->shard_i, sw->shard_n);
    for (size_t k = 0; k < params_count; k++) {
        param_value v;
        /* A late parameter at its default is not written (the reader
         * starts from the defaults): files of before stay as they were. */
        if (params_table[k].late && !params_is_changed(&sw->base, &params_table[k]))
            continue;
        params_load(&sw->base, &params_table[k], &v);
        sd_buf_printf(&b, "par %s %d %.17g\n", params_table[k].name, v.mode, v.x);
    }
    sd_buf_printf(&b, "points %d\n", count);
    for (int d = 0; d < sw->ndir; d++)
        for (int i = 0; i < s->n; i++) {
            const sweep_point *p = &sw->pts[d][i];
            if (p->status == SWEEP_PT_MISSING)
                continue;
            sd_buf_printf(&b, "pt %d %d ", d, i);
            point_text_key(&b, p, key != NULL ? key(sw, p, ctx) : p->key);
            if (b.bad)
                break;
        }
    sd_buf_printf(&b, "eof\n");
    if (b.bad) {
        free(b.s);
        return sd_err_set(err, SD_ENOMEM, "out of memory writing the sweep");
    }
    size_t w = fwrite(b.s, 1, b.n, f);
    free(b.s);
    if (w != b.n || ferror(f))
        return sd_err_set(err, SD_EIO, "%s", strerror(errno));   /* the caller names the file */
    return SD_OK;
}

/* Line reader with the line number for messages. */
typedef struct lreader {
    FILE *f;                  /* the file, borrowed */
    char *line;               /* current line, owned (sd_getline) */
    size_t cap;               /* allocated for it */
    long no;                  /* its number */
    sd_err bad;               /* why the stream ended early (code 0: end of file) */
} lreader;

/* 0 with the next line that is neither empty nor a comment; -1 at end of
 * file or when the file cannot be read on (r->bad.code set: a read error,
 * a line over SD_LINE_MAX, an invisible byte). */
static int
next_line(lreader *r)
{
    for (;;) {
        long k = sd_getline(r->f, &r->line, &r->cap, SD_LINE_MAX);
        if (k < 0) {
            if (k == SD_LINE_ERROR)
                sd_err_set(&r->bad, SD_EIO, "line %ld: read error: %s", r->no + 1,
                           strerror(errno));
            else if (k == SD_LINE_LONG)
                sd_err_set(&r->bad, SD_EINVAL, "line %ld: line longer than %zu bytes",
                           r->no + 1, SD_LINE_MAX);
            else if (k == SD_LINE_NOMEM)
                sd_err_set(&r->bad, SD_ENOMEM, "line %ld: out of memory", r->no + 1);
            return -1;
        }
        r->no++;
        while (k > 0 && r->line[k - 1] == '\r')
            r->line[--k] = '\0';
        sd_err e;
        if (sd_line_check(r->line, (size_t)k, &e) != SD_OK) {
            sd_err_set(&r->bad, SD_EINVAL, "line %ld: %s", r->no, e.msg);
            return -1;
        }
        if (r->line[0] != '#' && r->line[0] != '\0')
            return 0;
    }
}

/* The error for a line that could not be had: what next_line recorded, else
 * what (a premature end of file). */
static int
no_line(lreader *r, sd_err *err, const char *what)
{
    if (r->bad.code != 0) {
        if (err != NULL)
            *err = r->bad;
        return r->bad.code;
    }
    return sd_err_set(err, SD_EINVAL, "%s", what);
}

/* A decimal integer in [lo, hi] and nothing else but blanks; -1 otherwise
 * (sscanf's %d and atoi are undefined on overflow). */
static int
int_field(const char *v, long lo, long hi, int *out)
{
    char *end;
    errno = 0;
    long x = strtol(v, &end, 10);
    if (end == v || errno == ERANGE || x < lo || x > hi)
        return -1;
    while (*end == ' ')
        end++;
    if (*end != '\0')
        return -1;
    *out = (int)x;
    return 0;
}

/* "NAME MODE VALUE" of a par line, each a whole token (MODE a decimal
 * int, VALUE a finite number, single blanks between, nothing after); -1
 * otherwise: sscanf's "%d %lf" would read "4.9e-324" as mode 4 and value
 * .9e-324, and "2.6par ..." as 2.6. */
static int
par_fields(const char *v, char *name, size_t n, int *mode, double *x)
{
    const char *sp = strchr(v, ' ');
    if (sp == NULL || sp == v || (size_t)(sp - v) >= n)
        return -1;
    memcpy(name, v, (size_t)(sp - v));
    name[sp - v] = '\0';
    /* As the writer puts them (%d and %.17g): no second blank, no '+'
     * sign, no hexadecimal (strtol and strtod would take all three). */
    char *end;
    if (!(sp[1] == '-' || isdigit((unsigned char)sp[1])))
        return -1;
    errno = 0;
    long m = strtol(sp + 1, &end, 10);
    if (end == sp + 1 || *end != ' ' || errno == ERANGE || m < INT_MIN || m > INT_MAX)
        return -1;
    const char *xs = end + 1;
    if (!(xs[0] == '-' || xs[0] == '.' || isdigit((unsigned char)xs[0])) || strpbrk(xs, "xX"))
        return -1;
    errno = 0;
    double d = strtod(xs, &end);
    if (end == xs || *end != '\0' || errno == ERANGE || !isfinite(d))
        return -1;
    *mode = (int)m;
    *x = d;
    return 0;
}

/* The value after "word " on the current line, or NULL. */
static const char *
field(const lreader *r, const char *word)
{
    size_t n = strlen(word);
    if (strncmp(r->line, word, n) != 0 || r->line[n] != ' ')
        return NULL;
    return r->line + n + 1;
}

static int
bad_line(lreader *r, sd_err *err, const char *what)
{
    return sd_err_set(err, SD_EINVAL, "line %ld: %s", r->no, what);
}

static int
read_header(lreader *r, sweep_spec *s, sd_params *base, char *key, int *shard_i, int *shard_n,
            int *points, sd_err *err)
{
    const char *v;
    char word[40];
    int ver = 0;
    memset(s, 0, sizeof *s);
    params_default(base);
    if (next_line(r) != 0)
        return no_line(r, err, "not a spurdyn sweep file (empty)");
    if (sscanf(r->line, "spurdyn-sweep %d", &ver) != 1)
        return sd_err_set(err, SD_EINVAL, "not a spurdyn sweep file");
    if (ver < SWEEP_FORMAT)
        return sd_err_set(err, SD_EINVAL, "sweep file format %d is from an older spurdyn whose "
                          "keys were hashed differently; run the sweep again (this program "
                          "reads format %d)", ver, SWEEP_FORMAT);
    if (ver != SWEEP_FORMAT)
        return sd_err_set(err, SD_EINVAL, "sweep file format %d is newer than this program "
                          "reads (%d)", ver, SWEEP_FORMAT);
    for (;;) {
        if (next_line(r) != 0)
            return no_line(r, err, "unexpected end of file in the header");
        if ((v = field(r, "key")) != NULL) {
            snprintf(key, 17, "%s", v);
        } else if (field(r, "base-key") != NULL || field(r, "grid") != NULL
                   || field(r, "reading") != NULL) {
            continue;         /* recomputed from the rest */
        } else if ((v = field(r, "param")) != NULL) {
            snprintf(s->param, sizeof s->param, "%s", v);
            /* Named with its line (sweep_init refused it later, with none). */
            if (sw_find_param(s->param, NULL) == NULL)
                return sd_err_set(err, SD_EINVAL, "line %ld: unknown parameter '%.40s'", r->no,
                                  v);
        } else if ((v = field(r, "range")) != NULL) {
            int used = 0;
            if (sscanf(v, "%lf %lf %n", &s->from, &s->to, &used) != 2 || used == 0
                || int_field(v + used, 2, SWEEP_MAX_POINTS, &s->n) != 0)
                return sd_err_set(err, SD_EINVAL, "line %ld: bad range '%.80s' (N must be "
                                  "in [2, %d])", r->no, v, SWEEP_MAX_POINTS);
        } else if ((v = field(r, "dirs")) != NULL) {
            s->dirs = strcmp(v, "up") == 0 ? SWEEP_UP : strcmp(v, "down") == 0 ? SWEEP_DOWN
                      : strcmp(v, "both") == 0 ? SWEEP_BOTH : 0;
            /* Named here, with its line (sweep_init said "unknown direction 0"). */
            if (s->dirs == 0)
                return sd_err_set(err, SD_EINVAL, "line %ld: bad direction '%.40s' (up, down or "
                                  "both)", r->no, v);
        } else if ((v = field(r, "start")) != NULL) {
            if ((s->start = sweep_start_parse(v)) < 0)
                return bad_line(r, err, "bad start policy");
        } else if ((v = field(r, "transient")) != NULL) {
            if (int_field(v, 0, 10000000, &s->transient) != 0)
                return bad_line(r, err, "bad transient");
        } else if ((v = field(r, "keep")) != NULL) {
            if (int_field(v, 2, 1000000, &s->keep) != 0)
                return bad_line(r, err, "bad keep");
        } else if ((v = field(r, "lyap")) != NULL) {
            if (int_field(v, 0, 1, &s->lyap) != 0)
                return bad_line(r, err, "bad lyap");
        } else if ((v = field(r, "chunk")) != NULL) {
            if (int_field(v, 0, SWEEP_MAX_POINTS, &s->chunk) != 0)
                return bad_line(r, err, "bad chunk");
        } else if ((v = field(r, "tables")) != NULL) {
            if (int_field(v, 0, 1, &s->tables) != 0)
                return bad_line(r, err, "bad tables");
        } else if ((v = field(r, "shard")) != NULL) {
            /* N is at most what --shard accepts: sweep_merge looks for each
             * of the N shards among the files. */
            char *end;
            long a = strtol(v, &end, 10), b = strtol(end, &end, 10);
            if (*end != '\0' || a < 0 || b < 0 || a > b || b > 1000000 || (b > 0 && a < 1))
                return bad_line(r, err, "bad shard");
            *shard_i = (int)a;
            *shard_n = (int)b;
        } else if ((v = field(r, "par")) != NULL) {
            int mode;
            double x;
            if (par_fields(v, word, sizeof word, &mode, &x) != 0)
                return bad_line(r, err, "bad parameter line (NAME MODE VALUE: a whole integer "
                                "and a whole number)");
            const param_desc *d = sw_find_param(word, NULL);
            if (d == NULL)
                return bad_line(r, err, "unknown parameter (written by another version?)");
            /* As the writer puts them (params_load): a number has mode 0, a
             * word has value 0. */
            if (((d->type == SD_PT_INT || d->type == SD_PT_REAL) && mode != 0)
                || (d->type == SD_PT_ENUM && x != 0.0))
                return bad_line(r, err, d->type == SD_PT_ENUM ? "a word's value must be 0"
                                                              : "a number's mode must be 0");
            param_value pv = {x, mode};
            sd_err e;
            if (params_check_value(d, &pv, &e) != SD_OK || params_store(base, d, &pv) != SD_OK)
                return sd_err_set(err, SD_EINVAL, "line %ld: par %s", r->no, e.msg);
        } else if ((v = field(r, "points")) != NULL) {
            if (int_field(v, 0, 2 * SWEEP_MAX_POINTS, points) != 0)
                return bad_line(r, err, "bad points count");
            return SD_OK;
        } else {
            return bad_line(r, err, "unknown header line");
        }
    }
}

/* The blank-separated tokens of v.  A line read with sscanf must have as
 * many tokens as conversions and end where the last one ends (used, from
 * %n): "%d %lf" takes "4.9e-324" as two numbers, and "%lf" stops before
 * "2.6junk"'s junk. */
static int
ntok(const char *v)
{
    int n = 0;
    for (const char *c = v; *c != '\0'; c++)
        n += *c != ' ' && (c == v || c[-1] == ' ');
    return n;
}

/* The end line's last token read whole: k numbers, the last one ending
 * the line (its text parses to its end). */
static int
end_whole(const char *v, int k)
{
    const char *last = v;
    for (int t = 1; t < k; t++) {
        last = strchr(last, ' ');
        if (last == NULL)
            return 0;
        last++;
    }
    char *e;
    (void)strtod(last, &e);
    return e != last && *e == '\0';
}

static int
whole(const char *v, int used, int nconv, int k)
{
    return k == nconv && used > 0 && v[used] == '\0' && ntok(v) == nconv;
}

static int
read_point(lreader *r, sweep_point *p, int keep, sd_err *err)
{
    integ_state *s = &p->end;
    const char *v;
    uint64_t key;
    int used = 0;
    int k = sscanf(r->line + 3, "%*d %*d %d %d %d %d %lf %d %lf %u %u %" SCNu64 " %" SCNu64
                   " %" SCNu64 " %" SCNu64 " %" SCNu64 " %" SCNu64 " %d %d %lf %lf %d %d %lf %lf "
                   "%lf %" SCNd64 " %d %" SCNx64 "%n",
                   &p->status, &p->err, &p->cls, &p->period, &p->resid, &p->have_lambda,
                   &p->lambda, &p->modes, &p->region, &p->impacts[0][0], &p->impacts[0][1],
                   &p->impacts[1][0], &p->impacts[1][1], &p->contacts[0], &p->contacts[1],
                   &p->run_max[0], &p->run_max[1], &p->run_mean[0], &p->run_mean[1],
                   &p->no_capture[0], &p->no_capture[1], &p->per_period[0], &p->per_period[1],
                   &p->pmax, &p->settle, &p->npc, &key, &used);
    /* 27 conversions and the two skipped ints: 29 tokens. */
    if (k != 27 || used == 0 || r->line[3 + used] != '\0' || ntok(r->line + 3) != 29
        || (p->status != SWEEP_PT_OK && p->status != SWEEP_PT_FAILED) || p->npc < 0
        || p->npc > keep)
        return bad_line(r, err, "bad point line");
    /* The classifier looks for periods up to PERIOD_PMAX, and an early
     * exit stops on one of those. */
    if (p->period < 0 || p->period > PERIOD_PMAX)
        return sd_err_set(err, SD_EINVAL, "line %ld: bad point line: a period outside [0, %d]",
                          r->no, PERIOD_PMAX);
    if (key != p->key)
        return bad_line(r, err, "the point's key does not match the sweep (edited file?)");
    if (next_line(r) != 0)
        return no_line(r, err, "missing msg line");
    if ((v = field(r, "msg")) == NULL)
        return bad_line(r, err, "missing msg line");
    snprintf(p->msg, sizeof p->msg, "%s", strcmp(v, "-") == 0 ? "" : v);
    int eu = 0;
    if (next_line(r) != 0 || (v = field(r, "end")) == NULL
        || (k = sscanf(v, "%" SCNd64 " %" SCNd64 " %d %d %d %d %d %lf %lf %lf %lf %lf %lf %lf "
                       "%lf %lf %lf %lf %lf %" SCNd64 "%n", &s->m, &s->m_org, &s->mode,
                       &s->clamped, &s->no_capture, &s->zone_in, &s->npulse, &s->tau_org,
                       &s->T_org, &s->x, &s->v, &s->lam, &s->v_in, &s->tau_in, &s->phi_in,
                       &s->f_peak, &s->d_max, &s->h_ad, &s->u_in, &s->m_in, &eu)) < 18
        || k == 19 || ntok(v) != k
        /* 20 fields: sscanf ended at the line's end; 18 (older files, the
         * last a number): that last token is a number whole. */
        || (k == 20 ? !(eu > 0 && v[eu] == '\0') : !end_whole(v, k))
        || s->npulse < 0 || s->npulse > INTEG_MAX_PULSE || s->mode < 0
        || s->mode >= INTEG_NMODES)
        return bad_line(r, err, "bad end state");
    /* The period counts (fuzz-sweep: an end state at period 10^20, read as
     * INT64_MAX, made the next period's m + 1 overflow in a continued
     * sweep), before integ_tau takes their difference. */
    const int64_t mx = INTEG_M_MAX;
    if (s->m < 0 || s->m > mx || s->m_org < 0 || s->m_org > mx
        || (k == 20 && (s->m_in < 0 || s->m_in > mx)))
        return bad_line(r, err, "bad end state: a period count outside [0, 2^53]");
    if (k == 18) {
        /* A file from before the episode's local entry time was kept: the
         * entry relative to the state's period, from the labels. */
        s->m_in = s->m;
        s->u_in = s->tau_in - integ_tau(s, NULL);
    }
    for (int j = 0; j < s->npulse; j++) {
        integ_pulse *q = &s->pulse[j];
        int u = 0, kp;
        if (next_line(r) != 0 || (v = field(r, "pulse")) == NULL
            || (kp = sscanf(v, "%lf %lf %lf %lf %lf %d%n", &q->d, &q->dv, &q->k, &q->lam, &q->g,
                            &q->side, &u)) != 6
            || !whole(v, u, 6, kp))
            return bad_line(r, err, "bad pulse line");
    }
    if (p->npc > 0) {
        p->x = malloc(2 * (size_t)p->npc * sizeof *p->x);
        if (p->x == NULL)
            return sd_err_set(err, SD_ENOMEM, "out of memory");
        p->v = p->x + p->npc;
        for (int j = 0; j < p->npc; j++) {
            int u = 0, kc = 0;
            if (next_line(r) != 0 || (v = field(r, "pc")) == NULL
                || (kc = sscanf(v, "%lf %lf%n", &p->x[j], &p->v[j], &u)) != 2
                || !whole(v, u, 2, kc))
                return bad_line(r, err, "bad Poincare point");
        }
    }
    return SD_OK;
}

int
sweep_read(FILE *f, sweep *sw, sd_err *err)
{
    lreader r = {f, NULL, 0, 0, {0, 0, ""}};
    sweep_spec s;
    sd_params base;
    char key[17] = "";
    int shard_i = 0, shard_n = 0, points = 0, nread = 0, rc;
    memset(sw, 0, sizeof *sw);
    rc = read_header(&r, &s, &base, key, &shard_i, &shard_n, &points, err);
    if (rc == SD_OK)
        rc = sweep_init(sw, &s, &base, err);
    if (rc != SD_OK) {
        free(r.line);
        return rc;
    }
    char mine[17];
    snprintf(mine, sizeof mine, "%016" PRIx64, sw->key);
    if (strcmp(mine, key) != 0) {
        sweep_free(sw);
        free(r.line);
        return sd_err_set(err, SD_EINVAL, "the sweep key %s does not match its contents (%s): "
                          "edited, or written by another version", key, mine);
    }
    sw->shard_i = shard_i;
    sw->shard_n = shard_n;
    for (;;) {
        if (next_line(&r) != 0) {
            rc = no_line(&r, err, "unexpected end of file (no 'eof' line): truncated?");
            break;
        }
        if (strcmp(r.line, "eof") == 0) {
            if (nread != points)
                rc = bad_line(&r, err, "the header's points count does not match the file");
            break;
        }
        int d, i;
        if (sscanf(r.line, "pt %d %d", &d, &i) != 2 || d < 0 || d >= sw->ndir || i < 0
            || i >= s.n) {
            rc = bad_line(&r, err, "expected a point");
            break;
        }
        sweep_point *p = &sw->pts[d][i];
        if (p->status != SWEEP_PT_MISSING) {
            rc = bad_line(&r, err, "a point given twice");
            break;
        }
        if ((rc = read_point(&r, p, s.keep, err)) != SD_OK) {
            sw_point_clear(p);
            break;
        }
        nread++;
    }
    free(r.line);
    if (rc != SD_OK)
        sweep_free(sw);
    return rc;
}

/* "xi 0.15 vs 0.2, eps 0.2 vs 0.1" for the dynamic parameters that differ. */
static void
param_diff(const sd_params *a, const sd_params *b, char *buf, size_t n)
{
    size_t len = 0;
    buf[0] = '\0';
    for (size_t k = 0; k < params_count && len + 1 < n; k++) {
        const param_desc *d = &params_table[k];
        if ((d->stages & SWEEP_STAGES) == 0)
            continue;
        char x[40], y[40];
        params_format(a, d, x, sizeof x);
        params_format(b, d, y, sizeof y);
        param_value va, vb;
        params_load(a, d, &va);
        params_load(b, d, &vb);
        if (va.x == vb.x && va.mode == vb.mode)
            continue;
        int k2 = snprintf(buf + len, n - len, "%s%s %s vs %s", len ? ", " : "", d->name, x, y);
        if (k2 < 0 || (size_t)k2 >= n - len)
            break;
        len += (size_t)k2;
    }
}

int
sw_shards_missing(const void *const *parts, size_t off, size_t n, int N, sd_err *err)
{
    char missing[200] = "";
    size_t len = 0;
    int nmiss = 0;
    for (int i = 1; i <= N; i++) {
        size_t k = 0;
        while (k < n && *(const int *)((const char *)parts[k] + off) != i)
            k++;
        if (k == n && nmiss++ < 10 && len < sizeof missing)
            len += (size_t)snprintf(missing + len, sizeof missing - len, "%s%d/%d",
                                    len ? ", " : "", i, N);
    }
    if (nmiss > 0)
        return sd_err_set(err, SD_EINVAL, "%d shard%s missing: %s%s", nmiss,
                          nmiss > 1 ? "s" : "", missing, nmiss > 10 ? ", ..." : "");
    return SD_OK;
}

int
sweep_merge(sweep *out, const sweep *const *parts, size_t n, sd_err *err)
{
    memset(out, 0, sizeof *out);
    if (n == 0)
        return sd_err_set(err, SD_EINVAL, "nothing to merge");
    const sweep *p0 = parts[0];
    int N = p0->shard_n;
    for (size_t k = 0; k < n; k++) {
        const sweep *p = parts[k];
        if (p->key != p0->key) {
            char a[400], b[400], diff[400];
            sweep_describe(p0, a, sizeof a);
            sweep_describe(p, b, sizeof b);
            if (strcmp(a, b) == 0) {
                param_diff(&p0->base, &p->base, diff, sizeof diff);
                return sd_err_at(err, SD_EINVAL, k + 1, "file %zu is another sweep: the same "
                                  "protocol with other parameters (%s)", k + 1,
                                  diff[0] ? diff : "the swept value of the base");
            }
            return sd_err_at(err, SD_EINVAL, k + 1, "file %zu is another sweep: %s, not %s", k + 1,
                              b, a);
        }
        if (p->shard_n <= 0)
            return sd_err_at(err, SD_EINVAL, k + 1, "file %zu is a whole sweep, not a shard: "
                              "nothing to merge", k + 1);
        if (p->shard_n != N)
            return sd_err_at(err, SD_EINVAL, k + 1, "file %zu is a shard of %d, file 1 of %d",
                              k + 1, p->shard_n, N);
        for (size_t q = 0; q < k; q++)
            if (parts[q]->shard_i == p->shard_i)
                return sd_err_at(err, SD_EINVAL, k + 1, "file %zu repeats shard %d/%d of file %zu",
                                  k + 1, p->shard_i, N, q + 1);
    }
    int mrc = sw_shards_missing((const void *const *)parts, offsetof(sweep, shard_i), n, N, err);
    if (mrc != SD_OK)
        return mrc;
    int rc = sweep_init(out, &p0->spec, &p0->base, err);
    if (rc != SD_OK)
        return rc;
    for (size_t k = 0; k < n; k++) {
        const sweep *p = parts[k];
        for (int d = 0; d < p->ndir; d++)
            for (int i = 0; i < p->spec.n; i++) {
                const sweep_point *src = &p->pts[d][i];
                if (src->status == SWEEP_PT_MISSING)
                    continue;
                if (!sweep_task_in_shard(sweep_task_of(p, d, i), p->shard_i, N)) {
                    sweep_free(out);
                    return sd_err_at(err, SD_EINVAL, k + 1, "file %zu holds a point outside its "
                                      "shard %d/%d", k + 1, p->shard_i, N);
                }
                if (sw_point_copy(&out->pts[d][i], src) != SD_OK) {
                    sweep_free(out);
                    return sd_err_set(err, SD_ENOMEM, "out of memory");
                }
            }
    }
    out->shard_i = out->shard_n = 0;
    return SD_OK;
}

/* Exact comparison through the text form: %.17g round-trips every double. */
static int
point_same(const sweep_point *a, const sweep_point *b)
{
    sd_buf x = {0}, y = {0};
    sw_point_text(&x, a);
    sw_point_text(&y, b);
    int same = !x.bad && !y.bad && x.n == y.n && memcmp(x.s, y.s, x.n) == 0;
    free(x.s);
    free(y.s);
    return same;
}

int
sweep_equal(const sweep *a, const sweep *b, int *ndiff, int *nmotion)
{
    int nd = 0, nm = 0;
    if (a->key != b->key || a->ndir != b->ndir || a->spec.n != b->spec.n) {
        if (ndiff != NULL)
            *ndiff = -1;
        if (nmotion != NULL)
            *nmotion = -1;
        return 0;
    }
    for (int d = 0; d < a->ndir; d++)
        for (int i = 0; i < a->spec.n; i++) {
            const sweep_point *p = &a->pts[d][i], *q = &b->pts[d][i];
            if (p->status == SWEEP_PT_MISSING && q->status == SWEEP_PT_MISSING)
                continue;
            if (!point_same(p, q)) {
                nd++;
                if (p->status != q->status || (sweep_compare_points(p, q) & SWEEP_CH_MOTION))
                    nm++;
            }
        }
    if (ndiff != NULL)
        *ndiff = nd;
    if (nmotion != NULL)
        *nmotion = nm;
    return nd == 0;
}
