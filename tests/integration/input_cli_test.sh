#!/usr/bin/env bash
# Inputs the program is told to read, refused through the CLI with a message naming them and the
# documented exit code (src/cli/commands.h: 2 for a usage error or an input that cannot be used),
# at once: a device (/dev/zero would be read forever), a FIFO (opening it would wait for a
# writer), a directory, an empty path, a file over the size limit, a key given twice; and the
# parser's own errors exit 2 too. Usage: input_cli_test.sh GRASPWATCH WORK_DIR
set -euo pipefail
gw="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

# Under qemu-user (the cross builds) a run of the simulator takes seconds: a hang is what the
# timeout catches, not slowness.
limit=60
expect() {  # expect CODE PATTERN ARGS...: graspwatch ARGS exits CODE within $limit s and says PATTERN
  local code="$1" pattern="$2"; shift 2
  local rc=0 msg
  msg="$(timeout "$limit" "$gw" "$@" 2>&1)" || rc=$?
  [[ $rc == 124 ]] && fail "graspwatch $*: still running after $limit s"
  [[ $rc == "$code" ]] || fail "graspwatch $*: exit $rc, expected $code ($msg)"
  grep -q -- "$pattern" <<<"$msg" || fail "graspwatch $*: expected '$pattern', got: $msg"
}

