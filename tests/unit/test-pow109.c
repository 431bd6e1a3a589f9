/* test-pow109.c - sd_pow109 against pow(d, 10.0/9.0): within 1 ulp over
 * the range the impact law meets and beyond, the special values, and the
 * cell and binade boundaries of its tables. */
#include <config.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include "core/pow109.h"
#include "tap.h"

/* |a - b| in units of the last place of b. */
static double
ulps(double a, double b)
{
    return fabs(a - b) / (nextafter(b, INFINITY) - b);
}

int
main(void)
{
    /* Special values: the impact-law convention is 0 without deformation. */
    ok(sd_pow109(0.0) == 0.0, "0^n = 0");
    ok(sd_pow109(-1.0) == 0.0, "negative d gives 0");
    ok(sd_pow109(NAN) == 0.0, "NaN gives 0 (as d > 0 ? pow : 0)");
    ok(sd_pow109(1e-310) == pow(1e-310, SD_N109), "subnormal d: pow");
    ok(sd_pow109(1e300) == pow(1e300, SD_N109), "huge d: pow");
    ok(sd_pow109(INFINITY) == INFINITY, "inf");
    /* A log-uniform scan of [2^-899, 2^899] and a uniform one of [0, 2]. */
    double worst = 0.0, at = 0.0;
    uint64_t s = 88172645463325252ULL;
    for (int k = 0; k < 2000000; k++) {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        double u = (double)(s >> 11) * 0x1p-53;
        double d = k & 1 ? 2.0 * u : exp2(-899.0 + 1798.0 * u);
        if (!(d > 0.0))
            continue;
        double e = ulps(sd_pow109(d), pow(d, SD_N109));
        if (e > worst) {
            worst = e;
            at = d;
        }
    }
    ok(worst <= 1.0, "random d: within 1 ulp of pow (worst %.2f at %.17g)", worst, at);
    /* Cell edges (1/128 of the mantissa) and binades around 1, both sides. */
    worst = 0.0;
    for (int e = -40; e <= 40; e++)
        for (int i = 0; i <= 128; i++) {
            double c = ldexp(1.0 + i / 128.0, e);
            double dd[3] = {nextafter(c, 0.0), c, nextafter(c, INFINITY)};
            for (int j = 0; j < 3; j++) {
                double x = ulps(sd_pow109(dd[j]), pow(dd[j], SD_N109));
                worst = x > worst ? x : worst;
            }
        }
    ok(worst <= 1.0, "cell and binade edges: within 1 ulp of pow (worst %.2f)", worst);
    ok(sd_pow109(1.0) == 1.0 || ulps(sd_pow109(1.0), 1.0) <= 1.0, "1^n");
    return tap_done();
}
