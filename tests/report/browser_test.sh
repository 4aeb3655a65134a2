#!/usr/bin/env bash
# The report rendered by a browser: `walkcompass report` on the bundled recordings, its HTML
# checked for every figure (one <svg> per expected plot, axis labels, nothing fetched from the
# network), then a headless Chromium screenshot checked not to be blank (check_png.py).
# Exit 77 (CTest: skipped) when chromium or python3 is absent: scripts/deps-browser.sh installs them.
# Usage: browser_test.sh WALKCOMPASS SOURCE_DIR WORK_DIR
set -euo pipefail
wc_bin=$1 src=$2 work=$3
mkdir -p "$work"
html=$work/report.html png=$work/report.png
"$wc_bin" report "$src/data/sample" "$src/data/fixtures" -o "$html" -j 2

fail=0
count() { { grep -o -- "$1" "$html" || true; } | wc -l; }
expect() {  # expect WHAT N: the page holds WHAT exactly N times
  local n; n=$(count "$1")
  if [[ $n -ne $2 ]]; then echo "FAIL: '$1' found $n times, expected $2"; fail=1; fi
}
# Two walks (the pocket sample, the palm fixture): three figures each; both have truth, so one
# local and one heading CDF per placement.
expect 'data-kind="heading"' 2
expect 'data-kind="track"' 2
expect 'data-kind="local"' 2
expect 'data-kind="local-cdf"' 2
expect 'data-kind="heading-cdf"' 2
expect '<svg' "$(count '<figure')"
expect '<svg' 10
expect 'class="xlabel"[^>]*>time (s)<' 4
expect 'class="ylabel"[^>]*>heading (deg clockwise from north)<' 2
expect 'class="xlabel"[^>]*>east (m)<' 2
expect 'class="ylabel"[^>]*>north (m)<' 2
expect 'class="xlabel"[^>]*>absolute error (deg)<' 4
for pattern in '<script' 'src="http' 'href="http' '<img' '<link' '@import'; do
  expect "$pattern" 0
done
# Every plot has tick values and a title.
expect 'class="title"' 10
if [[ $(count 'class="tick"') -lt 60 ]]; then echo "FAIL: fewer than 60 tick values"; fail=1; fi
((fail == 0)) || exit 1
echo "HTML: 10 figures, axis labels, no external resources"

browser=$(command -v chromium || command -v chromium-browser || true)
if [[ -z $browser ]] || ! command -v python3 >/dev/null; then
  echo "SKIPPED: the screenshot needs chromium and python3 (scripts/deps-browser.sh installs them)"
  exit 77
fi
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
rm -f "$png"
# Headless, offline: nothing phones home (no sync, updates, QUIC or background networking).
timeout 120 "$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --disable-dev-shm-usage --hide-scrollbars --user-data-dir="$profile" \
  --screenshot="$png" --window-size=1400,3400 "file://$html" >"$work/chromium.log" 2>&1 || {
  echo "FAIL: chromium exited with $?"; tail -20 "$work/chromium.log"; exit 1; }
[[ -s $png ]] || { echo "FAIL: no screenshot written"; tail -20 "$work/chromium.log"; exit 1; }
python3 "$src/tests/report/check_png.py" "$png" 4
