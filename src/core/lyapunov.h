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
 * lyap_variational (impacts off or boundary): the tangent vector is carried
 * with the variational equation w' = Df w by RK4 on the model's grid, with
 * the saltation matrices at every event (integrate.h: impact episodes
 * included, their lambda-bar's variation with them); renormalised every
 * period; lambda = SUM ln|w| / (n T).
 *
 * Both start from a copy of `start` (normally the end state of a
 * trajectory after its transient) and leave it untouched.
 *
 * Which to use: Benettin needs a fixed-step method (rk4).  With an adaptive
 * method each copy runs its own step-size control, whose error (of the
 * order of tol per step) enters a separation of only d0 = 1e-8 and biases
 * the estimate upward: at rk8pd, tol 1e-9, omega 0.78 Benettin gave +0.95
 * where the variational method (and Benettin at rk4) give -0.0012 per unit
 * tau.  The variational method needs no switching-impact pulses (impacts
 * off or boundary).  lyap_method_for makes that choice for every caller.
 */
#ifndef SD_LYAPUNOV_H
#define SD_LYAPUNOV_H

#include <stdint.h>
#include "sd.h"
#include "model.h"
#include "integrate.h"

#define LYAP_D0 1e-8          /* default initial separation of the Benettin copies */

/* The exponent methods. */
enum { LYAP_BENETTIN = 1, LYAP_VARIATIONAL = 2 };

typedef struct lyap_result {
    double lambda;            /* top exponent per unit tau */
    int64_t periods;          /* forcing periods integrated */
    int64_t renorms;          /* renormalisations (Benettin) or periods (variational) */
    int64_t delayed;          /* Benettin: renormalisations that waited past the boundary */
    int64_t inside;           /* Benettin: renormalisations inside an impact (fallback) */
    double tau;               /* time span of the average */
    /* Standard error of lambda from batch means: the periods split into
     * nbatch consecutive batches, se = sd(batch exponents) / sqrt(nbatch)
     * (NaN when fewer than 2 batches have time). */
    int nbatch;
    double se;
} lyap_result;

#define LYAP_NBATCH 10        /* batches for the standard error */

/* The monodromy d(x, x')(end) / d(x, x')(start) of p forcing periods from
 * `start`, at the start of interval sec of a period, from the variational
 * equation with the saltation matrices at every event (integ_interval's
 * tangent: impacts off or boundary; the start outside impact episodes).
 * *ldet (NULL allowed) receives ln |det| accumulated along the way (the
 * trace's integral and the saltation determinants, Liouville). */
int lyap_monodromy(const model *m, const integ_state *start, int sec, int p, double M[2][2],
                   double *ldet, sd_err *err);

/* The Floquet multipliers of a P-p orbit through `start` (impacts off or boundary):
 * the monodromy matrix of p periods from the variational equation (two
 * tangent columns, saltation matrices at the contact changes), its
 * eigenvalues, and lambda = ln max |mu| / (p T). */
typedef struct lyap_floquet {
    double M[2][2];           /* monodromy, d(x, x')(pT) / d(x, x')(0) */
    double mu_re[2], mu_im[2];/* multipliers, largest modulus first */
    double lambda;            /* top exponent per unit tau */
    int p;                    /* periods of the orbit */
} lyap_floquet;

/* The method that gives the exponent asked for (LYAP_*) under the numerics
 * method (SD_METHOD_*) and the impacts setting (SD_IMPACTS_*): Benettin
 * asked with an adaptive method becomes variational unless impacts are
 * full; with impacts full it stays Benettin and *unreliable (NULL allowed)
 * is set to 1 (else 0): no reliable method exists there, the caller should
 * say so.  The variational method is returned as asked (it needs no S1
 * pulses; lyap_variational refuses impacts full). */
int lyap_method_for(int asked, int method, int impacts, int *unreliable);
/* Benettin two-trajectory method over n periods (d0 <= 0: LYAP_D0).  Runs
 * with any impacts setting and method, but is reliable with a fixed-step
 * method only (see lyap_method_for).  SD_EINTR keeps the partial estimate.
 * Both methods count each finished period in *progress (NULL: none). */
int lyap_benettin(const model *m, const integ_state *start, int64_t n, double d0,
                  const sd_cancel *cancel, sd_progress *progress, lyap_result *res,
                  sd_err *err);
/* Variational method over n periods; SD_EINVAL with impacts full. */
int lyap_variational(const model *m, const integ_state *start, int64_t n,
                     const sd_cancel *cancel, sd_progress *progress, lyap_result *res,
                     sd_err *err);
/* The eigenvalues of a real 2x2 matrix (the multipliers of a monodromy),
 * largest modulus first: a real pair in re (im 0), or a complex pair
 * re +- i im (im[0] > 0). */
void lyap_eig2(const double M[2][2], double re[2], double im[2]);
/* Floquet exponent of the P-p orbit through start; SD_EINVAL unless
 * impacts are off and p >= 1. */
int lyap_floquet_of(const model *m, const integ_state *start, int p, lyap_floquet *res,
                    sd_err *err);

#endif /* SD_LYAPUNOV_H */
