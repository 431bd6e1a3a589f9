/* plot-text.c - the parts of a figure before gnuplot sees it: the columns
 * drawn, their symbols and labels, the series and their style. */
#include <config.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "plot-int.h"
#include "util.h"

/* Symbols of columns (legend entries and default axis labels); a column
 * not listed is shown by its name, escaped. */
static const char *const col_symbols[][2] = {
    {"k", "{/:Italic k}"}, {"k1", "{/:Italic k}_1"}, {"k2", "{/:Italic k}_2"},
    {"k_uncoupled", "uncoupled"}, {"k_coupled", "coupled"},
    {"L1", "{/:Italic L}_1"}, {"L2", "{/:Italic L}_2"},
    {"L1_linear", "{/:Italic L}_1 linear"}, {"L1_stiffness", "{/:Italic L}_1 stiffness"},
    {"L1_coupled", "{/:Italic L}_1 coupled"}, {"L2_linear", "{/:Italic L}_2 linear"},
    {"L2_stiffness", "{/:Italic L}_2 stiffness"}, {"L2_coupled", "{/:Italic L}_2 coupled"},
    {"mu1", "{/:Italic \xce\xbc}_1"}, {"mu2", "{/:Italic \xce\xbc}_2"},
    {"F_energy", "{/:Italic F} energy"}, {"F_impulse", "{/:Italic F} impulse"},
    {"F_ode", "{/:Italic F} contact ODE"}, {"T_imp", "{/:Italic T} energy"},
    {"t_impulse", "{/:Italic T} impulse"}, {"T_ode", "{/:Italic T} contact ODE"},
    {"x", SYM_X}, {"v", SYM_V}, {"force", "force " SYM_F}, {"tau", SYM_TAU},
    {"mode", "contact mode"}, {"omega", "{/:Italic \xcf\x89}"}, {"xi", "{/:Italic \xce\xbe}"},
    {"eps", "{/:Italic \xce\xb5}"}, {"Fm", "{/:Italic F}_m"}, {"D", "{/:Italic D\xcc\x84}"},
    {"lambda", "{/:Italic \xce\xbb}_1"}, {"speed", "{/:Italic n}_1"},
    {"t", SYM_T}, {"dte", SYM_XE}, {"vel", SYM_VE}, {"F", "force " SYM_FE},
};

/* Symbols of the key parameters. */
static const char *const par_symbols[][2] = {
    {"Fm", "{/:Italic F}_m"}, {"omega", "{/:Italic \xcf\x89}"}, {"xi", "{/:Italic \xce\xbe}"},
    {"eps", "{/:Italic \xce\xb5}"}, {"D", "{/:Italic D\xcc\x84}"}, {"z1", "{/:Italic z}_1"},
    {"z2", "{/:Italic z}_2"}, {"module", "{/:Italic m}"}, {"kappa", "{/:Italic \xce\xba}"},
    {"speed", "{/:Italic n}_1"}, {"power", "{/:Italic P}"}, {"torque", "{/:Italic T}_1"},
    {"backlash", "{/:Italic b}"}, {"static_te", "{/:Italic e}_a"},
    /* The lubricant as `show` names it (Xu et al.'s nu_0, the inlet
     * dynamic viscosity, and S, the composite RMS roughness: not R_a,
     * which is an arithmetic mean). */
    {"viscosity", "{/:Italic \xce\xbd}_0"}, {"roughness", "{/:Italic S}"},
    {"restitution", "{/:Italic e}"}, {"contact_index", "{/:Italic n}"},
    {"hub_ratio", "{/:Italic r}_{int}/{/:Italic r}_f"}, {"impact_damping", "{/:Italic c}_v"},
    {"pulse_scale", "{/:Italic a}_{S1}"}, {"impact_k", "{/:Italic k}_{imp}"},
    {"lsr", "load sharing"}, {"damping_law", "damping law"}, {"preload", "preload"},
    {"xi_factor", "{/:Italic c}_{\xce\xbe}"},
};

/* ===================== Columns ===================== */

static int
col_index(const struct table *t, const char *name, size_t len)
{
    for (int c = 0; c < t->ncols; c++)
        if (strlen(t->col[c]) == len && strncmp(t->col[c], name, len) == 0)
            return c;
    return -1;
}

