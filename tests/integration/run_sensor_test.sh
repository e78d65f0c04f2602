#!/usr/bin/env bash
# graspwatch run --sensor: frames through OpenNI2 (an .oni recorded from the graspwatch driver
# plugin) into the run loop on the real clock; no hand on the bus -> every frame stale, the
# heartbeat says so, no events; a missing file is a clear error; SIGTERM ends a device run
# cleanly with its summary. The frame watchdog (issue #6): a plugin device whose session has
# played out stops delivering -> sensor-stalled in the heartbeat, stall and recovery attempts
# (stop, reset: a no-op, no USB device; start) counted in the summary; sensor.stall_ms from
# --config is the threshold; an out-of-range value is refused naming the key.
# Usage: run_sensor_test.sh GRASPWATCH WORKDIR
set -uo pipefail
gw="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work"
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }
# SIGTERM to a background run after SECONDS, then its exit status in rc; one that has not
# exited 20 s later is a failure of its own (killed, rc 124), not a hang of the whole test.
stop_after() {
  local seconds="$1" pid="$2" waited=0
  sleep "$seconds"; kill -TERM "$pid" 2>/dev/null
  while kill -0 "$pid" 2>/dev/null && [ $waited -lt 200 ]; do sleep 0.1; waited=$((waited + 1)); done
  if kill -0 "$pid" 2>/dev/null; then
    echo "FAIL: pid $pid still running 20 s after SIGTERM"; fail=1; kill -KILL "$pid"; wait "$pid"; rc=124; return
  fi
  wait "$pid"; rc=$?
}
"$gw" sim -q --out "$work/sess" --frames 40 || { echo "FAIL: sim"; exit 1; }
timeout 60 "$gw" record --source "graspwatch://$work/sess" --out "$work/x.oni" --frames 20 > "$work/record.txt" 2>&1
check "record ~20 frames to .oni (real time: one may be missed)" 'grep -qE "record: (1[5-9]|20) frames" "$work/record.txt"'
timeout 60 "$gw" run --sensor "$work/x.oni" > "$work/run.txt" 2>&1; rc=$?
check "run --sensor FILE.oni ends at the file's end, status 0 ($rc)" '[ $rc -eq 0 ]'
check "real clock, the .oni as the source" 'grep -q "x.oni source, stale after 50 ms, real clock" "$work/run.txt"'
check "frames seen, all stale, no events" 'grep -qE "run: [1-9][0-9]* frames, 0 processed, [1-9][0-9]* stale .* 0 events" "$work/run.txt"'
check "heartbeat flags joints-stale" 'grep -q "status errors seen: .*joints-stale" "$work/run.txt"'
check "a file played at its rate never stalls; the watchdog is attached, no attempt" \
  'grep -qE "sensor: 0 stalls \(no frame for 200 ms\); watchdog: 0 attempts" "$work/run.txt"'
timeout 30 "$gw" run --sensor "$work/missing.oni" > "$work/missing.txt" 2>&1; rc=$?
check "a missing .oni: status $rc, the file named" '[ $rc -ne 0 ] && grep -q "missing.oni" "$work/missing.txt"'
"$gw" run --sensor "graspwatch://$work/sess" > "$work/term.txt" 2>&1 &
pid=$!
stop_after 5 $pid
check "SIGTERM: status $rc, summary printed" '[ $rc -eq 0 ] && grep -q "status out" "$work/term.txt"'
# 40 frames (1.3 s) played once, then nothing: stalled from ~1.5 s, attempts at 1.5, 1.75, 2.25,
# 3.25 s (doubling back-off) after the start.
check "played out: heartbeat flags sensor-stalled" 'grep -q "status errors seen: sensor-stalled" "$work/term.txt"'
check "played out: 1 stall, recovery attempts (stop, reset, start) counted, none failed" \
  'grep -qE "sensor: 1 stalls \(no frame for 200 ms\); watchdog: ([1-9][0-9]*) attempts, \1 stream stops \(0 failed\), \1 resets \(0 failed\), \1 stream starts \(0 failed\), 0 recoveries" "$work/term.txt"'
check "the plugin has no USB device: the reset is a no-op" 'grep -q "reset: no-op (no USB device" "$work/term.txt"'
printf 'sensor:\n  stall_ms: 1000\n' > "$work/stall.yaml"
"$gw" run --sensor "graspwatch://$work/sess" --config "$work/stall.yaml" > "$work/stall.txt" 2>&1 &
pid=$!
stop_after 4 $pid
check "sensor.stall_ms 1000 from --config: the threshold, one stall, attempts ($rc)" \
  '[ $rc -eq 0 ] && grep -q "sensor stalled after 1000 ms" "$work/stall.txt" && grep -qE "sensor: 1 stalls \(no frame for 1000 ms\); watchdog: [1-9][0-9]* attempts" "$work/stall.txt"'
printf 'sensor:\n  stall_ms: 5\n' > "$work/bad.yaml"
timeout 30 "$gw" run --sensor "$work/x.oni" --config "$work/bad.yaml" > "$work/bad.txt" 2>&1; rc=$?
check "sensor.stall_ms 5: refused ($rc), the key and its range named" \
  '[ $rc -ne 0 ] && grep -q "sensor.stall_ms must be in \[20, 10000\] ms" "$work/bad.txt"'
[ $fail -eq 0 ] && echo "run_sensor_test: ok"
exit $fail
