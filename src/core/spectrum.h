/*
 * spectrum.h - one-sided amplitude spectrum of a sampled signal (GSL FFT).
 *
 * The samples may be unevenly spaced (a trajectory records every step end
 * and every event); they are first resampled by linear interpolation onto
 * n uniform points over [t0, t0 + n dt).  The mean is removed.  The result
 * holds n/2 + 1 bins: frequency k/(n dt) (cycles per unit of t) and the
 * amplitude of a cosine of that frequency (a pure A cos(2 pi f t) with f
 * on a bin gives A in that bin; at 0 and the Nyquist bin the factor is
 * halved accordingly).  No I/O; caller-owned buffers.
 */
#ifndef SD_SPECTRUM_H
#define SD_SPECTRUM_H

#include <stddef.h>
#include "sd.h"

/* Resample (t[i], y[i]) (t non-decreasing, m points) at t0 + j dt, j < n. */
int spec_resample(const double *t, const double *y, size_t m, double t0, double dt, size_t n,
                  double *out, sd_err *err);

/* Amplitude spectrum of n uniform samples spaced dt (n >= 4; any n, mixed
 * radix): freq[k], amp[k] for k = 0 .. n/2.  work holds n doubles. */
int spec_amplitude(const double *y, size_t n, double dt, double *freq, double *amp,
                   double *work, sd_err *err);

#endif /* SD_SPECTRUM_H */
