#!/usr/bin/env bash
# The measurement behind the end-of-run and time-step defaults (docs/MATERIAL.md,
# "The end of a run" and "The time step"): a sample of events at R = 10 and 20 cm,
# eta = 0.3, 0.5, 0.7, 1.0, 1.5 (v0 from the target E_s = 1.4e6 erg and each event's own
# N_c and mass), seeds 1-3, each run
#   - with the default end rule (relax = "damped") at c_dt = 0.1,
#   - undamped to 40 wave crossings (relax = "none", no quiet end) at c_dt = 0.1,
#   - with the default end rule at other c_dt (R = 10: 0.05, 0.2, 0.3, 0.5; R = 20: 0.3).
# The tables of docs/MATERIAL.md were measured when t_1 was 20 x 2R/c (run.t_1_crossings = 20
# since); the default is now 10.
# Every run writes its folder under OUT; scripts/end_rule_tables.py makes the tables.
# Usage: scripts/measure_end_rule.sh OUT [JOBS]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:?usage: measure_end_rule.sh OUT [JOBS]}"
jobs="${2:-$(nproc)}"
source scripts/event_sample.sh
variants() {
  local tag=$1 base=$2 c
  echo "${tag}_damped_c0.1 $base --set run.c_dt=0.1"
  echo "${tag}_none_c0.1 $base --set run.c_dt=0.1 --set run.relax=none --set run.t_quiet=1e9"
  if [ "$5" = 10 ]; then cdts="0.05 0.2 0.3 0.5"; else cdts="0.3"; fi
  for c in $cdts; do echo "${tag}_damped_c$c $base --set run.c_dt=$c"; done
}
run_sample "$out" "$jobs" measure_end_rule
