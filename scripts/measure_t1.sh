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
bin=${FRAGSIM_BIN:-$PWD/build/release/fragsim}
mkdir -p "$out"
list="$out/runs.txt"
: > "$list"
for R in 20 10; do
  for seed in 1 2 3; do
    probe="$out/probe_R${R}_s${seed}"
    "$bin" run examples/reference.toml --set collision.R_A=$R --set collision.seed=$seed \
      --set run.t_cap=1e-7 --set run.threads=1 -q --force --out "$probe" >/dev/null
    read -r Nc M wave cdt < <(python3 -c "import json; s=json.load(open('$probe/summary.json')); d=s['derived']; print(d['N_c'], d['M_tot_g'], d['wave_time_s'], s['inputs']['run']['c_dt'])")
    for eta in 0.3 0.5 0.7 1.0 1.5; do
      v0=$(python3 -c "print(round($eta * (2 * $Nc * 1.4e6 / $M) ** 0.5, 3))")
      base="--set collision.R_A=$R --set collision.seed=$seed --set collision.v0=$v0"
      tag="R${R}_eta${eta}_s${seed}"
      echo "${tag}_damped_c$cdt $base --set run.t_1_crossings=20" >> "$list"
      echo "${tag}_t1x10_c$cdt $base --set run.t_1=$(python3 -c "print(10 * $wave)")" >> "$list"
      echo "${tag}_gammaq_c$cdt $base --set run.t_1_crossings=20 --set run.gamma=$(python3 -c "print(0.5 / $wave)")" >> "$list"
      echo "${tag}_none_c$cdt $base --set run.relax=none --set run.t_quiet=1e9" >> "$list"
    done
  done
done
# Longest first (R = 20, undamped first), so that the cores stay busy to the end.
sort -t_ -k1,1r -k4,4r "$list" -o "$list"
export bin out
xargs -P "$jobs" -L 1 bash -c 'name=$0; [ -f "$out/$name/summary.json" ] || "$bin" run examples/reference.toml "$@" --set run.threads=1 -q --force --out "$out/$name" > /dev/null' < "$list"
echo "measure_t1: $(wc -l < "$list") runs in $out"
