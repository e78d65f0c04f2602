#!/usr/bin/env bash
# Issue #19's replay criterion on simulated sessions: a session replayed with the rig that
# graspwatch calibrate measured scores like the same session with the true rig (detection
# figures per object within 0.01). Per object: the session rendered twice with the same seed and
# camera, once with the marker board (board/boards/sim_hand_back_4tags.yaml, for calibrate) and
# once without (the one replayed, so the board's plate is not in the depth the pipeline sees);
# calibrate on the first writes its camera_T_base into a copy of the second (--write
# COPY/rig.yaml); graspwatch evaluate scores the copy and the original.
# Usage: scripts/calibrate_replay.sh [GRASPWATCH] [WORK_DIR]   (~3 minutes)
set -euo pipefail
cd "$(dirname "$0")/.."
gw="${1:-build/host/bin/graspwatch}"; work="${2:-build/host/calibrate_replay}"
rm -rf "$work"; mkdir -p "$work"
board=board/boards/sim_hand_back_4tags.yaml
objects=(sponge brick glass insole block can)
for i in "${!objects[@]}"; do
  o=${objects[$i]}
  args=(--object "$o" --seed $((300 + i)) --frames 250 --camera-azimuth $((i * 8 - 20)))
  "$gw" sim --quiet --out "$work/${o}_board" "${args[@]}" --board "$board"
  "$gw" sim --quiet --out "$work/${o}_true" "${args[@]}"
  cp -r "$work/${o}_true" "$work/${o}_cal"
  "$gw" calibrate --quiet "$work/${o}_board" --write "$work/${o}_cal/rig.yaml"
  "$gw" calibrate "$work/${o}_board" | sed -n "s/^vs the session's rig.yaml camera_T_base: /$o: calibrated rig off by /p"
  rm -rf "$work/${o}_board"
done
"$gw" evaluate --json-file "$work/true.json" "$work"/*_true > /dev/null 2>&1
"$gw" evaluate --json-file "$work/cal.json" "$work"/*_cal > /dev/null 2>&1
/usr/bin/python3 - "$work/true.json" "$work/cal.json" <<'PY'
import json, sys
t, c = (json.load(open(p))["objects"] for p in sys.argv[1:3])
worst = 0.0
print("object   sensitivity (true rig, calibrated)  specificity  accuracy")
for o in sorted(t):
    row = []
    for k in ("sensitivity", "specificity", "accuracy"):
        a, b = t[o][k], c[o][k]
        if a is None or b is None:  # no positives (a rigid control): both must say so
            worst = max(worst, 0.0 if a is b else 1.0)
            row.append(f"{a} {b}")
            continue
        worst = max(worst, abs(a - b))
        row.append(f"{a:.3f} {b:.3f}")
    print(f"{o:8} " + "   ".join(row))
print(f"largest difference: {worst:.3f} (goal <= 0.01)")
sys.exit(0 if worst <= 0.01 else 1)
PY
