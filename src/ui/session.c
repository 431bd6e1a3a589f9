/* session.c - session state and error reporting (see session.h). */
#include <config.h>
#include "session.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include "util.h"

volatile sig_atomic_t sd_interrupted = 0;

void
sess_init(struct session *s)
{
    memset(s, 0, sizeof *s);
    params_default(&s->params);
    /* The built-in reference pair always passes the checks. */
    geom_compute(&s->params, &s->geom, NULL);
    s->out = stdout;
    s->hist = xcalloc(SESS_HISTORY_MAX, sizeof *s->hist);
}

void
sess_free(struct session *s)
{
    for (size_t i = 0; i < SESS_HISTORY_MAX; i++)
        free(s->hist[i]);
    free(s->hist);
    s->hist = NULL;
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
    geom_pair g;
    int rc = geom_compute(p, &g, err);
    if (rc != SD_OK)
        return rc;
    s->params = *p;
    s->geom = g;
    return SD_OK;
}

void
sess_history_add(struct session *s, const char *line)
{
    size_t slot = s->hist_total % SESS_HISTORY_MAX;
    free(s->hist[slot]);
    s->hist[slot] = xstrdup(line);
    s->hist_total++;
    if (s->hist_n < SESS_HISTORY_MAX)
        s->hist_n++;
}
