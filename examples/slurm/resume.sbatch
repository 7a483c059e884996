#!/bin/bash
# Resumes a fragsim study whose allocation ran out (docs/CLUSTER.md): runs study.sbatch again
# on the copy of the store in $RESULTS, and, when this allocation runs out too, submits
# itself once more to start when this job has ended, until the study is done (at most
# MAX_RESUBMITS times, default 10). Submit it like study.sbatch:
#
#   sbatch --export=ALL,STUDY=my_study.toml,NAME=mine examples/slurm/resume.sbatch
#
# Or chain it behind a running job, to start when that one ends however it ends:
#   sbatch --dependency=afterany:JOBID --export=ALL,STUDY=my_study.toml,NAME=mine examples/slurm/resume.sbatch
#
# The same command resumes: the store keeps every event stored, and the study skips them.
# A rank that died took its job down; this resumes it the same way, without repeating an
# event that was stored or losing one.
#
#SBATCH --job-name=fragsim-resume
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=2
#SBATCH --mem-per-cpu=1G
#SBATCH --time=12:00:00
#SBATCH --signal=B:USR1@600
#SBATCH --output=fragsim-%x-%j.out

set -euo pipefail

STUDY=${STUDY:?set STUDY to the study file (TOML) of the study to resume}
NAME=${NAME:-$(basename "$STUDY" .toml)}
RESULTS=${RESULTS:-$SLURM_SUBMIT_DIR/studies/$NAME}
if [ ! -f "$RESULTS/results.db" ]; then
  echo "resume.sbatch: $RESULTS/results.db is missing: start the study with examples/slurm/study.sbatch" >&2
  exit 2
fi
# The same job as study.sbatch, in this shell (exec: Slurm's USR1 reaches it), which submits
# the next resume.sbatch when this allocation runs out too.
export STUDY NAME RESULTS RESUBMIT=1
exec bash "$SLURM_SUBMIT_DIR/examples/slurm/study.sbatch"
