/*
 * lyapunov.h - the top Lyapunov exponent (MODEL.md 7).
 *
 * lyap_benettin: two copies of the trajectory, the fiducial one and one
 * perturbed by d0 along (1, 1)/sqrt 2 in (x, x'), each with its own mode
 * machine and events; renormalised once per forcing period at the first
 * step end after the period boundary where both copies are in the same
 * mode, neither is inside an impact episode and both carry the same
 * number of S1 pulses (the distance includes the pulse states then).  When
 * that does not happen within a whole period (an orbit that is always in
 * an impact, e.g. D = 0 with impacts on) the copies are renormalised in
 * the same mode inside the episode, each keeping its own episode data;
 * such renormalisations are counted in `inside`.
 * lambda = SUM ln(d/d0) / (time from the start to the last renormalisation).
 *
 * lyap_variational (impacts off only): the tangent vector is carried with
 * the variational equation w' = Df w by RK4 on the model's grid, with the
 * saltation matrices at the contact changes; renormalised every period;
 * lambda = SUM ln|w| / (n T).
 *
 * Both start from a copy of `start` (normally the end state of a
 * trajectory after its transient) and leave it untouched.
 */
#ifndef SD_LYAPUNOV_H
#define SD_LYAPUNOV_H

#include <stdint.h>
#include "sd.h"
#include "model.h"
#include "integrate.h"

#define LYAP_D0 1e-8          /* default initial separation of the Benettin copies */

typedef struct lyap_result {
    double lambda;            /* top exponent per unit tau */
    int64_t periods;          /* forcing periods integrated */
    int64_t renorms;          /* renormalisations (Benettin) or periods (variational) */
    int64_t delayed;          /* Benettin: renormalisations that waited past the boundary */
    int64_t inside;           /* Benettin: renormalisations inside an impact (fallback) */
    double tau;               /* time span of the average */
} lyap_result;

/* Benettin two-trajectory method over n periods (d0 <= 0: LYAP_D0).  Any
 * impacts setting and method.  SD_EINTR keeps the partial estimate. */
int lyap_benettin(const model *m, const integ_state *start, int64_t n, double d0,
                  const sd_cancel *cancel, lyap_result *res, sd_err *err);
/* Variational method over n periods; SD_EINVAL unless impacts are off. */
int lyap_variational(const model *m, const integ_state *start, int64_t n,
                     const sd_cancel *cancel, lyap_result *res, sd_err *err);

#endif /* SD_LYAPUNOV_H */
