/*
 * mpiui.h - one batch session over several MPI ranks (./configure --with-mpi).
 *
 * Every rank runs the same command script, so every rank holds the same
 * session.  The sweep runner shares out the chunks of every sweep and map
 * (sweep.h, sweep_dist: rank r computes the tasks r, r + size, ... of the
 * list of tasks with work left, on its own OpenMP threads) and every rank
 * receives every point, so the sessions stay the same for the commands
 * that follow.  Rank 0 alone is heard: the others' standard output and
 * error go to /dev/null, their files (afile_open, gnuplot's figures) too,
 * and the result of each write on rank 0 (it may fail) is handed to all
 * (sdmpi_agree), so that no rank takes another branch of the script.
 *
 * MPI starts only when the program was launched by an MPI launcher
 * (mpirun, mpiexec, srun: OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_SIZE in
 * the environment); otherwise it is one process as in a build without MPI,
 * and every function here says "rank 0 of 1".
 *
 * Interruption.  Open MPI's mpirun answers Ctrl-C (SIGINT) by sending
 * SIGTERM to every rank and SIGKILL a second later (odls_base_sigkill_timeout,
 * 1 s by default); Slurm's scancel sends SIGTERM too.  Under MPI both signals
 * are taken by a thread of their own (sigwait: every other thread has them
 * blocked) and set sd_interrupted, but only while a command runs
 * (sdmpi_exec_begin .. sdmpi_exec_end); one that comes between commands is
 * held for the next.  A sweep passes an interruption on to the other ranks
 * between points (sweep_dist's poll), its exchange tells every rank whether
 * any was interrupted, and after every command the ranks agree on the flag,
 * so every rank stops the script at the same command, with the finished
 * points of every rank kept, as a lone interrupted process keeps them.
 */
#ifndef SD_MPI_H
#define SD_MPI_H

#include <stddef.h>
#include <stdio.h>
#include "core/sweep.h"

#ifdef HAVE_MPI
/* Start MPI when launched by an MPI launcher (before any thread starts):
 * 0, or -1 after printing why on stderr. */
int sdmpi_start(void);
/* Leave MPI (every rank, at the end of main). */
void sdmpi_finish(void);
int sdmpi_rank(void);
int sdmpi_size(void);
/* 1 on the ranks that write nothing (all but rank 0). */
int sdmpi_quiet(void);
/* Collective: rank 0's status rc (0 or -1) and its message msg (n bytes,
 * the same n on every rank) on every rank; returns rank 0's rc. */
int sdmpi_agree(int rc, char *msg, size_t n);
/* Around a command's work (dispatch.c): signals reach sd_interrupted only in
 * between; sdmpi_exec_end makes the flag the same on every rank. */
void sdmpi_exec_begin(void);
void sdmpi_exec_end(void);
/* The sweep runner's processes (NULL when alone). */
const sweep_dist *sdmpi_sweep_dist(void);
/* A stream to /dev/null for the quiet ranks' files (never NULL: it aborts
 * the job when /dev/null cannot be opened). */
FILE *sdmpi_devnull(void);
#else
/* Without MPI: one process, rank 0 of 1. */
static inline int sdmpi_rank(void) { return 0; }
static inline int sdmpi_size(void) { return 1; }
static inline int sdmpi_quiet(void) { return 0; }
static inline int sdmpi_agree(int rc, char *msg, size_t n) { (void)msg; (void)n; return rc; }
static inline void sdmpi_exec_begin(void) { }
static inline void sdmpi_exec_end(void) { }
static inline const sweep_dist *sdmpi_sweep_dist(void) { return NULL; }
static inline FILE *sdmpi_devnull(void) { return NULL; }
#endif

#endif /* SD_MPI_H */
