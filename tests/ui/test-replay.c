/*
 * test-replay.c - `save` replays what was computed.  Sessions of random
 * state-changing commands (set in every spelling the parser takes, with
 * abbreviated names, units and many-digit values; reset of a name, a
 * group or everything; run, run --from-rest, runs interrupted by a timer
 * through the same flag as Ctrl-C; ic; gear load; reading; refused
 * commands) are saved, the file is sourced in a new session, and the
 * replay must give the same `state` and `show changed` text and the same
 * bits in every parameter.  The seed is printed; SD_SEED=N repeats one.
 * Links the UI library.  TAP output.
 */
#include <config.h>

#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/time.h>
#include <unistd.h>
#include "tap.h"
#include "cmdgen.h"
#include "cmd.h"
#include "commands.h"
#include "dispatch.h"
#include "core/params.h"
#include "session.h"

#define ROUNDS 24
#define COMMANDS 28

/* The text commands print, read from a temporary file. */
static char *
slurp(FILE *f)
{
    fflush(f);
    long len = ftell(f);
    char *s = calloc((size_t)len + 1, 1);
    rewind(f);
    if (len > 0 && fread(s, 1, (size_t)len, f) != (size_t)len)
        s[0] = '\0';
    return s;
}

/* `state` and `show changed` of s, as text. */
static char *
observe(struct session *s)
{
    FILE *f = tmpfile(), *keep = s->out;
    s->out = f;
    cmd_execute_line(s, "state");
    cmd_execute_line(s, "show changed");
    s->out = keep;
    char *t = slurp(f);
    fclose(f);
    return t;
}

/* Every parameter holds the same bits in a and b. */
static int
same_params(const sd_params *a, const sd_params *b, char *which, size_t n)
{
    for (size_t i = 0; i < params_count; i++) {
        param_value x, y;
        params_load(a, &params_table[i], &x);
        params_load(b, &params_table[i], &y);
        if (x.mode != y.mode || memcmp(&x.x, &y.x, sizeof x.x) != 0) {
            snprintf(which, n, "%s: %.17g (mode %d) against %.17g (mode %d)",
                     params_table[i].name, x.x, x.mode, y.x, y.mode);
            return 0;
        }
    }
    return 1;
}

int
main(void)
{
    char tmpl[] = "/tmp/test-replay-XXXXXX";
    if (mkdtemp(tmpl) == NULL || chdir(tmpl) != 0) {
        printf("1..0 # SKIP cannot make a scratch directory\n");
        return 0;
    }
    const char *env = getenv("SD_SEED");
    uint64_t seed = env != NULL ? strtoull(env, NULL, 10) : 20261217;
    printf("# seed %llu (SD_SEED=N to repeat one)\n", (unsigned long long)seed);
    cmdgen_files();

    timer_install();

    /* Commands' messages (the refused ones, the interrupted runs) go to
     * stderr; they are kept out of the TAP stream. */
    FILE *noise = tmpfile();
    fflush(stderr);
    int saved_err = dup(STDERR_FILENO);
    dup2(fileno(noise), STDERR_FILENO);

    int interrupted = 0, total_cmds = 0;
    for (int round = 0; round < ROUNDS; round++) {
        rng_state = seed * 1000003u + (uint64_t)round + 1;
        char log[COMMANDS][160];
        struct session a, b;
        sess_init(&a);
        a.cmds = cmd_table;
        a.batch = 1;
        FILE *out = tmpfile();
        a.out = out;
        /* Short runs: a session of many commands stays well under a second. */
        cmd_execute_line(&a, "set transient 10 keep 8");
        for (int i = 0; i < COMMANDS; i++) {
            int intr;
            random_command(log[i], sizeof log[i], &intr);
            if (intr)
                timer_ms(2 + pick(8));
            sd_interrupted = 0;
            cmd_execute_line(&a, log[i]);
            timer_ms(0);
            if (intr && sd_interrupted)
                interrupted++;
            sd_interrupted = 0;
        }
        total_cmds += COMMANDS;
        char *want = observe(&a);
        cmd_execute_line(&a, "save replay.sd");

        sess_init(&b);

        b.cmds = cmd_table;
        b.batch = 1;
        b.out = out;
        int nerr = b.nerr;
        cmd_execute_line(&b, "source replay.sd");
        char *got = observe(&b);
        char which[200] = "";
        int params_same = same_params(&a.params, &b.params, which, sizeof which);
        ok(b.nerr == nerr && strcmp(want, got) == 0 && params_same,
           "round %d: the replay of %d random commands gives the same state, show changed "
           "and parameters", round, COMMANDS);
        if (b.nerr != nerr || strcmp(want, got) != 0 || !params_same) {
            printf("# replay errors: %d\n# parameters: %s\n", b.nerr - nerr,
                   params_same ? "same" : which);
            printf("# session:\n");
            for (int i = 0; i < COMMANDS; i++)
                printf("#   %s\n", log[i]);
            printf("# want:\n%s# got:\n%s", want, got);
            FILE *f = fopen("replay.sd", "r");
            char line[400];
            printf("# saved file:\n");
            while (f != NULL && fgets(line, sizeof line, f) != NULL)
                printf("#   %s", line);
            if (f != NULL)
                fclose(f);
        }
        free(want);
        free(got);
        sess_free(&a);
        sess_free(&b);
        fclose(out);
    }
    fflush(stderr);
    dup2(saved_err, STDERR_FILENO);
    close(saved_err);
    fclose(noise);
    /* The timer must have stopped runs, or the test says nothing about them. */
    ok(interrupted >= ROUNDS / 2, "%d of %d commands were runs interrupted by the timer",
       interrupted, total_cmds);
    unlink("g1.gear");
    unlink("g2.gear");
    unlink("replay.sd");
    if (chdir("/") == 0)
        rmdir(tmpl);
    return tap_done();
}
