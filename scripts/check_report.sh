#!/usr/bin/env bash
# Renders a study report's index.html with headless Chromium and prints the path
# of the screenshot, to look at the page as a browser shows it.
#
#   scripts/check_report.sh REPORT_DIR [OUT.png] [WIDTHxHEIGHT]
#
# Defaults: OUT = REPORT_DIR/screenshot.png, window 1400x4000 (a wide screen,
# so the figures sit in two columns). Needs chromium (apt-get install -y chromium).
set -euo pipefail

if [[ $# -lt 1 || $# -gt 3 ]]; then
  echo "usage: $0 REPORT_DIR [OUT.png] [WIDTHxHEIGHT]" >&2
  exit 2
fi
report_dir=$(cd "$1" && pwd)
page="$report_dir/index.html"
if [[ ! -f "$page" ]]; then
  echo "check_report: no index.html in $report_dir (write the report first)" >&2
  exit 1
fi
out=${2:-$report_dir/screenshot.png}
case "$out" in /*) ;; *) out="$PWD/$out" ;; esac
size=${3:-1400x4000}
width=${size%x*}
height=${size#*x}

browser=""
for b in chromium chromium-browser google-chrome; do
  if command -v "$b" > /dev/null 2>&1; then
    browser=$b
    break
  fi
done
if [[ -z "$browser" ]]; then
  echo "check_report: Chromium not found: install it (apt-get install -y chromium)" >&2
  exit 1
fi

profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
rm -f "$out"
# Chromium is chatty on stderr even when it succeeds; keep it for a failure.
if ! "$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$profile" --hide-scrollbars \
    --screenshot="$out" --window-size="$width,$height" "file://$page" > "$profile/log" 2>&1 ||
    [[ ! -s "$out" ]]; then
  echo "check_report: $browser did not write $out:" >&2
  cat "$profile/log" >&2
  exit 1
fi
echo "$out"
