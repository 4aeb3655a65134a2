#!/usr/bin/env bash
# Regenerates the tables in docs/accuracy/ (quoted by docs/accuracy-summary.md and
# docs/research/local-direction.md) from the corpus (../shared/data/real or
# $WALKCOMPASS_CORPUS). Usage: bash scripts/accuracy.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
B=${1:-build}
C=${WALKCOMPASS_CORPUS:-../shared/data/real}
out=docs/accuracy
mkdir -p $out
wc=$B/walkcompass
$wc eval "$C" --json $out/eval_auto.json --json-no-events > $out/eval_auto.md
$wc eval "$C" --placement meta > $out/eval_meta_placement.md
$wc eval "$C/inria-attitude" --placement meta --by-os > $out/eval_inria_by_os.md
$wc eval "$C/inria-attitude" --placement meta --method paper > $out/eval_paper_rules.md
$wc eval "$C/inria-attitude" --placement meta --per-trace > $out/eval_inria_per_trace.md
echo "wrote $out/*.md"
