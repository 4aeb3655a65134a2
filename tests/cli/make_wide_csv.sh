#!/bin/sh
# Writes the committed sample (SAMPLE: accelerometer, gyroscope, magnetometer) as ONE wide CSV
# file of another layout, for the tests of `--columns` (docs/formats.md, "Any CSV file"):
#   OUT/walk.csv            time_ms,acc_x,acc_y_neg,acc_z,gyr_x,gyr_y,gyr_z,mag_x,mag_y,mag_z,label
#                           time in ms, acc_y with its sign flipped, each row one sensor's sample
#                           (the other sensors' cells empty), rows sorted by time
#   OUT/walk_semicolon.csv  the same with ';' separators and decimal commas
# and the sample's meta.json beside each (FILE.meta.json). Usage: make_wide_csv.sh SAMPLE OUT.
set -eu
SAMPLE=$1
OUT=$2
rm -rf "$OUT"
mkdir -p "$OUT"
{
  awk -F, 'NR > 1 { printf "%.1f,%s,%s,%s,,,,,,,acc\n", $1 * 1000, $2, ($3 ~ /^-/ ? substr($3, 2) : "-" $3), $4 }' "$SAMPLE/accelerometer.csv"
  awk -F, 'NR > 1 { printf "%.1f,,,,%s,%s,%s,,,,gyr\n", $1 * 1000, $2, $3, $4 }' "$SAMPLE/gyroscope.csv"
  awk -F, 'NR > 1 { printf "%.1f,,,,,,,%s,%s,%s,mag\n", $1 * 1000, $2, $3, $4 }' "$SAMPLE/magnetometer.csv"
} | sort -s -t, -k1,1n > "$OUT/body"
{ echo "time_ms,acc_x,acc_y_neg,acc_z,gyr_x,gyr_y,gyr_z,mag_x,mag_y,mag_z,label"; cat "$OUT/body"; } > "$OUT/walk.csv"
sed 's/,/;/g; s/\./,/g' "$OUT/walk.csv" > "$OUT/walk_semicolon.csv"
rm "$OUT/body"
cp "$SAMPLE/meta.json" "$OUT/walk.csv.meta.json"
cp "$SAMPLE/meta.json" "$OUT/walk_semicolon.csv.meta.json"
