#!/usr/bin/env bash
# graspwatch calibrate end to end (issue #19): a simulated session with the marker board drawn
# on the hand base (graspwatch sim --board); calibrate must recover the simulator's truth (the
# session's own rig.yaml camera_T_base) within the issue's tolerance, from the session and from
# the same session served as an OpenNI2 device; --write replaces only camera_T_base (comments,
# other keys, every other byte kept) and keeps the previous file as .bak; every refused input
# exits non-zero with a message naming it and writes nothing.
# Usage: calibrate_cli_test.sh GRASPWATCH WORK_DIR SOURCE_DIR
set -euo pipefail
gw="$1"; work="$2"; src="$3"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
board="$src/board/boards/sim_hand_back_4tags.yaml"

"$gw" sim --quiet --out "$work/s" --frames 40 --board "$board"
cmp -s "$board" "$work/s/board.yaml" || fail "the session should hold the board file verbatim"
"$gw" sim --quiet --out "$work/plain" --frames 40
[ ! -e "$work/plain/board.yaml" ] || fail "a session without --board has no board.yaml"
rc=0; "$gw" sim --quiet --out "$work/nosim" --frames 40 --board "$work/none.yaml" 2> "$work/sim.err" || rc=$?
[ "$rc" = 2 ] && grep -q "none.yaml does not exist" "$work/sim.err" && [ ! -e "$work/nosim" ] ||
  fail "sim --board with a missing file: exit $rc, $(cat "$work/sim.err"), nothing written"

# check_pose OUTPUT TRUTH_RIG MAX_MM MAX_DEG: the printed camera_T_base against the truth.
check_pose() {
  /usr/bin/python3 - "$1" "$2" "$3" "$4" <<'PY'
import math, re, sys
def matrix(text):
    m = re.search(r"camera_T_base: \[([^\]]*)\]", text, re.S)
    v = [float(x) for x in m.group(1).replace("\n", " ").split(",")]
    assert len(v) == 16, v
    return [v[0:3], v[4:7], v[8:11]], [v[3], v[7], v[11]]
(r, t), (rt, tt) = matrix(open(sys.argv[1]).read()), matrix(open(sys.argv[2]).read())
mm = 1000 * math.dist(t, tt)
# angle of R Rt^T: trace = sum_ij R_ij Rt_ij
tr = sum(r[i][j] * rt[i][j] for i in range(3) for j in range(3))
deg = math.degrees(math.acos(max(-1.0, min(1.0, (tr - 1) / 2))))
print(f"error {mm:.3f} mm, {deg:.4f} deg")
assert mm <= float(sys.argv[3]) and deg <= float(sys.argv[4]), (mm, deg)
PY
}

# 1. From the session (its own board.yaml). The board is ~0.66 m away: the issue's 0.5 m
#    figures (2 mm, 0.3 deg) are the tolerance.
"$gw" calibrate "$work/s" > "$work/out.txt" || fail "calibrate on the simulated session: $(cat "$work/out.txt")"
grep -q '^frames: 30 read, 30 used (30 with the depth plane), 0 rejected' "$work/out.txt" || fail "$(cat "$work/out.txt")"
grep -q '^reprojection: RMS ' "$work/out.txt" || fail "no reprojection line"
grep -q '^std dev per frame: translation x ' "$work/out.txt" || fail "no std dev line"
check_pose "$work/out.txt" "$work/s/rig.yaml" 2.0 0.3 || fail "calibrate from the session is off the truth"
# Every line within 118 characters.
awk 'length > 118 { print; bad = 1 } END { exit bad }' "$work/out.txt" || fail "an output line over 118 characters"

# 2. The same session served as an OpenNI2 device (the --sensor path), the board given.
"$gw" calibrate --sensor "graspwatch://$work/s" --board "$board" --frames 20 > "$work/sensor.txt" ||
  fail "calibrate --sensor: $(cat "$work/sensor.txt")"
check_pose "$work/sensor.txt" "$work/s/rig.yaml" 2.0 0.3 || fail "calibrate --sensor is off the truth"

