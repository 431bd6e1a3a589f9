/* textplot.c - text plots with the session's width and charset. */
#include <config.h>
#include "textplot.h"

#include <langinfo.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <unistd.h>
#include "session.h"

/* The width of out: the terminal's own size when out is a terminal, asked
 * at every plot so that a window resized at the prompt is followed (a
 * $COLUMNS inherited from the shell, or one readline exported at start,
 * would be stale then); $COLUMNS when out is a pipe or a file; else 80. */
static int
term_width(FILE *out)
{
    int fd = fileno(out);
    if (fd >= 0 && isatty(fd)) {
        struct winsize ws;
        if (ioctl(fd, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0)
            return ws.ws_col;
        return 80;
    }
    const char *c = getenv("COLUMNS");
    if (c != NULL && atoi(c) > 0)
        return atoi(c);
    return 80;
}

static int
utf8_locale(void)
{
    const char *cs = nl_langinfo(CODESET);
    return cs != NULL && (strcmp(cs, "UTF-8") == 0 || strcmp(cs, "utf8") == 0);
}

void
textplot_setup(struct session *s, tplot_opts *o)
{
    o->width = term_width(s->out);
    if (o->width < 30)
        o->width = 30;    /* the narrowest frame tplot draws */
    if (o->width > 200)
        o->width = 200;
    switch (s->params.charset) {
    case SD_CHARSET_BRAILLE:
        o->charset = TPLOT_BRAILLE;
        break;
    case SD_CHARSET_ASCII:
        o->charset = TPLOT_ASCII;
        break;
    default:
        o->charset = utf8_locale() ? TPLOT_BRAILLE : TPLOT_ASCII;
    }
}

int
textplot_print(struct session *s, tplot_opts *o, const tplot_series *sr, size_t ns)
{
    char *txt = tplot_render(o, sr, ns);
    if (txt == NULL) {
        sess_error(s, "out of memory drawing the plot");
        return -1;
    }
    fputs(txt, s->out);
    free(txt);
    return 0;
}

void
textplot_title_params(const struct session *s, char *buf, size_t n)
{
    const sd_params *p = &s->params;
    static const char *const imp[] = {"off", "boundary", "full"};
    snprintf(buf, n, "Fm=%g omega=%g xi=%g eps=%g D=%g impacts %s", p->Fm, p->omega, p->xi,
             p->eps, p->D, imp[p->impacts]);
}
