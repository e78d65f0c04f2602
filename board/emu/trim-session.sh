#!/usr/bin/env bash
# Copies frames FIRST .. FIRST+COUNT-1 of a TUM-style session folder (graspwatch sim's output)
# into a new folder: the depth.txt lines and their images (hard links when possible), and the
# joints.csv / truth.csv rows and can.log lines within those frames' time span; the camera,
# hand and rig files as they are. Timestamps are kept (readers take the first frame's as the
# origin). The board test plays a slice around the grasp: the emulated board is slow.
# Usage: board/emu/trim-session.sh SRC DST FIRST COUNT
set -euo pipefail
src=$1 dst=$2 first=$3 count=$4
rm -rf "$dst"
mkdir -p "$dst/depth"
for f in "$src"/*; do [ -f "$f" ] && cp "$f" "$dst/"; done
awk -v a="$first" -v n="$count" '/^#/ {print; next} {i++} i > a && i <= a + n {print}' "$src/depth.txt" > "$dst/depth.txt"
got=$(grep -vc '^#' "$dst/depth.txt" || true)
[ "$got" = "$count" ] || { echo "trim-session: $src has fewer than $((first + count)) frames" >&2; exit 1; }
t0=$(awk '!/^#/ {print $1; exit}' "$dst/depth.txt")
t1=$(awk '!/^#/ {t = $1} END {print t}' "$dst/depth.txt")
awk '!/^#/ {print $2}' "$dst/depth.txt" | while read -r p; do
  ln "$src/$p" "$dst/$p" 2>/dev/null || cp "$src/$p" "$dst/$p"
done
for c in joints.csv truth.csv; do
  [ -f "$src/$c" ] && awk -F, -v a="$t0" -v b="$t1" 'NR == 1 || ($1 + 0 >= a - 1e-6 && $1 + 0 <= b + 1e-6)' "$src/$c" > "$dst/$c"
done
if [ -f "$src/can.log" ]; then
  awk -v a="$t0" -v b="$t1" '{t = substr($1, 2, length($1) - 2) + 0} t >= a - 1e-6 && t <= b + 1e-6' "$src/can.log" > "$dst/can.log"
fi
