#!/usr/bin/env python3
"""Share of heading events more than 90 deg off the truth, per recording set.

    python3 scripts/heading_flips.py WALKCOMPASS DATASET_DIR [--list]

Runs `WALKCOMPASS run` on every recording under DATASET_DIR (folders with truth.csv) and
compares each event's heading_deg (deg) with truth.csv's walk_heading_deg at the nearest truth
row in time, where that row has valid=1. Prints the events scored, the events more than 90 deg
off and their share; --list prints those events (recording, t in s, error in deg, flags,
placement). `eval` reports the heading's median / p75 / p90, not this tail
(docs/research/local-direction.md, "Palm: the edge ahead").
"""
import bisect
import csv
import os
import subprocess
import sys
import tempfile


def main() -> int:
    if len(sys.argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    exe, root = sys.argv[1], sys.argv[2]
    listing = "--list" in sys.argv[3:]
    scored = flips = 0
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "events.csv")
        for name in sorted(os.listdir(root)):
            rec = os.path.join(root, name)
            truth_path = os.path.join(rec, "truth.csv")
            if not os.path.isfile(truth_path):
                continue
            subprocess.run([exe, "run", rec, "-o", out], stderr=subprocess.DEVNULL, check=True)
            with open(truth_path, newline="") as f:
                truth = list(csv.DictReader(f))
            times = [float(r["t"]) for r in truth]
            with open(out, newline="") as f:
                for e in csv.DictReader(f):
                    if not e["heading_deg"]:
                        continue
                    t = float(e["t"])
                    i = bisect.bisect_left(times, t)
                    if i >= len(times):
                        continue
                    if i > 0 and abs(times[i - 1] - t) < abs(times[i] - t):
                        i -= 1
                    if truth[i]["valid"] != "1":
                        continue
                    err = abs((float(e["heading_deg"]) - float(truth[i]["walk_heading_deg"]) + 180.0) % 360.0 - 180.0)
                    scored += 1
                    if err > 90.0:
                        flips += 1
                        rows.append((name, t, round(err), e["flags"], e["placement"]))
    print(f"events {scored}, more than 90 deg off {flips} ({100.0 * flips / max(scored, 1):.2f}%)")
    if listing:
        for r in rows:
            print(*r)
    return 0


if __name__ == "__main__":
    sys.exit(main())
