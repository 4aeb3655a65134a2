#!/bin/sh
# One case of the bad-input matrix for outputs and sites (docs/bad-input.md): usage
# bad_input_case.sh WALKCOMPASS SAMPLE WORK CASE. Copies the committed sample trace SAMPLE to
# WORK/CASE/trace, runs the command of CASE, and checks its exit code, its message (stderr),
# that the recording's files are unchanged and, where the case has one, that an earlier output is
# unchanged and no temporary file is left. Prints what it saw, then "case CASE passed" (exit 0)
# or "case CASE FAILED: why" (exit 1). POSIX sh + cksum.
set -u
WC=$1
SAMPLE=$2
CASE=$4
D=$3/$CASE
T=$D/trace
rm -rf "$D"
mkdir -p "$D"
cp -R "$SAMPLE" "$T"

fail() { echo "case $CASE FAILED: $*"; exit 1; }
sums() { (cd "$1" && find . -type f | LC_ALL=C sort | xargs cksum) 2>/dev/null; }
BEFORE=$(sums "$T")
# run_wc ARGS...: runs walkcompass, stderr in $ERR, exit code in $RC.
run_wc() {
  "$WC" "$@" > "$D/stdout" 2> "$D/stderr"
  RC=$?
  ERR=$(cat "$D/stderr")
  echo "walkcompass $* -> exit $RC"
  echo "$ERR" | tail -3
}
expect() {  # expect RC REGEX
  [ "$RC" -eq "$1" ] || fail "exit $RC, expected $1"
  echo "$ERR" | grep -Eq -- "$2" || fail "stderr lacks /$2/"
}
inputs_unchanged() { [ "$(sums "$T")" = "$BEFORE" ] || fail "the recording's files changed"; }
no_temp_left() {  # no temporary output file in $1
  left=$(find "$1" -name '.*.tmp.*' | head -1)
  [ -z "$left" ] || fail "temporary file left: $left"
}
# earlier_result FILE: a good earlier output (run on the sample), its checksum in $GOOD.
earlier_result() {
  "$WC" run "$SAMPLE" -o "$1" 2>/dev/null || fail "the earlier run failed"
  GOOD=$(cksum < "$1")
}
unchanged() { [ "$(cksum < "$1")" = "$GOOD" ] || fail "$1 changed"; }
# flagged FILE BIT: rows of the step CSV FILE whose flags have BIT set.
flagged() {
  awk -F, -v bit="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "flags") c = i; next }
    int($c / bit) % 2 == 1 { n++ } END { print n + 0 }' "$1"
}
# after FILE T: rows of the step CSV FILE with t > T.
after() { awk -F, -v t="$2" 'NR > 1 && $1 > t { n++ } END { print n + 0 }' "$1"; }
# accel_spike FROM TO Z: the sample's accelerometer with z = Z on file lines FROM..TO.
accel_spike() {
  awk -F, -v a="$1" -v b="$2" -v z="$3" 'BEGIN { OFS = "," } NR >= a && NR <= b { $4 = z } { print }' \
    "$SAMPLE/accelerometer.csv" > "$T/accelerometer.csv"
  BEFORE=$(sums "$T")
  "$WC" run "$SAMPLE" -o "$D/clean.csv" 2>/dev/null || fail "the run on the sample failed"
}

# edit_sensor NAME AWK: the sample's NAME.csv through the awk program AWK (-F, OFS=,; line 1 is
# the header), then the checksums again (the case's trace is the edited one).
edit_sensor() {
  awk -F, -v OFS=, "$2" "$SAMPLE/$1.csv" > "$T/$1.csv"
  BEFORE=$(sums "$T")
}
# all_flagged FILE BIT AFTER: every row of FILE with t > AFTER has BIT set (and there are some).
all_flagged() {
  n=$(after "$1" "$3")
  [ "$n" -gt 10 ] || fail "only $n rows after t = $3"
  m=$(awk -F, -v bit="$2" -v t="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "flags") c = i; next }
    $1 > t && int($c / bit) % 2 == 1 { n++ } END { print n + 0 }' "$1")
  [ "$m" -eq "$n" ] || fail "$m of $n rows after t = $3 carry flag $2"
}
# headings FILE: rows of FILE with a heading.
headings() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "heading_deg") c = i; next }
    $c != "" { n++ } END { print n + 0 }' "$1"
}

