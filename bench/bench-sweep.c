/*
 * bench-sweep.c - speed and accuracy of bifurcation sweeps (`make bench`;
 * not a test: it prints, takes about a minute, and its figures depend on
 * the machine and on what else runs on it).
 *
 * The workload (issue 6): omega from 0.5 to 2.5 in 201 points, Fm 0.1,
 * xi 0.15, eps 0.2, D 1, 300 transient and 100 kept periods per point, rk4
 * at 256 steps per period with every event located, start fixed, impacts
 * off.  Cases: the square-wave stiffness with h = 1 (no tables: exactly
 * the equations of bench/sweep.ode), the square wave with the reference
 * pair's contact tables (h with friction), the geometric stiffness table,
 * and the square wave with impacts boundary (graded episode ends, and
 * `impact_steps plain`), whose 1-thread time against the same case with
 * impacts off is printed as the impacts/no-impacts ratio (issue 10: the
 * impact path should cost <= 1.3x; impact_ratio below).  Each case
 * runs on 1 and on 2 threads, best of NREP runs (the slowest is printed
 * as the spread), no cache.
 *
 * Figures: points per second; RK4 steps per second per core, counting the
 * integration intervals (one classical RK4 step each) of the trajectories
 * and of the exponent copies, divided by wall time and threads; the
 * speed-up of 2 threads over 1.  XPPAUT (when `xppaut` is on the PATH):
 * the same sweep from bench/sweep.ode, headless (-silent), its rungekutta
 * at the same step, timed in the same run; the ratio of its time to ours
 * on one thread, and how often its motion types agree with rk8pd's.
 *
 * Accuracy: the motion types of the sweep at 256 and at the default 512
 * steps against the same sweep at rk8pd, tol 1e-9 (its step capped at a
 * period/64 only), for start fixed (the benchmark's protocol) and start
 * continue (the sweep's default).  Types are compared after classifying
 * every sweep's Poincare points at the same period tolerance, 1e-6.
 */
#include <config.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <gsl/gsl_errno.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/mesh.h"
#include "core/model.h"
#include "core/period.h"
#include "core/trajectory.h"
#include "core/sweep.h"

#define NREP 3                /* timed runs per case and thread count */
#define N_POINTS 201
#define PERIOD_TOL 1e-6       /* period tolerance of every classification */
#define ODE_PHIS 0.595011068317178   /* constants written in bench/sweep.ode */
#define ODE_DK 0.474119510936028

static sd_params P;           /* the benchmark point */
static geom_pair G;
static mesh_tables T;         /* the reference pair's tables */

static double
now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void
spec_init(sweep_spec *s, int start, int transient, int keep)
{
    memset(s, 0, sizeof *s);
    snprintf(s->param, sizeof s->param, "omega");
    s->from = 0.5;
    s->to = 2.5;
    s->n = N_POINTS;
    s->dirs = SWEEP_UP;
    s->start = start;
    s->transient = transient;
    s->keep = keep;
}

/* Run a sweep into sw (initialised here); the wall time, or a negative
 * number after printing the error. */
static double
run(sweep *sw, const sweep_spec *s, const sd_params *p, const mesh_tables *tab, int threads)
{
    sweep_env e;
    sd_err err;
    memset(&e, 0, sizeof e);
    e.geom = &G;
    e.tables = tab;
    e.threads = threads;
    sweep_spec sp = *s;
    sp.tables = tab != NULL;
    if (sweep_init(sw, &sp, p, &err) != SD_OK) {
        fprintf(stderr, "bench-sweep: %s\n", err.msg);
        return -1.0;
    }
    double t0 = now();
    int rc = sweep_run(sw, &e, &err);
    double dt = now() - t0;
    if (rc != SD_OK) {
        fprintf(stderr, "bench-sweep: %s\n", err.msg);
        sweep_free(sw);
        return -1.0;
    }
    return dt;
}