/* The first column of "a|b|..." that t holds, or -1. */
int
col_alt(const struct table *t, const char *alts)
{
    for (const char *p = alts; *p;) {
        size_t len = strcspn(p, "|");
        int c = col_index(t, p, len);
        if (c >= 0)
            return c;
        p += len + (p[len] == '|');
    }
    return -1;
}

static int
col_has_data(const struct table *t, int c)
{
    for (size_t r = 0; r < t->nrows; r++)
        if (isfinite(t->v[r * (size_t)t->ncols + c]))
            return 1;
    return 0;
}

/* Add the columns of a space-separated list that t holds with data. */
void
add_cols(struct plot_cols *pc, const struct table *t, const char *list, int kind)
{
    for (const char *p = list; p != NULL && *p;) {
        p += strspn(p, " ");
        size_t len = strcspn(p, " ");
        int c = len > 0 ? col_index(t, p, len) : -1;
        if (c >= 0 && c != pc->x && pc->n < TABLE_MAX_COLS && col_has_data(t, c)) {
            pc->y[pc->n] = c;
            pc->kind[pc->n++] = kind;
        }
        p += len;
    }
}

/* Is word one of the space-separated list? */
int
in_list(const char *list, const char *word)
{
    size_t len = strlen(word);
    for (const char *p = list; p != NULL && *p;) {
        p += strspn(p, " ");
        size_t l = strcspn(p, " ");
        if (l == len && strncmp(p, word, len) == 0)
            return 1;
        p += l;
    }
    return 0;
}

int
skip_row(const struct plot_spec *sp, const struct table *t, size_t r)
{
    return sp->skip_tag != NULL && t->tag != NULL && t->tag[r] != NULL
           && strncmp(t->tag[r], sp->skip_tag, strlen(sp->skip_tag)) == 0;
}

double
cell(const struct table *t, size_t r, int c)
{
    return t->v[r * (size_t)t->ncols + c];
}

/* The tag of row r ("" for none). */
const char *
tag_of(const struct table *t, size_t r)
{
    return t->tag != NULL && t->tag[r] != NULL ? t->tag[r] : "";
}

/* ===================== Text ===================== */

/* The symbol of a name in a two-column list, or NULL. */
static const char *
symbol_of(const char *const (*list)[2], size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(list[i][0], name) == 0)
            return list[i][1];
    return NULL;
}

/* Append s to buf escaped as enhanced text (a table's own words). */
static void
append_plain(char *buf, size_t n, const char *s)
{
    size_t len = strlen(buf);
    for (; *s && len + 3 < n; s++) {
        if (strchr("^_@&~{}", *s) != NULL)
            buf[len++] = '\\';
        buf[len++] = *s;
    }
    buf[len] = '\0';
}

/* A column's legend entry or default label: its symbol, else its name. */
void
col_markup(char *buf, size_t n, const char *col)
{
    const char *sym = symbol_of(col_symbols, sizeof col_symbols / sizeof col_symbols[0], col);
    buf[0] = '\0';
    if (sym != NULL)
        snprintf(buf, n, "%s", sym);
    else
        append_plain(buf, n, col);
}

/* The quantity of `plot history VAR` on its axis. */
const char *
var_label(const char *var)
{
    static const char *const labels[][2] = {
        {"x", "displacement " SYM_X}, {"v", "velocity " SYM_V}, {"force", "force " SYM_F},
        {"k", "mesh stiffness {/:Italic k}/{/:Italic k}_{av}"}, {"mode", "contact mode"},
        {"dte", "transmission error " SYM_XE}, {"vel", "velocity " SYM_VE},
        {"F", "force " SYM_FE},
    };
    const char *l = symbol_of(labels, sizeof labels / sizeof labels[0], var);
    return l;
}

/* A table's unit as printed: micro as the sign, not 'u'. */
void
unit_text(char *buf, size_t n, const char *unit)
{
    if (unit[0] == 'u' && unit[1] != '\0' && strchr("smgmN", unit[1]) != NULL)
        snprintf(buf, n, "\xc2\xb5%s", unit + 1);
    else
        snprintf(buf, n, "%s", unit);
}

/* "quantity (10^{e} unit)": the unit, and the power of ten the axis is
 * divided by (scale 1: none; a dimensionless axis shows only the power). */
