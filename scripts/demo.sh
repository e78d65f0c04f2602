#!/usr/bin/env bash
# The demo: builds graspwatch if needed, then, on its embedded default (simulated Kinect and
# Allegro hand):
#   1. graspwatch sim      renders a sponge grasp to a TUM-style session folder,
#   2. graspwatch replay   runs the pipeline on it, printing each event as it happens,
#   3. graspwatch run      the board's run loop on a simulated CAN bus: the session's joint frames
#                          (can.log) in, events / measurements / heartbeats out (bus.log),
#   4. graspwatch monitor  decodes and checks that bus log (E2E counters, CRCs) as a CAN tool would,
#   5. graspwatch evaluate scores it against the session's ground truth (paper Eq. 16-18),
#   6. graspwatch report   draws the figure (H, O, I, curvature, deformation, FSM).
# Everything goes to build/demo/. Options after the script name go to `sim` (e.g. --object brick).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
if [ ! -f build/host/build.ninja ]; then cmake --preset host >/dev/null; fi
cmake --build --preset host --target graspwatch >/dev/null
gw=build/host/bin/graspwatch
out=build/demo
rm -rf "$out"; mkdir -p "$out"
echo "== graspwatch sim --out $out/session $*"
"$gw" sim --out "$out/session" "$@"
echo "== graspwatch replay $out/session --csv $out/replay.csv --events $out/events.txt"
"$gw" replay "$out/session" --csv "$out/replay.csv" --events "$out/events.txt"
echo "== graspwatch run --session $out/session --tx-log $out/bus.log   (simulated bus)"
"$gw" run --session "$out/session" --tx-log "$out/bus.log"
echo "== graspwatch monitor --quiet $out/bus.log"
"$gw" monitor --quiet "$out/bus.log"
echo "== graspwatch evaluate $out/session"
"$gw" evaluate "$out/session" 2>/dev/null | sed -n '/^object/,$p'
echo "== graspwatch report $out/session -o $out/report.png"
"$gw" report "$out/session" -o "$out/report.png"
