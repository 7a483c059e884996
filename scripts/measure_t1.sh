#!/usr/bin/env bash
# Fewer wasted steps (issue 20, item 3): the default end rule against a shorter collision
# phase and a gentler relaxation, each against the undamped run of the same event to 40 wave
# crossings. The sample of docs/MATERIAL.md "The end of a run": R = 10 and 20 cm,
# eta = 0.3, 0.5, 0.7, 1.0, 1.5 (v0 from E_s = 1.4e6 erg and each event's own N_c and mass),
# seeds 1-3, at the default c_dt. Each event runs four ways:
#   damped  the rule of 2026-12-24 before this measurement (t_1 = 20 x 2R/c, gamma = 2 c / R)
#   t1x10   t_1 = 10 x 2R/c (the collision phase ends 10 crossings sooner at the latest; the
#           default since, run.t_1_crossings = 10)
#   gammaq  gamma = c / (4 R) (the relaxation damps the soft, jammed modes less overdamped)
#   none    undamped, no quiet end, to the cap of 40 crossings (the reference)
# Every run writes its folder under OUT; scripts/t1_tables.py makes the tables.
# Usage: scripts/measure_t1.sh OUT [JOBS]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:?usage: measure_t1.sh OUT [JOBS]}"
jobs="${2:-$(nproc)}"
source scripts/event_sample.sh
variants() {
  local tag=$1 base=$2 wave=$3 cdt=$4
  echo "${tag}_damped_c$cdt $base --set run.t_1_crossings=20"
  echo "${tag}_t1x10_c$cdt $base --set run.t_1=$(python3 -c "print(10 * $wave)")"
  echo "${tag}_gammaq_c$cdt $base --set run.t_1_crossings=20 --set run.gamma=$(python3 -c "print(0.5 / $wave)")"
  echo "${tag}_none_c$cdt $base --set run.relax=none --set run.t_quiet=1e9"
}
run_sample "$out" "$jobs" measure_t1
