#!/usr/bin/env bash
# The marker board's figures (issue #19, README "Marker board"): graspwatch calibrate on
# simulated sessions (graspwatch sim --board, the board on the back of the simulated Allegro
# hand, board/boards/sim_hand_back_4tags.yaml), against the simulator's truth (each session's
# own rig.yaml camera_T_base). Three camera distances put the board at about 0.5, 0.8 and 1.2 m;
# 10 poses each (camera azimuth -45..45 deg, elevation 30..50 deg, noise seed); 30 frames
# averaged. "half hidden": the simulator draws only tags 0 and 3 (the two nearer the wrist; the
# plate stays), calibrate is given the whole 4-tag board.
# Prints one line per session and the medians. Usage:
#   scripts/calibrate_figures.sh [GRASPWATCH] [WORK_DIR]
# (defaults: build/host/bin/graspwatch, build/host/calibrate_figures). ~3 minutes on one core.
set -euo pipefail
cd "$(dirname "$0")/.."
gw="${1:-build/host/bin/graspwatch}"; work="${2:-build/host/calibrate_figures}"
rm -rf "$work"; mkdir -p "$work"
board=${GW_CAL_BOARD:-board/boards/sim_hand_back_4tags.yaml}  # GW_CAL_BOARD: another board file
/usr/bin/python3 - "$board" "$work/half.yaml" <<'PY'
import re, sys
t = open(sys.argv[1]).read()
t = re.sub(r"(  - id: [12]\n    position: \[[^\]]*\]\n)", "", t)
open(sys.argv[2], "w").write(t)
PY
azimuths=(-45 -35 -25 -15 -5 5 15 25 35 45)
elevations=(30 35 40 45 50 30 35 40 45 50)
: > "$work/results.txt"
for camera in 0.65 0.95 1.35; do
  for i in $(seq 0 9); do
    for variant in full half; do
      s="$work/s_${camera}_${i}_$variant"
      b="$board"; [ "$variant" = half ] && b="$work/half.yaml"
      if ! "$gw" sim --quiet --out "$s" --frames 31 --seed $((100 + i)) --camera-distance "$camera" \
           --camera-azimuth "${azimuths[$i]}" --camera-elevation "${elevations[$i]}" --board "$b" 2> "$s.err"; then
        echo "camera $camera pose $i $variant: sim refused: $(cat "$s.err")" | tee -a "$work/results.txt"
        continue
      fi
      if "$gw" calibrate "$s" --board "$board" --frames 30 > "$s.txt" 2> "$s.err"; then
        /usr/bin/python3 - "$s.txt" "$camera" "$i" "$variant" <<'PY' | tee -a "$work/results.txt"
import re, sys
t = open(sys.argv[1]).read()
d = re.search(r"board at ([0-9.]+) m", t).group(1)
used = re.search(r"frames: (\d+) read, (\d+) used", t).groups()
mm, deg = re.search(r"camera_T_base: ([0-9.]+) mm, ([0-9.]+) deg", t.split("vs the session's rig.yaml")[1]).groups()
print(f"camera {sys.argv[2]} pose {sys.argv[3]} {sys.argv[4]}: board {d} m, {used[1]}/{used[0]} frames, "
      f"error {mm} mm {deg} deg")
PY
      else
        echo "camera $camera pose $i $variant: calibrate failed: $(head -3 "$s.err" | tr '\n' ' ')" |
          tee -a "$work/results.txt"
      fi
      rm -rf "$s"
    done
  done
done
/usr/bin/python3 - "$work/results.txt" <<'PY'
import re, statistics, sys
rows = {}
for line in open(sys.argv[1]):
    m = re.match(r"camera ([0-9.]+) pose \d+ (\w+): board ([0-9.]+) m, .* error ([0-9.]+) mm ([0-9.]+) deg", line)
    key = (line.split()[1], line.split()[4].rstrip(":"))
    rows.setdefault(key, []).append(m.groups()[2:] if m else None)
print("camera m  variant  sessions  board m (median)  translation mm (median, max)  rotation deg (median, max)")
for (camera, variant), v in sorted(rows.items()):
    ok = [tuple(map(float, x)) for x in v if x]
    if not ok:
        print(f"{camera:8}  {variant:7}  0/{len(v)}")
        continue
    d, mm, deg = zip(*ok)
    print(f"{camera:8}  {variant:7}  {len(ok)}/{len(v):<6}  {statistics.median(d):16.3f}  "
          f"{statistics.median(mm):10.2f} {max(mm):8.2f}          {statistics.median(deg):10.3f} {max(deg):8.3f}")
PY