void
axis_label(char *buf, size_t n, const char *quantity, const struct table *t, int c,
           double scale)
{
    char q[200], u[48], sc[32] = "";
    if (quantity != NULL)
        snprintf(q, sizeof q, "%s", quantity);
    else
        col_markup(q, sizeof q, t->col[c]);
    unit_text(u, sizeof u, t->unit[c]);
    if (scale != 1.0)
        snprintf(sc, sizeof sc, "10^{%.0f}%s", log10(scale), u[0] ? " " : "");
    if (u[0] || sc[0])
        snprintf(buf, n, "%s (%s%s)", q, sc, u);
    else
        snprintf(buf, n, "%s", q);
}

/* The compact key: "z_1 = 21, z_2 = 26, m = 5 mm" for the spec's
 * parameters (those named in skip, a space-separated list, left out; a mode such as impacts only
 * when it is not the default), as enhanced text. */
void
param_key(const struct session *s, const struct plot_spec *sp, const char *skip, char *out,
          size_t n)
{
    size_t len = 0;
    out[0] = '\0';
    for (const char *p = sp->params; p != NULL && *p && len + 1 < n;) {
        p += strspn(p, " ");
        size_t l = strcspn(p, " ");
        if (l == 0)
            break;
        char word[64], val[48], unit[24];
        snprintf(word, sizeof word, "%.*s", (int)l, p);
        p += l;
        char *eq = strchr(word, '=');
        const char *label = word, *name = word;
        if (eq != NULL) {
            *eq = '\0';
            name = eq + 1;
        }
        if (skip != NULL && in_list(skip, name))
            continue;
        const param_desc *d = params_lookup(name, NULL);
        if (d == NULL)
            continue;         /* a spec naming no parameter: leave it out */
        params_format(&s->params, d, val, sizeof val);
        /* A unit follows numbers only (not "event", "derived", ...); four
         * digits are enough for a key (the script's comments have all). */
        int numeric = strchr("0123456789+-.", val[0]) != NULL;
        char *end;
        double x = strtod(val, &end);
        if (numeric && end != val && isfinite(x))
            snprintf(val, sizeof val, "%.4g%s", x, end);
        unit_text(unit, sizeof unit, numeric && d->dim != SD_DIM_NONE ? d->unit : "");
        const char *sym = symbol_of(par_symbols, sizeof par_symbols / sizeof par_symbols[0],
                                    label);
        char lab[80] = "";
        if (sym != NULL)
            snprintf(lab, sizeof lab, "%s", sym);
        else
            append_plain(lab, sizeof lab, label);
        char dflt[48];
        params_format_default(d, dflt, sizeof dflt);
        if (numeric)
            len += (size_t)snprintf(out + len, n - len, "%s%s = %s%s%s", len ? ", " : "", lab,
                                    val, unit[0] ? " " : "", unit);
        else if (strcmp(val, dflt) != 0)   /* a mode: named when not the default */
            len += (size_t)snprintf(out + len, n - len, "%s%s %s", len ? ", " : "", lab, val);
        if (len >= n)
            len = n - 1;
    }
}

/* ===================== Series ===================== */

struct series *
series_add(struct figure *f, const char *title, const char *with)
{
    if (f->n == PLOT_MAX_SERIES)
        return NULL;
    struct series *sr = &f->sr[f->n++];
    memset(sr, 0, sizeof *sr);
    snprintf(sr->title, sizeof sr->title, "%s", title);
    snprintf(sr->with, sizeof sr->with, "%s", with);
    return sr;
}

void
series_point(struct series *sr, double x, double y)
{
    if (sr->n == sr->cap) {
        sr->cap = sr->cap ? 2 * sr->cap : 256;
        sr->x = xrealloc(sr->x, sr->cap * sizeof *sr->x);
        sr->y = xrealloc(sr->y, sr->cap * sizeof *sr->y);
    }
    sr->x[sr->n] = x;
    sr->y[sr->n++] = y;
}

/* A break in the line (an empty line in the data block). */
static void
series_break(struct series *sr)
{
    if (sr->n > 0 && isfinite(sr->x[sr->n - 1]))
        series_point(sr, NAN, NAN);
}

void
figure_free(struct figure *f)
{
    for (int i = 0; i < f->n; i++) {
        free(f->sr[i].x);
        free(f->sr[i].y);
    }
}

/* Real points of a series (not breaks). */
size_t
series_count(const struct series *sr)
{
    size_t k = 0;
    for (size_t i = 0; i < sr->n; i++)
        k += isfinite(sr->x[i]) != 0;
    return k;
}

