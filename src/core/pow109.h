/*
 * pow109.h - d^n for the default contact index n = 10/9 (MODEL.md 6.4),
 * without pow().
 *
 * Why: the impact law needs d^n at every RK4 stage, and glibc's pow was
 * 40 % of the whole bench-dyn profile (perf, cpu-clock), most of the time of
 * its impact cases (19-26 M steps/s against 90 M without impacts).  On the
 * development machine pow(d, 10/9) takes 9.5 ns (throughput) and 26 ns
 * (latency, what the sequential RK4 stages wait for); this takes 4.8 and
 * 17 ns.  (d * cbrt(cbrt(d)) was no option: 32 ns and 15 ulp.)
 *
 * What: sd_pow109(d) = pow(d, N109) with N109 = 10.0/9.0 rounded to double
 * (the value m->n holds by default), for every d > 0, and 0 for d <= 0 or
 * NaN (the convention of the impact law: no force without deformation).
 * With d = 2^e m, m in [1, 2), e = 9q + r (0 <= r < 9) and m = c_i (1 + t),
 * c_i the midpoint of the i-th of 128 cells of [1, 2) (|t| <= 2^-8):
 *     d^(10/9) = 2^(e+q) A[r][i] (1 + t)^(10/9),  A[r][i] = 2^(r/9) c_i^(10/9)
 * with A a correctly rounded double-double hi + lo (pow109.c) and
 * (1+t)^(10/9) - 1 by its Taylor polynomial of degree 6 (truncation below
 * 2e-19).  The double exponent
 * exceeds 10/9 by dn = 4.93e-17; the factor d^dn = 1 + dn ln d is applied
 * through ln d ~ e ln 2 + x - x^2/2 + x^3/3, x = m - 1 (its error, <= 0.14,
 * costs < 1e-17 relative).  Error against a 64-bit-mantissa powl, over
 * 10^7 random d, log-uniform on [1e-12, 1e3] and uniform on [0, 2]: at most
 * 0.57 ulp (pow: 0.51 ulp); it differs from pow in about 1 % of the
 * arguments, by one ulp (tests/unit/test-pow109 checks <= 1 ulp from pow
 * over [2^-899, 2^899]).  No FMA is assumed; no -ffast-math is needed.
 * Outside [2^-900, 2^900] it calls pow.
 *
 * Tables (pow109.c: 1/c_i, 1 KB; A, 9 x 128 double-doubles, 18 KB) are
 * written by tools/gen-pow109.py (`make gen-pow109`; tests/check-pow109.sh
 * checks the committed file is its output).  They are not smaller because
 * every smaller form changes results or speed: 64 cells need a degree-7
 * polynomial on the stages' critical path; A as a product of 2^(r/9) and
 * c_i^(10/9) rounds differently, which moves sd_pow109 by an ulp for some
 * d and so every impact result at rounding level; 1/c_i = 256/(257 + 2i)
 * is one correctly rounded division (the same doubles as the table) but
 * puts a division's latency before t.
 */
#ifndef SD_POW109_H
#define SD_POW109_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#define SD_POW109_N 128
#define SD_N109 (10.0 / 9.0)   /* the default contact index, as a double */

extern const double sd_pow109_ic[SD_POW109_N];    /* 1/c_i */
extern const double sd_pow109_a[9][SD_POW109_N][2];  /* 2^(r/9) c_i^(10/9), hi + lo */

static inline double
sd_pow109(double d)
{
    if (!(d >= 0x1p-900 && d <= 0x1p900))
        return d > 0.0 ? pow(d, SD_N109) : 0.0;
    uint64_t b;
    memcpy(&b, &d, sizeof b);
    const int e = (int)(b >> 52) - 1023;          /* d > 0 and normal here */
    const int eo = e + 1800, q9 = eo / 9;         /* floor division, 1800 = 9 * 200 */
    const int q = q9 - 200, r = eo - 9 * q9;
    const int i = (int)(b >> 45) & (SD_POW109_N - 1);
    /* m and the cell midpoint c = 1 + (i + 1/2)/128 by their bits. */
    const uint64_t mb = (b & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL;
    const uint64_t cb = (b & 0x000fe00000000000ULL) | 0x3ff0100000000000ULL;
    const uint64_t sb = (uint64_t)(e + q + 1023) << 52;   /* 2^(e+q), normal */
    double m, c, s;
    memcpy(&m, &mb, sizeof m);
    memcpy(&c, &cb, sizeof c);
    memcpy(&s, &sb, sizeof s);
    const double t = (m - c) * sd_pow109_ic[i];   /* m - c is exact */
    /* Off the critical path: the scaled A = hi + lo and the factor
     * d^dn = 1 + dl, dl = dn ln d:  A (1 + t Q)(1 + dl) = A + A dl + A (1 + dl) t Q. */
    const double x = m - 1.0;
    const double lnd = (double)e * 0x1.62e42fefa39efp-1 + x * (1.0 - x * (0.5 - x * (1.0 / 3.0)));
    const double *A = sd_pow109_a[r][i];
    const double dl = 0x1.c71c71c71c71cp-55 * lnd;   /* dn ln d, up to 5e-14 */
    const double ah = A[0] * s;
    const double al = A[1] * s + ah * dl;
    const double aht = (ah * (1.0 + dl)) * t;   /* keeps the cross term t Q dn ln d */
    /* (1+t)^(10/9) - 1 = t Q(t), degree 6, in Estrin's form (a short
     * dependency chain: the RK4 stages wait on it). */
    const double t2 = t * t, t4 = t2 * t2;
    const double Q = ((0x1.1c71c71c71c72p+0 + t * 0x1.f9add3c0ca458p-5)
                      + t2 * (-0x1.2ba96109f31fcp-6 + t * 0x1.1b038650820fcp-7))
                     + t4 * (-0x1.4709c307b2bcep-8 + t * 0x1.a7f035b4a553ap-9);
    /* A (1 + t Q) with A = hi + lo: one rounding of the result to first order. */
    return ah + (al + aht * Q);
}

#endif /* SD_POW109_H */
