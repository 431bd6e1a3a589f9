/*
 * soak.c - a long session (`make soak`, not in `make check`; issue 26
 * item 5): one session runs SOAK_N (default 100000) random commands --
 * the replay test's generator (state changes in every spelling, runs, runs
 * stopped by a timer of CPU time as Ctrl-C stops them, refused commands)
 * and, a third of the time, commands that read, build and write results
 * (show, state, small sweeps, stiffness tables, exports, gnuplot scripts,
 * unknown words) -- while its resident size and heap in use (mallinfo2)
 * are sampled every SAMPLE commands, each after malloc_trim.
 *
 * It passes when the least resident size over the last tenth of the
 * commands exceeds the least over the tenth after the first by less than
 * 10 %.  Why the least: a sample is the state of its moment, and that
 * state is of two kinds -- the session holding little (heap about 5 MiB
 * in the release build) or holding a run's logs or a table (10 to 23
 * MiB) -- so the median of a window jumps between them with the share of
 * each (with ten samples a window, the same seed gave +22 %, +15 %, +7 %
 * and -2 %).  The least is the floor the session comes back to whenever it
 * holds little, and every byte leaked, or held by fragmentation, raises
 * it as much as any other sample.  The median and mean are printed too,
 * as is the high-water mark (ru_maxrss), which is the largest of ever
 * more states and so creeps up without any leak.  The timer counts CPU
 * time (cmdgen.c) so that where a stopped run stops depends less on the
 * machine's load.  The sweep cache, which keeps every point up to 256 MB
 * by design, is emptied before each sample (SOAK_KEEP_CACHE=1 keeps it).
 * Under AddressSanitizer (configure with CFLAGS=-fsanitize=address) every
 * memory error and leak fails it, and the 10 % is judged on the least
 * heap in use, as the sanitizer's allocator counts it: the resident size
 * there is mostly ASan's own (its shadow, printed, and pages of freed
 * blocks its allocator keeps), and is printed less the shadow.  SD_SEED=N
 * repeats a sequence; SOAK_TRACE=1 prints every tenth sample.
 */
#include <config.h>

#include <malloc.h>
#include <sys/resource.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "cmdgen.h"
#include "commands.h"
#include "dispatch.h"
#include "interrupt.h"
#include "session.h"

/* Commands between samples. */
#define SAMPLE 100

