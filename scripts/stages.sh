# Sourced by scripts/test.sh and scripts/test_deep.sh: `stage NAME COMMAND...` runs one stage
# and prints the time it took at its end; `stages_done` prints every stage's time.
_stage_log=()
stage() {
  local name=$1 t0 t1
  shift
  echo "== stage: ${name}"
  t0=$(date +%s)
  "$@"
  t1=$(date +%s)
  _stage_log+=("$(printf '%-28s %4d min %02d s' "${name}" $(((t1 - t0) / 60)) $(((t1 - t0) % 60)))")
  echo "== stage: ${name} took $(((t1 - t0) / 60)) min $(((t1 - t0) % 60)) s"
}
stages_done() {
  echo "== stages"
  printf '%s\n' "${_stage_log[@]}"
}
