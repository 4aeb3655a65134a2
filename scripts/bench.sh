#!/usr/bin/env bash
# Builds Release, runs the benchmarks (bench/pipeline_bench.cpp) and the end-to-end timing of
# `walkcompass run` on a simulated 1-hour 100 Hz walk, and prints the table of docs/research/speed.md.
#
#   bash scripts/bench.sh            (environment: BUILD=build-release REPS=5 TRACE=/tmp/wc_1h
#                                     RUNS=5 PIN_CPU=0; results kept in $BUILD/bench-results/)
#
# Timings are CPU time of the benchmark thread (Google Benchmark's default), the fastest of REPS
# randomly interleaved repetitions (on a shared machine the least disturbed one; medians are in
# $BUILD/bench-results/bench.json too); the end-to-end rows are wall and CPU (user+sys) time,
# best of RUNS.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build-release}
REPS=${REPS:-5}
RUNS=${RUNS:-5}
TRACE=${TRACE:-/tmp/wc_1h}
OUT="$BUILD/bench-results"

bash scripts/deps.sh
command -v python3 >/dev/null || { echo "bench.sh: python3 is needed for the table" >&2; exit 1; }
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DWALKCOMPASS_BUILD_BENCH=ON >&2
cmake --build "$BUILD" -j"$(nproc)" --target walkcompass_bench walkcompass_read_bench walkcompass_cli >&2
mkdir -p "$OUT"
# Every timed process is pinned to one CPU (PIN_CPU, default 0) when taskset is there: unpinned,
# runs on the shared 2-vCPU VM were bimodal (~30% slower at random, as the process moved between
# CPUs), pinned they are not. Another process busy on the same CPU still slows them down: see
# the load average in the table's first line.
PIN=()
command -v taskset >/dev/null && PIN=(taskset -c "${PIN_CPU:-0}")

echo "--- benchmarks (${REPS} repetitions) ..." >&2
"${PIN[@]}" "$BUILD/bench/walkcompass_bench" --benchmark_repetitions="$REPS" \
  --benchmark_report_aggregates_only=true --benchmark_enable_random_interleaving=true \
  --benchmark_out="$OUT/bench.json" --benchmark_out_format=json >"$OUT/bench.txt"

echo "--- end to end on a simulated 1-hour 100 Hz walk (${TRACE}) ..." >&2
if [[ ! -f "$TRACE/accelerometer.csv" ]]; then
  "$BUILD/walkcompass" simulate -o "$TRACE" --duration 3600 --placement pocket --path turns >&2
fi
# Best of RUNS (by wall time): "wall_s user_s sys_s peak_rss_kB" (peak 0 without GNU time).
time_best() {
  local best="" line
  for ((i = 0; i < RUNS; ++i)); do
    if [[ -x /usr/bin/time ]]; then
      line=$(/usr/bin/time -f '%e %U %S %M' "${PIN[@]}" "$@" 2>&1 >/dev/null | tail -n 1)
    else
      line="$( { TIMEFORMAT='%R %U %S'; time "${PIN[@]}" "$@" >/dev/null 2>&1; } 2>&1 ) 0"
    fi
    if [[ -z $best ]] || awk -v a="${line%% *}" -v b="${best%% *}" 'BEGIN{exit !(a<b)}'; then
      best=$line
    fi
  done
  echo "$best"
}
time_best "$BUILD/walkcompass" run "$TRACE" -o /dev/null >"$OUT/run_time.txt"
time_best "$BUILD/bench/walkcompass_read_bench" "$TRACE" >"$OUT/read_time.txt"
"${PIN[@]}" "$BUILD/bench/walkcompass_read_bench" "$TRACE" --estimate --repeat "$RUNS" >"$OUT/stages.txt"
du -sb "$TRACE" | cut -f1 >"$OUT/trace_bytes.txt"

python3 - "$OUT" <<'EOF'
import json, os, platform, sys
out = sys.argv[1]
with open(os.path.join(out, "bench.json")) as f:
    data = json.load(f)
ctx = data["context"]
med = {}
for b in data["benchmarks"]:
    if b.get("aggregate_name") == "min":
        med[b["run_name"]] = b
def get(name, key):
    return med[name][key]
def ns(v): return f"{v:,.0f}" if v >= 100 else f"{v:.1f}"

pipe = med["BM_Pipeline/minutes:10"]
madg = med["BM_Madgwick/minutes:10"]
upd = med["BM_MadgwickUpdate"]
ev = med["BM_StepEvent/minutes:10"]
al = med["BM_PipelineAllocations"]
stages = {}
for l in open(os.path.join(out, "stages.txt")).read().splitlines():
    k, *v = l.split()
    stages[k] = [float(x) for x in v]
run_wall, run_user, run_sys, run_rss = map(float, open(os.path.join(out, "run_time.txt")).read().split())
rd_wall, rd_user, rd_sys, rd_rss = map(float, open(os.path.join(out, "read_time.txt")).read().split())
mb = int(open(os.path.join(out, "trace_bytes.txt")).read()) / 1e6
cpu = ""
try:
    for l in open("/proc/cpuinfo"):
        if l.startswith("model name"):
            cpu = l.split(":", 1)[1].strip(); break
