#!/usr/bin/env bash
# A whole `fragsim run` with a fixed amount of simulated time: the figure BENCHMARKS.md quotes
# beside the LAMMPS peer. Prints polygons, steps, wall seconds and polygon-steps/s.
#
# Usage: bash bench/fixed_run.sh [-b BINARY] [-R RADIUS_CM] [-t THREADS] [-s STEPS]
#   -b  the fragsim binary (default build/release/fragsim)
#   -R  radius of both discs in cm (default 20: the R = 20 pair, 2515 polygons)
#   -t  run.threads (default: not set, i.e. 1 in builds before the key existed; 0 = every core)
#   -s  steps to run (default 5000); the time cap is (STEPS + 0.5) dt, with dt read from a
#       first, 1-step run of the same configuration
# The collision is the fragmenting one of BENCHMARKS.md: v0 = 1423 cm/s, no relaxation phase.
set -euo pipefail
bin=build/release/fragsim
R=20
threads=""
steps=5000
while getopts "b:R:t:s:h" opt; do
  case "$opt" in
    b) bin=$OPTARG ;;
    R) R=$OPTARG ;;
    t) threads=$OPTARG ;;
    s) steps=$OPTARG ;;
    *) sed -n '2,11p' "$0"; exit 2 ;;
  esac
done
here=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
common=(run "$here/examples/reference.toml" --set collision.R_A="$R" --set collision.v0=1423
        --set run.relax=none --set run.t_quiet=1)
[ -n "$threads" ] && common+=(--set run.threads="$threads")
# dt of this configuration, from the first line of a run capped at once.
dt=$("$bin" "${common[@]}" --set run.t_cap=1e-9 --out "$work/dt" 2>&1 | sed -n 's/.*dt = \([0-9.e+-]*\) s.*/\1/p' | head -1)
cap=$(python3 -c "print(($steps + 0.5) * $dt)")
t0=$(date +%s.%N)
out=$("$bin" "${common[@]}" --set run.t_cap="$cap" --out "$work/run" 2>&1)
t1=$(date +%s.%N)
polys=$(sed -n 's/.*collision, \([0-9]*\) polygons.*/\1/p' <<<"$out" | head -1)
nsteps=$(sed -n 's/.*simulated ([^)]*), \([0-9]*\) steps.*/\1/p' <<<"$out" | head -1)
broken=$(sed -n 's/.*broken beams \([0-9]*\) of.*/\1/p' <<<"$out" | head -1)
python3 -c "
w = $t1 - $t0
print(f'fragsim R = $R: {$polys} polygons x {$nsteps} steps in {w:.2f} s = {$polys*$nsteps/w/1e6:.2f} M polygon-steps/s'
      f' (run.threads = ${threads:-default}; {$broken} broken beams; dt = $dt s)')"
