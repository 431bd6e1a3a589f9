/* cmd-lyap.c - lyap: top Lyapunov exponent of the current attractor. */
#include <config.h>
#include <math.h>
#include <string.h>
#include "cmd.h"
#include "dyn.h"
#include "session.h"

static enum cmd_retval
cmd_lyap_exec(struct session *s, int argc, char **argv)
{
    long n = 0;
    int method = 1, both = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--benettin") == 0)
            method = 1;
        else if (strcmp(argv[i], "--variational") == 0)
            method = 2;
        else if (strcmp(argv[i], "--both") == 0)
            both = 1;
        else if (argv[i][0] == '-' && argv[i][1] == '-')
            return cmd_bad_option(s, "lyap", argv[i]);
        else if (cmd_arg_int(s, argv[i], "lyap: periods", 1, 100000000, &n) != 0)
            return CMD_ERROR;
    }
    if ((method == 2 || both) && s->params.impacts != SD_IMPACTS_OFF) {
        sess_error(s, "lyap: the variational method needs impacts off (set impacts off); "
                      "Benettin works with impacts");
        return CMD_ERROR;
    }
    lyap_result a, b;
    if (dyn_lyap(s, both ? 1 : method, n, &a) != 0)
        return CMD_ERROR;
    const char *what = a.lambda > s->params.lyap_tol     ? "positive: chaos"
                       : fabs(a.lambda) <= s->params.lyap_tol ? "about zero: quasi-periodic"
                                                             : "negative: a stable orbit";
    fprintf(s->out, "lambda1 = %.6g per unit tau (%s, %lld periods from the current state; %s)\n",
            a.lambda, s->lyap_method == 1 ? "Benettin, d0 1e-8" : "variational",
            (long long)a.periods, what);
    if (both) {
        if (dyn_lyap(s, 2, n, &b) != 0)
            return CMD_ERROR;
        fprintf(s->out, "lambda1 = %.6g per unit tau (variational, saltation matrices); "
                "difference %.3g\n", b.lambda, fabs(a.lambda - b.lambda));
    }
    return CMD_OK;
}

static const char *const lyap_words[] = {"--benettin", "--variational", "--both", NULL};

const struct cmd_entry cmd_lyap_entry = {
    .name = "lyap",
    .usage = "[N] [--benettin|--variational|--both]",
    .help = "top Lyapunov exponent of the current attractor",
    .longhelp =
        "Computes the top Lyapunov exponent over N forcing periods (default\n"
        "`keep`) from the current state, without advancing the trajectory:\n"
        "Benettin's two-trajectory method with the same event logic in each\n"
        "copy (default; any impact setting), or the variational method with\n"
        "saltation matrices at the contact changes (impacts off). --both\n"
        "prints both. Negative for a periodic orbit, positive for chaos.",
    .min_args = 0, .max_args = 3,
    .flags = CMD_SLOW,
    .complete = CMPL_WORDS,
    .words = lyap_words,
    .exec = cmd_lyap_exec
};