/* "P-n", or the class by the exponent, from n Poincare points. */
static void
classify(const double *x, const double *v, int n, int have_lambda, double lambda,
         double lyap_tol, char *buf, size_t len)
{
    traj_point *pts = malloc((size_t)(n > 0 ? n : 1) * sizeof *pts);
    int per = 0;
    if (pts != NULL && n > 0) {
        for (int i = 0; i < n; i++) {
            pts[i].m = i;
            pts[i].x = x[i];
            pts[i].v = v[i];
            pts[i].mode = 0;
        }
        per = period_detect(pts, (size_t)n, PERIOD_PMAX, PERIOD_TOL, NULL);
    }
    free(pts);
    if (per > 0)
        snprintf(buf, len, "P-%d", per);
    else
        snprintf(buf, len, "%s",
                 period_class_name(period_classify(0, have_lambda, lambda, lyap_tol)));
}

static void
point_class(const sweep_point *p, char *buf, size_t len)
{
    if (p->status != SWEEP_PT_OK)
        snprintf(buf, len, "failed");
    else
        classify(p->x, p->v, p->npc, p->have_lambda, p->lambda, P.lyap_tol, buf, len);
}

/* Agreement of two sweeps' motion types, in per cent. */
static double
agreement(const sweep *a, const sweep *b, int *same)
{
    int k = 0;
    for (int i = 0; i < a->spec.n; i++) {
        char x[32], y[32];
        point_class(&a->pts[0][i], x, sizeof x);
        point_class(&b->pts[0][i], y, sizeof y);
        k += strcmp(x, y) == 0;
    }
    *same = k;
    return 100.0 * k / a->spec.n;
}

/* ===== Speed ===== */

static double t1_square = 0.0;   /* best 1-thread time of the XPPAUT case */
static uint64_t steps_square = 0;
/* Contact tables: impacts off, boundary (graded episode ends), boundary
 * with `impact_steps plain`. */
static double t1_tab[3] = {0.0, 0.0, 0.0};

static int
speed_case(const char *label, int kwave, const mesh_tables *tab, int impacts, int istep)
{
    sd_params p = P;
    p.mesh_stiffness = kwave;
    p.impacts = impacts;
    p.impact_steps = istep;
    sweep_spec s;
    spec_init(&s, SWEEP_START_FIXED, 300, 100);
    double best[3] = {0, 1e300, 1e300}, worst[3] = {0, 0, 0};
    uint64_t steps = 0;
    for (int th = 1; th <= 2; th++)
        for (int r = 0; r < NREP; r++) {
            sweep sw;
            double dt = run(&sw, &s, &p, tab, th);
            if (dt < 0)
                return 1;
            if (dt < best[th]) {
                best[th] = dt;
                steps = sw.steps;
            }
            if (dt > worst[th])
                worst[th] = dt;
            sweep_free(&sw);
        }
    for (int th = 1; th <= 2; th++)
        printf("%-40s %2d %7.3f %8.1f %9.2f %9.2f %7s  (%.3f-%.3f s)\n", th == 1 ? label : "",
               th, best[th], N_POINTS / best[th], steps / best[th] * 1e-6,
               steps / best[th] / th * 1e-6, th == 2 ? "" : "-", best[th], worst[th]);
    printf("%-40s    speed-up on 2 threads: %.2fx\n", "", best[1] / best[2]);
    if (kwave == SD_KW_SQUARE && tab != NULL)
        t1_tab[impacts == SD_IMPACTS_OFF ? 0 : istep == SD_ISTEP_PLAIN ? 2 : 1] = best[1];
    if (kwave == SD_KW_SQUARE && tab == NULL && impacts == SD_IMPACTS_OFF) {
        t1_square = best[1];
        steps_square = steps;
    }
    return 0;
}