expect 2 "config file /dev/zero is a character device" config --file /dev/zero
expect 2 "config file /dev/urandom is a character device" replay -c /dev/urandom "$work"
mkfifo "$work/fifo.yaml"
expect 2 "is a FIFO" config --file "$work/fifo.yaml"
expect 2 "config file $work is a directory" config --file "$work"
mkfifo "$work/fifo.gwrec"
expect 2 "cannot open .*fifo.gwrec: it is a FIFO, not a file" replay -q "$work/fifo.gwrec"
expect 2 "/dev/zero is not a session folder" replay -q /dev/zero
expect 2 "an empty path" config --file ""
expect 2 "an empty path" replay --config "" "$work"
expect 2 "does not exist" config --file "$work/missing.yaml"
head -c $((1024 * 1024 + 1)) /dev/zero | tr '\0' '#' > "$work/big.yaml"
expect 2 "1048577 bytes, more than the 1048576-byte limit" config --file "$work/big.yaml"
printf 'camera:\n  fx: 500\n  fx: 600\n' > "$work/twice.yaml"
expect 2 "$work/twice.yaml line 3: camera.fx: given twice (first at line 2)" config --file "$work/twice.yaml"
printf 'camera:\n  fz: 1\n' > "$work/unknown.yaml"
expect 2 "$work/unknown.yaml line 2: camera.fz: unknown key" config --file "$work/unknown.yaml"
printf 'camera:\n  fx: 500\ncontact:\n  indent_depth: 0.2\n' > "$work/range.yaml"
expect 2 "$work/range.yaml line 4: contact.indent_depth must be in" config --file "$work/range.yaml"
# A candump log must be a file or a FIFO; a stream without newlines through a FIFO is read in
# bounded steps, so SIGTERM ends monitor and run with their summary at once.
expect 2 "/dev/zero is a character device, not a candump log" monitor /dev/zero
expect 2 "/dev/zero is a character device, not a candump log" run --can-log /dev/zero --frames 5
stop_within() {  # stop_within NAME ARGS...: graspwatch ARGS reading a FIFO of zeros stops on SIGTERM
  local name="$1"; shift
  local fifo="$work/$name.fifo"
  mkfifo "$fifo"
  cat /dev/zero > "$fifo" 2>/dev/null &
  local feeder=$!
  "$gw" "$@" "$fifo" > "$work/$name.out" 2>&1 &
  local pid=$!
  # Started (its first line written: the signal handlers are in place), then a moment of reading.
  local started=0
  for _ in $(seq 300); do [[ -s "$work/$name.out" ]] && { started=1; break; }; sleep 0.1; done
  ((started)) || fail "$name: nothing written in 30 s (a live input's lines are written at once)"
  sleep 0.5
  kill -0 "$pid" 2>/dev/null || fail "$name: ended before the signal: $(cat "$work/$name.out")"
  local t0 t1
  t0=$(date +%s%N)
  kill -TERM "$pid"
  local rc=0
  wait "$pid" || rc=$?
  t1=$(date +%s%N)
  kill "$feeder" 2>/dev/null || true
  wait "$feeder" 2>/dev/null || true
  local ms=$(( (t1 - t0) / 1000000 ))
  echo "$name: stopped ${ms} ms after SIGTERM (exit $rc)"
  # The signal is seen between two frames: the bound is one frame's work (run renders it with
  # the simulator, 34 ms on the host) and the exit. 100 ms is the goal; a loaded 2-core CI
  # machine gets 500; a qemu-user emulated target (the wrapper build/<preset>/emulated/, ~20x
  # slower) and an ASan/UBSan build (GW_TEST_SANITIZED, ~10x: 250-600 ms measured on 2 busy
  # cores) get 3000. A reader stuck in the endless line would never stop: the timeout's case.
  local bound=500
  [[ "$gw" == */emulated/* || -n "${GW_TEST_SANITIZED:-}" ]] && bound=3000
  (( ms <= bound )) || fail "$name: ${ms} ms after SIGTERM (at most $bound)"
}
stop_within monitor monitor
grep -q "longer than 512 characters" "$work/monitor.out" || fail "monitor: no message for the overlong line"
grep -q "^result: errors found" "$work/monitor.out" || fail "monitor: no summary after SIGTERM"
stop_within run run --frames 400 --can-log
grep -q "rx dropped 1" "$work/run.out" || fail "run: the overlong line is not counted: $(tail -3 "$work/run.out")"
# A joint sample no hand can have (1e6 rad; joint_1.0's limit is 1.61) is not turned into a pose
# or events: the frame is not processed, and replay and evaluate say so and exit 1.
"$gw" sim --quiet --out "$work/session" --object sponge --frames 32 --no-rgb
awk -F, 'BEGIN { OFS = "," } NR == 6 { $3 = "1e6" } { print }' "$work/session/joints.csv" > "$work/joints.csv"
mv "$work/joints.csv" "$work/session/joints.csv"
expect 1 "1 frames not processed, their joints beyond the hand's limits (first: frame 4: pipeline: joint 1 (joint_1.0) = 1e+06, beyond its limits" \
  replay -q --csv "$work/refused.csv" "$work/session"
[[ $(wc -l < "$work/refused.csv") == 32 ]] || fail "replay --csv: expected the header and 31 processed frames"
expect 1 "1 frames not processed" evaluate "$work/session"
# Another hand's session: a joints column that is no joint of the URDF, a rig whose base is not
# the URDF's root link.
cp -r "$work/session" "$work/extra"
sed -i '1s/$/,joint_99.0/; 2,$s/$/,0/' "$work/extra/joints.csv"
expect 2 "the joints have 'joint_99.0', not an actuated joint of the hand URDF" replay -q "$work/extra"
cp -r "$work/session" "$work/base"
sed -i 's/^base_link: .*/base_link: forearm/' "$work/base/rig.yaml"
expect 2 "rig.yaml base_link 'forearm' is not the hand URDF's root link" replay -q "$work/base"
printf 'base_link: palm\nbase_link: palm\n' >> "$work/base/rig.yaml"
expect 2 "rig.yaml line .*: 'base_link' given twice (first at line 1)" replay -q "$work/base"
# Nothing to check is not a clean bus: an empty log, or a stream none of whose frames is ours
# (hand 0's FINGER_POSE frames watched as hand 1).
: > "$work/empty.log"
expect 1 "result: no frames" monitor "$work/empty.log"
grep -E ' 08[0-9A-F]#' "$(dirname "$0")/monitor/bus.log" > "$work/hand0.log"
expect 1 "result: no frame decoded" monitor --hand-id 1 "$work/hand0.log"
"$gw" monitor "$work/hand0.log" > /dev/null || fail "hand 0's frames as hand 0 should be clean"
printf 'garbage\nmore garbage\n' > "$work/garbage.log"
expect 1 "garbage.log: 2 lines are no candump frames (rx dropped): not replayed whole" run --frames 20 --can-log "$work/garbage.log"
# A collision mesh the hand filter cannot use is said, not skipped silently.
cp -r "$work/extra" "$work/mesh"
cp "$work/session/joints.csv" "$work/mesh/joints.csv"
sed -i '0,/<collision>/s//<collision><geometry><mesh filename="x.stl"\/><\/geometry><\/collision><collision>/' "$work/mesh/hand.urdf"
"$gw" replay -q "$work/mesh" 2> "$work/mesh.err" || true
grep -q "warning: .*hand.urdf: 1 <collision> <mesh> elements skipped" "$work/mesh.err" || fail "no warning for a mesh: $(cat "$work/mesh.err")"
# Nothing overwritten unasked, nothing half-written that looks complete.
"$gw" sim --quiet --out "$work/r.gwrec" --object sponge --frames 32 --no-rgb
size=$(stat -c %s "$work/r.gwrec")
expect 2 "r.gwrec exists (a recording is not overwritten unless asked to)" sim --quiet --out "$work/r.gwrec" --object brick --frames 32 --no-rgb
[[ $(stat -c %s "$work/r.gwrec") == "$size" ]] || fail "sim -o: the existing recording changed"
"$gw" sim --quiet --force --out "$work/r.gwrec" --object brick --frames 32 --no-rgb || fail "sim --force"
expect 2 "r.gwrec exists" convert -q "$work/session" "$work/r.gwrec"
"$gw" convert -q --force "$work/session" "$work/r.gwrec" || fail "convert --force"
expect 2 "is not empty (a session is never overwritten)" convert -q "$work/r.gwrec" "$work/session"
# A convert that fails leaves no folder behind (the folder form is written in a hidden staging
# folder and renamed when complete).
mkfifo "$work/not_a_session.gwrec"
expect 2 "FIFO" convert -q "$work/not_a_session.gwrec" "$work/out_folder"
[[ ! -e "$work/out_folder" ]] || fail "a failed convert left $work/out_folder"
# The outputs of replay and report are never one of their inputs.
expect 2 "is a file of the session this command reads: not overwritten" replay -q --csv "$work/session/joints.csv" "$work/session"
expect 2 "is an input this command reads" replay -q --events "$work/r.gwrec" "$work/r.gwrec"
expect 2 "--csv and --events name the same file" replay -q --csv "$work/x.csv" --events "$work/x.csv" "$work/r.gwrec"
echo old > "$work/rep.csv"
expect 2 "rep.csv exists (the report's data; --force replaces it)" report -o "$work/rep.png" "$work/r.gwrec"
[[ $(cat "$work/rep.csv") == old ]] || fail "report replaced rep.csv unasked"
# Killed while writing (host/output_file_test.cpp tests the mechanism): a session folder does
# not appear until it is complete.
"$gw" sim --quiet --out "$work/killed" --object sponge --frames 200 &
pid=$!
for _ in $(seq 50); do compgen -G "$work/.killed.partial-*/depth/*.png" > /dev/null && break; sleep 0.1; done
kill -KILL "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
[[ ! -e "$work/killed" ]] || fail "a killed sim left $work/killed looking like a session"
compgen -G "$work/.killed.partial-*" > /dev/null || fail "the killed sim's staging folder should be left under its partial name"
# The parser's errors: CLI11's own exit codes (104..109) are not passed on.
expect 2 "The following argument was not expected: --nope" replay --nope x
expect 2 "not in range" sim --plan-only --focal 900
expect 2 "A subcommand is required" 
# Help and version are not errors.
"$gw" --help > /dev/null || fail "--help exits non-zero"
"$gw" --version > /dev/null || fail "--version exits non-zero"
echo "input_cli_test: ok"