/* Series that coincide (the same points, to 1e-9 of their largest value)
 * are drawn once, the key naming them all ("meshing-in, meshing-out"): a
 * key must not promise a curve that lies hidden under another. */
void
figure_merge_equal(struct figure *f)
{
    for (int i = 0; i < f->n; i++)
        for (int j = i + 1; j < f->n; j++) {
            const struct series *a = &f->sr[i], *b = &f->sr[j];
            if (a->n != b->n || a->n == 0 || a->y2 != b->y2 || a->lambda || b->lambda
                || a->impulses || b->impulses)
                continue;
            double big = 0.0;
            for (size_t k = 0; k < a->n; k++)
                if (isfinite(a->y[k]))
                    big = fmax(big, fabs(a->y[k]));
            double tol = 1e-9 * big;
            size_t k = 0;
            for (; k < a->n; k++) {
                int fa = isfinite(a->x[k]) && isfinite(a->y[k]);
                int fb = isfinite(b->x[k]) && isfinite(b->y[k]);
                if (fa != fb || (fa && (a->x[k] != b->x[k] || fabs(a->y[k] - b->y[k]) > tol)))
                    break;
            }
            if (k < a->n)
                continue;
            struct series *keep = &f->sr[i];
            size_t len = strlen(keep->title);
            if (len + 2 + strlen(b->title) < sizeof keep->title)
                snprintf(keep->title + len, sizeof keep->title - len, ", %s", b->title);
            free(f->sr[j].x);
            free(f->sr[j].y);
            memmove(&f->sr[j], &f->sr[j + 1], (size_t)(f->n - j - 1) * sizeof f->sr[0]);
            f->n--;
            j--;
        }
}

/* ===================== Style ===================== */

/* The "with ..." clause of drawn column kind (0 main, 1 thin, 2 right-hand
 * axis) as series number k, line type k + 1 of the house palette; marked
 * points change shape from series to series (the line type's own), so
 * that coinciding curves stay distinguishable. */
static void
style_of(char *buf, size_t n, const struct plot_spec *sp, int kind, int k, double dot_ps)
{
    int lt = k + 1;
    if (kind == 1) {
        snprintf(buf, n, "with lines lt %d lw 1 dt 2", lt);
        return;
    }
    switch (sp->style) {
    case PS_LINESPOINTS:
        snprintf(buf, n, "with linespoints lt %d lw 1.5%s ps 0.8", lt, kind == 2 ? " dt 2" : "");
        break;
    case PS_POINTS:
        snprintf(buf, n, "with points lt %d pt 7 ps 0.5", lt);
        break;
    case PS_DOTS:
        snprintf(buf, n, "with points lt %d pt 7 ps %.3g", lt, dot_ps);
        break;
    default:
        snprintf(buf, n, "with lines lt %d lw %s%s", lt, k == 0 ? "1.5" : "1.25",
                 kind == 2 ? " dt 2" : "");
        break;
    }
}

/* The point size of a bifurcation cloud: a point about as wide as the
 * spacing of the nparam parameter values across the plot (about 80 % of
 * the figure's width; 0.6 of it, as the outline adds a line width), so
 * that 201 values read as separate columns and 2001 as a dense band;
 * between 1.2 device units (a pixel or a point, no smaller: it would
 * vanish) and 2.4.  A filled circle at ps 1 is about 6
 * units across on the cairo and svg terminals (measured: 61 pixels at ps
 * 10). */
static double
dot_size(const struct gp_target *tg, size_t nparam)
{
    double w = tg->width > 0 ? tg->width : GP_PIXELS_W;
    double spacing = 0.8 * w / (double)(nparam > 0 ? nparam : 1);
    double d = fmin(2.4, fmax(1.2, 0.6 * spacing));
    return floor(1000.0 * d / 6.0 + 0.5) / 1000.0;
}

/* Distinct tags of the rows (in order of first appearance); "" for none. */
int
distinct_tags(const struct plot_spec *sp, const struct table *t, const char **tags, int max)
{
    int n = 0;
    for (size_t r = 0; r < t->nrows; r++) {
        if (skip_row(sp, t, r))
            continue;
        const char *tg = tag_of(t, r);
        int k = 0;
        while (k < n && strcmp(tags[k], tg) != 0)
            k++;
        if (k == n) {
            if (n == max)
                return -1;
            tags[n++] = tg;
        }
    }
    return n;
}

/* ===================== The series of each figure ===================== */

