/* test-continue.c - scratch */
#include <config.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "core/params.h"
#include "core/geometry.h"
#include "core/model.h"
#include "core/integrate.h"
#include "core/trajectory.h"
#include "core/period.h"
#include "core/orbit.h"
#include "core/continue.h"
#include "tap.h"

int
main(int argc, char **argv)
{
    sd_params p;
    sd_err e;
    geom_pair G;
    model m;
    traj t;
    orbit_result r;
    gsl_set_error_handler_off();
    params_default(&p);
    geom_compute(&p, &G, &e);
    p.mesh_stiffness = SD_KW_SQUARE;
    p.Fm = 0.1; p.xi = 0.15; p.eps = 0.2;
    p.omega = argc > 1 ? atof(argv[1]) : 0.6;
    double to = argc > 2 ? atof(argv[2]) : 0.8;
    if (argc > 3) p.impacts = SD_IMPACTS_OFF;
    model_init(&m);
    model_build(&m, &p, &G, NULL, &e);
    traj_init(&t);
    traj_reset(&t, &m, &e);
    traj_run(&t, &m, 700, NULL, &e);
    size_t np = traj_npoints(&t);
    int per = period_detect(traj_points(&t) + np - 200, 200, PERIOD_PMAX, period_tol_abs(&m), NULL);
    printf("period %d\n", per);
    int rc = orbit_shoot(&m, &t.st, per, NULL, NULL, &r, &e);
    printf("shoot %d %s mu %g %g\n", rc, rc ? e.msg : "", r.mu_re[0], r.mu_re[1]);
    cont_ctx c;
    cont_branch b;
    cont_branch_init(&b);
    cont_ctx_init(&c, &p, cont_find_param("omega", &e), &G, NULL, &e);
    cont_opts o;
    cont_opts_default(&o);
    rc = cont_start(&c, &r, to, &o, &b, &e);
    printf("start %d %s\n", rc, rc ? e.msg : "");
    rc = cont_run(&c, &b, &o, NULL, &e);
    printf("run %d %s: %zu points, stop %s (%s), orbits %ld\n", rc, rc ? e.msg : "", b.n, cont_stop_name(b.stop), b.msg, b.orbits);
    for (size_t k = 0; k < b.n; k += 10)
        printf("  p %.6f z %.6f %.6f mu %.5f%+.5fi %.5f stable %d tf %.3g %.3g %.3g %.3g seq %d\n", b.pt[k].p, b.pt[k].z[0], b.pt[k].z[1], b.pt[k].mu_re[0], b.pt[k].mu_im[0], b.pt[k].mu_re[1], b.pt[k].stable, b.pt[k].tf[0], b.pt[k].tf[1], b.pt[k].tf[3], b.pt[k].tf[4], b.pt[k].nseq);
    for (size_t k = 0; k < b.nev; k++)
        printf("ev %s p %.12f width %.3g resid %.3g mu %.8f%+.8fi located %d trials %d [%s] -> [%s]\n", cont_event_name(b.ev[k].type), b.ev[k].p, b.ev[k].width, b.ev[k].resid, b.ev[k].mu_re, b.ev[k].mu_im, b.ev[k].located, b.ev[k].trials, b.ev[k].seq_before, b.ev[k].seq_after);
    for (size_t k = 0; k < b.nev; k++)
        if (b.ev[k].type == CONT_EV_PD) {
            cont_branch b2;
            cont_branch_init(&b2);
            b2.parent = 1;
            rc = cont_start_pd(&c, &b, &b.ev[k], to, &o, &b2, &e);
            printf("pd start %d %s\n", rc, rc ? e.msg : "");
            if (rc == 0) {
                rc = cont_run(&c, &b2, &o, NULL, &e);
                printf("run2 %d: %zu points, stop %s (%s)\n", rc, b2.n, cont_stop_name(b2.stop), b2.msg);
                for (size_t j = 0; j < b2.n; j += 10)
                    printf("  p %.6f x %.6f %.6f mu %.5f %.5f\n", b2.pt[j].p, b2.px[j*2], b2.px[j*2+1], b2.pt[j].mu_re[0], b2.pt[j].mu_re[1]);
                for (size_t j = 0; j < b2.nev; j++)
                    printf("ev2 %s p %.12f width %.3g resid %.3g mu %.8f%+.8fi\n", cont_event_name(b2.ev[j].type), b2.ev[j].p, b2.ev[j].width, b2.ev[j].resid, b2.ev[j].mu_re, b2.ev[j].mu_im);
            }
            break;
        }
    return 0;
}