/* The impacts/no-impacts time ratio (issue 10, goal <= 1.3) of the square
 * wave with the contact tables on one thread: impacts off, boundary with
 * graded episode ends (the default) and with `impact_steps plain`, run in
 * turn NRATIO times so that a change of the machine's load falls on all
 * three alike, each the best of its runs.  The times are the process's CPU
 * time: one thread, so it is the sweep's own work, and other programs on
 * the machine (a build) disturb it far less than they disturb wall time.
 * The wall-time ratio of the table above is printed beside it. */
#define NRATIO 5

static double
cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int
impact_ratio(void)
{
    static const int imp[3] = {SD_IMPACTS_OFF, SD_IMPACTS_BOUNDARY, SD_IMPACTS_BOUNDARY};
    static const int ist[3] = {SD_ISTEP_GRADED, SD_ISTEP_GRADED, SD_ISTEP_PLAIN};
    double best[3] = {1e300, 1e300, 1e300};
    uint64_t steps[3] = {0, 0, 0};
    sweep_spec s;
    spec_init(&s, SWEEP_START_FIXED, 300, 100);
    for (int r = 0; r < NRATIO; r++)
        for (int c = 0; c < 3; c++) {
            sd_params p = P;
            p.mesh_stiffness = SD_KW_SQUARE;
            p.impacts = imp[c];
            p.impact_steps = ist[c];
            sweep sw;
            double c0 = cpu_now();
            if (run(&sw, &s, &p, &T, 1) < 0)
                return 1;
            double dt = cpu_now() - c0;
            if (dt < best[c])
                best[c] = dt;
            steps[c] = sw.steps;
            sweep_free(&sw);
        }
    printf("impacts/no-impacts time ratio: %.2f (graded), %.2f (plain)\n", best[1] / best[0],
           best[2] / best[0]);
    printf("  square wave, contact tables, 1 thread, CPU time, best of %d in turn: off %.3f s "
           "(%.1f Msteps/s), graded %.3f s (%.1f), plain %.3f s (%.1f); goal <= 1.3\n",
           NRATIO, best[0], steps[0] / best[0] * 1e-6, best[1], steps[1] / best[1] * 1e-6,
           best[2], steps[2] / best[2] * 1e-6);
    if (t1_tab[0] > 0.0)
        printf("  the same from the wall times of the table: %.2f (graded), %.2f (plain)\n",
               t1_tab[1] / t1_tab[0], t1_tab[2] / t1_tab[0]);
    return 0;
}

/* ===== XPPAUT ===== */

static int
on_path(const char *prog, char *full, size_t n)
{
    const char *path = getenv("PATH");
    if (path == NULL)
        return 0;
    for (const char *p = path; *p;) {
        size_t len = strcspn(p, ":");
        snprintf(full, n, "%.*s/%s", (int)len, p, prog);
        if (len > 0 && access(full, X_OK) == 0)
            return 1;
        p += len + (p[len] == ':');
    }
    return 0;
}

/* Read out.dat.K (t x v per line); the last keep points. */
static int
read_xpp(const char *dir, int k, double *x, double *v, int keep)
{
    char name[4200], line[256];
    snprintf(name, sizeof name, "%s/out.dat.%d", dir, k);
    FILE *f = fopen(name, "r");
    int n = 0;
    double buf[2][512];
    if (f == NULL)
        return -1;
    while (fgets(line, sizeof line, f) != NULL && n < 512) {
        double t;
        if (sscanf(line, "%lf %lf %lf", &t, &buf[0][n], &buf[1][n]) == 3)
            n++;
    }
    fclose(f);
    if (n < keep)
        return -1;
    memcpy(x, buf[0] + (n - keep), (size_t)keep * sizeof *x);
    memcpy(v, buf[1] + (n - keep), (size_t)keep * sizeof *v);
    return 0;
}