case $CASE in
  run_gyro_stops)  # the gyroscope stops at t = 60 s: degraded mode, flags 2 + 2048
    edit_sensor gyroscope 'NR == 1 || $1 < 60 { print }'
    run_wc run "$T" -o "$D/out.csv"
    expect 0 "warning: .*: gyroscope stopped while the accelerometer went on: degraded mode \(no gyroscope\) from there \(from t = 59\.9[0-9]* s\); flag 2050"
    all_flagged "$D/out.csv" 2048 62.5
    all_flagged "$D/out.csv" 2 62.5
    inputs_unchanged ;;
  run_gyro_one_row)  # a gyroscope file with one row
    edit_sensor gyroscope 'NR <= 2 { print }'
    run_wc run "$T" -o "$D/out.csv"
    expect 0 "warning: .*: gyroscope stopped while the accelerometer went on"
    all_flagged "$D/out.csv" 2048 3
    inputs_unchanged ;;
  run_gyro_5hz)  # every 40th gyroscope row of 200 Hz: starved
    edit_sensor gyroscope 'NR == 1 || NR % 40 == 2 { print }'
    run_wc run "$T" -o "$D/out.csv"
    expect 0 "warning: .*: gyroscope below the usable rate \(20 Hz\): degraded mode"
    all_flagged "$D/out.csv" 2048 5
    inputs_unchanged ;;
  run_accel_in_g)  # the accelerometer in g: rescaled, the steps found
    edit_sensor accelerometer 'NR == 1 { print; next } { print $1, $2 / 9.80665, $3 / 9.80665, $4 / 9.80665 }'
    run_wc run "$T" -o "$D/out.csv"
    "$WC" run "$SAMPLE" -o "$D/clean.csv" 2>/dev/null || fail "the run on the sample failed"
    expect 0 "warning: .*: accelerometer in g .*: rescaled to m/s\^2 .*; flag 8192"
    all_flagged "$D/out.csv" 8192 0
    [ "$(after "$D/out.csv" 5)" -ge "$(($(after "$D/clean.csv" 5) - 3))" ] || fail "steps lost"
    inputs_unchanged ;;
  run_gyro_in_degrees)  # the gyroscope in deg/s: rescaled
    edit_sensor gyroscope 'NR == 1 { print; next } { k = 57.29577951308232; print $1, $2 * k, $3 * k, $4 * k }'
    run_wc run "$T" -o "$D/out.csv"
    expect 0 "warning: .*: gyroscope in deg/s .*: rescaled to rad/s .*; flag 8192"
    all_flagged "$D/out.csv" 8192 10
    inputs_unchanged ;;
  run_mag_zeros)  # a magnetometer of zeros: no compass, flag 16384, no heading
    edit_sensor magnetometer 'NR == 1 { print; next } { print $1, 0, 0, 0 }'
    run_wc run "$T" -o "$D/out.csv"
    expect 0 "warning: .*: magnetometer implausible .*: no compass from it .*; flag 16384"
    all_flagged "$D/out.csv" 16384 0
    [ "$(headings "$D/out.csv")" -eq 0 ] || fail "rows with a heading from a field of zeros"
    inputs_unchanged ;;
  run_mag_in_nt)  # the magnetometer in nT: rescaled
    edit_sensor magnetometer 'NR == 1 { print; next } { print $1, $2 * 1000, $3 * 1000, $4 * 1000 }'
    run_wc run "$T" -o "$D/out.csv"
    expect 0 "warning: .*: magnetometer in nT or gauss .*: rescaled to uT"
    all_flagged "$D/out.csv" 8192 0
    [ "$(headings "$D/out.csv")" -gt 100 ] || fail "no headings after the rescale"
    inputs_unchanged ;;
  run_mag_flipped)  # the magnetometer's axes negated: the dip against the model's says so
    edit_sensor magnetometer 'NR == 1 { print; next } { print $1, -$2, -$3, -$4 }'
    run_wc run "$T" -o "$D/out.csv"
    expect 0 "warning: .*: the magnetic field dips the other way than the model's at the site: an axis sign convention is wrong"
    inputs_unchanged ;;
  run_healthy_no_health_warning)  # the sample itself: none of these warnings, none of the flags
    run_wc run "$T" -o "$D/out.csv"
    expect 0 "heel strikes"
    echo "$ERR" | grep -Eq "stopped while|usable rate|in g \(|in deg/s|implausible|arrived late|nT or gauss|dips the other" && fail "a health warning on the healthy sample"
    for bit in 2048 4096 8192 16384; do
      [ "$(flagged "$D/out.csv" $bit)" -eq 0 ] || fail "rows flagged $bit"
    done
    inputs_unchanged ;;
  run_onto_accelerometer)
    run_wc run "$T" -o "$T/accelerometer.csv"
    expect 2 "accelerometer.csv: is in the recording .* named like its file accelerometer.csv: write the output elsewhere" ;;
  run_onto_meta)
    run_wc run "$T" -o "$T/meta.json"
    expect 2 "meta.json: is in the recording .*named like its file meta.json" ;;
  run_onto_truth)
    run_wc run "$T" -o "$T/truth.csv"
    expect 2 "truth.csv: is in the recording .*named like its file truth.csv" ;;
  run_onto_trace_dir)
    run_wc run "$T" -o "$T"
    expect 2 "is the recording.* itself" ;;
  run_onto_other_file)  # an existing file in the recording that run did not write
    echo "my notes" > "$T/notes.txt"; BEFORE=$(sums "$T")
    run_wc run "$T" -o "$T/notes.txt"
    expect 2 "notes.txt: exists inside the recording .* not an output of this command" ;;
  run_onto_sidecar)  # the meta.json beside a one-file recording
    cp "$T/accelerometer.csv" "$D/walk.csv"; echo '{"placement": "palm"}' > "$D/walk.csv.meta.json"
    BEFORE_SIDE=$(cksum < "$D/walk.csv.meta.json")
    run_wc run "$D/walk.csv" --columns t=t,ax=x,ay=y,az=z -o "$D/walk.csv.meta.json"
    expect 2 "is the meta.json beside the recording"
    [ "$(cksum < "$D/walk.csv.meta.json")" = "$BEFORE_SIDE" ] || fail "the sidecar changed" ;;
  run_rerun_in_trace)  # an earlier output of run inside the recording may be replaced
    run_wc run "$T" -o "$T/steps_out.csv"; expect 0 "heel strikes"
    BEFORE=$(sums "$T")
    run_wc run "$T" -o "$T/steps_out.csv"; expect 0 "heel strikes"
    no_temp_left "$T" ;;
  run_failed_keeps_earlier)
    earlier_result "$D/out.csv"
    run_wc run "$D/no_such_trace" -o "$D/out.csv"
    expect 2 "no such"
    unchanged "$D/out.csv"; no_temp_left "$D" ;;
  run_strict_keeps_earlier)  # --strict stops mid-stream: the rows before are not left behind
    earlier_result "$D/out.csv"
    awk -F, 'BEGIN { OFS = "," } NR == 5000 { $3 = "NaN" } { print }' "$SAMPLE/accelerometer.csv" > "$T/accelerometer.csv"
    BEFORE=$(sums "$T")
    run_wc run "$T" --strict -o "$D/out.csv"
    expect 2 "accelerometer.csv:5000: non-finite value 'NaN'"
    unchanged "$D/out.csv"; no_temp_left "$D" ;;
  run_full_disk)  # every write checked: a full device is an error naming it
    [ -w /dev/full ] || { echo "no /dev/full: case $CASE passed (skipped)"; exit 0; }
    run_wc run "$T" -o /dev/full
    expect 1 "/dev/full: write failed" ;;
  run_stdout_full)
    [ -w /dev/full ] || { echo "no /dev/full: case $CASE passed (skipped)"; exit 0; }
    "$WC" run "$T" > /dev/full 2> "$D/stderr"; RC=$?; ERR=$(cat "$D/stderr")
    echo "walkcompass run > /dev/full -> exit $RC"
    expect 1 "standard output: write failed" ;;
  run_no_directory)
    run_wc run "$T" -o "$D/no_dir/out.csv"
    expect 1 "no_dir/out.csv: cannot write: No such file or directory" ;;
  run_sigterm_removes_temp)  # killed mid-run: the temporary file goes, the earlier output stays
    earlier_result "$D/out.csv"
    # A long walk (the sample's rows 40 times over, time shifted) so the run is still going.
    awk -F, 'BEGIN { OFS = "," } NR == 1 { h = $0; next } { t[NR] = $1; r[NR] = $0; n = NR }
      END { print h; for (k = 0; k < 40; k++) for (i = 2; i <= n; i++) { split(r[i], f, ",")
            printf "%.6f,%s,%s,%s\n", f[1] + k * 120, f[2], f[3], f[4] } }' \
      "$SAMPLE/accelerometer.csv" > "$T/accelerometer.csv"
    rm -f "$T/gyroscope.csv" "$T/magnetometer.csv" "$T/truth.csv"
    BEFORE=$(sums "$T")
    "$WC" run "$T" -o "$D/out.csv" 2> "$D/stderr" &
    PID=$!
    i=0
    while [ $i -lt 600 ] && [ -z "$(find "$D" -maxdepth 1 -name '.out.csv.tmp.*')" ]; do
      sleep 0.05; i=$((i + 1)); done
    [ -n "$(find "$D" -maxdepth 1 -name '.out.csv.tmp.*')" ] || fail "no temporary file seen"
    kill -TERM $PID; wait $PID; RC=$?
    echo "walkcompass run killed by SIGTERM -> exit $RC"
    [ "$RC" -ne 0 ] || fail "exit 0 after SIGTERM"
    unchanged "$D/out.csv"; no_temp_left "$D" ;;
  run_accel_spike)  # one sample of 1e5 m/s^2 at t = 60 s: counted, flagged, steps go on
    accel_spike 12002 12002 100000
    run_wc run "$T" -o "$D/out.csv"
    expect 0 "warning: .*: [0-9]+ accelerometer sample\(s\) clipped at the sensor's range or beyond a body's acceleration \(1 of them replaced by the last plausible sample\): the steps around them carry flag 512"
    [ "$(flagged "$D/out.csv" 512)" -gt "$(flagged "$D/clean.csv" 512)" ] || fail "no more rows flagged 512"
    [ "$(after "$D/out.csv" 62)" -eq "$(after "$D/clean.csv" 62)" ] || fail "steps after the spike lost" ;;
  run_accel_burst_16g)  # 0.1 s at 16 g from t = 60 s
    accel_spike 12002 12021 156.9
    run_wc run "$T" -o "$D/out.csv"
    expect 0 "\(20 of them replaced by the last plausible sample\): the steps around them carry flag 512"
    [ "$(flagged "$D/out.csv" 512)" -gt "$(flagged "$D/clean.csv" 512)" ] || fail "no more rows flagged 512"
    [ "$(after "$D/out.csv" 62)" -eq "$(after "$D/clean.csv" 62)" ] || fail "steps after the burst lost" ;;
  run_low_confidence_counted)  # rows whose sigma is above 45 deg: flag 1024, counted on stderr
    run_wc run "$T" -o "$D/out.csv"
    n=$(flagged "$D/out.csv" 1024)
    expect 0 "heel strikes, [0-9]+ with a walking direction \($n of low confidence, flag 1024\)"
    bad=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "flags") c = i; if ($i == "heading_sigma_deg") s = i }; next }
      $s != "" && $s + 0 > 45 && int($c / 1024) % 2 == 0 { n++ } END { print n + 0 }' "$D/out.csv")
    [ "$bad" -eq 0 ] || fail "$bad rows with heading sigma above 45 deg not flagged 1024" ;;
  hwa_onto_input)  # hwa's output folder is checked against its inputs too
    run_wc hwa "$T" -o "$T"
    expect 2 "is the recording.* itself: write the output elsewhere"
    [ ! -e "$T/hwa_profiles.csv" ] || fail "an output was written" ;;
  convert_onto_itself)
    run_wc convert "$T" -o "$T"
    expect 2 "is the recording.* itself" ;;
  convert_strict_keeps_trace)  # a failed convert leaves an earlier trace directory as it was
    "$WC" convert "$T" -o "$D/out" 2>/dev/null || fail "the earlier convert failed"
    GOOD=$(sums "$D/out")
    awk -F, 'BEGIN { OFS = "," } NR == 50 { $2 = "x" } { print }' "$SAMPLE/gyroscope.csv" > "$T/gyroscope.csv"
    BEFORE=$(sums "$T")
    run_wc convert "$T" --strict -o "$D/out"
    expect 2 "gyroscope.csv:50: malformed number"
    [ "$(sums "$D/out")" = "$GOOD" ] || fail "the earlier trace changed"; no_temp_left "$D/out" ;;
  convert_full_disk_keeps_trace)  # a write that fails half-way leaves no truncated trace
    "$WC" convert "$T" -o "$D/out" 2>/dev/null || fail "the earlier convert failed"
    GOOD=$(sums "$D/out")
    rm "$D/out/meta.json"; mkdir "$D/out/meta.json"; GOOD=$(sums "$D/out")
    run_wc convert "$T" -o "$D/out"
    expect 1 "out/meta.json: is a directory"
    [ "$(sums "$D/out")" = "$GOOD" ] || fail "the earlier trace changed"; no_temp_left "$D/out" ;;
  batch_onto_input)  # batch's outputs are checked against its inputs too
    # A trace directory named "accelerometer": its output would be corpus/accelerometer.csv.
    mkdir -p "$D/corpus"; mv "$T" "$D/corpus/accelerometer"; T=$D/corpus/accelerometer
    run_wc batch "$D/corpus" -o "$D/corpus"
    expect 2 "accelerometer.csv: is in the recording .*write the output elsewhere"
    [ ! -e "$D/corpus/accelerometer.csv" ] || fail "an output was written" ;;
  eval_json_full_disk)
    [ -w /dev/full ] || { echo "no /dev/full: case $CASE passed (skipped)"; exit 0; }
    run_wc eval "$T" --json /dev/full
    expect 1 "/dev/full: write failed" ;;
  zip_same_as_folder)  # a zipped export (zipped as its folder, or flat) reads as the folder
    command -v python3 > /dev/null || { echo "no python3: case $CASE passed (skipped)"; exit 0; }
    python3 -c 'import sys, os, zipfile
