#!/usr/bin/env bash
# Builds the seed corpora of the fuzz targets (fuzz/) into OUT/<target>/ (default build-fuzz/seeds),
# packed the way the targets read their input (fuzz/fuzz_files.hpp): for directory formats a mask
# byte of which files exist, then the files' contents separated by '\0'; for single-file formats
# the file itself. Sources: the committed fixtures (data/), the small synthetic recordings in
# fuzz/seeds/ and, when present, the raw format samples in ../shared/data/formats (not committed:
# some have no licence). Files are cut to their first lines: short seeds fuzz faster.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build-fuzz/seeds}
shared=${WALKCOMPASS_FORMATS:-../shared/data/formats}
lines=${FUZZ_SEED_LINES:-40}
rm -rf "$out"
mkdir -p "$out"

# The file names of each directory format, in the order of its target (fuzz/fuzz_*.cpp).
declare -A names=(
  [trace_dir]="accelerometer.csv|gyroscope.csv|magnetometer.csv|truth.csv|steps.csv|meta.json"
  [phyphox]="Accelerometer.csv|Gyroscope.csv|Magnetometer.csv|Linear Acceleration.csv|Location.csv|meta/device.csv|meta/time.csv"
  [sensor_logger]="Metadata.csv|TotalAcceleration.csv|Accelerometer.csv|Gravity.csv|Gyroscope.csv|Magnetometer.csv|Location.csv|meta.json"
  [inria_android]="accelerometer.txt|gyroscope-calibrated.txt|gyroscope.txt|magnetometer-calibrated.txt|magnetometer.txt|record.properties|timeAlignment.txt"
  [inria_ios]="description.txt|accelerometer.txt|gyroscope.txt|magnetometer-calibrated.txt|magnetometer.txt|timeAlignment.txt"
)

n=0
# pack TARGET DIR: one seed from the files of recording directory DIR.
pack() {
  local target=$1 dir=$2 mask=0 i=0 f
  local -a files
  IFS='|' read -r -a files <<<"${names[$target]}"
  for f in "${files[@]}"; do [[ -f $dir/$f ]] && mask=$((mask | (1 << i))); i=$((i + 1)); done
  ((mask)) || return 0
  mkdir -p "$out/$target"
  n=$((n + 1))
  {
    printf "\\x$(printf %02x "$mask")"
    i=0
    for f in "${files[@]}"; do
      ((i)) && printf '\0'
      [[ -f $dir/$f ]] && head -n "$lines" "$dir/$f" | tr -d '\0'
      i=$((i + 1))
    done
  } >"$out/$target/seed$n"
}
# single TARGET FILE [LINES]: the first lines of one file.
single() {
  mkdir -p "$out/$1"
  n=$((n + 1))
  head -n "${3:-$lines}" "$2" >"$out/$1/seed$n"
}
each_dir() {  # each_dir TARGET GLOB...: pack every existing directory
  local target=$1 d
  shift
  for d in "$@"; do [[ -d $d ]] && pack "$target" "$d"; done
  return 0
}

each_dir trace_dir data/sample data/fixtures/* fuzz/seeds/trace_dir/*
for f in data/sample/*.csv data/fixtures/*/{accelerometer,gyroscope,magnetometer}.csv; do
  [[ -f $f ]] && single csv_rows "$f"
