/*
 * start.h - start protocols: the state a trajectory starts from
 * (MODEL.md 7.5).
 *
 * A study that reports "the" motion at a point reports the attractor its
 * start state falls into; where attractors coexist, the start decides.
 * The protocols name that choice:
 *
 *   rest      (x0, v0) at tau = 0 (the parameters; rest by default);
 *   noimpact  the end state of the no-impact model (impacts off, every
 *             other parameter the same) after `periods` periods from rest;
 *   state     a given (x, v);
 *   ramp      continuation in one parameter: from rest at param = from,
 *             then `stages` equal steps to the parameter's present value,
 *             `periods` periods at each, the state carried over.
 *
 * Every start ends at a forcing-period boundary, whose phase is that of
 * tau = 0 (the forcing and the mesh tables are periodic in one forcing
 * period), so the state it gives is a state at tau = 0.
 */
#ifndef SD_START_H
#define SD_START_H

#include <stdint.h>
#include "sd.h"
#include "params.h"
#include "model.h"

enum { SD_START_REST, SD_START_NOIMPACT, SD_START_STATE, SD_START_RAMP };

typedef struct sd_start {
    int kind;                 /* SD_START_* */
    int64_t periods;          /* noimpact: periods of the no-impact run; ramp: per stage */
    double x, v;              /* state */
    const param_desc *param;  /* ramp: the parameter (a real of the model stage) */
    double from;              /* ramp: its first value (SI) */
    int stages;               /* ramp: steps from `from` to the present value (>= 1) */
} sd_start;

#define SD_START_STAGES 10    /* default ramp stages */

/* The protocol's name ("rest", "noimpact", "state", "ramp"). */
const char *sd_start_name(int kind);

/* NULL when d can be ramped (a real parameter read by the model stage
 * only, so the mesh tables stay); else why not. */
const char *sd_start_ramp_check(const param_desc *d);

/* The start state of protocol s for the parameters p on the geometry g and
 * tables t (those of p: the session's pipeline).  *x, *v at tau = 0.
 * SD_EINTR when *cancel was set; the integrator's codes with a message
 * that names the protocol's stage. */
int sd_start_state(const sd_start *s, const sd_params *p, const geom_pair *g,
                   const mesh_tables *t, const sd_cancel *cancel, double *x, double *v,
                   sd_err *err);

#endif
