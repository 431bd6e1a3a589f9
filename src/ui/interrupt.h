/*
 * interrupt.h - the cancel flag and the SIGINT handler that sets it.
 *
 * A leaf: it depends on nothing of the UI.  The flag is process-wide by
 * nature (a signal reaches the process, not a session), so it is not in
 * the session.  The handler only sets it (Lua's laction); the core polls
 * it between steps and points through sd_cancel, the commands between
 * periods, and mpiui.c's signal thread sets it under MPI.
 */
#ifndef SD_INTERRUPT_H
#define SD_INTERRUPT_H

#include <signal.h>

extern volatile sig_atomic_t sd_interrupted;

/* Install the SIGINT handler (no SA_RESTART: a blocked read returns
 * EINTR; never exits), and ignore SIGPIPE (a dead gnuplot or a closed
 * pipe is then an EPIPE). */
void sd_interrupt_install(void);
/* The same handler for signal sig (the UI tests' timers stand for Ctrl-C). */
void sd_interrupt_on(int sig);

#endif /* SD_INTERRUPT_H */