static void
clean_dir(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    char name[4200];
    while (d != NULL && (e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.')
            continue;
        snprintf(name, sizeof name, "%s/%s", dir, e->d_name);
        unlink(name);
    }
    if (d != NULL)
        closedir(d);
    rmdir(dir);
}

static void
xppaut_case(const char *ode, const sweep *ref)
{
    char prog[4096], abs_ode[4096], dir[] = "/tmp/bench-sweep-XXXXXX", cmd[9000];
    if (!on_path("xppaut", prog, sizeof prog)) {
        printf("XPPAUT: not installed (Debian package xppaut); skipped\n");
        return;
    }
    if (realpath(ode, abs_ode) == NULL) {
        printf("XPPAUT: cannot find %s (%s); skipped\n", ode, strerror(errno));
        return;
    }
    if (mkdtemp(dir) == NULL) {
        printf("XPPAUT: no temporary directory; skipped\n");
        return;
    }
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' -silent '%s' > xpp.log 2>&1", dir, prog,
             abs_ode);
    double t0 = now();
    int rc = system(cmd);
    double dt = now() - t0;
    double x[100], v[100];
    int got = 0, agree_ref = 0, agree_us = 0;
    for (int k = 0; k < N_POINTS; k++) {
        if (read_xpp(dir, k, x, v, 100) != 0)
            continue;
        got++;
        char cx[32], cr[32], cu[32];
        /* No exponent from XPPAUT: an aperiodic point counts as aperiodic. */
        classify(x, v, 100, 0, 0.0, P.lyap_tol, cx, sizeof cx);
        point_class(&ref[0].pts[0][k], cr, sizeof cr);
        point_class(&ref[1].pts[0][k], cu, sizeof cu);
        int xp = cx[0] == 'P';
        agree_ref += xp ? strcmp(cx, cr) == 0 : cr[0] != 'P';
        agree_us += xp ? strcmp(cx, cu) == 0 : cu[0] != 'P';
    }
    clean_dir(dir);
    if (rc != 0 || got != N_POINTS) {
        printf("XPPAUT: failed (status %d, %d of %d output files)\n", rc, got, N_POINTS);
        return;
    }
    double xsteps = (double)N_POINTS * 400.0 * 256.0;
    printf("XPPAUT 6 (rungekutta, dt = period/256, no events), same sweep: %.2f s, %.1f "
           "points/s, %.2f M steps/s\n", dt, N_POINTS / dt, xsteps / dt * 1e-6);
    printf("  time ratio XPPAUT / spurdyn (1 thread, same work): %.1fx; per step: %.1fx "
           "(spurdyn also locates every event)\n", dt / t1_square,
           (dt / xsteps) / (t1_square / (double)steps_square));
    printf("  XPPAUT's motion types against rk8pd: %d of %d agree (%.1f %%); spurdyn's "
           "rk4 at 256 steps against XPPAUT's: %d of %d\n", agree_ref, N_POINTS,
           100.0 * agree_ref / N_POINTS, agree_us, N_POINTS);
}

/* ===== Accuracy ===== */

static int
accuracy(sweep *ref_fixed, sweep *rk4_fixed)
{
    static const int starts[2] = {SWEEP_START_FIXED, SWEEP_START_CONTINUE};
    sd_params q = P, p512 = P;
    q.method = SD_METHOD_RK8PD;
    q.tol = 1e-9;
    q.steps = 64;
    p512.steps = 512;
    printf("\naccuracy: motion types against rk8pd (tol 1e-9), period tolerance %g, %d points\n",
           PERIOD_TOL, N_POINTS);
    for (int k = 0; k < 2; k++) {
        sweep_spec s;
        sweep ref, a, b;
        spec_init(&s, starts[k], 300, 100);
        double tr = run(&ref, &s, &q, NULL, 2);
        if (tr < 0 || run(&a, &s, &P, NULL, 2) < 0 || run(&b, &s, &p512, NULL, 2) < 0)
            return 1;
        int na, nb;
        double sa = agreement(&a, &ref, &na), sb = agreement(&b, &ref, &nb);
        printf("  start %-8s 256 steps: %3d of %d (%.1f %%); 512 steps (default): %3d of %d "
               "(%.1f %%)   [rk8pd sweep %.1f s]\n", sweep_start_name(starts[k]), na,
               N_POINTS, sa, nb, N_POINTS, sb, tr);
        sweep_free(&b);
        if (starts[k] == SWEEP_START_FIXED) {
            *ref_fixed = ref;   /* kept for the XPPAUT comparison */
            *rk4_fixed = a;
        } else {
            sweep_free(&ref);
            sweep_free(&a);
        }
    }
    printf("  (from rest, many points are still in a chaotic transient after 300 periods;\n"
           "   which attractor they reach depends on rounding, so methods differ there)\n");
    return 0;
}

