#!/usr/bin/env bash
# Checks that a structural change left a study's outputs as they were: analyses and draws the
# report of each store with two fragsim binaries and compares what they wrote, file by file
# (analysis.json, every data CSV, events.csv, index.html, the SVG figures and gnuplot
# scripts; the PNGs are not compared), and what `fragsim analyze` printed. Lines that carry
# the code version (0.1.0+<commit>) are the only ones allowed to differ. Exit 0 when all agree.
#
#   scripts/compare_outputs.sh OLD_FRAGSIM NEW_FRAGSIM STORE.db...
#
# e.g. with a binary built from the commit before the change and one from after it, on copies
# of studies/*/results.db (copies: a running study changes its store).
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: compare_outputs.sh OLD_FRAGSIM NEW_FRAGSIM STORE.db..." >&2; exit 2; }
old=$1 new=$2
shift 2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
version='0\.1\.0+[0-9a-f]*'
rc=0
for db in "$@"; do
  [ -f "$db" ] || { echo "compare_outputs: no store $db" >&2; exit 2; }
  name=$(basename "$(dirname "$(realpath "$db")")")
  for side in old new; do
    bin=${!side}
    mkdir -p "$work/$side"
    "$bin" analyze "$db" --out "$work/$side/analysis" | sed "s#$work/$side#OUT#g" > "$work/$side/stdout.txt"
    "$bin" report "$db" --out "$work/$side/report" -q
  done
  if diff -r -I "$version" -x '*.png' "$work/old" "$work/new" > "$work/diff.txt"; then
    echo "compare_outputs: $name ($db): the same"
  else
    echo "compare_outputs: $name ($db): differs"
    head -20 "$work/diff.txt"
    rc=1
  fi
  rm -rf "$work/old" "$work/new"
done
exit $rc
