/*
 * soak.c - a long session (`make soak`, not in `make check`; issue 26
 * item 5): one session runs SOAK_N (default 100000) random commands --
 * the replay test's generator (state changes in every spelling, runs, runs
 * stopped by a timer as Ctrl-C stops them, refused commands) and, a third
 * of the time, commands that read, build and write results (show, state,
 * small sweeps, stiffness tables, exports, gnuplot scripts, unknown words)
 * -- while its resident size is sampled every 1000 commands.  It passes
 * when the resident size over the last tenth of the commands exceeds the
 * one over the tenth after the first by less than 10 %, each the median of
 * its ten samples, each taken after malloc_trim: one sample moves with the
 * state of the moment (a run's logs, the arena's fragmentation), and the
 * high-water mark (ru_maxrss, printed too) is the largest of ever more
 * such states, so it creeps up without any leak; the median of a window
 * moves only with what the session keeps.  The heap in use (mallinfo2)
 * is printed as well.  The sweep cache,
 * which keeps every point up to 256 MB by design, is emptied before each
 * sample (SOAK_KEEP_CACHE=1 keeps it).  Under AddressSanitizer (configure
 * with CFLAGS=-fsanitize=address) every memory error and leak fails it as
 * well.  SD_SEED=N repeats a sequence; SOAK_TRACE=1 prints each sample.
 */
#include <config.h>

#include <malloc.h>
#include <sys/resource.h>
#include <signal.h>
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

/* The resident size's high-water mark of this process, bytes. */
static double
maxrss_bytes(void)
{
    struct rusage ru;
    return getrusage(RUSAGE_SELF, &ru) == 0 ? (double)ru.ru_maxrss * 1024.0 : 0.0;
}

/* Heap bytes in use (mallinfo2). */
static double
heap_bytes(void)
{
    struct mallinfo2 mi = mallinfo2();
    return (double)(mi.uordblks + mi.hblkhd);
}

/* Resident bytes of this process (Linux: /proc/self/statm), or 0. */
static double
rss_bytes(void)
{
    FILE *f = fopen("/proc/self/statm", "r");
    long pages = 0, res = 0;
    if (f == NULL)
        return 0.0;
    if (fscanf(f, "%ld %ld", &pages, &res) != 2)
        res = 0;
    fclose(f);
    return (double)res * (double)sysconf(_SC_PAGESIZE);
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

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_alarm;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGALRM, &sa, NULL);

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
    const long nsamp = ncmd / 1000;
    double *rs = calloc((size_t)nsamp + 1, sizeof *rs);
    if (rs == NULL)
        return 99;
    double heap_lo[2] = {1e300, 1e300}, heap_hi[2] = {0.0, 0.0};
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
        if (i % 1000 == 0) {
            /* The sweep cache keeps every point computed, up to 256 MB by
             * design: emptied before each sample, so that what is measured
             * is what the session should not keep. */
            if (getenv("SOAK_KEEP_CACHE") == NULL)
                cmd_execute_line(&s, "sweep cache clear");
            /* The allocator's free pages back to the system first, so that
             * the sample is what is in use and its fragmentation. */
#ifndef __SANITIZE_ADDRESS__
            malloc_trim(0);
#endif
            double r = rss_bytes(), hw = maxrss_bytes(), hp = heap_bytes();
            if (getenv("SOAK_TRACE") != NULL)
                printf("soak: %ld commands: resident %.1f MiB, high-water %.1f MiB, heap in use "
                       "%.1f MiB\n", i, r / 1048576.0, hw / 1048576.0, hp / 1048576.0);
            if (r > rss_max)
                rss_max = r;
            if (rss_tenth == 0.0 && i >= ncmd / 10) {
                rss_tenth = r;
                hw_tenth = hw;
            }
            if (rss_tenth > 0.0) {
                int half = i > ncmd / 10 + (ncmd - ncmd / 10) / 2;
                heap_lo[half] = hp < heap_lo[half] ? hp : heap_lo[half];
                heap_hi[half] = hp > heap_hi[half] ? hp : heap_hi[half];
            }
            rss_end = r;
            hw_end = hw;
            rs[i / 1000 - 1] = r;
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
    long w = nsamp / 10 > 0 ? nsamp / 10 : 1;
    double med_a = median(rs + w, w), med_b = median(rs + nsamp - w, w);
    free(rs);
    double growth = med_a > 0 ? (med_b - med_a) / med_a : 0.0;
    printf("soak: %ld commands in %ld s (seed %llu): %ld refused or failed, %ld runs stopped "
           "by the timer\n", ncmd, (long)(time(NULL) - t0), (unsigned long long)seed, failed,
           interrupted);
    long tenth = (ncmd / 10 + 999) / 1000 * 1000;
    printf("soak: resident size, median of commands %ld..%ld: %.1f MiB; of the last %ld: "
           "%.1f MiB (%+.1f %%)\n", w * 1000, 2 * w * 1000, med_a / 1048576.0, w * 1000,
           med_b / 1048576.0, 100.0 * growth);
    printf("soak: resident high-water after %ld commands %.1f MiB, at the end %.1f MiB\n", tenth,
           hw_tenth / 1048576.0, hw_end / 1048576.0);
    printf("soak: resident size sampled after %ld commands %.1f MiB, at the end %.1f MiB, "
           "largest %.1f MiB\n", tenth, rss_tenth / 1048576.0, rss_end / 1048576.0,
           rss_max / 1048576.0);
    printf("soak: heap in use, first and second half after that: %.1f..%.1f MiB, "
           "%.1f..%.1f MiB\n", heap_lo[0] / 1048576.0, heap_hi[0] / 1048576.0,
           heap_lo[1] / 1048576.0, heap_hi[1] / 1048576.0);
    if (growth >= 0.10) {
        printf("soak: FAIL: the resident size grew by 10 %% or more\n");
        return 1;
    }
    printf("soak: PASS\n");
    return 0;
}
