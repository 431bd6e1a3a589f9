#!/bin/bash
# mpi.slurm - one spurdyn command file over the nodes of a Slurm allocation
# with MPI (spurdyn built with ./configure --with-mpi; doc/CLUSTER.md).
#
#   sbatch mpi.slurm JOB.sd
#
# One MPI rank per node, OpenMP threads on the node's cores inside it: every
# rank runs JOB.sd, the chunks of each sweep and map are shared out across
# the ranks, and rank 0 alone prints (to this job's output file) and writes
# JOB.sd's files, the same bytes as `spurdyn -b -j 1 JOB.sd` on one machine.
# Edit the #SBATCH lines for your site (partition, account, time).
#SBATCH --job-name=spurdyn-mpi
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=02:00:00
#SBATCH --output=%x-%j.out
set -eu
job=${1:?usage: sbatch mpi.slurm JOB.sd}
threads=${SLURM_CPUS_PER_TASK:-1}
export OMP_NUM_THREADS=$threads OMP_PROC_BIND=close OMP_PLACES=cores
# At the time limit Slurm sends SIGTERM (and SIGKILL KillWait seconds
# later): the ranks stop as at Ctrl-C, rank 0 reports the finished cells,
# and the rest of JOB.sd does not run.  Give JOB.sd the time it needs, or
# use shards (shards.slurm), which write each part as it ends.
#
# Open MPI's mpirun reads the allocation from Slurm; each rank is bound to
# its node's cores.  With a Slurm built with PMIx, `srun --mpi=pmix
# spurdyn ...` does the same.
exec mpirun -np "${SLURM_NTASKS:-1}" --map-by "ppr:1:node:PE=$threads" --bind-to core \
    spurdyn -b -j "$threads" "$job"
