/* view.c - the full-screen explorer (see view.h). */
#include <config.h>
#include "view.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "core/integrate.h"
#include "core/operating.h"
#include "core/params.h"
#include "core/trajectory.h"
#include "dyn.h"
#include "session.h"
#include "sweepui.h"
#include "textplot.h"
#include "tplot.h"
#include "tplot-curses.h"
#include "util.h"

#ifdef HAVE_NCURSES

/* ===================== Constants ===================== */

enum { PANE_PHASE, PANE_POINCARE, PANE_FORCE, PANE_SWEEP, PANE_N };
static const char *const pane_names[PANE_N] = {"phase", "poincare", "force", "sweep"};

/* The parameters the keys nudge, and their first steps. */
#define VIEW_NKNOBS 6
static const char *const knob_names[VIEW_NKNOBS] = {"Fm", "omega", "xi", "eps", "D", "impacts"};
static const double knob_step0[VIEW_NKNOBS] = {0.05, 0.01, 0.01, 0.01, 0.05, 1.0};
/* Under mapping operating omega, Fm and eps (and xi with mesh_damping)
 * follow from the operating point (MODEL.md 6.7): the keys nudge what they
 * follow from, in storage units (N m, rpm, m, N s/m). */
static const char *const knob_op_names[VIEW_NKNOBS] = {"torque", "speed", "xi", "static_te", "D",
                                                       "impacts"};
static const double knob_op_step0[VIEW_NKNOBS] = {10.0, 100.0, 0.01, 0.5e-6, 0.05, 1.0};
#define VIEW_CMESH_STEP0 100.0  /* mesh_damping, N s/m */

#define VIEW_FORCE_PERIODS 8  /* forcing periods shown by the force pane */
#define VIEW_PHASE_MAX 200000 /* latest history samples drawn by the phase pane */
#define VIEW_STEP_MIN 1e-9    /* smallest nudge ([ stops there) */
#define VIEW_TWO_PI 6.283185307179586
#define VIEW_SLICE_MAX 64     /* most periods run between two looks at the keyboard */
#define VIEW_SLICE_SEC 0.02   /* wanted duration of a slice, seconds */
#define VIEW_FRAME_SEC 0.08   /* least time between two redraws while running */
#define VIEW_IDLE_MS 100      /* keyboard poll while nothing runs (Ctrl-C is seen) */
#define VIEW_MIN_COLS 30      /* smallest usable screen */
#define VIEW_MIN_LINES 12
#define CTRL(c) ((c) & 0x1f)

/* A parameter's display unit over its storage unit. */
static double
unit_factor(const param_desc *d)
{
    double f = 1.0;
    if (d->dim != SD_DIM_NONE && d->unit[0] != '\0' && params_unit_factor(d->dim, d->unit, &f) != 0)
        f = 1.0;
    return f;
}

/* The words of an enum or a REALENUM (a REALENUM holds a number at this
 * mode). */
static int
word_count(const param_desc *d)
{
    int n = 0;
    while (d->words != NULL && d->words[n] != NULL)
        n++;
    return n;
}

/* The explorer's state for one `view` command. */
struct view {
    struct session *s;        /* the session explored (parameters, model, trajectory) */
    const param_desc *knob[VIEW_NKNOBS]; /* descriptors of knob_names */
    double step[VIEW_NKNOBS]; /* nudge of each knob */
    int sel;                  /* selected knob */
    int zoom;                 /* -1: every pane; else the pane shown alone */
    int help;                 /* 1 while the key list is shown */
    int charset;              /* TPLOT_ASCII or TPLOT_BRAILLE */
    int64_t goal;             /* periods still to integrate */
    int slice;                /* periods per slice (adapts to the speed) */
    int failed;               /* 1 after a failed run: nothing runs until a change */
    int have_motion;          /* 1 when motion describes the trajectory */
    char motion[48];          /* "P-3", "chaos", ... */
    char msg[400];            /* message line (errors, limits) */
    int dirty;                /* 1 when the screen must be drawn again */
    double last_draw;         /* monotonic clock of the last drawing */
    int64_t ran;              /* periods integrated since the last record for `save` */
    int restarted;            /* 1: they started from rest (a restart not yet recorded) */
};

/* Record for `save` the periods run since the last record, as `run`
 * would have: the keys' changes go in between as canonical `set`s, so the
 * replay follows the same trajectory through the same parameters. */