src, dst, flat = sys.argv[1], sys.argv[2], sys.argv[3] == "1"
with zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as z:
    for n in sorted(os.listdir(src)):
        z.write(os.path.join(src, n), n if flat else "walk/" + n)' "$T" "$D/folder.zip" 0
    python3 -c 'import sys, zipfile
zipfile.ZipFile(sys.argv[1], "w").write(sys.argv[2] + "/accelerometer.csv", "accelerometer.csv")' "$D/flat.zip" "$T"
    "$WC" run "$T" > "$D/folder.csv" 2>/dev/null || fail "run on the folder failed"
    run_wc run "$D/folder.zip" -o "$D/zip.csv"
    expect 0 "heel strikes"
    cmp "$D/folder.csv" "$D/zip.csv" || fail "the zip's steps differ from the folder's"
    run_wc info "$D/flat.zip"
    expect 0 "accelerometer"
    [ -z "$(find "${TMPDIR:-/tmp}" -maxdepth 1 -name 'walkcompass-zip-*' -newer "$D/folder.zip" 2>/dev/null)" ] ||
      fail "extracted files left in ${TMPDIR:-/tmp}" ;;
  zip_entry_outside)  # an entry that climbs out of the archive is refused, nothing written there
    command -v python3 > /dev/null || { echo "no python3: case $CASE passed (skipped)"; exit 0; }
    python3 -c 'import sys, zipfile
z = zipfile.ZipFile(sys.argv[1], "w")
z.write(sys.argv[2] + "/accelerometer.csv", "accelerometer.csv")
z.writestr("../escaped.csv", "t,x,y,z\n")
z.close()' "$D/evil.zip" "$T"
    run_wc run "$D/evil.zip"
    expect 2 "evil.zip: zip entry '../escaped.csv' is outside the archive: refused"
    [ ! -e "${TMPDIR:-/tmp}/escaped.csv" ] || fail "an entry was written outside" ;;
  unknown_csv_points_to_columns)
    printf 'time_ms,acc_x,acc_y,acc_z\n1,0,0,9.8\n' > "$D/walk.csv"
    run_wc run "$D/walk.csv"
    expect 2 "not a recording walkcompass can read.*--columns, .*e.g. --columns t=.*this file's columns: time_ms,acc_x,acc_y,acc_z" ;;
  *) fail "unknown case" ;;
esac
inputs_unchanged
echo "case $CASE passed"
