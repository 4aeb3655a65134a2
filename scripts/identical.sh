#!/usr/bin/env bash
# Checks that a change left every output byte-identical: `walkcompass eval` over the whole corpus
# (default, --placement meta, --method paper, --smooth, --per-trace, --json), `run` on the bundled
# sample, fixture and raw formats with every north source, and the C++ reference events that the
# C API test compares against.
#
#   scripts/identical.sh [BASE_REV]        build BASE_REV (default HEAD) and the work tree, compare
#
# Environment:
#   BASE_BUILD=DIR  a build directory of the base already made (skips building BASE_REV)
#   NEW_BUILD=DIR   the build directory of the work tree (default build/; built if missing)
#   WALKCOMPASS_CORPUS  the corpus (default ../shared/data/real); without it only the bundled
#                   recordings are compared, and the script says so.
# Exits 0 and prints "identical" when every output matches, else lists the differing ones.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
rev=${1:-HEAD}
corpus=${WALKCOMPASS_CORPUS:-$root/../shared/data/real}
jobs=$(nproc)

build() {  # build SRC_DIR BUILD_DIR
  cmake -S "$1" -B "$2" -DCMAKE_BUILD_TYPE=Release -DWALKCOMPASS_BUILD_BENCH=OFF >/dev/null
  cmake --build "$2" -j"$jobs" --target walkcompass_cli walkcompass_reference_events >/dev/null
}

if [[ -z ${BASE_BUILD:-} ]]; then
  tmp=$(mktemp -d)
  trap 'git -C "$root" worktree remove --force "$tmp/src" >/dev/null 2>&1 || true; rm -rf "$tmp"' EXIT
  git worktree add --detach "$tmp/src" "$rev" >/dev/null 2>&1
  BASE_BUILD=$tmp/build
  echo "building the base ($rev) in $BASE_BUILD"
  build "$tmp/src" "$BASE_BUILD"
fi
NEW_BUILD=${NEW_BUILD:-$root/build}
echo "building the work tree in $NEW_BUILD"
build "$root" "$NEW_BUILD"

find_exe() {  # find_exe BUILD NAME: the executable, wherever the build put it
  find "$1" -type f -name "$2" -perm -u+x | head -n 1
}

out=$(mktemp -d)
run_all() {  # run_all BUILD OUTDIR
  local wc ref
  wc=$(find_exe "$1" walkcompass)
  ref=$(find_exe "$1" walkcompass_reference_events)
  mkdir -p "$2"
  local -a traces=("$root/data/sample" "$root/data/fixtures/inria-iphone5-palm")
  for f in "$root"/data/formats/*/*; do [[ -e $f ]] && traces+=("$f"); done
  local i=0
  for t in "${traces[@]}"; do
    for north in robust tracking complementary fusion imt compass; do
      "$wc" run "$t" --north "$north" >"$2/run_${i}_$north.csv" 2>/dev/null || echo "exit $?" >>"$2/run_${i}_$north.csv"
    done
    "$wc" run "$t" --smooth >"$2/run_${i}_smooth.csv" 2>/dev/null || echo "exit $?" >>"$2/run_${i}_smooth.csv"
    i=$((i + 1))
  done
  "$ref" "$root/data/sample" "$2/capi_sample.txt" >/dev/null 2>&1 || true
  "$ref" "$root/data/sample" "$2/capi_sample_paper.txt" --method paper >/dev/null 2>&1 || true
  "$ref" "$root/data/fixtures/inria-iphone5-palm" "$2/capi_palm.txt" --placement palm >/dev/null 2>&1 || true
  if [[ -d $corpus ]]; then
    "$wc" eval "$corpus" --jobs "$jobs" --json "$2/eval.json" >"$2/eval.txt" 2>/dev/null
    "$wc" eval "$corpus" --jobs "$jobs" --placement meta >"$2/eval_meta.txt" 2>/dev/null
    "$wc" eval "$corpus" --jobs "$jobs" --method paper >"$2/eval_paper.txt" 2>/dev/null
    "$wc" eval "$corpus" --jobs "$jobs" --smooth >"$2/eval_smooth.txt" 2>/dev/null
    "$wc" eval "$corpus" --jobs "$jobs" --per-trace >"$2/eval_per_trace.txt" 2>/dev/null
  fi
}
run_all "$BASE_BUILD" "$out/base"
run_all "$NEW_BUILD" "$out/new"
[[ -d $corpus ]] || echo "note: no corpus at $corpus: eval over the corpus was not compared"

n=$(find "$out/base" -type f | wc -l)
if diff -rq "$out/base" "$out/new" >"$out/diff.txt"; then
  echo "identical ($n outputs compared)"
  rm -rf "$out"
else
  cat "$out/diff.txt"
  echo "DIFFERENT: outputs kept in $out"
  exit 1
fi
