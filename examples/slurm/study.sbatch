#!/bin/bash
# A fragsim study on a Slurm cluster under MPI (docs/CLUSTER.md). Rank 0 hands out the events
# and alone writes the store; every other rank runs one event at a time on run.threads
# threads. Submit from the repository (or wherever STUDY is):
#
#   sbatch --export=ALL,STUDY=my_study.toml,NAME=mine examples/slurm/study.sbatch
#
# Before submitting, ask what it will cost (nothing runs):
#   fragsim study my_study.toml --plan 64
#
# The store lives on the node-local disk of rank 0's node while the job runs (SQLite in WAL
# mode wants a local file system: its -shm file is memory-mapped and locked) and is copied
# back to $RESULTS (a shared file system) every COPY_EVERY seconds, at the end, and when the
# allocation is about to run out (Slurm's USR1, 10 minutes before the time limit). A job
# that ran out resumes from the copy: examples/slurm/resume.sbatch.
#
# A rank that dies (a node lost, out of memory) takes the whole job down: MPI aborts every
# rank. Nothing stored is lost; the events in flight are run again by the next job.
#
#SBATCH --job-name=fragsim-study
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=2
#SBATCH --mem-per-cpu=1G
#SBATCH --time=12:00:00
#SBATCH --signal=B:USR1@600
#SBATCH --output=fragsim-%x-%j.out

set -euo pipefail

STUDY=${STUDY:?set STUDY to the study file (TOML); its [run] threads must equal --cpus-per-task}
NAME=${NAME:-$(basename "$STUDY" .toml)}
FRAGSIM=${FRAGSIM:-fragsim}                       # the same fragsim binary on every node
RESULTS=${RESULTS:-$SLURM_SUBMIT_DIR/studies/$NAME}  # shared: results.db and report/ end up here
LOCAL=${LOCAL:-${TMPDIR:-/tmp}/fragsim-$SLURM_JOB_ID/$NAME}  # node-local, on rank 0's node
COPY_EVERY=${COPY_EVERY:-1800}                    # seconds between copies of the store (unit: s)
RESUBMIT=${RESUBMIT:-0}                           # 1 (resume.sbatch): submit the next job when this one runs out
MAX_RESUBMITS=${MAX_RESUBMITS:-10}
RESUBMITTED=${RESUBMITTED:-0}

threads=${SLURM_CPUS_PER_TASK:-1}
export OMP_NUM_THREADS=$threads   # run.threads of the study sets the threads; this keeps OpenMP at it
export OMP_PROC_BIND=close OMP_PLACES=cores
if ! grep -Eq "^[[:space:]]*threads[[:space:]]*=[[:space:]]*$threads([[:space:]]|#|$)" "$STUDY"; then
  echo "study.sbatch: $STUDY does not set [run] threads = $threads (--cpus-per-task): each event would" \
       "use another number of threads than the cores Slurm gives each rank. Set it in the study file." >&2
  exit 2
fi

mkdir -p "$LOCAL" "$RESULTS"
# Resume: start from the copy of the store that an earlier job left.
if [ -f "$RESULTS/results.db" ] && [ ! -f "$LOCAL/results.db" ]; then
  sqlite3 "$RESULTS/results.db" ".backup '$LOCAL/results.db'"
fi

# A consistent copy of the live store (SQLite's online backup: safe while rank 0 writes),
# written under a temporary name and renamed, so that $RESULTS/results.db is always whole.
copy_back() {
  [ -f "$LOCAL/results.db" ] || return 0
  sqlite3 "$LOCAL/results.db" ".backup '$RESULTS/results.db.part'" && mv -f "$RESULTS/results.db.part" "$RESULTS/results.db"
}

"$FRAGSIM" study "$STUDY" --plan "${SLURM_NTASKS:-1}" --out "$LOCAL" || true

srun --cpu-bind=cores --cpus-per-task="$threads" "$FRAGSIM" study "$STUDY" -q --out "$LOCAL" &
step=$!
ran_out=0
trap 'ran_out=1; kill -TERM "$step" 2>/dev/null || true' USR1
last_copy=$SECONDS
while kill -0 "$step" 2>/dev/null; do
  sleep 60 & wait $! || true
  if [ "$ran_out" = 0 ] && [ $((SECONDS - last_copy)) -ge "$COPY_EVERY" ]; then
    copy_back || true
    last_copy=$SECONDS
  fi
done
status=0
wait "$step" || status=$?
copy_back

if [ "$ran_out" = 1 ]; then
  echo "study.sbatch: the allocation ran out; the store is in $RESULTS/results.db"
  if [ "$RESUBMIT" = 1 ] && [ "$RESUBMITTED" -lt "$MAX_RESUBMITS" ]; then
    sbatch --dependency=afterany:"$SLURM_JOB_ID" \
      --export=ALL,STUDY="$STUDY",NAME="$NAME",RESULTS="$RESULTS",RESUBMITTED=$((RESUBMITTED + 1)) \
      "$SLURM_SUBMIT_DIR/examples/slurm/resume.sbatch"
  else
    echo "study.sbatch: resume with: sbatch --export=ALL,STUDY=$STUDY,NAME=$NAME examples/slurm/resume.sbatch"
  fi
  exit 0
fi
if [ "$status" != 0 ]; then
  echo "study.sbatch: the job failed (status $status; a dead rank ends the job). Nothing stored is lost:" \
       "resubmit and it resumes from $RESULTS/results.db" >&2
  exit "$status"
fi
# Finished: the report beside the store (the study drew one in $LOCAL; draw it from the copy).
"$FRAGSIM" report "$RESULTS/results.db" -q --out "$RESULTS/report"
echo "study.sbatch: done: $RESULTS/results.db, $RESULTS/report/index.html"