/* The window's rows of the impact episode chosen (rows lo..hi of the
 * history table, contiguous samples in an impact mode), with as many rows
 * of context on each side (at least 3).  0, or -1 when there is none. */
int
pick_episode(struct session *s, const struct table *t, long which, size_t *lo, size_t *hi,
             size_t *e0, size_t *e1)
{
    int cm = col_index(t, "mode", 4), cf = col_index(t, "force", 5);
    long k = 0;
    double best = -1.0;
    int found = 0;
    for (size_t r = 0; r < t->nrows;) {
        int m = (int)cell(t, r, cm);
        if (m != INTEG_IMPACT_D && m != INTEG_IMPACT_K) {
            r++;
            continue;
        }
        size_t a = r;
        double peak = 0.0;
        while (r < t->nrows && ((int)cell(t, r, cm) == INTEG_IMPACT_D
                                || (int)cell(t, r, cm) == INTEG_IMPACT_K)) {
            peak = fmax(peak, fabs(cell(t, r, cf)));
            r++;
        }
        k++;
        if ((which > 0 && k == which) || (which == 0 && peak > best)) {
            best = peak;
            *lo = a;
            *hi = r - 1;
            found = 1;
        }
    }
    if (!found) {
        if (which > 0 && k > 0)
            sess_error(s, "plot: episode %ld: the window holds %ld impact episodes", which, k);
        else
            sess_error(s, "plot: no boundary-impact episode in the window: choose one with "
                          "--from and --periods, `set keep N` to keep more, or `run "
                          "--from-rest` to see the start-up");
        return -1;
    }
    *e0 = *lo;
    *e1 = *hi;
    size_t w = *hi - *lo + 1, pad = w > 3 ? w : 3;
    *lo = *lo > pad ? *lo - pad : 0;
    *hi = *hi + pad < t->nrows ? *hi + pad : t->nrows - 1;
    return 0;
}

/*
 * Lines, points: one series per drawn column (times each tag with
 * PF_BY_TAG).  Absent values (NaN, a pair not in contact) are left out and
 * the line breaks across them; with PF_BREAK_X it also breaks where x
 * repeats or goes back, as at a switch instant, whose left and right
 * limits are rows of their own.
 */
int
table_series(struct session *s, struct figure *f, const struct gp_target *tg,
             const struct plot_spec *sp, const struct table *t, const struct plot_cols *pc,
             size_t r0, size_t r1)
{
    const char *tags[PLOT_MAX_SERIES];
    int ntags = 1;
    tags[0] = "";
    if (sp->flags & PF_BY_TAG) {
        ntags = distinct_tags(sp, t, tags, PLOT_MAX_SERIES);
        if (ntags < 0 || ntags * pc->n > PLOT_MAX_SERIES - 4) {
            sess_error(s, "plot: too many series (more than %d)", PLOT_MAX_SERIES - 4);
            return -1;
        }
    }
    /* Bifurcation: the sweep directions apart, and the number of
     * parameter values for the point size. */
    int cdir = (sp->flags & PF_LAMBDA) ? col_index(t, "dir", 3) : -1;
    size_t nparam = 0;
    for (size_t r = r0; r <= r1 && r < t->nrows; r++)
        if (r == r0 || cell(t, r, pc->x) != cell(t, r - 1, pc->x))
            nparam++;
    int ndir = 1;
    if (cdir >= 0)
        for (size_t r = r0; r <= r1 && r < t->nrows; r++)
            if (cell(t, r, cdir) != cell(t, r0, cdir))
                ndir = 2;
    if (ndir == 2)
        nparam /= 2;
    double dps = dot_size(tg, nparam);
    for (int k = 0; k < ntags; k++)
        for (int d = 0; d < ndir; d++)
            for (int i = 0; i < pc->n; i++) {
                char title[200] = "", with[120], sym[120];
                col_markup(sym, sizeof sym, t->col[pc->y[i]]);
                if (ndir == 2)
                    snprintf(title, sizeof title, "%s", d == 0 ? "up" : "down");
                else if (sp->flags & PF_PHASE)
                    snprintf(title, sizeof title, "orbit");
                else if (!(sp->flags & PF_BY_TAG))
                    snprintf(title, sizeof title, "%s", sym);
                else if (pc->n == 1 && tags[k][0])
                    append_plain(title, sizeof title, tags[k]);
                else if (pc->n == 1)
                    snprintf(title, sizeof title, "%s", sym);
                else {
                    snprintf(title, sizeof title, "%s ", sym);
                    append_plain(title, sizeof title, tags[k]);
                }
                style_of(with, sizeof with, sp, pc->kind[i], f->n, dps);
                struct series *sr = series_add(f, title, with);
                sr->y2 = pc->kind[i] == 2;
                sr->points = sp->style == PS_POINTS || sp->style == PS_DOTS;
                double xprev = NAN, dir0 = cdir >= 0 ? cell(t, r0, cdir) : 0;
                int gap = 0;
                for (size_t r = r0; r <= r1 && r < t->nrows; r++) {
                    if (skip_row(sp, t, r))
                        continue;
                    if ((sp->flags & PF_BY_TAG) && strcmp(tag_of(t, r), tags[k]) != 0) {
                        /* The kv figure's classes share the speed axis: a
                         * stretch of another class is a gap in this one. */
                        if (sp->flags & PF_TAG_GAPS)
                            gap = 1;
                        continue;
                    }
                    if (ndir == 2 && (cell(t, r, cdir) == dir0) != (d == 0))
                        continue;
                    double x = cell(t, r, pc->x), y = cell(t, r, pc->y[i]);
                    int jump = (sp->flags & PF_BREAK_X) && x <= xprev;
                    xprev = x;
                    if (!isfinite(x) || !isfinite(y)) {
                        gap = 1;
                        continue;
                    }
                    if (gap || jump)
                        series_break(sr);
                    series_point(sr, x, y);
                    gap = 0;
                }
            }
    return 0;
}

