/* cmdgen.c - random command lines for the UI tests (see cmdgen.h). */
#include <config.h>
#include "cmdgen.h"

#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/time.h>
#include "core/params.h"
#include "interrupt.h"

uint64_t rng_state;

/* xorshift64*: a fixed sequence per seed on every platform. */
uint64_t
rng(void)
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return rng_state * 2685821657736338717ull;
}

int
pick(int n)
{
    return (int)(rng() % (uint64_t)n);
}

double
uniform(double lo, double hi)
{
    return lo + (hi - lo) * (double)(rng() >> 11) / 9007199254740992.0;
}

/* What Ctrl-C does at the terminal, from the timer's signal. */
void
timer_install(void)
{
    sd_interrupt_on(SIGPROF);
}

/* ITIMER_PROF: the process's user and system time, all threads together.
 * Neither libFuzzer nor the sanitizers use SIGPROF. */
void
timer_ms(int ms)
{
    struct itimerval it;
    memset(&it, 0, sizeof it);
    it.it_value.tv_usec = ms * 1000;
    it.it_interval.tv_usec = ms * 1000;
    setitimer(ITIMER_PROF, &it, NULL);
}

/* The parameters the sessions change, with the ranges their values are
 * drawn from (in the display unit; a unit suffix is sometimes added). */
struct knob {
    const char *name;
    double lo, hi;
    const char *unit;         /* a unit the value may be written in, or NULL */
    double per_unit;          /* display units per that unit */
};
static const struct knob knobs[] = {
    {"omega", 0.8, 1.6, NULL, 0},
    {"Fm", 0.1, 0.9, NULL, 0},
    {"xi", 0.02, 0.1, NULL, 0},
    {"eps", 0.05, 0.2, NULL, 0},
    {"D", 0.5, 1.5, NULL, 0},
    {"phase0", 0.0, 0.9, NULL, 0},
    {"restitution", 0.6, 1.0, NULL, 0},
    {"module", 4.0, 6.0, "m", 1e-3},
    {"backlash", 20.0, 80.0, "mm", 1e-3},
    {"E1", 150.0, 220.0, "MPa", 1e3},
    {"I1", 0.15, 0.3, "kgm2", 1e-6},
    {"speed", 500.0, 4000.0, "Hz", 1.0 / 60.0},
    {"z1", 18, 25, NULL, 0},
    {"impacts", 0, 0, NULL, 0},
    {"backside", 0, 0, NULL, 0},
    {"mesh_stiffness", 0, 0, NULL, 0},
    {"method", 0, 0, NULL, 0},
};
#define NKNOBS (sizeof knobs / sizeof knobs[0])

/* A unique prefix of name, sometimes shorter than the whole. */
static void
typed_name(const char *name, char *buf, size_t n)
{
    size_t len = strlen(name);
    size_t cut = len;
    if (pick(3) == 0) {
        /* The shortest prefix that still finds this parameter alone. */
        for (size_t k = 1; k < len; k++) {
            snprintf(buf, n, "%.*s", (int)k, name);
            const param_desc *d = params_lookup(buf, NULL);
            if (d != NULL && strcmp(d->name, name) == 0) {
                cut = k + (size_t)pick((int)(len - k) + 1);
                break;
            }
        }
    }
    snprintf(buf, n, "%.*s", (int)cut, name);
}

static void
typed_value(const struct knob *k, char *buf, size_t n)
{
    const param_desc *d = params_lookup(k->name, NULL);
    if (d->type == SD_PT_ENUM) {
        int nw = 0;
        while (d->words[nw] != NULL)
            nw++;
        snprintf(buf, n, "%s", d->words[pick(nw)]);
        return;
    }
    if (d->type == SD_PT_INT) {
        snprintf(buf, n, "%d", (int)k->lo + pick((int)(k->hi - k->lo) + 1));
        return;
    }
    double x = uniform(k->lo, k->hi);
    int digits = pick(2) ? 4 : 17;     /* short, or every digit of a double */
    if (k->unit != NULL && pick(2))
        snprintf(buf, n, "%.*g%s", digits, x * k->per_unit, k->unit);
    else
        snprintf(buf, n, "%.*g", digits, x);
}

/* One random state-changing command into buf; *interrupt set when the
 * command is a long run to be stopped by the timer. */
void
random_command(char *buf, size_t n, int *interrupt)
{
    static const char *const groups[] = {"model", "gear", "numerics", "operating"};
    static const char *const readings[] = {"elastic", "line", "literal", "viscous", "best161",
                                           "noimpact"};
    static const char *const gears[] = {"g1.gear", "g2.gear"};
    static const char *const refused[] = {
        "set omega -1", "set z1 30 z2 -1", "set Fm 0.3 omgea 1", "reset nosuch",
        "set z1 80 z2 80 addendum_coef 1.4", "run 0", "ic 1", "gear load nosuch.gear"
    };
    char name[40], value[40];
    size_t len;
    *interrupt = 0;
    int r = pick(100);
    if (r < 32) {
        len = (size_t)snprintf(buf, n, "set");
        int pairs = 1 + pick(3);
        for (int i = 0; i < pairs; i++) {
            const struct knob *k = &knobs[pick((int)NKNOBS)];
            typed_name(k->name, name, sizeof name);
            typed_value(k, value, sizeof value);
            static const char *const forms[] = {" %s %s", " %s=%s", " %s= %s", " %s = %s"};
            len += (size_t)snprintf(buf + len, n - len, forms[pick(4)], name, value);
        }
    } else if (r < 40) {
        typed_name(knobs[pick((int)NKNOBS)].name, name, sizeof name);
        snprintf(buf, n, "reset %s", name);
    } else if (r < 43) {
        snprintf(buf, n, "reset %s", groups[pick(4)]);
    } else if (r < 45) {
        snprintf(buf, n, pick(2) ? "reset" : "reset all");
    } else if (r < 60) {
        snprintf(buf, n, "run %d", 1 + pick(15));
    } else if (r < 64) {
        snprintf(buf, n, "run --from-rest %d", 1 + pick(10));
    } else if (r < 66) {
        snprintf(buf, n, "run");
    } else if (r < 77) {
        /* More periods than run in the timer's time: Ctrl-C stops it. */
        snprintf(buf, n, pick(4) ? "run 200000" : "run --from-rest 200000");
        *interrupt = 1;
    } else if (r < 82) {
        snprintf(buf, n, "ic %.17g %.4g", uniform(-1, 1), uniform(-0.5, 0.5));
    } else if (r < 87) {
        snprintf(buf, n, "gear load %s", gears[pick(2)]);
    } else if (r < 92) {
        snprintf(buf, n, "reading %s", readings[pick(6)]);
    } else {
        snprintf(buf, n, "%s", refused[pick((int)(sizeof refused / sizeof refused[0]))]);
    }
}

void
cmdgen_files(void)
{
    static const char *const text[2] = {
        "z1 = 23\nmodule = 4.5 mm\nbacklash = 60 um\n",
        "E1 = 206 GPa\nface1 = 40 mm\nI1 = 0.25 kgmm2\nbacklash = unset\n"};
    static const char *const name[2] = {"g1.gear", "g2.gear"};
    for (int i = 0; i < 2; i++) {
        FILE *f = fopen(name[i], "w");
        if (f != NULL) {
            fputs(text[i], f);
            fclose(f);
        }
    }
}
