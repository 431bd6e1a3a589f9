/* mat2.h - 2x2 matrix helpers the monodromy tests share (test-orbit,
 * test-orbit-impact): products, the exponential of a damped oscillator's
 * matrix, and max-norm distances. */
#ifndef SD_TEST_MAT2_H
#define SD_TEST_MAT2_H

#include <math.h>

/* C = A B (C may alias A or B). */
static inline void
mul2(const double A[2][2], const double B[2][2], double C[2][2])
{
    double T[2][2];
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            T[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j];
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            C[i][j] = T[i][j];
}

/* exp(A t) for A = [[0, 1], [-a, -b]], underdamped (a > b^2/4): with
 * w = sqrt(a - b^2/4), exp(A t) = e^(-b t/2) [cos(w t) I + sin(w t)/w (A + b/2 I)]
 * (A + b/2 I squares to -w^2 I). */
static inline void
expm_osc(double a, double b, double t, double E[2][2])
{
    double w = sqrt(a - b * b / 4.0), g = exp(-b * t / 2.0);
    double cs = cos(w * t), sn = sin(w * t) / w;
    E[0][0] = g * (cs + sn * b / 2.0);
    E[0][1] = g * sn;
    E[1][0] = g * sn * -a;
    E[1][1] = g * (cs + sn * (-b + b / 2.0));
}

/* The largest |A - B| and |A| entries; NaN when an entry is NaN (an
 * 'if (e > d)' maximum skipped NaN, so a matrix of NaN was at distance 0
 * from any other and every check of it passed). */
static inline double
mat_dist(const double A[2][2], const double B[2][2])
{
    double d = 0.0;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            double e = fabs(A[i][j] - B[i][j]);
            if (!(e <= d))
                d = e;
        }
    return d;
}

static inline double
mat_max(const double A[2][2])
{
    double d = 0.0;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            double e = fabs(A[i][j]);
            if (!(e <= d))
                d = e;
        }
    return d;
}

#endif /* SD_TEST_MAT2_H */