static void
record_runs(struct view *v)
{
    sess_replay_run(v->s, v->ran, v->restarted);
    v->ran = 0;
    v->restarted = 0;
}

static double
now_sec(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Periods that settle the trajectory after a change: a transient and the
 * kept periods, as a first `run` does. */
static int64_t
settle_periods(const struct session *s)
{
    return (int64_t)s->params.transient + s->params.keep;
}

static void say(struct view *v, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Put a message on the message line. */
static void
say(struct view *v, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(v->msg, sizeof v->msg, fmt, ap);
    va_end(ap);
    v->dirty = 1;
}

/* Take the last error the session reported (captured from stderr) into the
 * message line. */
static void
grab_report(struct view *v)
{
    char buf[256];
    if (tplot_curses_message(buf, sizeof buf)) {
        snprintf(v->msg, sizeof v->msg, "%s", buf);
        v->dirty = 1;
    }
}

/* ===================== Panes ===================== */

/* The pane frame: a bold title, then the rendered plot below it.  A plot
 * of height h uses h - 4 rows of cells (title, two frame lines, tick
 * labels). */
static void
pane_plot(const struct view *v, int y, int x, int h, int w, const char *title,
          tplot_opts *o, const tplot_series *sr, size_t ns)
{
    attron(A_BOLD);
    mvaddnstr(y, x, title, w);
    attroff(A_BOLD);
    if (w < VIEW_MIN_COLS || h < 8) {
        mvaddnstr(y + 1, x, "(pane too small)", w);
        return;
    }
    o->width = w;
    o->height = h - 4;
    o->charset = v->charset;
    char *txt = tplot_render(o, sr, ns);
    if (txt == NULL) {
        mvaddnstr(y + 1, x, "(out of memory)", w);
        return;
    }
    tplot_curses_paint(stdscr, y + 1, x, h - 1, w, txt);
    free(txt);
}

static void
pane_note(int y, int x, int w, const char *title, const char *note)
{
    attron(A_BOLD);
    mvaddnstr(y, x, title, w);
    attroff(A_BOLD);
    mvaddnstr(y + 2, x + 2, note, w - 2);
}

/* The Poincare points of the kept periods: the last `keep` points. */
static size_t
kept_points(const struct session *s, const traj_point **first)
{
    size_t np = traj_npoints(&s->tr), k = (size_t)s->params.keep;
    if (k > np)
        k = np;
    *first = traj_points(&s->tr) + (np - k);
    return k;
}

static void
draw_phase(const struct view *v, int y, int x, int h, int w)
{
    const struct session *s = v->s;
    /* In engineering units (dyn_eng_scales) x in um, x' in m/s. */
    double sc[4];
    const int eng = dyn_eng_scales(s, sc);
    const double kx = sc[1], kv = sc[2];
    const char *title = eng ? "Phase portrait x' [m/s] over x [um], o: Poincare points"
                            : "Phase portrait v(x), o: Poincare points";
    size_t nh = traj_hist_count(&s->tr), h0 = 0;
    if (nh == 0) {
        pane_note(y, x, w, title, "no trajectory yet");
        return;
    }
    /* A huge `keep` would make every frame slow: draw the latest part. */
    if (nh > VIEW_PHASE_MAX) {
        h0 = nh - VIEW_PHASE_MAX;
        nh = VIEW_PHASE_MAX;
    }
    const traj_point *pt;
    size_t np = kept_points(s, &pt);
    double *buf = xmalloc((2 * nh + 2 * np + 1) * sizeof *buf);
    double *hx = buf, *hv = buf + nh, *px = buf + 2 * nh, *pv = buf + 2 * nh + np;
    for (size_t i = 0; i < nh; i++) {
        const integ_sample *smp = traj_hist_at(&s->tr, h0 + i);
        hx[i] = smp->x * kx;
        hv[i] = smp->v * kv;
    }
    for (size_t i = 0; i < np; i++) {
        px[i] = pt[i].x * kx;
        pv[i] = pt[i].v * kv;
    }
    tplot_series sr[2] = {
        {.x = hx, .y = hv, .n = nh, .style = TPLOT_LINE},
        {.x = px, .y = pv, .n = np, .style = TPLOT_SCATTER, .cellmark = 'o'}
    };
    tplot_opts o;
    tplot_opts_init(&o);
    pane_plot(v, y, x, h, w, title, &o, sr, 2);
    free(buf);
}

static void
draw_poincare(const struct view *v, int y, int x, int h, int w)
{
    const struct session *s = v->s;
    const traj_point *pt;
    size_t np = kept_points(s, &pt);
    char title[96];
    double sc[4];
    const int eng = dyn_eng_scales(s, sc);
    const double kx = sc[1], kv = sc[2];
    snprintf(title, sizeof title, eng ? "Poincare map x' [m/s] over x [um], %zu points"
                                      : "Poincare map v(x), %zu points", np);
    if (np == 0) {
        pane_note(y, x, w, title, "no periods yet");
        return;
    }
    double *buf = xmalloc(2 * np * sizeof *buf);
    for (size_t i = 0; i < np; i++) {
        buf[i] = pt[i].x * kx;
        buf[np + i] = pt[i].v * kv;
    }
    tplot_series sr = {.x = buf, .y = buf + np, .n = np, .style = TPLOT_SCATTER, .mark = 'o'};
    tplot_opts o;
    tplot_opts_init(&o);
    pane_plot(v, y, x, h, w, title, &o, &sr, 1);
    free(buf);
}

static void
draw_force(const struct view *v, int y, int x, int h, int w)
{
    const struct session *s = v->s;
    char title[96];
    double sc[4];
    const int eng = dyn_eng_scales(s, sc);
    const double kt = sc[0], kf = sc[3];
    snprintf(title, sizeof title, eng ? "Force history F [N] over t [ms], last %d periods"
                                      : "Force history P(tau), last %d periods",
             VIEW_FORCE_PERIODS);
    size_t nh = traj_hist_count(&s->tr);
    if (nh == 0) {
        pane_note(y, x, w, title, "no trajectory yet");
        return;
    }
    /* The samples of the last few forcing periods (period 2 pi / omega). */
    double tau_end = traj_hist_at(&s->tr, nh - 1)->tau;
    double from = tau_end - VIEW_FORCE_PERIODS * VIEW_TWO_PI / s->params.omega;
    size_t i0 = nh;
    while (i0 > 0 && traj_hist_at(&s->tr, i0 - 1)->tau >= from)
        i0--;
    size_t n = nh - i0;
    double *buf = xmalloc((2 * n + 1) * sizeof *buf);
    for (size_t i = 0; i < n; i++) {
        const integ_sample *smp = traj_hist_at(&s->tr, i0 + i);
        buf[i] = smp->tau * kt;
        buf[n + i] = smp->P * kf;
    }
    tplot_series sr = {.x = buf, .y = buf + n, .n = n, .style = TPLOT_LINE};
    tplot_opts o;
    tplot_opts_init(&o);
    pane_plot(v, y, x, h, w, title, &o, &sr, 1);
    free(buf);
}

static void
draw_sweep(const struct view *v, int y, int x, int h, int w)
{
    sweepui_pane sw;
    memset(&sw, 0, sizeof sw);
    if (sweepui_pane_get(v->s, &sw) != 1 || sw.n == 0) {
        pane_note(y, x, w, "Sweep", "no sweep");
        return;
    }
    tplot_series sr = {.x = sw.x, .y = sw.y, .n = sw.n, .style = sw.style};
    tplot_opts o;
    tplot_opts_init(&o);
    pane_plot(v, y, x, h, w, sw.title[0] != '\0' ? sw.title : "Sweep", &o, &sr, 1);
}

static void
draw_pane(const struct view *v, int pane, int y, int x, int h, int w)
{
    switch (pane) {
    case PANE_PHASE:
        draw_phase(v, y, x, h, w);
        break;
    case PANE_POINCARE:
        draw_poincare(v, y, x, h, w);
        break;
    case PANE_FORCE:
        draw_force(v, y, x, h, w);
        break;
    default:
        draw_sweep(v, y, x, h, w);
        break;
    }
}

/* ===================== Status, help, the whole screen ===================== */

/* Line LINES-2: the knobs, the selected one in reverse video and brackets;
 * line LINES-1: period, motion, and the message. */
static void
draw_status(const struct view *v)
{
    const struct session *s = v->s;
    int y = LINES - 2;
    move(y, 0);
    for (int i = 0; i < VIEW_NKNOBS; i++) {
        char val[64], item[96];
        params_format(&s->params, v->knob[i], val, sizeof val);
        if (i == v->sel)
            snprintf(item, sizeof item, "[%s %s]", v->knob[i]->name, val);
        else
            snprintf(item, sizeof item, " %s %s ", v->knob[i]->name, val);
        if (i == v->sel)
            attron(A_REVERSE);
        addnstr(item, COLS - getcurx(stdscr) - 1 > 0 ? COLS - getcurx(stdscr) - 1 : 0);
        if (i == v->sel)
            attroff(A_REVERSE);
    }
    char tail[64];
    if (v->knob[v->sel]->type == SD_PT_ENUM)
        snprintf(tail, sizeof tail, " step: next setting");
    else if (v->knob[v->sel]->dim != SD_DIM_NONE)
        snprintf(tail, sizeof tail, " step %g %s", v->step[v->sel] / unit_factor(v->knob[v->sel]),
                 v->knob[v->sel]->unit);
    else
        snprintf(tail, sizeof tail, " step %g", v->step[v->sel]);
    if (getcurx(stdscr) < COLS - 1)
        addnstr(tail, COLS - 1 - getcurx(stdscr));

    char info[640], state[96];
    if (v->failed)
        snprintf(state, sizeof state, "stopped (change a parameter or press r)");
    else if (v->goal > 0)
        snprintf(state, sizeof state, "running, %lld periods to go", (long long)v->goal);
    else
        snprintf(state, sizeof state, "%s", v->have_motion ? v->motion : "...");
    snprintf(info, sizeof info, "period %lld  motion: %s%s%s", (long long)traj_periods(&s->tr),
             state, v->msg[0] != '\0' ? "  | " : "", v->msg);
    mvaddnstr(LINES - 1, 0, info, COLS - 1);
}

static void
draw_header(const struct view *v)
{
    char line[256];
    snprintf(line, sizeof line,
             " spurdyn view [%s]   1 phase  2 poincare  3 force  4 sweep  0 all   ? keys   q back",
             v->zoom >= 0 ? pane_names[v->zoom] : "all");
    attron(A_REVERSE);
    mvhline(0, 0, ' ', COLS);
    mvaddnstr(0, 0, line, COLS);
    attroff(A_REVERSE);
}

static void
draw_help(const struct view *v)
{
    static const char text[] = VIEW_KEYS_TEXT;
    int nl = 0, wmax = 4;
    for (const char *p = text; *p != '\0';) {
        const char *e = strchr(p, '\n');
        int len = (int)(e - p);
        if (len > wmax)
            wmax = len;
        nl++;
        p = e + 1;
    }
    int bw = wmax + 4, bh = nl + 4;
    if (bw > COLS)
        bw = COLS;
    if (bh > LINES)
        bh = LINES;
    int y0 = (LINES - bh) / 2, x0 = (COLS - bw) / 2;
    /* Line-drawing characters with the braille charset, else plain ASCII,
     * like the frames of the plots. */
    chtype hl = '-', vl = '|', ul = '+', ur = '+', ll = '+', lr = '+';
    if (v->charset == TPLOT_BRAILLE) {
        hl = ACS_HLINE;
        vl = ACS_VLINE;
        ul = ACS_ULCORNER;
        ur = ACS_URCORNER;
        ll = ACS_LLCORNER;
        lr = ACS_LRCORNER;
    }
    for (int r = 0; r < bh; r++)
        mvhline(y0 + r, x0, ' ', bw);
    mvhline(y0, x0, hl, bw);
    mvhline(y0 + bh - 1, x0, hl, bw);
    mvvline(y0, x0, vl, bh);
    mvvline(y0, x0 + bw - 1, vl, bh);
    mvaddch(y0, x0, ul);
    mvaddch(y0, x0 + bw - 1, ur);
    mvaddch(y0 + bh - 1, x0, ll);
    mvaddch(y0 + bh - 1, x0 + bw - 1, lr);
    attron(A_BOLD);
    mvaddnstr(y0, x0 + 2, " Keys of view ", bw - 4);
    attroff(A_BOLD);
    int r = 0;
    for (const char *p = text; *p != '\0' && r < bh - 4; r++) {
        const char *e = strchr(p, '\n');
        mvaddnstr(y0 + 2 + r, x0 + 2, p, (int)(e - p) < bw - 4 ? (int)(e - p) : bw - 4);
        p = e + 1;
    }
}

static void
draw(struct view *v)
{
    erase();
    if (COLS < VIEW_MIN_COLS || LINES < VIEW_MIN_LINES) {
        mvaddnstr(0, 0, "terminal too small for view", COLS);
        mvaddnstr(1, 0, "(needs 30x12; q leaves)", COLS);
        refresh();
        return;
    }
    draw_header(v);
    int top = 1, ah = LINES - 3;          /* rows between the header and the status */
    if (v->zoom >= 0) {
        draw_pane(v, v->zoom, top, 0, ah, COLS);
    } else if (COLS >= 2 * VIEW_MIN_COLS + 2 && ah >= 16) {
        int hw = COLS / 2, hh = ah / 2;
        draw_pane(v, PANE_PHASE, top, 0, hh, hw - 1);
        draw_pane(v, PANE_POINCARE, top, hw, hh, COLS - hw);
        draw_pane(v, PANE_FORCE, top + hh, 0, ah - hh, hw - 1);
        draw_pane(v, PANE_SWEEP, top + hh, hw, ah - hh, COLS - hw);
    } else if (ah >= 16) {
        /* Narrow: two panes stacked; 1-4 show the others. */
        int hh = ah / 2;
        draw_pane(v, PANE_PHASE, top, 0, hh, COLS);
        draw_pane(v, PANE_FORCE, top + hh, 0, ah - hh, COLS);
    } else {
        draw_pane(v, PANE_PHASE, top, 0, ah, COLS);
    }
    draw_status(v);
    if (v->help)
        draw_help(v);
    refresh();
}

/* ===================== Running ===================== */

/* The motion type of the settled trajectory (period, else the exponent). */
static void
find_motion(struct view *v)
{
    dyn_motion dm;
    snprintf(v->motion, sizeof v->motion, "unresolved");
    if (traj_npoints(&v->s->tr) >= 2 && dyn_motion_of(v->s, &dm) == 0)
        dyn_motion_name(&dm, v->motion, sizeof v->motion);
    v->have_motion = 1;
    v->dirty = 1;
    grab_report(v);
}

/* Integrate one slice of at most v->slice periods; the slice grows while
 * it is quick and shrinks when it is slow.  -1 when Ctrl-C stopped it. */
static int
run_slice(struct view *v)
{
    struct session *s = v->s;
    sd_err err;
    int64_t n = v->goal < v->slice ? v->goal : v->slice;
    int64_t before = traj_periods(&s->tr);
    double t0 = now_sec();
    int rc = traj_run(&s->tr, &s->mdl, n, &sd_interrupted, &err);
    double dt = now_sec() - t0;
    v->goal -= traj_periods(&s->tr) - before;
    v->ran += traj_periods(&s->tr) - before;
    v->dirty = 1;
    if (rc == SD_EINTR)
        return -1;
    if (rc != SD_OK) {
        say(v, "run: %s (at period %lld)", err.msg, (long long)traj_periods(&s->tr));
        v->goal = 0;
        v->failed = 1;
        return 0;
    }
    if (dt < 0.5 * VIEW_SLICE_SEC && v->slice < VIEW_SLICE_MAX)
        v->slice *= 2;
    else if (dt > 2 * VIEW_SLICE_SEC && v->slice > 1)
        v->slice /= 2;
    if (v->goal <= 0) {
        v->goal = 0;
        find_motion(v);
    }
    return 0;
}

/* After a parameter change: bring the model up to date and let the
 * trajectory settle on the new attractor from where it is. */
static void
changed(struct view *v)
{
    v->have_motion = 0;
    v->failed = 0;
    v->dirty = 1;
    if (sess_model(v->s) != 0) {
        v->goal = 0;
        v->failed = 1;
        grab_report(v);
        return;
    }
    v->goal = settle_periods(v->s);
}

/* The value a knob starts from: its own, or for a word of an operating
 * knob the value in use (the torque derived from power and speed, the TE
 * amplitude eps D_c, the damping the model applies); storage units. */
static double
knob_value(const struct session *s, const param_desc *d, const param_value *pv)
{
    const sd_params *p = &s->params;
    if (d->type != SD_PT_REALENUM || pv->mode == word_count(d))
        return pv->x;
    if (strcmp(d->name, "torque") == 0)
        return op_torque(p);
    if (strcmp(d->name, "static_te") == 0)
        return op_length_m(p, p->eps);
    if (strcmp(d->name, "mesh_damping") == 0)
        return (double)p->xi_factor * s->pipe.mesh.m_e * s->pipe.mesh.omega_n * p->xi;
    return pv->x;
}

/* Move the selected knob one step up (dir 1) or down (dir -1), within the
 * range of the parameter; the change is committed like `set`. */
static void
nudge(struct view *v, int dir)
{
    struct session *s = v->s;
    const param_desc *d = v->knob[v->sel];
    sd_params p = s->params;
    param_value pv;
    sd_err err;
    char cur[64];

    params_load(&p, d, &pv);
    params_format(&p, d, cur, sizeof cur);
    if (d->type == SD_PT_ENUM) {
        int nw = 0;
        while (d->words[nw] != NULL)
            nw++;
        pv.mode = (pv.mode + dir + nw) % nw;
    } else {
        const double x0 = knob_value(s, d, &pv);
        double x = x0 + dir * v->step[v->sel];
        if (x > d->hi)
            x = d->hi;
        if (x < d->lo)
            x = d->lo;
        if (x == x0 && (d->type != SD_PT_REALENUM || pv.mode == word_count(d))) {
            say(v, "%s is at its %s, %s", d->name, dir > 0 ? "maximum" : "minimum", cur);
            return;
        }
        /* Through text, as `set` reads it: 1.2 + 0.01 is stored as 1.21;
         * a dimensional value in its display unit, named. */
        char text[64];
        if (d->dim != SD_DIM_NONE)
            snprintf(text, sizeof text, "%.12g %s", x / unit_factor(d), d->unit);
        else
            snprintf(text, sizeof text, "%.12g", x);
        if (params_parse(d, text, &pv, &err) != SD_OK) {
            say(v, "%s", err.msg);
            return;
        }
    }
    params_store(&p, d, &pv);
    sd_params before = s->params;
    if (sess_commit_params(s, &p, &err) != SD_OK) {
        say(v, "refused: %s", err.msg);
        return;
    }
    record_runs(v);
    sess_replay_params(s, &before);
    v->msg[0] = '\0';
    changed(v);
}

static void
restart(struct view *v)
{
    struct session *s = v->s;
    sd_err err;
    v->msg[0] = '\0';
    v->have_motion = 0;
    v->dirty = 1;
    if (sess_model(s) != 0) {
        v->failed = 1;
        grab_report(v);
        return;
    }
    if (traj_reset(&s->tr, &s->mdl, &err) != SD_OK) {
        say(v, "restart: %s", err.msg);
        v->failed = 1;
        return;
    }
    record_runs(v);
    v->restarted = 1;
    s->tr_dirty = 0;
    v->failed = 0;
    v->goal = settle_periods(s);
}

/* One key; returns 1 when it asks to leave. */
static int
on_key(struct view *v, int ch)
{
    int was_dirty = v->dirty;
    v->dirty = 1;
    if (v->help && ch != KEY_RESIZE) {
        v->help = 0;                      /* any key closes the list */
        return 0;
    }
    switch (ch) {
    case 'q':
    case 'Q':
        return 1;
    case '\t':
    case KEY_DOWN:
    case 'j':
        v->sel = (v->sel + 1) % VIEW_NKNOBS;
        break;
    case KEY_BTAB:
    case KEY_UP:
    case 'k':
        v->sel = (v->sel + VIEW_NKNOBS - 1) % VIEW_NKNOBS;
        break;
    case '+':
    case '=':
    case KEY_RIGHT:
    case 'l':
        nudge(v, 1);
        break;
    case '-':
    case '_':
    case KEY_LEFT:
    case 'h':
        nudge(v, -1);
        break;
    case '[':
        /* Steps stay between VIEW_STEP_MIN and the width of the range. */
        if (v->knob[v->sel]->type != SD_PT_ENUM && v->step[v->sel] / 2 >= VIEW_STEP_MIN)
            v->step[v->sel] /= 2;
        break;
    case ']':
        if (v->knob[v->sel]->type != SD_PT_ENUM
            && v->step[v->sel] * 2 <= v->knob[v->sel]->hi - v->knob[v->sel]->lo)
            v->step[v->sel] *= 2;
        break;
    case ' ':
        if (sess_model(v->s) != 0) {
            v->failed = 1;
            grab_report(v);
            break;
        }
        v->failed = 0;
        v->have_motion = 0;
        v->goal += v->s->params.keep;
        break;
    case 'r':
        restart(v);
        break;
    case '0':
        v->zoom = -1;
        break;
    case '1':
    case '2':
    case '3':
    case '4':
        v->zoom = ch - '1';
        break;
    case '?':
        v->help = 1;
        break;
    case CTRL('l'):
        clearok(curscr, TRUE);
        break;
    case KEY_RESIZE:
        v->last_draw = 0;                 /* redraw at once at the new size */
        break;
    default:
        v->dirty = was_dirty;             /* not a key of ours */
        break;
    }
    return 0;
}

/* ===================== The loop ===================== */

int
view_run(struct session *s, const char *what)
{
    struct view v;
    memset(&v, 0, sizeof v);
    v.s = s;
    v.zoom = -1;
    v.slice = 4;
    if (what != NULL && strcmp(what, "all") != 0) {
        for (int i = 0; i < PANE_N; i++)
            if (strcmp(what, pane_names[i]) == 0)
                v.zoom = i;
        if (v.zoom < 0) {
            sess_error(s, "view: unknown pane '%s' (phase, poincare, force, sweep or all)", what);
            return -1;
        }
    }
    const int op = s->params.mapping == SD_MAP_OPERATING;
    for (int i = 0; i < VIEW_NKNOBS; i++) {
        const char *name = op ? knob_op_names[i] : knob_names[i];
        v.step[i] = op ? knob_op_step0[i] : knob_step0[i];
        if (op && i == 2 && s->params.cmesh_mode == SD_CMESH_VALUE) {
            name = "mesh_damping";
            v.step[i] = VIEW_CMESH_STEP0;
        }
        v.knob[i] = params_lookup(name, NULL);
        if (v.knob[i] == NULL) {
            sess_error(s, "view: no parameter '%s'", name);
            return -1;
        }
    }
    v.sel = 1;                            /* omega, the usual control parameter */
    tplot_opts o;
    tplot_opts_init(&o);
    textplot_setup(s, &o);
    v.charset = o.charset;

    /* Errors before the screen is taken are reported as usual. */
    unsigned long builds = s->mdl_builds;
    if (sess_model(s) != 0)
        return -1;
    sd_err err;
    if (!s->tr.started || s->tr_dirty) {
        if (traj_reset(&s->tr, &s->mdl, &err) != SD_OK) {
            sess_error(s, "view: %s", err.msg);
            return -1;
        }
        s->tr_dirty = 0;
        v.restarted = 1;
        v.goal = settle_periods(s);
    } else if (s->mdl_builds != builds) {
        v.goal = settle_periods(s);       /* parameters changed since the last run */
    }
    if (tplot_curses_begin(&err) != 0) {
        record_runs(&v);                  /* a restart from rest happened */
        sess_error(s, "view: %s", err.msg);
        return -1;
    }

    v.dirty = 1;
    for (;;) {
        if (sd_interrupted)
            break;
        if (tplot_curses_resized()) {
            v.dirty = 1;
            v.last_draw = 0;
        }
        grab_report(&v);
        double t = now_sec();
        if (v.dirty && (v.goal == 0 || t - v.last_draw >= VIEW_FRAME_SEC)) {
            draw(&v);
            v.dirty = 0;
            v.last_draw = t;
        }
        timeout(v.goal > 0 ? 0 : VIEW_IDLE_MS);
        int ch = getch();
        if (ch != ERR) {
            if (on_key(&v, ch))
                break;
            continue;                     /* take every waiting key before running */
        }
        if (sd_interrupted)
            break;
        if (v.goal > 0) {
            if (run_slice(&v) != 0)
                break;
        } else if (!v.have_motion && !v.failed) {
            find_motion(&v);
        }
    }
    tplot_curses_end();
    record_runs(&v);
    sd_interrupted = 0;                   /* Ctrl-C here means "back to the prompt" */

    char pars[200];
    textplot_title_params(s, pars, sizeof pars);
    fprintf(s->out, "view: %s; period %lld: %s\n", pars, (long long)traj_periods(&s->tr),
            v.goal > 0 ? "not settled (`run` continues)" : v.have_motion ? v.motion
            : "unresolved");
    return 0;
}

#else /* !HAVE_NCURSES */

int
view_run(struct session *s, const char *what)
{
    (void)what;
    sess_error(s, "view is not available: this spurdyn was built without ncurses");
    return -1;
}

#endif /* HAVE_NCURSES */
