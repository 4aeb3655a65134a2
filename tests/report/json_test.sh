#!/usr/bin/env bash
# `info --json` and `batch --json` say what their text says: the same numbers, checked against
# the text output and the files written. Exit 77 (skipped) without python3 (the JSON parser).
# Usage: json_test.sh WALKCOMPASS SOURCE_DIR WORK_DIR
set -euo pipefail
wc_bin=$1 src=$2 work=$3
command -v python3 >/dev/null || { echo "SKIPPED: needs python3 to parse the JSON"; exit 77; }
rm -rf "$work" && mkdir -p "$work"
for rec in "$src/data/sample" "$src/data/formats/ms-ilc"/*.txt; do
  "$wc_bin" info "$rec" >"$work/info.txt" 2>/dev/null
  "$wc_bin" info --json "$rec" >"$work/info.json" 2>/dev/null
  python3 - "$work/info.txt" "$work/info.json" <<'PY'
import json, re, sys
text = open(sys.argv[1]).read()
j = json.load(open(sys.argv[2]))
def field(name):
    return re.search(r"^" + name + r":\s*(.*)$", text, re.M).group(1)
assert field("format").startswith(j["format"] + " ("), (field("format"), j["format"])
assert field("clock") == j["clock"]
dur = float(field("duration").split()[0])
assert abs(dur - j["duration_s"]) < 0.0006, (dur, j["duration_s"])
for name, s in j["sensors"].items():
    m = re.search(r"^  " + name + r"\s+(absent|(\d+) samples.*?(?:, ([0-9.]+) Hz)?)$", text, re.M)
    assert m, name
    if not s["present"]:
        assert m.group(1) == "absent", name
        continue
    assert int(m.group(2)) == s["samples"], (name, m.group(2), s["samples"])
    if m.group(3):
        assert abs(float(m.group(3)) - s["rate_hz"]) < 0.051, (name, m.group(3), s["rate_hz"])
    gaps = re.search(r"gaps > [0-9.]+ s: (\d+)", text[m.end():]).group(1)
    assert int(gaps) == s["gaps"], (name, gaps, s["gaps"])
truth = field("truth")
if j["truth"]["present"]:
    assert truth.startswith("yes, %d rows, %d valid" % (j["truth"]["rows"], j["truth"]["valid_rows"])), truth
else:
    assert truth == "no"
susp = text.split("suspicious:", 1)[1]
lines = [l.strip() for l in susp.splitlines() if l.strip() and l.strip() != "nothing found"]
assert lines == j["suspicious"], (lines, j["suspicious"])
files = re.search(r"^files:\n((?:  .*\n)*)", text, re.M).group(1).split("\n")
assert [f.strip() for f in files if f.strip()] == j["files"]
print("info --json agrees with the text:", sys.argv[2], j["format"])
PY
done

# batch: the JSON file beside the table, then --json - (the JSON alone on stdout).
out=$work/batch
"$wc_bin" batch "$src/data/sample" "$src/data/fixtures" -o "$out" -q -j 2 --json "$work/batch.json" \
  >"$work/batch.txt"
"$wc_bin" batch "$src/data/sample" "$src/data/fixtures" -o "$out" -q -j 2 --json - >"$work/batch_stdout.json"
# A recording that fails is in the JSON with its error (and the exit status is 1).
set +e
"$wc_bin" batch "$src/data/sample" "$work/no_such_dir" -o "$out" -q --json "$work/batch_failed.json" \
  >/dev/null 2>&1
status=$?
set -e
[[ $status -eq 1 ]] || { echo "FAIL: batch with a missing input exited $status, expected 1"; exit 1; }
python3 - "$work" "$out" <<'PY'
import json, os, re, sys
work, out = sys.argv[1], sys.argv[2]
j = json.load(open(os.path.join(work, "batch.json")))
j2 = json.load(open(os.path.join(work, "batch_stdout.json")))
text = open(os.path.join(work, "batch.txt")).read()
assert [r["trace"] for r in j["recordings"]] == [r["trace"] for r in j2["recordings"]]
assert len(j["recordings"]) == 2 and j["total"]["ok"] == 2 and j["total"]["failed"] == 0
for r in j["recordings"]:
    assert r["status"] == "ok" and r["error"] is None
    row = re.search(r"^" + re.escape(r["trace"]) + r"\s+(\d+)\s+([0-9.]+)\s+[0-9.]+\s+(\d+)\s+ok$", text, re.M)
    assert row, r["trace"]
    assert int(row.group(1)) == r["steps"], (row.group(1), r["steps"])
    assert abs(float(row.group(2)) - r["duration_s"]) < 0.051
    assert int(row.group(3)) == r["rejected"]
    rows = sum(1 for _ in open(r["output"])) - 1  # header
    assert rows == r["steps"], (r["output"], rows, r["steps"])
assert j["total"]["steps"] == sum(r["steps"] for r in j["recordings"])
total = re.search(r"(\d+) heel strikes in", text).group(1)
assert int(total) == j["total"]["steps"]
f = json.load(open(os.path.join(work, "batch_failed.json")))
bad = [r for r in f["recordings"] if r["status"] == "failed"]
assert len(bad) == 1 and "no such file" in bad[0]["error"] and bad[0]["steps"] is None, bad
assert f["total"]["failed"] == 1
print("batch --json agrees with the table and the CSV files")
PY
