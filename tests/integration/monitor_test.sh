#!/bin/bash
# graspwatch monitor end to end on tests/integration/monitor/bus.log: a candump log of frames the
# protocol codecs encoded (drivers/can/monitor_fixture_test.cpp keeps it in sync) whose first 12
# lines are clean, followed by a counter jump, a CRC error, a malformed line and a bus error
# frame. Checks the per-frame lines, the summary and the exit codes (0 clean, 1 errors, 2 usage/IO).
# Usage: monitor_test.sh <graspwatch> <work dir>
set -u
GW="$1"
WORK="$2"
HERE="$(cd "$(dirname "$0")" && pwd)"
LOG="$HERE/monitor/bus.log"
mkdir -p "$WORK"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
expect_line() {  # file, exact line
  grep -qxF -- "$2" "$1" || fail "missing line in $(basename "$1"): $2"
}
run() {  # expected rc, output file, args...
  local want="$1" out="$2"
  shift 2
  "$GW" monitor "$@" > "$out" 2> "$out.err"
  local rc=$?
  [ "$rc" = "$want" ] || fail "graspwatch monitor $* -> exit $rc, expected $want ($(head -c 300 "$out.err"))"
}

# 1. The whole log: every kind decoded, every fault reported, exit 1.
run 1 "$WORK/all.txt" "$LOG" --joints 3
A="$WORK/all.txt"
expect_line "$A" "t=1700000000.000000 0x041 GW_STATUS state=supervising fps=30.00 errors=none uptime=12s ctr=0 crc ok"
expect_line "$A" "t=1700000000.003000 0x400 GW_MEASUREMENT fsm=undeformed d=0.100 H=120.00 O=80.00 I=10.00 cm3 ctr=0 crc ok"
expect_line "$A" "t=1700000000.006000 0x080 ALLEGRO_FINGER_POSE_INDEX hand=0 joints 0-3 deg=0.00,5.73,11.46,17.19"
expect_line "$A" "t=1700000000.015000 0x08C ALLEGRO_FINGER_POSE_THUMB hand=0 joints 12-15 deg=68.75,74.49,80.21,85.94 (hand complete)"
expect_line "$A" "t=1700000000.021000 0x040 GW_EVENT kind=deformed level=0.5000 I/O=0.2500 frame=42 ctr=0 crc ok"
expect_line "$A" "t=1700000000.027000 0x04D GW_ARM_POSE_ORIENTATION ctr=5 q=(1.0000, 0.0000, 0.0000, 0.0000) (pose complete)"
expect_line "$A" "t=1700000000.030000 0x048 GW_JOINTS sample=7 frame=0/0 joints=0.1000,-0.2000,0.3000 (sample of 3 joints complete)"
expect_line "$A" "t=1700000000.033000 0x700 other len=2 data=0102"
expect_line "$A" "t=1700000000.036000 0x400 GW_MEASUREMENT LOSS 1 frame before this one (counter jump)"
expect_line "$A" "t=1700000000.039000 0x400 GW_MEASUREMENT ERROR crc: E2E data id 0x4703: CRC 0x34, expected 0xCB data=34541F780014A000"
expect_line "$A" "ERROR malformed: bus.log line 15: id: expected 3 (standard) or 8 (extended) hex digits, got '12G'"
expect_line "$A" "t=1700000000.045000 ERROR bus: controller rx-passive (error frame class=0x4 data=0010000000000000)"
expect_line "$A" "t=1700000000.048000 0x041 GW_STATUS state=supervising fps=30.00 errors=none uptime=12s ctr=1 crc ok"
expect_line "$A" "summary: $LOG: frames=16 malformed=1 crc_errors=1 invalid=0 wrong_length=0 sequence_errors=0 losses=1 lost=1 bus_errors=1 rx_dropped=0 other=1"
expect_line "$A" "  0x400 GW_MEASUREMENT                   frames=4 errors=2"
expect_line "$A" "  0x080 ALLEGRO_FINGER_POSE_INDEX        frames=1 errors=0"
expect_line "$A" "  bus: error_frames=1 bus_off=0 error_passive=1 error_warning=0 restarted=0 rx_overflow=0"
expect_line "$A" "result: errors found"
[ "$(grep -c '^t=' "$A")" = 17 ] || fail "expected 17 timestamped lines (16 frames + 1 loss), got $(grep -c '^t=' "$A")"

# 2. --quiet: the summary only (summary line, 11 ids, bus, samples, result).
run 1 "$WORK/quiet.txt" "$LOG" --joints 3 --quiet
[ "$(wc -l < "$WORK/quiet.txt")" = 15 ] || fail "--quiet printed $(wc -l < "$WORK/quiet.txt") lines, expected 15"
grep -q '^t=' "$WORK/quiet.txt" && fail "--quiet printed frame lines"

# 3. The clean head of the log: exit 0.
head -n 12 "$LOG" > "$WORK/clean.log"
run 0 "$WORK/clean.txt" "$WORK/clean.log" --joints 3
expect_line "$WORK/clean.txt" "result: clean"

# 4. Without --joints the GW_JOINTS frame is unexpected: an error.
run 1 "$WORK/nojoints.txt" "$WORK/clean.log"
grep -q '0x048 GW_JOINTS ERROR invalid: GW_JOINTS frame received but no generic joints configured' "$WORK/nojoints.txt" ||
  fail "GW_JOINTS without --joints not reported"

# 5. --hand-id 1: hand 0's FINGER_POSE frames are not decoded (but are no error).
run 1 "$WORK/hand1.txt" "$WORK/clean.log" --hand-id 1
expect_line "$WORK/hand1.txt" "t=1700000000.006000 0x080 allegro (not decoded) len=8 data=00006704CD08340D"

# 6. Usage and I/O errors: exit 2 with a message.
run 2 "$WORK/u1.txt"
grep -q 'give either --can IFACE or a candump LOG' "$WORK/u1.txt.err" || fail "no usage message"
run 2 "$WORK/u2.txt" "$LOG" --can can0
run 2 "$WORK/u3.txt" "$LOG" --hand-id 4
run 2 "$WORK/u4.txt" "$WORK/missing.log"
grep -q "cannot read .*: No such file or directory (errno 2)" "$WORK/u4.txt.err" || fail "no message for a missing log"
run 2 "$WORK/u5.txt" --can gwcan9
grep -q '^graspwatch monitor: socketcan gwcan9: .*(errno [0-9]*)$' "$WORK/u5.txt.err" || fail "no message for a missing interface"

if [ "$fails" -ne 0 ]; then
  echo "monitor_test: $fails failure(s)"
  exit 1
fi
echo "monitor_test: ok"
