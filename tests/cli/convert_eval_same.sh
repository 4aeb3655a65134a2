#!/bin/sh
# walkcompass eval on a raw recording gives the same table as on the native trace made from it
# (walkcompass convert; written under a folder of the same name, the dataset when meta.json
# does not name one): usage WALKCOMPASS RAW WORKDIR [META_JSON]. RAW is copied into WORKDIR
# (with META_JSON beside it as its sidecar meta.json when given). Exit 77 (skipped) when RAW
# does not exist.
set -eu
WC=$1
RAW=$2
WORK=$3
META=${4:-}
if [ ! -e "$RAW" ]; then echo "skipped: $RAW does not exist"; exit 77; fi
rm -rf "$WORK"
mkdir -p "$WORK/raw"
cp -R "$RAW" "$WORK/raw/"
chmod -R u+w "$WORK/raw"
R="$WORK/raw/$(basename "$RAW")"
if [ -n "$META" ]; then
  if [ -d "$R" ]; then cp "$META" "$R/meta.json"; else cp "$META" "$R.meta.json"; fi
fi
# eval exits 1 when nothing could be scored (the small fixture): the tables still compare.
"$WC" eval "$R" --per-trace > "$WORK/raw.md" || test $? -eq 1
"$WC" convert "$R" -o "$WORK/native/raw/$(basename "$RAW" .txt)"
"$WC" eval "$WORK/native/raw/$(basename "$RAW" .txt)" --per-trace > "$WORK/native.md" || test $? -eq 1
if cmp -s "$WORK/raw.md" "$WORK/native.md"; then
  steps=$(grep -c '^| ' "$WORK/raw.md" || true)
  echo "same table: raw and native ($steps table rows)"
  cat "$WORK/raw.md"
else
  diff "$WORK/raw.md" "$WORK/native.md" || true
  exit 1
fi