done
for d in data/sample data/fixtures/*; do [[ -f $d/meta.json ]] && single meta "$d/meta.json" 1000; done
printf '{}' >"$out/meta/empty"
each_dir phyphox fuzz/seeds/phyphox/* "$shared"/phyphox/*
for f in fuzz/seeds/phyphox_raw/*/"Raw Data.csv"; do single phyphox_raw "$f"; done
for d in "$shared"/phyphox/*; do [[ -f $d/Accelerometer.csv ]] && single phyphox_raw "$d/Accelerometer.csv"; done
each_dir sensor_logger fuzz/seeds/sensor_logger/*
# Zipped exports (fuzz/fuzz_zip.cpp): the whole archive, never cut at a line.
for f in fuzz/seeds/zip/*.zip; do [[ -f $f ]] && single zip "$f" 100000000; done
for f in data/formats/ms-ilc/*.txt "$shared"/ms-ilc/*.txt; do [[ -f $f ]] && single ms_ilc "$f" 120; done
for f in fuzz/seeds/ipin/*/*.txt "$shared"/ipin/*.txt; do [[ -f $f ]] && single ipin "$f" 120; done
each_dir inria_android data/formats/inria-android/* "$shared"/inria-android/*
each_dir inria_ios data/formats/inria-ios/* fuzz/seeds/inria_ios/* "$shared"/inria-ios/*
# The CSV reader of a column map: the column map (what --columns takes) on the first line, then
# the CSV file (fuzz/fuzz_generic_csv.cpp). The committed sample as the wide CSV of the tests of
# --columns (tests/cli/make_wide_csv.sh: ',' and ';' with decimal commas), by name and by number
# (no header, tabs), the sample's own accelerometer.csv, and the phyphox exports when present.
mkdir -p "$out/generic_csv"
csvmap() {  # csvmap MAP FILE [FILTER]: one seed, MAP then the first lines of FILE
  n=$((n + 1))
  { printf '%s\n' "$1"; head -n "$lines" "$2" | ${3:-cat}; } >"$out/generic_csv/seed$n"
}
wide=$(mktemp -d)
sh tests/cli/make_wide_csv.sh data/sample "$wide"
# The first rows of each sensor (the gyroscope and magnetometer rows start later than the 40th).
for f in walk walk_semicolon; do
  awk -F'[,;]' 'NR == 1 || n[$NF]++ < 13' "$wide/$f.csv" >"$wide/$f.cut" && mv "$wide/$f.cut" "$wide/$f.csv"
done
wide_map="t=time_ms:ms,ax=acc_x,ay=-acc_y_neg,az=acc_z,gx=gyr_x,gy=gyr_y,gz=gyr_z,mx=mag_x,my=mag_y,mz=mag_z"
csvmap "$wide_map" "$wide/walk.csv"
csvmap "$wide_map" "$wide/walk_semicolon.csv"
csvmap " t = \"time_ms\" : ms , ax=acc_x:g, ay=-acc_y_neg , az=acc_z,gx=gyr_x:deg/s,gy=gyr_y,gz=gyr_z,mx=mag_x:nT,my=mag_y,mz=mag_z" "$wide/walk.csv"
tail -n +2 "$wide/walk.csv" | tr ',' '\t' >"$wide/numbers.tsv"
csvmap "t=1:us,ax=2:m/s^2,ay=-3,az=4,gx=5:rad/s,gy=6,gz=7,mx=8:G,my=9,mz=10" "$wide/numbers.tsv"
# integer unix times in units of 0.1 ms (kept exact), accelerometer only
awk -F'\t' -v OFS='\t' '{ $1 = sprintf("1734000000%06d", $1 * 10); print $1, $2, $3, $4 }' \
  "$wide/numbers.tsv" >"$wide/unix.tsv"
csvmap "t=1:ns,ax=2,ay=3,az=4" "$wide/unix.tsv"
rm -rf "$wide"
csvmap "t=t,ax=x,ay=y,az=z" data/sample/accelerometer.csv
for f in fuzz/seeds/generic_csv/*.txt; do  # reproducers of the bugs found (docs/fuzzing.md)
  n=$((n + 1))
  cp "$f" "$out/generic_csv/seed$n"
done
for f in "$shared"/phyphox/*/Accelerometer.csv; do
  [[ -f $f ]] && csvmap "t=Time (s),ax=Acceleration x (m/s^2),ay=Acceleration y (m/s^2),az=Acceleration z (m/s^2)" "$f"
done
single cof data/geomag/WMM2025.COF 1000
single cof data/geomag/WMM2025.COF 12

# The streaming core: settings bytes, then a walk of accelerometer + gyroscope (+ magnetometer)
# pushes (fuzz/fuzz_estimator.cpp): op 0x08 = accelerometer, t += 10 ms, walking-like values with
# 3 amplitude bytes; 0x01 = gyroscope at the same t, walking-like; 0x02 = magnetometer.
mkdir -p "$out/estimator"
for placement in 0 1 2 3 4; do
  n=$((n + 1))
  {
    printf "\\x$(printf %02x "$placement")\\x00"
    for ((k = 0; k < 400; k++)); do
      printf '\x08\x30\x40\x28\x01\x04\x04\x04'
      ((k % 5 == 0)) && printf '\x02\x10\x10\x10'
      ((k % 50 == 49)) && printf '\x03'
    done
  } >"$out/estimator/seed$n"
done
printf '\x80\xff\x08\x30\x40\x28\x0b\x1f\x1b\xe8\x01' >"$out/estimator/edges"

for t in "$out"/*/; do echo "$(basename "$t"): $(ls "$t" | wc -l) seeds, $(du -sk "$t" | cut -f1) KiB"; done
