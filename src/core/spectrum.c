/* spectrum.c - amplitude spectra by GSL's mixed-radix real FFT. */
#include <config.h>
#include "spectrum.h"

#include <math.h>
#include <string.h>
#include <gsl/gsl_fft_real.h>

int
spec_resample(const double *t, const double *y, size_t m, double t0, double dt, size_t n,
              double *out, sd_err *err)
{
    if (m < 2 || !(dt > 0) || n < 1)
        return sd_err_set(err, SD_EINVAL, "resampling needs 2 samples and dt > 0");
    size_t i = 0;
    for (size_t j = 0; j < n; j++) {
        double tj = t0 + (double)j * dt;
        while (i + 2 < m && t[i + 1] <= tj)
            i++;
        double a = t[i], b = t[i + 1];
        double f = b > a ? (tj - a) / (b - a) : 0.0;
        if (f < 0.0)
            f = 0.0;
        if (f > 1.0)
            f = 1.0;
        out[j] = y[i] + f * (y[i + 1] - y[i]);
    }
    return SD_OK;
}

int
spec_amplitude(const double *y, size_t n, double dt, double *freq, double *amp, double *work,
               sd_err *err)
{
    if (n < 4 || !(dt > 0))
        return sd_err_set(err, SD_EINVAL, "a spectrum needs at least 4 samples and dt > 0");
    double mean = 0.0;
    for (size_t i = 0; i < n; i++)
        mean += y[i];
    mean /= (double)n;
    for (size_t i = 0; i < n; i++)
        work[i] = y[i] - mean;

    gsl_fft_real_wavetable *wt = gsl_fft_real_wavetable_alloc(n);
    gsl_fft_real_workspace *ws = gsl_fft_real_workspace_alloc(n);
    if (wt == NULL || ws == NULL) {
        gsl_fft_real_wavetable_free(wt);
        gsl_fft_real_workspace_free(ws);
        return sd_err_set(err, SD_ENOMEM, "out of memory for a %zu-point FFT", n);
    }
    int rc = gsl_fft_real_transform(work, 1, n, wt, ws);
    gsl_fft_real_wavetable_free(wt);
    gsl_fft_real_workspace_free(ws);
    if (rc != GSL_SUCCESS)
        return sd_err_set(err, SD_EFAILED, "FFT failed: %s", gsl_strerror(rc));

    /* GSL's half-complex order: work[0] = re0, then (re_k, im_k) pairs,
     * and re_{n/2} last when n is even. */
    double scale = 2.0 / (double)n;
    for (size_t k = 0; k <= n / 2; k++) {
        double re, im;
        if (k == 0) {
            re = work[0];
            im = 0.0;
        } else if (2 * k == n) {
            re = work[n - 1];
            im = 0.0;
        } else {
            re = work[2 * k - 1];
            im = work[2 * k];
        }
        double a = hypot(re, im) * scale;
        if (k == 0 || 2 * k == n)
            a *= 0.5;
        freq[k] = (double)k / ((double)n * dt);
        amp[k] = a;
    }
    return SD_OK;
}
