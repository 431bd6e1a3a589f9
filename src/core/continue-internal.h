/* continue-internal.h - what the parts of the continuation share
 * (continue.c: set-up and branches; continue-orbit.c: the map, corrector,
 * analysis, sections and tangents; continue-locate.c: the test functions'
 * location and the natural-parameter steps past a grazing).  Not an
 * interface. */
#ifndef SD_CONTINUE_INTERNAL_H
#define SD_CONTINUE_INTERNAL_H

#include "continue.h"

/* ct_analyse_at: the section no longer serves (the caller goes to
 * ct_analyse, which picks one afresh). */
#define CONT_ESECTION (-1000)
/* ct_detect: a change between the points could not be followed; take the
 * step again, shorter. */
#define CONT_EREJECT (-1001)
/* A grazing is located to its margin (the signed distance of the turning
 * point from the boundary) below this: the trace's Hermite interpolant
 * errs by about 1e-10 in it (MODEL.md 7.4), so a smaller target means
 * nothing. */
#define CONT_GRAZE_TOL 1e-10

/* continue.c */
int ct_slot_model(cont_ctx *c, int i, double p, sd_err *err);

/* continue-orbit.c */
double ct_dot3(const double a[3], const double b[3]);
int ct_correct(cont_ctx *c, const integ_state *tmpl, int sec, int N, double y[3],
               const double nrm[3], double rhs, int *iters, sd_err *err);
void ct_point_tests(const orbit_result *r, cont_point *q, char *seq, size_t nseq);
int ct_analyse(cont_ctx *c, const integ_state *tmpl, int sec, int N, const double z[2],
               double p, orbit_result *res, sd_err *err);
int ct_analyse_at(cont_ctx *c, const integ_state *tmpl, int sec, int N, const double z[2],
                  double p, orbit_result *res, sd_err *err);
int ct_reseat(cont_ctx *c, orbit_result *r, double p, int force, int *moved, sd_err *err);
int ct_tangent(cont_ctx *c, const orbit_result *r, double p, double t[3], sd_err *err);
int ct_push_point(cont_branch *b, const cont_point *q, const orbit_result *r, sd_err *err);
int ct_push_event(cont_branch *b, const cont_event *e, sd_err *err);
void ct_make_point(const cont_ctx *c, const orbit_result *r, double p, const double t[3],
                   int iters, cont_point *q);

/* continue-locate.c */
void ct_crit_mu(const orbit_result *r, double target, double *re, double *im);
double ct_tf_of(const orbit_result *r, int tf);
int ct_detect(cont_ctx *c, cont_branch *b, size_t k, const integ_state *tmpl, double tolp,
              int may_reject, const char *seq_a, const char *seq_b, sd_err *err);
int ct_jump(cont_ctx *c, cont_branch *b, double tolp, int *jumped, sd_err *err);
/* A P-N found merged into its P-N/2 between points k and k + 1: that
 * P-N/2's period doubling located and appended (when credible). */
int ct_halve(cont_ctx *c, cont_branch *b, size_t k, double tolp, const integ_state *tmpl,
             sd_err *err);

#endif /* SD_CONTINUE_INTERNAL_H */
