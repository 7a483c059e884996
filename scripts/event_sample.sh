# The sample of events behind the end-of-run measurements (docs/MATERIAL.md, "The end of a
# run"), sourced by scripts/measure_end_rule.sh and scripts/measure_t1.sh: R = 20 and 10 cm,
# seeds 1-3, eta = 0.3, 0.5, 0.7, 1.0, 1.5 with v0 from E_s = 1.4e6 erg and each event's own
# N_c and mass (read from a probe run of one step). The sourcing script defines
#   variants TAG BASE WAVE CDT R
# which prints one line "NAME ARGS..." per run of that event (TAG = R<R>_eta<eta>_s<seed>,
# BASE its --set arguments, WAVE its 2R/c in s, CDT the default c_dt), then calls
#   run_sample OUT JOBS NAME
# which runs every line not yet run (its OUT/NAME/summary.json absent), longest first.
run_sample() {
  local out=$1 jobs=$2 name=$3 list R seed probe Nc M wave cdt eta v0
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
        variants "R${R}_eta${eta}_s${seed}" "--set collision.R_A=$R --set collision.seed=$seed --set collision.v0=$v0" \
          "$wave" "$cdt" "$R" >> "$list"
      done
    done
  done
  # Longest first (R = 20, undamped first), so that the cores stay busy to the end.
  sort -t_ -k1,1r -k4,4r "$list" -o "$list"
  export bin out
  # One thread per run, one run per core (the results are the same bit for bit for any count).
  xargs -P "$jobs" -L 1 bash -c 'name=$0; [ -f "$out/$name/summary.json" ] || "$bin" run examples/reference.toml "$@" --set run.threads=1 -q --force --out "$out/$name" > /dev/null' < "$list"
  echo "$name: $(wc -l < "$list") runs in $out"
}
