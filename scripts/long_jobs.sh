#!/usr/bin/env bash
# The project's own long measurements, which outlive no session of its developers' machine:
# each keeps its state in studies/ (committed), works in a scratch folder, and resumes from
# what studies/ holds. Every job runs one fixed code version (studies/<job>/CODE), built from
# that commit in a worktree of its own, so that the events of one store come from one binary.
#
#   scripts/long_jobs.sh start [JOB...]   restore the saved state and start (niced, detached)
#   scripts/long_jobs.sh save  [JOB...]   copy the state back into studies/ (safe while running)
#   scripts/long_jobs.sh status [JOB...]  what each store holds
#
# Jobs: critical (the critical preset, issue 21), damping (docs/results/damping/study.toml),
# t1 (scripts/measure_t1.sh, issue 20). Scratch: $FRAGSIM_LONG (default /work/long).
set -euo pipefail
shopt -s inherit_errexit # a failed build inside $(binary ...) stops the script, not only its subshell
cd "$(dirname "$0")/.."
root=$PWD
scratch=${FRAGSIM_LONG:-/work/long}
cmd=${1:?usage: long_jobs.sh start|save|status [JOB...]}
shift
jobs=("$@")
[ ${#jobs[@]} -gt 0 ] || jobs=(critical damping t1)

# The fragsim of commit $1, built once in $scratch/bin.
binary() {
  local commit=$1 bin="$scratch/bin/fragsim-$1"
  if [ ! -x "$bin" ]; then
    local src="$scratch/src-$commit"
    [ -d "$src" ] || git -C "$root" worktree add --detach "$src" "$commit" >/dev/null
    local log="$scratch/build-$commit.log"
    mkdir -p "$scratch"
    if ! { cmake -S "$src" -B "$src/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DFRAGSIM_BUILD_TESTS=OFF \
      -DFRAGSIM_BUILD_BENCH=OFF && cmake --build "$src/build" --target fragsim -j "$(nproc)"; } > "$log" 2>&1; then
      echo "long_jobs: building fragsim at $commit failed (log $log; run scripts/setup.sh if a package is missing)" >&2
      exit 2
    fi
    mkdir -p "$scratch/bin"
    cp "$src/build/fragsim" "$bin"
  fi
  echo "$bin"
}

code_of() { tr -d '[:space:]' < "studies/$1/CODE"; }

# A consistent copy of a live SQLite store (WAL included).
snapshot_db() {
  python3 - "$1" "$2" <<'EOF'
import os, sqlite3, sys
src, dst = sys.argv[1], sys.argv[2]
tmp = dst + ".tmp"
if os.path.exists(tmp):
    os.remove(tmp)
con = sqlite3.connect(src)
con.execute("VACUUM INTO ?", (tmp,))
con.close()
os.replace(tmp, dst)
EOF
}

study_args() {
  case $1 in
    critical) echo "--preset critical" ;;
    damping) echo "$root/docs/results/damping/study.toml" ;;
  esac
}

start() {
  local job=$1 bin work
  bin=$(binary "$(code_of "$job")")
  work="$scratch/$job"
  mkdir -p "$work"
  case $job in
    critical | damping)
      if [ ! -f "$work/results.db" ] && [ -f "studies/$job/results.db" ]; then
        cp "studies/$job/results.db" "$work/results.db"
      fi
      # shellcheck disable=SC2046
      setsid nohup "${lowered[@]}" "$bin" study $(study_args "$job") -j "$(nproc)" --out "$work" \
        >> "$scratch/$job.log" 2>&1 < /dev/null &
      ;;
    t1)
      if [ -d studies/t1/runs ]; then
        (cd studies/t1/runs && find . -name summary.json) | while read -r f; do
          mkdir -p "$work/$(dirname "$f")"
          [ -f "$work/$f" ] || cp "studies/t1/runs/$f" "$work/$f"
        done
      fi
      FRAGSIM_BIN=$bin setsid nohup "${lowered[@]}" bash scripts/measure_t1.sh "$work" "$(nproc)" \
        >> "$scratch/$job.log" 2>&1 < /dev/null &
      ;;
    *) echo "long_jobs: unknown job '$job' (critical, damping, t1)" >&2; exit 2 ;;
  esac
  echo "long_jobs: $job started with fragsim $(code_of "$job") in $work (log $scratch/$job.log)"
}

# setsid puts the job in a scheduler autogroup of its own (kernel.sched_autogroup_enabled), in
# which `nice` ranks it only against itself: against an interactive build or test it would still
# get a full share. So the job first lowers its own autogroup, then runs niced.
lowered=(bash -c 'echo 19 > /proc/self/autogroup 2> /dev/null; exec nice -n 19 "$@"' _)

save() {
  local job=$1 work="$scratch/$1"
  case $job in
    critical | damping)
      [ -f "$work/results.db" ] || { echo "long_jobs: $job has no store yet"; return; }
      snapshot_db "$work/results.db" "studies/$job/results.db"
      ;;
    t1)
      (cd "$work" && find . -mindepth 2 -maxdepth 2 -name summary.json ! -path './probe_*') | while read -r f; do
        mkdir -p "studies/t1/runs/$(dirname "$f")"
        cp "$work/$f" "studies/t1/runs/$f"
      done
      ;;
  esac
  echo "long_jobs: $job saved into studies/$job"
}

status() {
  local job=$1
  case $job in
    critical | damping)
      local db="$scratch/$job/results.db"
      [ -f "$db" ] || db="studies/$job/results.db"
      [ -f "$db" ] || { echo "$job: no store"; return; }
      python3 - "$db" "$job" <<'EOF'
import sqlite3, sys
con = sqlite3.connect(sys.argv[1])
tables = [r[0] for r in con.execute("select name from sqlite_master where type='table'")]
counts = {t: con.execute(f"select count(*) from {t}").fetchone()[0] for t in tables}
print(sys.argv[2] + ": " + ", ".join(f"{t} {n}" for t, n in sorted(counts.items())))
EOF
      ;;
    t1)
      local n
      n=$(find "$scratch/t1" studies/t1/runs -mindepth 2 -maxdepth 2 -name summary.json ! -path '*/probe_*' 2>/dev/null \
        | xargs -r -n1 dirname | xargs -r -n1 basename | sort -u | wc -l)
      echo "t1: $n of 120 runs done"
      ;;
  esac
}

for job in "${jobs[@]}"; do
  [ -f "studies/$job/CODE" ] || { echo "long_jobs: studies/$job/CODE is missing (the commit to run)" >&2; exit 2; }
  "$cmd" "$job"
done
