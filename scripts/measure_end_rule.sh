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
bin=${FRAGSIM_BIN:-$PWD/build/release/fragsim}
mkdir -p "$out"
list="$out/runs.txt"
: > "$list"
for R in 20 10; do
  for seed in 1 2 3; do
    probe="$out/probe_R${R}_s${seed}"
    "$bin" run examples/reference.toml --set collision.R_A=$R --set collision.seed=$seed \
      --set run.t_cap=1e-7 -q --force --out "$probe" >/dev/null
    read -r Nc M < <(python3 -c "import json; d=json.load(open('$probe/summary.json'))['derived']; print(d['N_c'], d['M_tot_g'])")
    for eta in 0.3 0.5 0.7 1.0 1.5; do
      v0=$(python3 -c "print(round($eta * (2 * $Nc * 1.4e6 / $M) ** 0.5, 3))")
      base="--set collision.R_A=$R --set collision.seed=$seed --set collision.v0=$v0"
      echo "R${R}_eta${eta}_s${seed}_damped_c0.1 $base" >> "$list"
      echo "R${R}_eta${eta}_s${seed}_none_c0.1 $base --set run.relax=none --set run.t_quiet=1e9" >> "$list"
      if [ "$R" = 10 ]; then cdts="0.05 0.2 0.3 0.5"; else cdts="0.3"; fi
      for c in $cdts; do echo "R${R}_eta${eta}_s${seed}_damped_c$c $base --set run.c_dt=$c" >> "$list"; done
    done
  done
done
# Longest first (R = 20 undamped), so that the two cores stay busy to the end.
sort -t_ -k1,1r -k4,4r "$list" -o "$list"
export bin out
xargs -P "$jobs" -L 1 bash -c 'name=$0; [ -f "$out/$name/summary.json" ] || "$bin" run examples/reference.toml "$@" -q --force --out "$out/$name" > /dev/null' < "$list"
echo "measure_end_rule: $(wc -l < "$list") runs in $out"