/* The extras of the trajectory figures, over the window w. */
void
traj_extras(struct session *s, struct figure *f, const struct plot_spec *sp,
            const struct dyn_window *w, const char *var, double tau_lo, double tau_hi)
{
    const traj *tr = &s->tr;
    char with[120];
    /* In engineering units the extras are scaled as the table's columns:
     * tau to ms, x to um, x' to m/s, a force to N. */
    double sc[4] = {1.0, 1.0, 1.0, 1.0};
    const int eng = (sp->flags & PF_ENG) != 0;
    if (eng && !dyn_eng_scales(s, sc))
        return;
    if (sp->flags & PF_PHASE) {
        /* The Poincare points of the window on the orbit. */
        snprintf(with, sizeof with, "with points lt 3 pt 7 ps 0.9");
        struct series *pcs = series_add(f, "Poincar\xc3\xa9 points", with);
        const traj_point *pt = traj_points(tr);
        for (size_t i = 0; pcs != NULL && i < traj_npoints(tr); i++)
            if (pt[i].m >= w->from && pt[i].m <= w->to)
                series_point(pcs, pt[i].x * sc[1], pt[i].v * sc[2]);
        if (pcs != NULL)
            pcs->points = 1;
        /* The backlash boundaries x = -D and x = D across the velocities,
         * each where the orbit comes near it (within a quarter of the
         * orbit's width): a boundary far from the motion would only
         * stretch the axis to a line at its edge. */
        double vlo = INFINITY, vhi = -INFINITY, xlo = INFINITY, xhi = -INFINITY;
        for (int i = 0; i < f->n; i++)
            for (size_t j = 0; j < f->sr[i].n; j++)
                if (isfinite(f->sr[i].y[j]) && isfinite(f->sr[i].x[j])) {
                    vlo = fmin(vlo, f->sr[i].y[j]);
                    vhi = fmax(vhi, f->sr[i].y[j]);
                    xlo = fmin(xlo, f->sr[i].x[j]);
                    xhi = fmax(xhi, f->sr[i].x[j]);
                }
        double D = s->params.D * sc[1], room = 0.25 * fmax(xhi - xlo, 1e-3 * fabs(D));
        int near[2] = {-D >= xlo - room && -D <= xhi + room, D >= xlo - room && D <= xhi + room};
        if (isfinite(vlo) && (near[0] || near[1])) {
            snprintf(with, sizeof with, "with lines lc rgb \"#808080\" lw 1 dt 3");
            /* x = -+D-bar D_c, D_c = b/2: in engineering units the
             * half-backlash b/2 when D-bar is 1. */
            const char *sym = !eng ? "{/:Italic D\xcc\x84}"
                              : s->params.D == 1.0 ? "{/:Italic b}/2"
                                                   : "{/:Italic D\xcc\x84 b}/2";
            char title[120];
            snprintf(title, sizeof title, "backlash %s%s",
                     near[0] && near[1] ? "\xc2\xb1" : near[0] ? "\xe2\x88\x92" : "", sym);
            struct series *b = series_add(f, title, with);
            for (int k = 0; b != NULL && k < 2; k++)
                if (near[k]) {
                    series_break(b);
                    series_point(b, k ? D : -D, vlo);
                    series_point(b, k ? D : -D, vhi);
                }
        }
    }
    if ((sp->flags & PF_SWITCHES) && var != NULL
        && strcmp(var, eng ? "F" : "force") == 0) {
        /* The switching-impact peaks (S0 diagnostics) of the window, as
         * impulses at their instants. */
        snprintf(with, sizeof with, "with impulses lt 3 lw 1.25 dt 1");
        struct series *e = series_add(f, "switching impacts {/:Italic f}_{sw}", with);
        if (e != NULL)
            e->impulses = 1;
        for (size_t i = 0; e != NULL && i < traj_nevents(tr); i++) {
            const integ_event *ev = traj_event_at(tr, i);
            if (ev->type == INTEG_EV_SWITCH && ev->tau * sc[0] >= tau_lo
                && ev->tau * sc[0] <= tau_hi && isfinite(ev->f_sw))
                series_point(e, ev->tau * sc[0], ev->f_sw * sc[3]);
        }
        if (e != NULL && e->n == 0)
            f->n--;
    }
}

