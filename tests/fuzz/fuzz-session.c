/*
 * fuzz-session.c - libFuzzer harness: one session across many commands.
 *
 * fuzz-cmd runs one line in a fresh session; most of the program's state
 * (a trajectory, the current sweep, map, basins grid, orbit and branches,
 * the output redirection, loaded gears) only exists after several commands,
 * and the code that reads it is reached only by a command that follows
 * those.  Here the input is read as a program: each command is drawn from
 * the input's bytes (a byte picks a template, the next bytes fill its
 * slots), up to FUZZ_SESSION_MAX commands in one session, so that a
 * mutation of a byte changes one command's word or number and keeps the
 * rest of the sequence.  A byte below 48 instead takes the replay test's
 * generator (tests/ui/cmdgen.c, its random source the input's bytes): the
 * state changes in every spelling the parser takes.
 *
 * The session starts as fuzz-cmd's (transient 4, keep 8, steps 64,
 * mem_limit 64); every command has FUZZ_SESSION_BUDGET_MS of wall time
 * (40, or the environment's FUZZ_SESSION_BUDGET_MS, 1 to 10000) before it
 * is stopped as Ctrl-C stops it.  Files: g1.gear and g2.gear
 * (cmdgen's) in the scratch directory, emptied after each input; no
 * command names a path outside it.  With SPURDYN_FUZZ_ECHO set, each line
 * is printed on standard error before it runs (to read what a finding did).
 */
#include <config.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "../ui/cmdgen.h"
#include "dispatch.h"
#include "fuzz.h"
#include "session.h"

#define FUZZ_SESSION_MAX 24
#define FUZZ_SESSION_BUDGET_MS 40

static long budget_ms = FUZZ_SESSION_BUDGET_MS;

int
LLVMFuzzerInitialize(int *argc, char ***argv)
{
    fuzz_setup(argc, argv);
    budget_ms = fuzz_env_ms("fuzz-session", "FUZZ_SESSION_BUDGET_MS", budget_ms);
    return 0;
}

/* Slots: {i:LO:HI} an integer, {f:LO:HI} a number, {w:A|B|C} a word. */
static const char *const templ[] = {
    "run {i:1:12}",
    "run --from-rest {i:1:8}",
    "ic {f:-1.5:1.5} {f:-1:1}",
    "set {w:omega|Fm|xi|eps|D|kamp|restitution|steps|transient|keep} {f:0:3}",
    "set impacts {w:off|boundary|full}; reading {w:elastic|line|literal|viscous|noimpact}",
    "set friction {w:off|on} backside {w:dynamic|literal} preload {w:off|on}",
    "set method {w:rk4|rkf45|rk8pd} tol {w:1e-6|1e-9|1e-3}",
    "set mesh_stiffness {w:table|constant|sine|square} kamp {f:0:0.5}",
    "reset {w:all|model|gear|numerics|operating|omega|steps}",
    "sweep {w:omega|Fm|xi|eps} {f:0.3:1.5} {f:0.4:2.5} {i:1:7} --transient {i:1:4} "
        "--keep {i:1:5} {w:--up|--down|--both|--lyap|--start fixed|--start noimpact|}",
    "sweep {w:table|cache|transitions|cache clear}",
    "sweep {w:save|load|compare} s.sweep",
    "bifurcation {w:x|v|--up|--down|--branches|}",
    "map omega {f:0.5:1.2} {f:1.2:2} {i:1:3} {w:Fm|xi|eps} {f:0.05:0.2} {f:0.2:0.4} {i:1:3} "
        "--transient {i:1:3} --keep {i:1:3} {w:--up|--down|--lyap|}",
    "map {w:show motion|show lyap|show impacts|show force|show contacts|}",
    "map {w:save|load|compare} m.map",
    "basins x {f:-1:0} {f:0:1} {i:1:4} v {f:-1:0} {f:0:1} {i:1:4} --transient {i:1:4} "
        "--keep {i:1:3} --stride {i:1:3} {w:--no-early|}",
    "basins {w:sample 3|sample 2 7|}",
    "basins {w:save|load|compare} b.basins",
    "orbit {i:1:4}",
    "continue {w:omega|Fm|xi} {f:0.5:2} {w:--max 5|--max 3|--step 0.01 --max 4|--branch pd --max 3}",
    "continue2 {w:pd|fold|grazing} {w:xi|eps|Fm} {f:0:0.3} --max {i:2:5}",
    "branches",
    "lyap {w:|20|--variational|--benettin|--both|--until 0.01}",
    "period",
    "state",
    "transient {w:|10}",
    "{w:phase|poincare|spectrum x|spectrum v --periods 4|spectrum force|history x}",
    "{w:impacts|meshforce|friction|loadshare|stiffness|geometry|impact 0.1}",
    "show {w:|derived|omega|model|gear}",
    "export {w:phase|poincare|sweep|map|basins|orbit|branch|spectrum|trajectory|impacts} e.{w:csv|tsv|dat}",
    "plot {w:phase|sweep|map|basins|orbit} to p.png",
    "gear {w:load g1.gear|load g2.gear|save g3.gear|load g3.gear}",
    "start {w:rest|noimpact 3|state 0.5 0.1|ramp omega 0.5 2 2}",
    "save s.sd",
    "source s.sd",
    "output {w:o.txt|}",
    "echo {w:a|\"b; c\"}",
    "history {i:1:5}",
    "timer {w:on|off}",
    "help {w:sweep|omega|map|set}",
};
#define NTEMPL (sizeof templ / sizeof templ[0])

