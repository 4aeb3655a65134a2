#!/bin/sh
# Checks what `walkcompass run TRACE` writes (the step CSV on stdout) for one bad-input case of
# docs/bad-input.md: usage check_steps.sh WALKCOMPASS TRACE CHECK. Prints what it counted, then
# "check CHECK passed" (exit 0) or "check CHECK FAILED" (exit 1).
set -eu
WC=$1
TRACE=$2
CHECK=$3
OUT=$("$WC" run "$TRACE" 2>/dev/null)
check() {
# Columns are found by their header name (more may be added).
COLS='NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }'
case $CHECK in
  header_only)  # a phone that never walks: the header and nothing else
    echo "$OUT" | awk 'END { print NR " line(s)"; exit NR == 1 ? 0 : 1 }' ;;
  flag2)  # no gyroscope: every step has flag 2
    echo "$OUT" | awk -F, "$COLS"' { n++; if (int($(c["flags"]) / 2) % 2 == 1) k++ }
      END { print k + 0 " of " n + 0 " steps flagged 2"; exit (n > 0 && k == n) ? 0 : 1 }' ;;
  no_heading)  # no magnetometer: local directions, never a heading
    echo "$OUT" | awk -F, "$COLS"' { n++; if ($(c["local_x"]) != "") l++; if ($(c["heading_deg"]) != "") h++ }
      END { print l + 0 " of " n + 0 " steps with a local direction, " h + 0 " with a heading"
            exit (l > 0 && h == 0) ? 0 : 1 }' ;;
  flag4)  # a gap: the first step after it has flag 4 (and no other)
    echo "$OUT" | awk -F, "$COLS"' int($(c["flags"]) / 4) % 2 == 1 { n++; t = $(c["t"]) }
      END { print n + 0 " step(s) flagged 4, the last at t = " t; exit n == 1 ? 0 : 1 }' ;;
  *) echo "unknown check $CHECK"; return 2 ;;
esac
}
if check; then echo "check $CHECK passed"; else echo "check $CHECK FAILED"; exit 1; fi