# 2b. A .gwrec session carries its board too (the board_yaml field).
"$gw" sim --quiet --out "$work/s.gwrec" --frames 40 --board "$board"
"$gw" calibrate "$work/s.gwrec" > "$work/gwrec.txt" || fail "calibrate on a .gwrec: $(cat "$work/gwrec.txt")"
grep -q "^board: .*s.gwrec (its board.yaml)" "$work/gwrec.txt" || fail "the .gwrec's own board: $(head -2 "$work/gwrec.txt")"
check_pose "$work/gwrec.txt" "$work/s/rig.yaml" 2.0 0.3 || fail "calibrate on the .gwrec is off the truth"

# 3. --write: a rig.yaml with comments, another key and a wrong camera_T_base.
cat > "$work/rig.yaml" <<'EOF'
# cell 3, measured by hand in 2026
base_link: palm   # the URDF's root
fingertip_links: [link_15.0_tip, link_3.0_tip, link_7.0_tip, link_11.0_tip]
palm_link: palm
camera_T_base: [1, 0, 0, 0.1,
                0, 1, 0, 0,
                0, 0, 1, 0.7,
                0, 0, 0, 1]  # to be measured
operator: someone
EOF
cp "$work/rig.yaml" "$work/rig.orig"
chmod 640 "$work/rig.yaml"
"$gw" calibrate "$work/s" --write "$work/rig.yaml" > "$work/write.txt" || fail "calibrate --write: $(cat "$work/write.txt")"
cmp -s "$work/rig.orig" "$work/rig.yaml.bak" || fail "rig.yaml.bak should be the previous file"
[ "$(stat -c %a "$work/rig.yaml")" = 640 ] || fail "the file's mode should be kept"
check_pose "$work/rig.yaml" "$work/s/rig.yaml" 2.0 0.3 || fail "the written camera_T_base is off the truth"
/usr/bin/python3 - "$work/rig.orig" "$work/rig.yaml" <<'PY' || fail "--write changed more than camera_T_base's value"
import sys
a, b = open(sys.argv[1]).read(), open(sys.argv[2]).read()
i = a.index("camera_T_base: [") + len("camera_T_base: ")
assert b[:i] == a[:i], "the text before the value changed"
assert b[b.index("]", i) + 1:] == a[a.index("]", i) + 1:], "the text after the value changed"
PY
[ -z "$(find "$work" -maxdepth 1 -name '.*calibrate-*')" ] || fail "a temporary file was left"
awk 'length > 118 { print; bad = 1 } END { exit bad }' "$work/write.txt" || fail "an output line over 118 characters"
# The deployment's graspwatch.yaml (hand.camera_T_base) is edited the same way.
cp "$src/board/graspwatch.yaml" "$work/graspwatch.yaml"
"$gw" calibrate "$work/s" --write "$work/graspwatch.yaml" > /dev/null || fail "calibrate --write graspwatch.yaml"
cmp -s "$src/board/graspwatch.yaml" "$work/graspwatch.yaml.bak" || fail "graspwatch.yaml.bak should be the previous file"
check_pose "$work/graspwatch.yaml" "$work/s/rig.yaml" 2.0 0.3 || fail "graspwatch.yaml's camera_T_base is off the truth"
[ "$(diff "$src/board/graspwatch.yaml" "$work/graspwatch.yaml" | grep -c '^[<>]')" = 5 ] ||
  fail "graspwatch.yaml: only the camera_T_base line should change (1 line -> 4)"