/* The numbers a {f:...} slot takes for its top sixteen values. */
static const char *const edge[16] = {"0", "-1", "1e9", "nan", "inf", "-0", "1e-300", "2",
                                     "10", "0.5", "3", "100", "-2", "1e3", "7", "1"};

static const uint8_t *src, *src_end;

static unsigned
byte(void)
{
    return src < src_end ? *src++ : 0u;
}

/* cmdgen's random source: the input's next eight bytes. */
static void
seed_cmdgen(void)
{
    uint64_t s = 0;
    for (int k = 0; k < 8; k++)
        s = s << 8 | byte();
    rng_state = s | 1u;
}

/* templ[t] with its slots filled from the input into buf. */
static void
fill(const char *t, char *buf, size_t n)
{
    size_t len = 0;
    for (const char *p = t; *p != '\0' && len + 1 < n;) {
        if (*p != '{') {
            buf[len++] = *p++;
            continue;
        }
        const char *close = strchr(p, '}');
        if (close == NULL)
            break;
        char spec[200];
        snprintf(spec, sizeof spec, "%.*s", (int)(close - p - 1), p + 1);
        char out[64] = "";
        double lo, hi;
        if (spec[0] == 'w') {
            /* The k-th of the words between '|'. */
            int nw = 1;
            for (const char *c = spec + 2; *c; c++)
                nw += *c == '|';
            int k = (int)(byte() % (unsigned)nw);
            const char *w = spec + 2;
            for (; k > 0; k--)
                w = strchr(w, '|') + 1;
            size_t wl = strcspn(w, "|");
            snprintf(out, sizeof out, "%.*s", (int)wl, w);
        } else if (sscanf(spec + 1, ":%lf:%lf", &lo, &hi) == 2) {
            unsigned b = byte() << 8 | byte();
            if (spec[0] == 'i')
                snprintf(out, sizeof out, "%d", (int)lo + (int)(b % (unsigned)(hi - lo + 1)));
            else if (b >= 0xfff0u)
                snprintf(out, sizeof out, "%s", edge[b & 15]);
            else
                snprintf(out, sizeof out, "%.6g", lo + (hi - lo) * (double)b / 65519.0);
        }
        len += (size_t)snprintf(buf + len, n - len, "%s", out);
        if (len >= n)
            len = n - 1;
        p = close + 1;
    }
    buf[len] = '\0';
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    src = data;
    src_end = data + size;
    cmdgen_files();
    struct session s;
    fuzz_session_begin(&s);
    fuzz_session_small(&s);
    char line[512];
    const char *e = getenv("SPURDYN_FUZZ_ECHO");
    const int echo = e != NULL && e[0] != '\0';
    for (int k = 0; k < FUZZ_SESSION_MAX && src < src_end; k++) {
        unsigned b = byte();
        if (b < 48) {
            int interrupt;
            seed_cmdgen();
            random_command(line, sizeof line, &interrupt);
        } else {
            fill(templ[b % NTEMPL], line, sizeof line);
        }
        if (echo)
            fprintf(stderr, "fuzz-session: %s\n", line);
        fuzz_budget_start(budget_ms);
        cmd_execute_line(&s, line);
        fuzz_budget_stop();
    }
    fuzz_session_end(&s);
    fuzz_clean_dir();
    return 0;
}
