#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan+UBSan, build-fuzz/) and runs each for SECONDS
# (default 600), then prints a table: target, seconds, executions, exec/s, coverage, corpus,
# result. docs/fuzzing.md explains the targets and how to reproduce a finding.
#
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]
#
# Environment: FUZZ_JOBS=N runs N targets at once (default 1); FUZZ_NICE (default 19) is the
# niceness of the fuzzers; FUZZ_TIMEOUT (default 60) the seconds after which one input counts as
# a hang (generous: on a loaded machine a fuzzer at nice 19 gets a fraction of a core);
# FUZZ_SEEDS_ONLY=1 only runs every seed once (no fuzzing).
# The corpus each target grows is kept in build-fuzz/corpus/TARGET and reused by the next run;
# crashes go to build-fuzz/artifacts/, logs to build-fuzz/logs/. Exit status 1 when any target
# found a crash, a hang (-timeout), a leak or a sanitizer report.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-600}
shift || true
targets=("$@")
if ((${#targets[@]} == 0)); then  # every target: fuzz/fuzz_TARGET.cpp (as fuzz/CMakeLists.txt)
  for f in fuzz/fuzz_*.cpp; do f=${f#fuzz/fuzz_}; targets+=("${f%.cpp}"); done
fi
jobs=${FUZZ_JOBS:-1}
build=build-fuzz

if [[ ! -f $build/CMakeCache.txt ]]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DWALKCOMPASS_FUZZ=ON -DWALKCOMPASS_BUILD_TESTS=OFF -DWALKCOMPASS_BUILD_TOOL=OFF \
    -DWALKCOMPASS_BUILD_BENCH=OFF >/dev/null
fi
cmake --build "$build" -j"${BUILD_JOBS:-2}" >/dev/null
bash scripts/fuzz_seeds.sh "$build/seeds" >/dev/null
mkdir -p "$build/logs" "$build/artifacts"

run_one() {
  local t=$1 log=$build/logs/$1.log corpus=$build/corpus/$1 dict=() rc=0
  mkdir -p "$corpus"
  [[ -f fuzz/dicts/$t.dict ]] && dict=(-dict="fuzz/dicts/$t.dict")
  # -max_len: room for the reader seeds (a few kB of each file); the estimator's inputs are
  # sample sequences, 4 kB is ~500 samples (several steps).
  local max_len=16384
  [[ $t == estimator ]] && max_len=4096
  local start=$SECONDS
  if [[ ${FUZZ_SEEDS_ONLY:-0} == 1 ]]; then
    nice -n "${FUZZ_NICE:-19}" "$build/fuzz/fuzz_$t" -runs=0 -timeout="${FUZZ_TIMEOUT:-60}" -rss_limit_mb=2048 \
      -print_final_stats=1 "$build/seeds/$t" >"$log" 2>&1 || rc=$?
  else
    nice -n "${FUZZ_NICE:-19}" "$build/fuzz/fuzz_$t" "${dict[@]}" -max_total_time="$secs" \
      -timeout="${FUZZ_TIMEOUT:-60}" -rss_limit_mb=2048 -max_len="$max_len" -print_final_stats=1 \
      -artifact_prefix="$build/artifacts/$t-" "$corpus" "$build/seeds/$t" >"$log" 2>&1 || rc=$?
  fi
  echo "$rc $((SECONDS - start))" >"$build/logs/$t.rc"
}

running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if ((running >= jobs)); then wait -n || true; running=$((running - 1)); fi
done
wait || true

status=0
printf '%-14s %7s %12s %8s %7s %7s %15s  %s\n' target seconds executions exec/s cov ft corpus result
for t in "${targets[@]}"; do
  log=$build/logs/$t.log
  read -r rc took <"$build/logs/$t.rc"
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  last=$(grep -E '^#[0-9]+' "$log" | grep 'cov:' | tail -1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  corp=$(sed -n 's/.* corp: \([^ ]*\).*/\1/p' <<<"$last")
  result=ok
  if [[ $rc != 0 ]]; then
    result="FAIL: $(grep -m1 -oE 'ERROR: [A-Za-z]+: [^ ]+( [a-z-]+)*|deadly signal|fuzz target exited|runtime error: .*' "$log" || echo "exit $rc") (see $log)"
    status=1
  fi
  printf '%-14s %7s %12s %8s %7s %7s %15s  %s\n' "$t" "$took" "${execs:--}" "${rate:--}" \
    "${cov:--}" "${ft:--}" "${corp:--}" "$result"
done
exit $status