static int
cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The median of v[0..n) (reordered). */
static double
median(double *v, long n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* A window of samples: its least, median, mean and largest. */
struct win {
    double lo, med, mean, hi;
};

static struct win
window(const double *v, long n)
{
    struct win r = {v[0], 0.0, 0.0, v[0]};
    double *c = malloc((size_t)n * sizeof *c);
    for (long k = 0; k < n; k++) {
        r.lo = v[k] < r.lo ? v[k] : r.lo;
        r.hi = v[k] > r.hi ? v[k] : r.hi;
        r.mean += v[k] / (double)n;
        if (c != NULL)
            c[k] = v[k];
    }
    if (c != NULL)
        r.med = median(c, n);
    free(c);
    return r;
}

/* The resident size's high-water mark of this process, bytes. */
static double
maxrss_bytes(void)
{
    struct rusage ru;
    return getrusage(RUSAGE_SELF, &ru) == 0 ? (double)ru.ru_maxrss * 1024.0 : 0.0;
}

#if defined(__SANITIZE_ADDRESS__)
#define SOAK_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SOAK_ASAN 1
#endif
#endif

#ifdef SOAK_ASAN
/* AddressSanitizer's allocator (sanitizer/allocator_interface.h, which
 * GCC does not install): mallinfo2 and malloc_trim know nothing of it. */
size_t __sanitizer_get_current_allocated_bytes(void);
void __sanitizer_purge_allocator(void);
#endif

/* Under ASan, the resident bytes of its shadow memory (x86-64: the
 * mappings from 0x7fff8000 up to 0x10007fff8000, /proc/self/smaps), else 0:
 * one byte per eight of every address the allocator has touched, which
 * grows as ASan's allocator spreads over fresh addresses (it holds off
 * reusing freed ones), not with what the program keeps. */
static double
shadow_bytes(void)
{
#if defined(SOAK_ASAN) && defined(__x86_64__)
    FILE *f = fopen("/proc/self/smaps", "r");
    char line[512];
    unsigned long lo = 0, hi = 0;
    double kb = 0.0;
    int in = 0;
    if (f == NULL)
        return 0.0;
    while (fgets(line, sizeof line, f) != NULL) {
        long v;
        if (sscanf(line, "%lx-%lx ", &lo, &hi) == 2)
            in = lo >= 0x7fff8000UL && hi <= 0x10007fff8000UL;
        else if (in && sscanf(line, "Rss: %ld kB", &v) == 1)
            kb += (double)v;
    }
    fclose(f);
    return kb * 1024.0;
#else
    return 0.0;
#endif
}

/* Heap bytes in use: mallinfo2's, or under ASan its allocator's. */
static double
heap_bytes(void)
{
#ifdef SOAK_ASAN
    return (double)__sanitizer_get_current_allocated_bytes();
#else
    struct mallinfo2 mi = mallinfo2();
    return (double)(mi.uordblks + mi.hblkhd);
#endif
}

/* The allocator's free memory back to the system before a sample, so that
 * the sample is what is in use and its fragmentation: malloc_trim, or
 * under ASan the purge of its quarantine (freed blocks it holds back, up
 * to 256 MB by default, so that a use after free is caught) and caches.
 * Without the purge the quarantine's filling and recycling was what the
 * samples measured: their least, 171 to 202 MiB, moved by +15 % with no
 * trend in it. */
static void
trim(void)
{
#ifdef SOAK_ASAN
    __sanitizer_purge_allocator();
#else
    malloc_trim(0);
#endif
}

/* Resident bytes of this process (Linux: /proc/self/statm), or 0; in
 * *anon those not backed by a file (resident less shared: the heap, the
 * stacks; not the pages of the program and its libraries, which grow as
 * more of their code is run). */
static double
rss_bytes(double *anon)
{
    FILE *f = fopen("/proc/self/statm", "r");
    long pages = 0, res = 0, shared = 0;
    *anon = 0.0;
    if (f == NULL)
        return 0.0;
    if (fscanf(f, "%ld %ld %ld", &pages, &res, &shared) != 3)
        res = shared = 0;
    fclose(f);
    const double pg = (double)sysconf(_SC_PAGESIZE);
    *anon = (double)(res - shared) * pg;
    return (double)res * pg;
}

/* A command that reads, builds or writes a result, or a bad one. */
static void
other_command(char *buf, size_t n)
{
    static const char *const fixed[] = {
        "state", "show changed", "show omega", "show derived", "period", "impacts",
        "stiffness --rows 8", "loadshare --rows 6", "friction --rows 6",
        "sweep omega 0.8 1.2 3 --transient 5 --keep 4",
        "sweep omega 1.4 1.0 3 --transient 5 --keep 4 --down",
        "sweep table", "sweep transitions", "export trajectory t.csv",
        "export stiffness s.tsv", "export sweep w.dat", "plot phase script fig.gp",
        "plot stiffness script k.gp", "save session.sd", "history", "help set",
        "nosuchcommand 1", "set nosuch 1", "sweep omega 1 0 3", "export nosuch x.csv",
        "run -5", "set omega", "\"unterminated", "show omega > shown.txt",
        "echo soak", "reset numerics", "set transient 10 keep 8"};
    snprintf(buf, n, "%s", fixed[pick((int)(sizeof fixed / sizeof fixed[0]))]);
}

int
main(void)
{
    char tmpl[] = "/tmp/spurdyn-soak-XXXXXX";
    if (mkdtemp(tmpl) == NULL || chdir(tmpl) != 0) {
        fprintf(stderr, "soak: cannot make a scratch directory\n");
        return 99;
    }
    const char *env = getenv("SD_SEED"), *nenv = getenv("SOAK_N");
    uint64_t seed = env != NULL ? strtoull(env, NULL, 10) : 20261224;
    long ncmd = nenv != NULL ? strtol(nenv, NULL, 10) : 100000;
    if (ncmd < 1000)
        ncmd = 1000;
    rng_state = seed * 1000003u + 1;
    cmdgen_files();

    timer_install();

    /* Messages of the refused commands go nowhere; the figures to stdout. */
    FILE *noise = fopen("/dev/null", "w");
    fflush(stderr);
    int saved_err = dup(STDERR_FILENO);
    if (noise == NULL || saved_err < 0) {
        fprintf(stderr, "soak: cannot open /dev/null\n");
        return 99;
    }
    dup2(fileno(noise), STDERR_FILENO);

    struct session s;
    sess_init(&s);
    s.cmds = cmd_table;
    s.batch = 1;
    FILE *out = fopen("/dev/null", "w");
    s.out = out;
    s.out_base = out;
    cmd_execute_line(&s, "set transient 10 keep 8");
    double rss_tenth = 0.0, rss_max = 0.0, rss_end = 0.0, hw_tenth = 0.0, hw_end = 0.0;
    double shadow_tenth = 0.0, shadow_end = 0.0;
    /* A sample every SAMPLE commands: the resident size (rs) and the heap
     * in use (hs). */
    const long nsamp = ncmd / SAMPLE;
    double *rs = calloc((size_t)nsamp + 1, sizeof *rs), *hs = calloc((size_t)nsamp + 1, sizeof *hs);
    double *as = calloc((size_t)nsamp + 1, sizeof *as);
    if (rs == NULL || hs == NULL || as == NULL)
        return 99;
    long interrupted = 0, failed = 0;
    time_t t0 = time(NULL);
    for (long i = 1; i <= ncmd; i++) {
        char line[200];
        int intr = 0;
        if (pick(3) == 0)
            other_command(line, sizeof line);
        else
            random_command(line, sizeof line, &intr);
        if (intr)
            timer_ms(2 + pick(8));
        sd_interrupted = 0;
        if (cmd_execute_line(&s, line) == CMD_ERROR)
            failed++;
        timer_ms(0);
        if (intr && sd_interrupted)
            interrupted++;
        sd_interrupted = 0;
        if (s.quit)
            s.quit = 0;
        if (i % SAMPLE == 0) {
            /* The sweep cache keeps every point computed, up to 256 MB by
             * design: emptied before each sample, so that what is measured
             * is what the session should not keep. */
            if (getenv("SOAK_KEEP_CACHE") == NULL)
                cmd_execute_line(&s, "sweep cache clear");
            trim();
            double an, r = rss_bytes(&an), hw = maxrss_bytes(), hp = heap_bytes();
            /* The sanitizer's shadow is not the session's (0 without ASan). */
            const double sh = shadow_bytes();
            r -= sh;
            an -= sh;
            shadow_end = sh;
            if (shadow_tenth == 0.0 && i >= ncmd / 10)
                shadow_tenth = sh;
            if (getenv("SOAK_TRACE") != NULL && i % 1000 == 0)
                printf("soak: %ld commands: resident %.1f MiB, high-water %.1f MiB, heap in use "
                       "%.1f MiB\n", i, r / 1048576.0, hw / 1048576.0, hp / 1048576.0);
            if (r > rss_max)
                rss_max = r;
            if (rss_tenth == 0.0 && i >= ncmd / 10) {
                rss_tenth = r;
                hw_tenth = hw;
            }
            rss_end = r;
            hw_end = hw;
            rs[i / SAMPLE - 1] = r;
            hs[i / SAMPLE - 1] = hp;
            as[i / SAMPLE - 1] = an;
        }
    }
    sess_free(&s);
    fclose(out);
    fflush(stderr);
    dup2(saved_err, STDERR_FILENO);
    close(saved_err);
    fclose(noise);
    const char *files[] = {"g1.gear", "g2.gear", "t.csv", "s.tsv", "w.dat", "fig.gp", "k.gp",
                           "session.sd", "shown.txt"};
    for (size_t k = 0; k < sizeof files / sizeof files[0]; k++)
        unlink(files[k]);
    if (chdir("/") == 0)
        rmdir(tmpl);
    /* The windows: the tenth after the first, and the last tenth. */
    const long w = nsamp / 10 > 0 ? nsamp / 10 : 1;
    struct win ra = window(rs + w, w), rb = window(rs + nsamp - w, w);
    struct win ha = window(hs + w, w), hb = window(hs + nsamp - w, w);
    /* The least of each tenth: a trend, or none. */
    printf("soak: least of each tenth, resident / anonymous / heap in use (MiB):");
    for (long t = 0; t < 10 && w * (t + 1) <= nsamp; t++) {
        struct win rt = window(rs + w * t, w), at = window(as + w * t, w);
        struct win ht = window(hs + w * t, w);
        printf(" %.1f/%.1f/%.1f", rt.lo / 1048576.0, at.lo / 1048576.0, ht.lo / 1048576.0);
    }
    printf("\n");
    struct win aa = window(as + w, w), ab = window(as + nsamp - w, w);
    free(rs);
    free(hs);
    free(as);
    const double growth = ra.lo > 0 ? (rb.lo - ra.lo) / ra.lo : 0.0;
    printf("soak: %ld commands in %ld s (seed %llu): %ld refused or failed, %ld runs stopped "
           "by the timer\n", ncmd, (long)(time(NULL) - t0), (unsigned long long)seed, failed,
           interrupted);
    const double MiB = 1048576.0;
    printf("soak: %ld samples, one every %d commands; windows of %ld: commands %ld..%ld and "
           "the last %ld\n", nsamp, SAMPLE, w, w * SAMPLE, 2 * w * SAMPLE, w * SAMPLE);
    printf("soak: resident size, least of each window: %.1f -> %.1f MiB (%+.1f %%)\n",
           ra.lo / MiB, rb.lo / MiB, 100.0 * growth);
    printf("soak: resident size, median %.1f -> %.1f MiB, mean %.1f -> %.1f MiB\n",
           ra.med / MiB, rb.med / MiB, ra.mean / MiB, rb.mean / MiB);
    printf("soak: anonymous resident size (not file pages), least %.1f -> %.1f MiB, median "
           "%.1f -> %.1f MiB\n", aa.lo / MiB, ab.lo / MiB, aa.med / MiB, ab.med / MiB);
    printf("soak: heap in use, least %.1f -> %.1f MiB, median %.1f -> %.1f MiB, mean %.1f -> "
           "%.1f MiB, largest %.1f -> %.1f MiB\n", ha.lo / MiB, hb.lo / MiB, ha.med / MiB,
           hb.med / MiB, ha.mean / MiB, hb.mean / MiB, ha.hi / MiB, hb.hi / MiB);
    long tenth = (ncmd / 10 + SAMPLE - 1) / SAMPLE * SAMPLE;
    printf("soak: resident high-water after %ld commands %.1f MiB, at the end %.1f MiB\n", tenth,
           hw_tenth / MiB, hw_end / MiB);
    printf("soak: resident size sampled after %ld commands %.1f MiB, at the end %.1f MiB, "
           "largest %.1f MiB\n", tenth, rss_tenth / MiB, rss_end / MiB, rss_max / MiB);
#ifdef SOAK_ASAN
    printf("soak: ASan's shadow memory, resident, left out of the sizes above: %.1f MiB after %ld "
           "commands, %.1f MiB at the end\n", shadow_tenth / MiB, tenth, shadow_end / MiB);
#else
    (void)shadow_tenth;
    (void)shadow_end;
#endif
#ifdef SOAK_ASAN
    /* Under ASan the resident size is mostly the sanitizer's: after the
     * purge its allocator still keeps pages of freed blocks (measured:
     * the least resident size less the shadow crept from 21.2 to 23.5 MiB
     * over 3 * 10^4 commands while the least heap in use stayed at 5.0 to
     * 5.1 MiB), so the verdict is on the bytes the program holds, which
     * its allocator counts exactly; the release build's is on the
     * resident size. */
    const double hgrowth = ha.lo > 0 ? (hb.lo - ha.lo) / ha.lo : 0.0;
    printf("soak: judged under ASan: the heap in use, least of each window, %+.1f %%\n",
           100.0 * hgrowth);
    if (hgrowth >= 0.10) {
        printf("soak: FAIL: the heap in use grew by 10 %% or more\n");
        return 1;
    }
#else
    if (growth >= 0.10) {
        printf("soak: FAIL: the resident size grew by 10 %% or more\n");
        return 1;
    }
#endif
    printf("soak: PASS\n");
    return 0;
}
