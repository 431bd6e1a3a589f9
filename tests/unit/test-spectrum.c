/* test-spectrum.c - amplitude spectra against known signals. */
#include <config.h>
#include <math.h>
#include <stdlib.h>
#include "core/spectrum.h"
#include "tap.h"

int
main(void)
{
    gsl_set_error_handler_off();
    sd_err e;
    /* 2.385 cos(2 pi 7 t / T) + 0.4 sin(2 pi 19 t / T) + 1.3 on 1000 points
     * (not a power of two: mixed radix) over T = 1000 dt. */
    enum { N = 1000 };
    double *y = malloc(N * sizeof *y), *w = malloc(N * sizeof *w);
    double *f = malloc((N / 2 + 1) * sizeof *f), *a = malloc((N / 2 + 1) * sizeof *a);
    double dt = 0.01;
    for (int i = 0; i < N; i++) {
        double t = i * dt;
        y[i] = 1.3 + 2.385 * cos(2 * M_PI * 7 * t / (N * dt))
               + 0.4 * sin(2 * M_PI * 19 * t / (N * dt));
    }
    ok(spec_amplitude(y, N, dt, f, a, w, &e) == SD_OK, "spectrum of 1000 points");
    /* Bins fall exactly on the tones: only rounding remains (1e-12). */
    is_rel(a[7], 2.385, 1e-12, "amplitude of the cosine");
    is_rel(a[19], 0.4, 1e-12, "amplitude of the sine");
    is_abs(a[0], 0.0, 1e-12, "mean removed");
    is_abs(a[8], 0.0, 1e-12, "no leakage on a neighbouring bin");
    is_rel(f[7], 7.0 / (N * dt), 1e-15, "frequency of bin 7");

    /* Resampling an uneven record of a line is exact. */
    double t[5] = {0, 0.3, 0.35, 1.2, 2.0}, yy[5], out[5];
    for (int i = 0; i < 5; i++)
        yy[i] = 2.0 * t[i] - 1.0;
    ok(spec_resample(t, yy, 5, 0.0, 0.5, 5, out, &e) == SD_OK, "resample");
    int exact = 1;
    for (int j = 0; j < 5; j++)
        exact &= fabs(out[j] - (2.0 * 0.5 * j - 1.0)) < 1e-14;
    ok(exact, "linear interpolation reproduces a line");

    ok(spec_amplitude(y, 3, dt, f, a, w, &e) == SD_EINVAL, "too few samples refused: %s", e.msg);
    ok(spec_resample(t, yy, 1, 0, 0.5, 5, out, &e) == SD_EINVAL, "one sample refused");
    free(y);
    free(w);
    free(f);
    free(a);
    return tap_done();
}
