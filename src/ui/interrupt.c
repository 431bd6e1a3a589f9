/* interrupt.c - the cancel flag and its SIGINT handler (interrupt.h). */
#include <config.h>
#include "interrupt.h"

#include <string.h>

/* Process-wide by nature: set by the SIGINT handler (and mpiui.c). */
volatile sig_atomic_t sd_interrupted = 0;

static void
on_sigint(int sig)
{
    (void)sig;
    /* Only a flag: the core polls it between steps (Lua's laction). */
    sd_interrupted = 1;
}

void
sd_interrupt_on(int sig)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;          /* no SA_RESTART: a blocked read returns EINTR */
    sigaction(sig, &sa, NULL);
}

void
sd_interrupt_install(void)
{
    sd_interrupt_on(SIGINT);
    signal(SIGPIPE, SIG_IGN);
}
