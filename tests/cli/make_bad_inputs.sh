#!/bin/sh
# Writes the bad-input cases of the command-line tests (docs/bad-input.md, one folder per case)
# under OUT, from the committed sample SAMPLE (a real palm walk at 200 Hz) and the committed
# MS ILC fixture MSILC: usage make_bad_inputs.sh SAMPLE OUT [MSILC]. POSIX sh + awk only.
set -eu
SAMPLE=$1
OUT=$2
MSILC=${3:-}
rm -rf "$OUT"
mkdir -p "$OUT"

# rows: the first 2999 rows of the sample with, by file line (line 1 = header):
#   5 NaN in y; 9 Inf in z; 12 a decimal comma in x (5 fields); 20 a missing column (3 fields);
#   25 an extra column (5 fields); 30 the time of line 29 again (duplicated timestamp);
#   40 the time of line 35 (time goes backwards); and a truncated last line (line 3001).
# 3000 rows read, 8 rejected. The sample's truth.csv comes along (eval scores it).
mkdir "$OUT/rows"
awk -F, 'BEGIN { OFS = "," }
  NR <= 3000 {
    t[NR] = $1
    if (NR == 5) $3 = "NaN"
    if (NR == 9) $4 = "Inf"
    if (NR == 12) $2 = "0" "," "5"
    if (NR == 20) $0 = $1 "," $2 "," $3
    if (NR == 25) $0 = $0 ",0"
    if (NR == 30) $1 = t[29]
    if (NR == 40) $1 = t[35]
    print
  }' "$SAMPLE/accelerometer.csv" > "$OUT/rows/accelerometer.csv"
printf '30.0,1,2' >> "$OUT/rows/accelerometer.csv"
cp "$SAMPLE/truth.csv" "$OUT/rows/"

# empty and header-only accelerometer files
mkdir "$OUT/empty" "$OUT/header_only"
: > "$OUT/empty/accelerometer.csv"
printf 't,x,y,z\r\n' > "$OUT/header_only/accelerometer.csv"

# gap: 3 s cut out of every sensor of the sample (50 s < t < 53 s)
mkdir "$OUT/gap"
for f in accelerometer gyroscope magnetometer; do
  awk -F, 'NR == 1 || $1 <= 50 || $1 >= 53' "$SAMPLE/$f.csv" > "$OUT/gap/$f.csv"
done

# rate: the accelerometer at 200 Hz up to t = 60 s, then every other row (100 Hz)
mkdir "$OUT/rate"
awk -F, 'NR == 1 || $1 < 60 || NR % 2 == 0' "$SAMPLE/accelerometer.csv" > "$OUT/rate/accelerometer.csv"
cp "$SAMPLE/gyroscope.csv" "$OUT/rate/"

# clock_jump: the accelerometer rows of 60 s <= t < 61 s written 30 s earlier (the clock jumps
# back by 30 s for one second, then returns)
mkdir "$OUT/clock_jump"
awk -F, 'BEGIN { OFS = "," } NR > 1 && $1 >= 60 && $1 < 61 { $1 = sprintf("%.4f", $1 - 30) } { print }' \
  "$SAMPLE/accelerometer.csv" > "$OUT/clock_jump/accelerometer.csv"

# still: a phone on a table for 30 s (100 Hz, tiny noise)
mkdir "$OUT/still"
awk 'BEGIN { print "t,x,y,z"; for (i = 0; i < 3000; i++) printf "%.2f,%.4f,0.0100,9.8100\n", i / 100, 0.001 * (i % 3) }' \
  > "$OUT/still/accelerometer.csv"
awk 'BEGIN { print "t,x,y,z"; for (i = 0; i < 3000; i++) printf "%.2f,0.0010,0.0000,0.0010\n", i / 100 }' \
  > "$OUT/still/gyroscope.csv"

# no gyroscope, no magnetometer: the sample without them
mkdir "$OUT/no_gyro" "$OUT/no_mag"
cp "$SAMPLE/accelerometer.csv" "$SAMPLE/magnetometer.csv" "$SAMPLE/meta.json" "$OUT/no_gyro/"
cp "$SAMPLE/accelerometer.csv" "$SAMPLE/gyroscope.csv" "$SAMPLE/meta.json" "$OUT/no_mag/"

# BOM and CRLF throughout
mkdir "$OUT/bom_crlf"
awk 'NR <= 2000 { sub(/\r$/, ""); printf "%s%s\r\n", (NR == 1 ? "\357\273\277" : ""), $0 }' \
  "$SAMPLE/accelerometer.csv" > "$OUT/bom_crlf/accelerometer.csv"

# raw_rows: the MS ILC fixture (a raw format) with a NaN in its 3rd accelerometer row and
# a malformed number in its 5th: the raw readers count bad rows the same way
if [ -n "$MSILC" ]; then
  mkdir "$OUT/raw"
  awk -F'\t' 'BEGIN { OFS = "\t" }
    $2 == "TYPE_ACCELEROMETER" { n++; if (n == 3) $4 = "NaN"; if (n == 5) $3 = "1.2.3" }
    { print }' "$MSILC" > "$OUT/raw/ilc.txt"
fi
