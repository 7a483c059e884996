#!/usr/bin/env bash
# Cost of one event at every radius of the paper preset, with the defaults: eta = 0.3, 0.7
# and 1.5 (v0 from the target E_s = 1.4e6 erg and each event's own N_c and mass), seeds 1
# and 2, one event per core (run.threads = 1). Prints the mean wall time per event (each event runs on one
# core) and steps per R, and the paper preset's estimate: 28 eta x 10 events at each of
# R = 10, 15, 20, 25, 30 cm, on the cores of this machine.
# Usage: scripts/measure_cost.sh OUT [JOBS] [fragsim --set overrides...]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:?usage: measure_cost.sh OUT [JOBS] [--set key=value ...]}"
jobs="${2:-$(nproc)}"
shift $(( $# >= 2 ? 2 : 1 ))
extra="$*"
bin=${FRAGSIM_BIN:-$PWD/build/release/fragsim}
mkdir -p "$out"
list="$out/runs.txt"
: > "$list"
for R in 30 25 20 15 10; do
  for seed in 1 2; do
    probe="$out/probe_R${R}_s${seed}"
    "$bin" run examples/reference.toml --set collision.R_A=$R --set collision.seed=$seed \
      --set run.t_cap=1e-7 -q --force --out "$probe" >/dev/null
    read -r Nc M < <(python3 -c "import json; d=json.load(open('$probe/summary.json'))['derived']; print(d['N_c'], d['M_tot_g'])")
    for eta in 1.5 0.7 0.3; do
      v0=$(python3 -c "print(round($eta * (2 * $Nc * 1.4e6 / $M) ** 0.5, 3))")
      echo "R${R}_eta${eta}_s${seed} --set collision.R_A=$R --set collision.seed=$seed --set collision.v0=$v0 --set run.threads=1${extra:+ $extra}" >> "$list"
    done
  done
done
export bin out
xargs -P "$jobs" -L 1 bash -c 'name=$0; [ -f "$out/$name/summary.json" ] || "$bin" run examples/reference.toml "$@" -q --force --out "$out/$name" > /dev/null' < "$list"
python3 - "$out" "$jobs" <<'PY'
import glob, json, os, statistics, sys
out, jobs = sys.argv[1], int(sys.argv[2])
by_R = {}
for f in glob.glob(os.path.join(out, "R*_eta*_s*", "summary.json")):
    s = json.load(open(f))
    R = s["inputs"]["collision"]["R_A"]
    by_R.setdefault(R, []).append(s)
print("| R (cm) | polygons | events | mean wall per event (s) | longest (s) | mean steps | median wave crossings | capped |")
print("|---|---|---|---|---|---|---|---|")
total = 0.0
for R in sorted(by_R):
    v = by_R[R]
    wall = [s["run"]["wall_s"] for s in v]
    steps = [s["run"]["steps"] for s in v]
    cr = [s["run"]["wave_crossings"] for s in v]
    capped = sum(1 for s in v if s["run"]["end"] == "time cap")
    polys = v[0]["derived"]["polygons_A"] + v[0]["derived"]["polygons_B"]
    print(f"| {R:g} | {polys} | {len(v)} | {statistics.fmean(wall):.1f} | {max(wall):.1f} | {statistics.fmean(steps):.0f} | "
          f"{statistics.median(cr):.1f} | {capped} |")
    total += 28 * 10 * statistics.fmean(wall)
print(f"\nPaper preset estimate (grid events only, 28 eta x 10 events per R): {total:.0f} CPU s = {total / 3600:.2f} CPU h, "
      f"{total / jobs / 3600:.2f} h on {jobs} cores.")
PY
