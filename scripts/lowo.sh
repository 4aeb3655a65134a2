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
# fitted on all walkers and W's numbers with that, and W's numbers at the grid's first value (list
# the default first).
#
# Environment:
#   WC=PATH          the walkcompass executable (default: build/walkcompass)
#   FLAG=--option    the constant to fit, any numeric estimator option (default --palm-turn-lead)
#   SET=PATH         instead of FLAG: any constant `eval --set` knows by its member path, e.g.
#                    SET=local.trim_deg (bools as 0 / 1; `walkcompass eval --help` lists them)
#   GRID="v1 v2..."  its values (default "0 0.25 0.5 0.75 1")
#   SCORE=median     what the fit minimises per placement: median (of the local error, default),
#                    p90, flips (share > 90 deg, ties broken by the median) or sigma (|share of
#                    errors within the stated local_sigma_deg - 68%|: an honest 1-sigma)
#   MIN_EVENTS=0.95  a value is eligible only where it scores at least this share of the events
#                    the grid's first value scores on the fit walkers (a step detector that
#                    finds fewer steps must not win by scoring only the easy ones)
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
score=${SCORE:-median}
case $score in median|p90|flips|sigma) ;; *) echo "lowo.sh: SCORE=$score: median, p90, flips or sigma" >&2; exit 2;; esac
jobs=${JOBS:-0}
[[ -x $wc ]] || { echo "lowo.sh: $wc: no walkcompass executable (build first, or set WC)" >&2; exit 2; }
[[ -d $corpus ]] || { echo "lowo.sh: $corpus: no such directory" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if [[ -n ${SET:-} ]]; then flag="--set $SET="; fi
for v in $grid; do
  if [[ -n ${SET:-} ]]; then set_arg=(--set "$SET=$v"); else set_arg=("$flag" "$v"); fi
  # shellcheck disable=SC2086
  "$wc" eval "$corpus" --placement "$placement" "${set_arg[@]}" --by-walker --jobs "$jobs" \
    --json "$tmp/eval_$v.json" ${EXTRA:-} >/dev/null 2>"$tmp/eval_$v.err" || {
    echo "lowo.sh: eval $flag $v failed:" >&2
    cat "$tmp/eval_$v.err" >&2
    exit 1
  }
done
python3 - "$flag" "$score" "${MIN_EVENTS:-0.95}" "$tmp" $grid <<'PY'
import json, math, sys
flag, score, min_events, tmp, grid = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4], sys.argv[5:]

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
        e.setdefault(key, []).extend((s["error_deg"], s["local_sigma_deg"])
                                     for s in t.get("scored_events", []))
    errors[g] = e

keys = sorted(next(iter(errors.values())).keys())
placements = sorted({p for p, _ in keys})
def pooled(g, placement, walkers, with_sigma=False):
    out = []
    for w in walkers:
        out += errors[g].get((placement, w), [])
    return out if with_sigma else [x for x, _ in out]
def in_sigma(ev):
    return 100 * sum(1 for x, s in ev if x <= s) / len(ev) if ev else math.nan
def stats(g, placement, walkers):
    v = pooled(g, placement, walkers)
    if not v:
        return "-"
    flips = 100 * sum(1 for x in v if x > 90) / len(v)
    text = f"{pct(v, 50):.1f} / {pct(v, 75):.1f} / {pct(v, 90):.1f} ({flips:.1f}%, n {len(v)})"
    if score == "sigma":
        text += f", in 1 sigma {in_sigma(pooled(g, placement, walkers, True)):.1f}%"
    return text
def cost(g, placement, walkers):
    v = pooled(g, placement, walkers)
    if not v:
        return math.nan
    if score == "p90":
        return pct(v, 90)
    if score == "flips":
        return sum(1 for x in v if x > 90) / len(v) * 1e3 + pct(v, 50) / 1e3
    if score == "sigma":
        return abs(in_sigma(pooled(g, placement, walkers, True)) - 68.0)
    return pct(v, 50)
def best(placement, walkers):
    n0 = len(pooled(grid[0], placement, walkers))
    scores = [(cost(g, placement, walkers), i, g) for i, g in enumerate(grid)
              if len(pooled(g, placement, walkers)) >= min_events * n0]
    scores = [s for s in scores if not math.isnan(s[0])]
    return min(scores)[2] if scores else None

print(f"# Leave-one-walker-out: {flag} over {' '.join(grid)} (fit: lowest {score})")
print()
print("Local walking direction error on the left-out walker, degrees: median / p75 / p90 "
      "(share > 90 deg). 'fit on others' = the value with the lowest score on the other "
      "walkers' walks of that placement; 'fit on all' = the same over every walker.")
print()
print(f"| placement | left-out walker | n | {flag} fit on others | left out | {flag} fit on all | fit on all | at {grid[0]} (first) |")
print("|:--|:--|--:|--:|--:|--:|--:|--:|")
for p in placements:
    walkers = sorted({w for q, w in keys if q == p})
    g_all = best(p, walkers)
    for w in walkers:
        others = [x for x in walkers if x != w]
        g_oth = best(p, others) if others else None
        n = len(pooled(grid[0], p, [w]))  # at the first value
        left = stats(g_oth, p, [w]) if g_oth is not None else "-"
        allv = stats(g_all, p, [w]) if g_all is not None else "-"
        first = stats(grid[0], p, [w])
        print(f"| {p} | {w} | {n} | {g_oth if g_oth is not None else '-'} | {left} | {g_all} | {allv} | {first} |")
PY
