#!/usr/bin/env bash
# graspwatch run's drift check end to end (issue #19): a session simulated with the marker board,
# run with calibration.check_hz 1 (real-time pacing: the loop sleeps between frames, as on a
# sensor): with its rig.yaml offset by 10 mm or turned by 2 deg, one calibration-drift event and
# the status bit are on the bus (the --tx-log decoded by graspwatch monitor); with the right rig
# neither. Refused: check_hz beyond 1 Hz, and the check without a board (exit 2).
# Usage: drift_cli_test.sh GRASPWATCH WORK_DIR SOURCE_DIR
set -euo pipefail
gw="$1"; work="$2"; src="$3"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$gw" sim --quiet --out "$work/s" --frames 90 --board "$src/board/boards/sim_hand_back_4tags.yaml"
printf 'calibration:\n  check_hz: 1\n  max_drift_mm: 5\n  max_drift_deg: 1\n' > "$work/drift.yaml"

# offset RIG MODE AMOUNT: camera_T_base moved AMOUNT mm along the camera's x (mm), or turned
# AMOUNT degrees about the hand base's origin, axis (0.3, 1, 0.2) (deg).
offset() {
  python3 - "$@" <<'PY'
import math, re, sys
path, mode, amount = sys.argv[1], sys.argv[2], float(sys.argv[3])
text = open(path).read()
m = re.search(r"camera_T_base:\s*\[([^\]]*)\]", text)
v = [float(x) for x in m.group(1).replace("\n", " ").split(",")]
T = [v[4 * r:4 * r + 4] for r in range(4)]
O = [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]
if mode == "mm":
    O[0][3] = amount / 1000.0
else:
    n = math.sqrt(0.3 ** 2 + 1 + 0.2 ** 2); a = [0.3 / n, 1 / n, 0.2 / n]
    c, s = math.cos(math.radians(amount)), math.sin(math.radians(amount))
    K = [[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]]
    R = [[(c if i == j else 0.0) + a[i] * a[j] * (1 - c) + s * K[i][j] for j in range(3)] for i in range(3)]
    p = [T[i][3] for i in range(3)]
    for i in range(3):
        O[i][:3] = R[i]
        O[i][3] = p[i] - sum(R[i][k] * p[k] for k in range(3))
N = [[sum(O[i][k] * T[k][j] for k in range(4)) for j in range(4)] for i in range(4)]
vals = ", ".join("%.10g" % x for row in N for x in row)
open(path, "w").write(text[:m.start()] + "camera_T_base: [" + vals + "]" + text[m.end():])
PY
}

run() {  # run NAME SESSION: the run's stdout in NAME.out, its frames in NAME.log, monitor in NAME.mon
  "$gw" run --session "$2" -c "$work/drift.yaml" --realtime --tx-log "$work/$1.log" > "$work/$1.out" 2> "$work/$1.err" ||
    fail "$1: run exit $?: $(cat "$work/$1.err")"
  "$gw" monitor "$work/$1.log" > "$work/$1.mon" || fail "$1: monitor found errors in the run's frames"
}

for case in mm:10 deg:2; do
  name="${case%%:*}"
  cp -r "$work/s" "$work/$name"
  offset "$work/$name/rig.yaml" "${case%%:*}" "${case#*:}"
  run "$name" "$work/$name"
  n=$(grep -c "GW_EVENT kind=calibration-drift" "$work/$name.mon" || true)
  [ "$n" = 1 ] || fail "$name: $n calibration-drift events on the bus, expected 1 (one episode)"
  grep -q "GW_STATUS .*errors=.*calibration-drift" "$work/$name.mon" || fail "$name: no status with the drift bit"
  grep -q "status errors seen: .*calibration-drift" "$work/$name.out" || fail "$name: the summary has no drift bit"
  grep -q "1 calibration-drift events, drifted" "$work/$name.out" || fail "$name: $(grep 'drift check' "$work/$name.out")"
  echo "$name: $(grep 'drift check' "$work/$name.out")"
done

run right "$work/s"
! grep -q "calibration-drift" "$work/right.mon" || fail "right rig: a calibration-drift event or bit on the bus"
grep -q "0 calibration-drift events, within the limits" "$work/right.out" || fail "right rig: $(grep 'drift check' "$work/right.out")"
grep -Eq "drift check: [1-9][0-9]* checks \(0 without" "$work/right.out" || fail "right rig: no check ran"
echo "right: $(grep 'drift check' "$work/right.out")"

# Refused: more than 1 Hz; a check without a board.
printf 'calibration:\n  check_hz: 2\n' > "$work/fast.yaml"
rc=0; "$gw" run --session "$work/s" -c "$work/fast.yaml" -q 2> "$work/fast.err" || rc=$?
[ "$rc" = 2 ] && grep -q "calibration.check_hz" "$work/fast.err" || fail "check_hz 2: exit $rc, $(cat "$work/fast.err")"
"$gw" sim --quiet --out "$work/plain" --frames 40
rc=0; "$gw" run --session "$work/plain" -c "$work/drift.yaml" -q 2> "$work/plain.err" || rc=$?
[ "$rc" = 2 ] && grep -q "needs the marker board: --board FILE" "$work/plain.err" ||
  fail "no board: exit $rc, $(cat "$work/plain.err")"
rc=0; "$gw" run --session "$work/plain" -c "$work/drift.yaml" --board "$work/none.yaml" -q 2> "$work/none.err" || rc=$?
[ "$rc" = 2 ] && grep -q "none.yaml" "$work/none.err" || fail "missing --board: exit $rc, $(cat "$work/none.err")"
echo "drift_cli_test: OK"