except OSError:
    pass

print(f"Machine: {cpu or platform.processor()}, {ctx.get('num_cpus')} CPUs at "
      f"{ctx.get('mhz_per_cpu')} MHz, load average {', '.join(f'{x:.2f}' for x in ctx.get('load_avg', []))}; "
      f"Release; fastest of {data['benchmarks'][0]['repetitions']} randomly interleaved repetitions, CPU time.")
print()
print("Stream: simulated walk, phone in a front trouser pocket, path \"turns\"; accelerometer and")
print(f"gyroscope 100 Hz, magnetometer 50 Hz (250 samples/s); 10 min = {int(pipe['samples']):,} samples, "
      f"{int(pipe['events']):,} step events.")
print()
print("| quantity | value |")
print("|---|---|")
print(f"| pipeline (Estimator::push + poll), ns per sample (all sensors) | **{ns(pipe['ns_per_sample'])}** |")
print(f"| pipeline, ns per accelerometer sample | {ns(pipe['ns_per_accel'])} |")
capi = med.get("BM_CApi/minutes:10")
if capi:
    print(f"| the same through the C API (walkcompass.h), ns per sample | {ns(capi['ns_per_sample'])} "
          f"({int(capi['events']):,} events) |")
print(f"| Madgwick MARG on the same stream, ns per sample (all sensors) | **{ns(madg['ns_per_sample'])}** |")
print(f"| Madgwick, one update alone, ns | {ns(upd['cpu_time'])} |")
print(f"| ratio pipeline / Madgwick (per sample) | **{pipe['ns_per_sample'] / madg['ns_per_sample']:.1f}x** |")
print(f"| one step event, marginal (event push minus plain accelerometer push, mean / median), ns | "
      f"{ns(ev['marginal_ns_per_event'])} / {ns(ev['marginal_median_ns'])} |")
amortised = pipe["cpu_time"] * 1e6 / pipe["events"]  # ms -> ns
print(f"| one step event, amortised (pipeline CPU time / events), ns | {ns(amortised)} |")
print(f"| share of the pipeline's time that the step events add (marginal x events) | "
      f"{100 * ev['marginal_ns_per_event'] * pipe['events'] / (pipe['cpu_time'] * 1e6):.0f}% |")
imt0, imt1 = med.get("BM_ImtSearch/refine:0"), med.get("BM_ImtSearch/refine:1")
if imt0 and imt1:
    print(f"| one IMT search (imt::solve, one triplet, 1 deg candidates), us | {imt0['cpu_time'] / 1e3:.1f} "
          f"(with {int(imt1['refinements'])} magnitude refinements: {imt1['cpu_time'] / 1e3:.1f}) |")
print(f"| heap allocations per sample / per event (after construction) | "
      f"{al['allocs_per_sample']:.3f} / {al['allocs_per_event']:.1f} |")
print(f"| pipeline, 10 min of walking, ms CPU | {pipe['cpu_time']:.1f} |")
print()
print("Scaling (the same walk, 1, 10, 60 minutes):")
print()
print("| trace | samples | events | pipeline ms | ns per sample |")
print("|---|---|---|---|---|")
for m in (1, 10, 60):
    b = med[f"BM_PipelineScaling/minutes:{m}"]
    print(f"| {m} min | {int(b['samples']):,} | {int(b['events']):,} | {b['cpu_time']:.1f} | {ns(b['ns_per_sample'])} |")
# Least-squares line through the origin, time = c * samples.
pts = [(med[f"BM_PipelineScaling/minutes:{m}"]["samples"], med[f"BM_PipelineScaling/minutes:{m}"]["cpu_time"] * 1e6)
       for m in (1, 10, 60)]
c = sum(n * t for n, t in pts) / sum(n * n for n, _ in pts)
dev = max(abs(t - c * n) / (c * n) for n, t in pts)
print()
print(f"Linear fit through the origin: {c:.0f} ns per sample; largest deviation of a point from it "
      f"{100 * dev:.1f}%.")
print()
print(f"End to end, `walkcompass run` on a simulated 1-hour 100 Hz walk ({int(stages['samples'][0]):,} samples, "
      f"{mb:.0f} MB of CSV), best of runs:")
print()
print("| stage | wall s | CPU s | peak RSS MB |")
print("|---|---|---|---|")
rss = lambda kb: f"{kb / 1024:.0f}" if kb else "-"
print(f"| `walkcompass run TRACE -o /dev/null` (whole command) | {run_wall:.2f} | {run_user + run_sys:.2f} | {rss(run_rss)} |")
print(f"| floor: `walkcompass_read_bench TRACE` (io::read_trace only, whole process) | {rd_wall:.2f} | {rd_user + rd_sys:.2f} | {rss(rd_rss)} |")
for key, label in (("read_trace", "io::read_trace (in process)"),
                   ("merge", "merged_samples (in process)"),
                   ("estimate", "Estimator push/poll over the merged stream (in process)")):
    w, c = stages[key]
    print(f"| {label} | {w:.3f} | {c:.3f} | |")
EOF
