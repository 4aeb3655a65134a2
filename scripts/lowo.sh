#!/usr/bin/env bash
# Leave-one-walker-out: fits one estimator constant on one walker's walks and scores the other
# walker's walks with it, beside the value fitted on every walker (docs/research/generalisation.md).
#
#   scripts/lowo.sh [CORPUS_DIR]
#
# The corpus directory defaults to ../shared/data/real/inria-attitude (walkers = the trace names'
# first field, as `walkcompass eval --by-walker` groups them). For every value of the grid the
# script runs `walkcompass eval --placement meta FLAG VALUE --json` once, then, for each walker W
# and each placement: the value that minimises the median local error of the OTHER walkers' walks
# of that placement (ties: the value listed first), and W's numbers with it, beside the value
# fitted on all walkers and W's numbers with that.
#
# Environment:
#   WC=PATH          the walkcompass executable (default: build/walkcompass)
#   FLAG=--option    the constant to fit, any numeric estimator option (default --palm-turn-lead)
#   GRID="v1 v2..."  its values (default "0 0.25 0.5 0.75 1")
#   PLACEMENT=...    --placement for every run (default meta: the placement is given, so the
#                    fit sees the constant and not the classifier; "auto" to include it)
#   EXTRA="..."      further eval options for every run
#   JOBS=N           eval --jobs (default 0: one per hardware thread)
set -euo pipefail
cd "$(dirname "$0")/.."
corpus=${1:-../shared/data/real/inria-attitude}
wc=${WC:-build/walkcompass}
flag=${FLAG:---palm-turn-lead}
grid=${GRID:-0 0.25 0.5 0.75 1}
placement=${PLACEMENT:-meta}
jobs=${JOBS:-0}
[[ -x $wc ]] || { echo "lowo.sh: $wc: no walkcompass executable (build first, or set WC)" >&2; exit 2; }
[[ -d $corpus ]] || { echo "lowo.sh: $corpus: no such directory" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for v in $grid; do
  # shellcheck disable=SC2086
  "$wc" eval "$corpus" --placement "$placement" "$flag" "$v" --by-walker --jobs "$jobs" \
    --json "$tmp/eval_$v.json" ${EXTRA:-} >/dev/null 2>"$tmp/eval_$v.err" || {
    echo "lowo.sh: eval $flag $v failed:" >&2
    cat "$tmp/eval_$v.err" >&2
    exit 1
  }
done
python3 - "$flag" "$tmp" $grid <<'PY'
import json, math, sys
flag, tmp, grid = sys.argv[1], sys.argv[2], sys.argv[3:]

def pct(v, p):
    """NumPy's default percentile (linear between closest ranks), as walkcompass eval."""
    if not v:
        return math.nan
    v = sorted(v)
    r = p / 100 * (len(v) - 1)
    lo = math.floor(r)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (r - lo)

# errors[value][(placement, walker)] = local direction errors, degrees
errors = {}
for g in grid:
    with open(f"{tmp}/eval_{g}.json") as f:
        j = json.load(f)
    e = {}
    for t in j["traces"]:
        key = (t["placement"], t.get("walker") or "-")
        e.setdefault(key, []).extend(s["error_deg"] for s in t.get("scored_events", []))
    errors[g] = e

keys = sorted(next(iter(errors.values())).keys())
placements = sorted({p for p, _ in keys})
def pooled(g, placement, walkers):
    out = []
    for w in walkers:
        out += errors[g].get((placement, w), [])
    return out
def stats(v):
    if not v:
        return "-"
    flips = 100 * sum(1 for x in v if x > 90) / len(v)
    return f"{pct(v, 50):.1f} / {pct(v, 75):.1f} / {pct(v, 90):.1f} ({flips:.1f}%)"
def best(placement, walkers):
    scores = [(pct(pooled(g, placement, walkers), 50), i, g) for i, g in enumerate(grid)]
    scores = [s for s in scores if not math.isnan(s[0])]
    return min(scores)[2] if scores else None

print(f"# Leave-one-walker-out: {flag} over {' '.join(grid)}")
print()
print("Local walking direction error on the left-out walker, degrees: median / p75 / p90 "
      "(share > 90 deg). 'fit on others' = the value with the lowest median on the other "
      "walkers' walks of that placement; 'fit on all' = the same over every walker.")
print()
print(f"| placement | left-out walker | n | {flag} fit on others | left out | {flag} fit on all | fit on all |")
print("|:--|:--|--:|--:|--:|--:|--:|")
for p in placements:
    walkers = sorted({w for q, w in keys if q == p})
    g_all = best(p, walkers)
    for w in walkers:
        others = [x for x in walkers if x != w]
        g_oth = best(p, others) if others else None
        n = len(pooled(grid[0], p, [w]))
        left = stats(pooled(g_oth, p, [w])) if g_oth is not None else "-"
        allv = stats(pooled(g_all, p, [w])) if g_all is not None else "-"
        print(f"| {p} | {w} | {n} | {g_oth if g_oth is not None else '-'} | {left} | {g_all} | {allv} |")
PY
