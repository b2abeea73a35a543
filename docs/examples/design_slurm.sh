#!/bin/bash
# A robust design over the ranks of a Slurm allocation (docs/design.md, "Running across ranks").
# Each rank runs the same optimiser; every evaluation's scenario simulations are spread over all
# ranks, so the design is the same as on one machine, only sooner. Rank 0 writes the outputs.
#
#   sbatch docs/examples/design_slurm.sh data/examples/design_rt_robot_w1.yaml
#
#SBATCH --job-name=adaptune-design
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=32     # one rank per core
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=design-%j.log
set -euo pipefail

problem=${1:?usage: sbatch design_slurm.sh PROBLEM.yaml}
name=$(basename "$problem" .yaml)

# Open MPI's mpirun takes the nodes and the task count from the allocation. One thread per rank
# (a rank per core); with --cpus-per-task=C set optimizer.threads=C instead. The problem file,
# its base config and the adaptune installation must be readable on every node (a shared file
# system); the outputs are written by rank 0 only, once every rank has finished.
mpirun adaptune design "$problem" -q \
  --set optimizer.threads="${SLURM_CPUS_PER_TASK:-1}" \
  -o "$name.designed.yaml" --report "$name.report.json" --markdown "$name.report.md"
