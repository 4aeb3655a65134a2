#!/usr/bin/env bash
# Sets up, builds and runs every test, three times over:
#   1. build/       Release, warnings as errors: the whole ctest suite;
#   2. build-asan/  AddressSanitizer + UndefinedBehaviorSanitizer (WALKCOMPASS_SANITIZE): the whole
#                   ctest suite again (any report fails the test);
#   3. build-fuzz/  the libFuzzer targets (clang): every seed once, then a short fuzz smoke
#                   (WALKCOMPASS_FUZZ_SMOKE seconds per target, default 15; 0 skips it).
# Real-data tests (label "real") use the corpus at ../shared/data/real or $WALKCOMPASS_CORPUS and
# say they were skipped when it is absent. docs/fuzzing.md has the long fuzz runs.
# Then the Python package (python/): built into a venv in build-python/, its pytest tests compared
# with the command of stage 1 (scripts/python_test.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
jobs=$(nproc)

echo "== 1/3 Release build and tests (build/)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DWALKCOMPASS_WERROR=ON
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

echo "== 2/3 ASan + UBSan build and tests (build-asan/)"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWALKCOMPASS_SANITIZE=ON \
  -DWALKCOMPASS_BUILD_BENCH=OFF
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1} \
UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
  ctest --test-dir build-asan --output-on-failure -j"$jobs"

echo "== 3/3 fuzz targets: every seed, then ${WALKCOMPASS_FUZZ_SMOKE:-15} s each (build-fuzz/)"
FUZZ_SEEDS_ONLY=1 FUZZ_NICE=0 BUILD_JOBS=$jobs bash scripts/fuzz.sh
if [[ ${WALKCOMPASS_FUZZ_SMOKE:-15} != 0 ]]; then
  FUZZ_NICE=0 FUZZ_JOBS=$jobs BUILD_JOBS=$jobs bash scripts/fuzz.sh "${WALKCOMPASS_FUZZ_SMOKE:-15}"
fi

echo "== python: the Python package and its tests (build-python/)"
bash scripts/python_test.sh build-python build/walkcompass
