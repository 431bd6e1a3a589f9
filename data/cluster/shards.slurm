#!/bin/bash
# shards.slurm - one spurdyn command file as a Slurm job array of shards, no
# MPI needed (doc/CLUSTER.md).
#
#   sbatch shards.slurm JOB.sd
#
# Task I of the array runs `spurdyn -b --shard I/N JOB.sd`: every sweep and
# map in JOB.sd computes its tasks t with t mod N = I - 1 and writes them to
# its default shard file (sweep-PARAM-KEY-IofN.sweep, map-P1-P2-KEY-IofN.map;
# give the sweeps and maps of JOB.sd no --out, which would make every task
# write the same name).  A last job, started when every task succeeded,
# joins each set of shards with `spurdyn merge`, which checks that they are
# parts of one sweep or map, each once and none missing; the merged files
# hold the same bytes as one process's --out.  Edit the #SBATCH lines for
# your site; the array's size is N.
#SBATCH --job-name=spurdyn-shards
#SBATCH --array=1-16
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=8
#SBATCH --time=02:00:00
#SBATCH --output=%x-%A_%a.out
set -eu
job=${1:?usage: sbatch shards.slurm JOB.sd}
N=${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1))}
I=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1))
threads=${SLURM_CPUS_PER_TASK:-1}
export OMP_NUM_THREADS=$threads
spurdyn -b -j "$threads" --shard "$I/$N" "$job"
# The last task to start submits the merge, to run after the whole array.
if [ "$I" = "$N" ]; then
    sbatch --dependency="afterok:$SLURM_ARRAY_JOB_ID" --job-name=spurdyn-merge \
        --output="spurdyn-merge-$SLURM_ARRAY_JOB_ID.out" --wrap "set -e
        for f in sweep-*-1of$N.sweep map-*-1of$N.map; do
            [ -e \"\$f\" ] || continue
            spurdyn merge -o \"\${f%-1of$N.*}.\${f##*.}\" \"\${f%-1of$N.*}\"-*of$N.\${f##*.}
        done"
fi
