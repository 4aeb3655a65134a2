#!/usr/bin/env bash
# Leave-one-walker-out for the north: fits one north (or attitude) setting on one walker's walks
# and scores the other walker's with it, by the north-only error (the true local direction with
# the estimator's north, placement given), beside the complementary filter's (docs/research/north.md,
# "Leave-one-walker-out").
#
#   scripts/lowo_north.sh [CORPUS_DIR]
#
# For every value of the grid: `walkcompass eval --by-walker --placement meta FLAG VALUE`. The
# fit on a walker W: the value with the least sum of W's north-only medians over every row
# (placement x disturbance; the palm's rows count only where the setting reaches them); ties: the
# value listed first. Printed: each value's sums per walker, then for each walker the value fitted
# on the OTHER walker and W's rows with it beside the complementary's, and the rows where W loses
# to the complementary (median).
#
# Environment: WC (default build/walkcompass), FLAG (default --north-window), GRID (default
# "45 60 90"), EXTRA (further eval options).
set -euo pipefail
cd "$(dirname "$0")/.."
corpus=${1:-../shared/data/real/inria-attitude}
wc=${WC:-build/walkcompass}
flag=${FLAG:---north-window}
grid=${GRID:-45 60 90}
[[ -x $wc ]] || { echo "lowo_north.sh: $wc: no walkcompass executable (build first, or set WC)" >&2; exit 2; }
[[ -d $corpus ]] || { echo "lowo_north.sh: $corpus: no such directory" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for v in $grid; do
  # shellcheck disable=SC2086
  "$wc" eval "$corpus" --by-walker --placement meta "$flag" "$v" ${EXTRA:-} >"$tmp/out" 2>"$tmp/err" || {
    echo "lowo_north.sh: eval $flag $v failed:" >&2; cat "$tmp/err" >&2; exit 1; }
  # value placement walker dist north-only(med p75 p90) complementary(med p75 p90)
  sed -n '/## Global heading/,/## Placement/p' "$tmp/out" | grep '^| ' | grep -v '^| dataset' |
    awk -F'|' -v v="$v" '$2 !~ /---/ {
      split($3, pw, "["); p = pw[1]; gsub(/ /, "", p); w = pw[2]; gsub(/[] ]/, "", w);
      d = $4; gsub(/ /, "", d); split($12, o, "/"); split($14, c, "/");
      printf "%s %s %s %s %g %g %g %g %g %g\n", v, p, w, d, o[1], o[2], o[3], c[1], c[2], c[3] }' >>"$tmp/rows"
done
echo "$flag: sum of the north-only medians per walker (rows: placement x disturbance)"
awk '{ s[$1" "$3] += $5; vs[$1] = 1; ws[$3] = 1 }
  END { for (v in vs) { line = v; for (w in ws) line = line "  " w " " s[v" "w]; print line } }' "$tmp/rows" | sort -g
echo
awk -v grid="$grid" '
  { s[$1" "$3] += $5; ws[$3] = 1; row[$1" "$3" "$2" "$4] = $5" / "$6" / "$7; comp[$1" "$3" "$2" "$4] = $8" / "$9" / "$10;
    om[$1" "$3" "$2" "$4] = $5; cm[$1" "$3" "$2" "$4] = $8; keys[$3" "$2" "$4] = 1 }
  END {
    n = split(grid, g, " ");
    for (w in ws) {
      for (o in ws) if (o != w) {
        best = g[1]; for (i = 2; i <= n; i++) if (s[g[i]" "o] < s[best" "o]) best = g[i];
        printf "scored on %s with the value fitted on %s: %s (sum %g; the default grid value'"'"'s sums above)\n", w, o, best, s[best" "w];
        for (k in keys) { split(k, kk, " "); if (kk[1] != w) continue;
          key = best" "w" "kk[2]" "kk[3];
          printf "  %-7s %-7s ours %-20s complementary %-20s %s\n", kk[2], kk[3], row[key], comp[key], (om[key] > cm[key] ? "LOSES" : "") }
      }
    }
  }' "$tmp/rows"