# 4. Refused: exit status, message, and nothing written (rig.yaml and its .bak untouched).
cp "$work/rig.yaml" "$work/rig.now"; cp "$work/rig.yaml.bak" "$work/bak.now"
expect_fail() {  # expect_fail STATUS PATTERN ARGS...
  local want="$1" pattern="$2"; shift 2
  local rc=0
  "$gw" calibrate "$@" --write "$work/rig.yaml" > "$work/fail.out" 2> "$work/fail.err" || rc=$?
  [ "$rc" = "$want" ] || fail "graspwatch calibrate $*: exit $rc, expected $want: $(cat "$work/fail.err")"
  grep -q -- "$pattern" "$work/fail.err" || fail "graspwatch calibrate $*: expected '$pattern', got: $(cat "$work/fail.err")"
  # Status messages hold 118 characters (the command's prefix aside).
  sed 's/^graspwatch calibrate: //' "$work/fail.err" | awk 'length > 118 { print; bad = 1 } END { exit bad }' ||
    fail "a message over 118 characters"
  cmp -s "$work/rig.now" "$work/rig.yaml" || fail "graspwatch calibrate $*: rig.yaml changed"
  cmp -s "$work/bak.now" "$work/rig.yaml.bak" || fail "graspwatch calibrate $*: rig.yaml.bak changed"
  [ -z "$(find "$work" -maxdepth 1 -name '.*calibrate-*')" ] || fail "a temporary file was left"
}
variant() {  # variant NAME SED-SCRIPT: a board file like the simulator's, edited
  sed "$2" "$board" > "$work/$1.yaml"
}
variant family 's/^family: tag36h11/family: tagStandard41h12/'
variant size 's/^tag_size: 0.040/tag_size: 0.050/'
variant ids 's/- id: \([0-3]\)/- id: 1\1/'
variant bad 's/^family: tag36h11/family: tag25h9/'
# Only tag 0 drawn (the other three hidden): a board file with tag 0 alone, for sim.
/usr/bin/python3 - "$board" "$work/one_tag.yaml" <<'PY'
import re, sys
t = open(sys.argv[1]).read()
t = re.sub(r"(  - id: [123]\n    position: \[[^\]]*\]\n)", "", t)
open(sys.argv[2], "w").write(t)
PY
grep -c -- '- id:' "$work/one_tag.yaml" | grep -qx 1 || fail "one_tag.yaml should hold one tag"
"$gw" sim --quiet --out "$work/hidden" --frames 40 --board "$work/one_tag.yaml"

expect_fail 2 "has no board.yaml: --board FILE is required" "$work/plain"
expect_fail 2 "does not exist" "$work/s" --board "$work/none.yaml"
expect_fail 2 "tag25h9" "$work/s" --board "$work/bad.yaml"
expect_fail 1 "frames 0-29: no tag of the board seen" "$work/plain" --board "$board"
expect_fail 1 "frames 0-29: too few of the board's tags" "$work/hidden" --board "$board"
expect_fail 1 "frame 0: 1 of the board's 4 tags (0), need 2" "$work/hidden" --board "$board"
expect_fail 1 "frame 0 shows 4 tag36h11 tags (0, 1, 2, 3), the board file says tagStandard41h12: wrong family?" \
  "$work/s" --board "$work/family.yaml"
expect_fail 1 "frames 0-29: image and depth disagree on the distance (tag_size?)" "$work/s" --board "$work/size.yaml"
expect_fail 1 "tag_size 0.0500 m" "$work/s" --board "$work/size.yaml"
expect_fail 1 "tags seen (0, 1, 2, 3) are none of the board's: wrong board file?" "$work/s" --board "$work/ids.yaml"
expect_fail 2 "give a SESSION or --sensor URI" "$work/s" --sensor "graspwatch://$work/s"
"$gw" sim --quiet --out "$work/norgb" --frames 40 --no-rgb --board "$board"
expect_fail 2 "norgb has no colour images" "$work/norgb"
# A rig.yaml that cannot be edited safely: refused before any frame is read.
printf 'base_link: palm\nfingertip_links: [a]\npalm_link: palm\ncamera_T_base: [1,0,0,0, 0,1,0,0, # x\n 0,0,1,0, 0,0,0,1]\n' \
  > "$work/comment.yaml"
cp "$work/comment.yaml" "$work/comment.orig"
rc=0; "$gw" calibrate "$work/s" --write "$work/comment.yaml" 2> "$work/fail.err" > /dev/null || rc=$?
[ "$rc" = 2 ] || fail "a rig.yaml with a comment inside camera_T_base: exit $rc"
grep -q "comment.yaml line 4: camera_T_base's \[ ... \] holds a comment" "$work/fail.err" || fail "$(cat "$work/fail.err")"
cmp -s "$work/comment.yaml" "$work/comment.orig" && [ ! -e "$work/comment.yaml.bak" ] || fail "comment.yaml was written"
echo "calibrate_cli_test: ok"
