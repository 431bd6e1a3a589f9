/*
 * cmdgen.h - random command lines for the UI tests (test-replay, soak):
 * state-changing commands in every spelling the parser takes, runs that a
 * timer stops through the same flag as Ctrl-C, and refused commands.  A
 * fixed sequence per seed (rng_state) on every platform.
 */
#ifndef SD_TEST_CMDGEN_H
#define SD_TEST_CMDGEN_H

#include <stddef.h>
#include <stdint.h>

extern uint64_t rng_state;
/* xorshift64*. */
uint64_t rng(void);
/* 0 .. n-1. */
int pick(int n);
double uniform(double lo, double hi);
/* Install the timer's signal handler (SIGPROF), which does what the SIGINT
 * handler does at the terminal: sets sd_interrupted. */
void timer_install(void);
/* Arm a repeating timer of ms milliseconds of this process's CPU time
 * (0: disarm).  CPU time, not wall time: on a loaded machine a wall-clock
 * timer lets a run advance fewer periods before it stops it. */
void timer_ms(int ms);
/* One random state-changing command into buf; *interrupt set when the
 * command is a long run to be stopped by the timer.  It reads g1.gear and
 * g2.gear of the current directory (cmdgen_files writes them). */
void random_command(char *buf, size_t n, int *interrupt);
/* Write g1.gear and g2.gear into the current directory. */
void cmdgen_files(void);

#endif /* SD_TEST_CMDGEN_H */
