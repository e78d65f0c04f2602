#!/usr/bin/env bash
# graspwatch sim's per-session variation through the CLI: the written session's intrinsics and
# rig are the ones rendered (focal length, principal offset, camera pose), the rigid controls
# render and are never deformed, --plan-only stages without writing, and bad values (an unknown
# hand or object, a focal length out of range, a camera that cannot see the object) fail with a
# message. Usage: sim_cli_test.sh GRASPWATCH WORK_DIR
set -euo pipefail
gw="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$gw" sim --quiet --out "$work/can" --object can --frames 35 --no-rgb --focal 560 --principal-offset 12 -7 \
  --camera-distance 0.6 --camera-elevation 60 --camera-azimuth 30 --size-scale 1.2 --stiffness 1.4
grep -q '^  data: \[560, 0, 331.5, 0, 560, 232.5, 0, 0, 1\]' "$work/can/camera.yaml" ||
  fail "camera.yaml should hold fx = fy = 560, cx = 331.5, cy = 232.5: $(grep data: "$work/can/camera.yaml" | head -1)"
grep -q '^object: can' "$work/can/session.yaml" || fail "session.yaml object"
# The rig as rendered: both sessions (same object size) place the hand base in the same world
# pose, and each camera looks at the target point (0, 0, 4 cm) from its distance: the default
# camera sees it at (0, 0, 0.8) in its frame, so camera_T_base(new) * camera_T_base(default)^-1 must carry
# (0, 0, 0.8) to (0, 0, 0.6).
"$gw" sim --quiet --out "$work/default" --object can --frames 35 --no-rgb --size-scale 1.2
/usr/bin/python3 - "$work/can/rig.yaml" "$work/default/rig.yaml" <<'PY'
import re, sys
def rig(path):
    m = re.search(r"camera_T_base: \[([^\]]*)\]", open(path).read(), re.S)
    v = [float(x) for x in m.group(1).replace("\n", " ").split(",")]
    assert len(v) == 16 and v[12:] == [0, 0, 0, 1], v
    return [v[0:3], v[4:7], v[8:11]], [v[3], v[7], v[11]]
def apply(rt, p):
    r, t = rt
    return [sum(r[i][k] * p[k] for k in range(3)) + t[i] for i in range(3)]
def inverse_apply(rt, p):
    r, t = rt
    q = [p[i] - t[i] for i in range(3)]
    return [sum(r[k][i] * q[k] for k in range(3)) for i in range(3)]
new, default = rig(sys.argv[1]), rig(sys.argv[2])
target = apply(new, inverse_apply(default, [0.0, 0.0, 0.8]))
assert max(abs(a - b) for a, b in zip(target, [0.0, 0.0, 0.6])) < 1e-4, target
PY

# A rigid control with a hand that reaches it: contact, never deformed.
out="$("$gw" sim --plan-only --object block --hand three_finger --frames 200)" || fail "plan-only block/three_finger"
echo "$out" | grep -q 'planned (nothing written): block grasp .*three_finger hand, 200 frames; motion from 30, contact [0-9][0-9]*, deformed (>= 3 mm) from -1$' ||
  fail "plan-only summary: $out"

expect_fail() {  # expect_fail PATTERN ARGS...: graspwatch sim fails and says PATTERN
  local pattern="$1"; shift
  if msg="$("$gw" sim --plan-only "$@" 2>&1)"; then fail "accepted: $*"; fi
  echo "$msg" | grep -q "$pattern" || fail "graspwatch sim $*: expected '$pattern', got: $msg"
}
expect_fail "unknown hand 'four_finger'" --hand four_finger
expect_fail "unknown object 'cup'" --object cup
expect_fail "not in range" --focal 700
expect_fail "not in range" --size-scale 2
expect_fail "leaves the image" --object insole --size-scale 1.3 --camera-distance 0.5 --camera-elevation 70 \
  --camera-azimuth 90 --focal 600 --principal-offset -20 -20
# The Shadow hand's back between the camera and the block at contact: 16 % of it seen.
expect_fail "the hand hides the object from the camera at first contact" --object block --hand shadow --frames 200
echo "sim_cli_test: ok"
