#!/bin/bash
# One cti experiment across the nodes of a Slurm allocation: `sbatch experiments/cluster/run.sbatch`
# from the cti source folder (or set CTI, EXPERIMENT and OUT below).
#
# Rank 0 writes every result file (runs.jsonl, results.csv, summary.md, figures); the other ranks
# only read the experiment and its scenario files, which must be at the same path on every node
# (a shared file system, or a copy at the same path). OUT needs to be on a disk rank 0's node can
# write; on a shared file system, keep it off node-local /tmp so that the results outlive the job.
#
# Each rank runs --jobs cases at once (default: its node's cores shared by the node's ranks), so
# one task per node with all its cores (below) or one task per core both work; a case's own
# parallel work uses the cores its rank was given.
#
# When the time limit comes, Slurm sends SIGTERM: rank 0 starts no further case, and every case
# recorded stays recorded. Submit again with --resume (RESUME=--resume) to finish the run.
#SBATCH --job-name=cti-run
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=04:00:00
#SBATCH --output=cti-run-%j.log
# Send the SIGTERM 2 minutes before the limit, so running cases can finish and be recorded.
#SBATCH --signal=TERM@120

set -euo pipefail
CTI=${CTI:-build/experiments/cti}
EXPERIMENT=${EXPERIMENT:-experiments/configs/latency_vs_speed.yaml}
OUT=${OUT:-results/latency_vs_speed}
RESUME=${RESUME:-}

# srun starts the ranks; cti finds its rank and the others through PMIx (Open MPI under Slurm).
# --rank-timeout: how long a silent node is waited for before its cases go to the others.
srun --mpi=pmix --cpus-per-task="${SLURM_CPUS_PER_TASK}" \
  "$CTI" run "$EXPERIMENT" --out "$OUT" --jobs "${SLURM_CPUS_PER_TASK}" --rank-timeout 60 $RESUME
