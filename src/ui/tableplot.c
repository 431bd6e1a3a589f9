/* tableplot.c - text plots of result tables (see tableplot.h). */
#include <config.h>
#include "tableplot.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "session.h"
#include "table.h"
#include "textplot.h"
#include "util.h"

int
tableplot(struct session *s, const struct table *t, const char *xcol, const char *const *ycols,
          int ny, const char *tagprefix)
{
    static const char marks[] = "*+ox#%";
    int xc = table_column(t, xcol);
    if (xc < 0 || ny < 1 || ny > 6) {
        sess_error(s, "internal: no column '%s' to plot", xcol);
        return -1;
    }
    tplot_opts o;
    tplot_opts_init(&o);
    textplot_setup(s, &o);
    o.height = s->params.plot_height;
    /* Up to 2 n points per series: a NaN break may follow every row. */
    size_t cap = 2 * t->nrows + 2;
    double *xs = xcalloc((size_t)ny * cap, sizeof *xs);
    double *ys = xcalloc((size_t)ny * cap, sizeof *ys);
    tplot_series sr[6];
    char legend[400] = "", ylab[200] = "", xlab[80], title[400], pars[200];
    for (int k = 0; k < ny; k++) {
        int yc = table_column(t, ycols[k]);
        if (yc < 0) {
            free(xs);
            free(ys);
            sess_error(s, "internal: no column '%s' to plot", ycols[k]);
            return -1;
        }
        size_t n = 0;
        double xprev = -INFINITY;
        for (size_t r = 0; r < t->nrows; r++) {
            if (tagprefix != NULL && (t->tag[r] == NULL
                                      || strncmp(t->tag[r], tagprefix, strlen(tagprefix)) != 0))
                continue;
            double xv = t->v[r * (size_t)t->ncols + xc], yv = t->v[r * (size_t)t->ncols + yc];
            if (xv <= xprev && n > 0) {
                xs[k * cap + n] = NAN;
                ys[k * cap + n] = NAN;
                n++;
            }
            xs[k * cap + n] = xv;
            ys[k * cap + n] = yv;
            n++;
            xprev = xv;
        }
        char mark = marks[k];
        sr[k].x = xs + k * cap;
        sr[k].y = ys + k * cap;
        sr[k].n = n;
        sr[k].style = TPLOT_LINE;
        sr[k].mark = mark;
        /* In braille every dot looks alike: later series mark cells. */
        sr[k].cellmark = (o.charset == TPLOT_BRAILLE && k > 0) ? mark : 0;
        if (sr[k].cellmark)
            sr[k].style = TPLOT_SCATTER;
        char item[80];
        snprintf(item, sizeof item, "%s%s %s", k ? "   " : "",
                 o.charset == TPLOT_BRAILLE && k == 0 ? "dots" : (char[2]){mark, 0}, ycols[k]);
        strncat(legend, item, sizeof legend - strlen(legend) - 1);
        if (k == 0 && ny == 1)
            snprintf(ylab, sizeof ylab, "%s%s%s%s", ycols[k], t->unit[yc][0] ? " (" : "",
                     t->unit[yc], t->unit[yc][0] ? ")" : "");
        else if (k == 0)
            snprintf(ylab, sizeof ylab, "%s", t->unit[yc][0] ? t->unit[yc] : "value");
    }
    snprintf(xlab, sizeof xlab, "%s%s%s%s", xcol, t->unit[xc][0] ? " (" : "", t->unit[xc],
             t->unit[xc][0] ? ")" : "");
    textplot_title_params(s, pars, sizeof pars);
    snprintf(title, sizeof title, "%s", t->title);
    o.title = title;
    o.xlabel = xlab;
    o.ylabel = ylab;
    int rc = textplot_print(s, &o, sr, (size_t)ny);
    if (rc == 0)
        fprintf(s->out, "%s\n", legend);
    free(xs);
    free(ys);
    return rc;
}
