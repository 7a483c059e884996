#!/usr/bin/env bash
# Copies a finished study's report into the repository (docs/results/NAME/): the page,
# its figures (PNG, SVG, gnuplot scripts), the data (CSV, analysis.json) and the events
# and fragments as gzip-compressed CSV; not the SQLite store.
# Usage: bash scripts/publish_study.sh STUDY_DIR DEST   e.g. studies/sizes docs/results/sizes
set -euo pipefail
src=${1:?study folder (holding results.db and report/)}
dest=${2:?destination folder}
[ -f "$src/report/index.html" ] || { echo "publish: $src/report/index.html is missing: run fragsim report first" >&2; exit 2; }
mkdir -p "$dest/data"
cp "$src"/report/index.html "$dest/"
cp "$src"/report/*.png "$src"/report/*.svg "$src"/report/*.gp "$dest/" 2>/dev/null || true
# The final-state pictures as SVG are about 2 MB each: keep their PNG and link it instead.
rm -f "$dest"/fig01_*.svg
sed -i 's|href="\(fig01_[^"]*\)\.svg"|href="\1.png"|g' "$dest/index.html"
for f in "$src"/report/data/*; do
  case "$(basename "$f")" in
    events.csv|fragments.csv) gzip -9 -n -c "$f" > "$dest/data/$(basename "$f").gz" ;;
    *) cp "$f" "$dest/data/" ;;
  esac
done
echo "publish: $(du -sh "$dest" | cut -f1) in $dest"