/* The exponent panel of a bifurcation diagram: one value per parameter
 * value and direction (the table repeats it on each point's row). */
void
lambda_series(struct figure *f, const struct table *t, int cx)
{
    int cl = col_index(t, "lambda", 6), cdir = col_index(t, "dir", 3);
    if (cl < 0 || !col_has_data(t, cl))
        return;
    int ndir = 0;
    double dirs[2];
    for (size_t r = 0; r < t->nrows && ndir < 2; r++) {
        double d = cdir >= 0 ? cell(t, r, cdir) : 0;
        if (ndir == 0 || d != dirs[0])
            dirs[ndir++] = d;
    }
    /* The line of each direction first, then their isolated points, so
     * that a figure short of series keeps the lines. */
    struct series *line[2] = {NULL, NULL};
    for (int k = 0; k < ndir; k++) {
        char with[80];
        snprintf(with, sizeof with, "with lines lt %d lw 1.25", k + 1);
        struct series *sr = series_add(f, ndir == 2 ? (k == 0 ? "up" : "down") : "", with);
        if (sr == NULL)
            break;
        line[k] = sr;
        sr->lambda = 1;
        double xprev = NAN;
        for (size_t r = 0; r < t->nrows; r++) {
            if (cdir >= 0 && cell(t, r, cdir) != dirs[k])
                continue;
            double x = cell(t, r, cx), l = cell(t, r, cl);
            if (x == xprev)
                continue;
            xprev = x;
            if (isfinite(x) && isfinite(l))
                series_point(sr, x, l);
            else
                series_break(sr);
        }
    }
    /* Without --lyap a sweep has exponents only at its non-periodic
     * points: one between periodic ones is a line of no length, so the
     * values with no neighbour are also drawn as points. */
    for (int k = 0; k < ndir && line[k] != NULL; k++) {
        const struct series *sr = line[k];
        struct series *iso = NULL;
        for (size_t j = 0; j < sr->n; j++) {
            if (!isfinite(sr->x[j]) || (j > 0 && isfinite(sr->x[j - 1]))
                || (j + 1 < sr->n && isfinite(sr->x[j + 1])))
                continue;
            if (iso == NULL) {
                char pw[80];
                snprintf(pw, sizeof pw, "with points lt %d pt 7 ps 0.6", k + 1);
                if ((iso = series_add(f, "", pw)) == NULL)
                    return;
                iso->lambda = 1;
                iso->points = 1;
            }
            series_point(iso, sr->x[j], sr->y[j]);
        }
        /* A line of isolated values alone draws nothing: its key entry
         * goes to the points, with their marker. */
        int segment = 0;
        for (size_t j = 1; j < sr->n && !segment; j++)
            segment = isfinite(sr->x[j - 1]) && isfinite(sr->x[j]);
        if (iso != NULL && !segment) {
            snprintf(iso->title, sizeof iso->title, "%s", sr->title);
            line[k]->title[0] = '\0';
        }
    }
}