int
main(int argc, char **argv)
{
    const char *ode = argc > 1 ? argv[1] : "bench/sweep.ode";
    sd_err e;
    gsl_set_error_handler_off();
    params_default(&P);
    P.Fm = 0.1;
    P.xi = 0.15;
    P.eps = 0.2;
    P.D = 1.0;
    P.steps = 256;
    P.mesh_stiffness = SD_KW_SQUARE;
    P.impacts = SD_IMPACTS_OFF;
    mesh_tables_init(&T);
    if (geom_compute(&P, &G, &e) != SD_OK || mesh_build_stiffness(&P, &G, &T, &e) != SD_OK
        || mesh_build_contact(&P, &G, &T, &e) != SD_OK) {
        fprintf(stderr, "bench-sweep: %s\n", e.msg);
        return 1;
    }
    model m;
    model_init(&m);
    if (model_build(&m, &P, &G, NULL, &e) != SD_OK) {
        fprintf(stderr, "bench-sweep: %s\n", e.msg);
        return 1;
    }
    if (fabs(m.phi_s - ODE_PHIS) > 1e-12 || fabs(m.dphi_k - ODE_DK) > 1e-12)
        printf("warning: bench/sweep.ode has eps_m - 1 = %.15g and dphi_k = %.15g, the model "
               "%.15g and %.15g: update it\n", ODE_PHIS, ODE_DK, m.phi_s, m.dphi_k);
    model_free(&m);

    printf("bench-sweep: omega 0.5..2.5 in %d points, Fm 0.1 xi 0.15 eps 0.2 D 1, 300 + 100 "
           "periods,\nrk4 256 steps/period with events, start fixed; best of %d (spread in "
           "parentheses)\n", N_POINTS, NREP);
    printf("%-40s %2s %7s %8s %9s %9s\n", "case", "th", "s", "points/s", "Msteps/s",
           "per core");
    int rc = 0;
    const int G4 = SD_ISTEP_GRADED;
    rc |= speed_case("square, h = 1, impacts off (= sweep.ode)", SD_KW_SQUARE, NULL,
                     SD_IMPACTS_OFF, G4);
    rc |= speed_case("square, contact tables, impacts off", SD_KW_SQUARE, &T, SD_IMPACTS_OFF, G4);
    rc |= speed_case("geometric table, impacts off", SD_KW_TABLE, &T, SD_IMPACTS_OFF, G4);
    rc |= speed_case("square, contact tables, impacts boundary", SD_KW_SQUARE, &T,
                     SD_IMPACTS_BOUNDARY, G4);
    rc |= speed_case("  the same, impact_steps plain", SD_KW_SQUARE, &T, SD_IMPACTS_BOUNDARY,
                     SD_ISTEP_PLAIN);
    if (rc == 0)
        rc |= impact_ratio();
    printf("Msteps/s: integration intervals (one RK4 step each, trajectories and exponent\n"
           "copies) per second of wall time; per core: divided by the threads.\n");
    sweep refs[2];
    if (rc == 0 && accuracy(&refs[0], &refs[1]) == 0) {
        printf("\n");
        xppaut_case(ode, refs);
        sweep_free(&refs[0]);
        sweep_free(&refs[1]);
    }
    mesh_tables_free(&T);
    return rc;
}
