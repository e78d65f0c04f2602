#!/usr/bin/env bash
# graspwatch run --sensor: frames through OpenNI2 (an .oni recorded from the graspwatch driver
# plugin) into the run loop on the real clock; no hand on the bus -> every frame stale, the
# heartbeat says so, no events; a missing file is a clear error; SIGTERM ends a device run
# cleanly with its summary.
# Usage: run_sensor_test.sh GRASPWATCH WORKDIR
set -uo pipefail
gw="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work"
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }
"$gw" sim -q --out "$work/sess" --frames 40 || { echo "FAIL: sim"; exit 1; }
"$gw" record --source "graspwatch://$work/sess" --out "$work/x.oni" --frames 20 > "$work/record.txt" 2>&1
check "record ~20 frames to .oni (real time: one may be missed)" 'grep -qE "record: (1[5-9]|20) frames" "$work/record.txt"'
timeout 60 "$gw" run --sensor "$work/x.oni" > "$work/run.txt" 2>&1; rc=$?
check "run --sensor FILE.oni ends at the file's end, status 0 ($rc)" '[ $rc -eq 0 ]'
check "real clock, the .oni as the source" 'grep -q "x.oni source, stale after 50 ms, real clock" "$work/run.txt"'
check "frames seen, all stale, no events" 'grep -qE "run: [1-9][0-9]* frames, 0 processed, [1-9][0-9]* stale .* 0 events" "$work/run.txt"'
check "heartbeat flags joints-stale" 'grep -q "status errors seen: .*joints-stale" "$work/run.txt"'
timeout 30 "$gw" run --sensor "$work/missing.oni" > "$work/missing.txt" 2>&1; rc=$?
check "a missing .oni: status $rc, the file named" '[ $rc -ne 0 ] && grep -q "missing.oni" "$work/missing.txt"'
"$gw" run --sensor "graspwatch://$work/sess" > "$work/term.txt" 2>&1 &
pid=$!
sleep 3; kill -TERM $pid; wait $pid; rc=$?
check "SIGTERM: status $rc, summary printed" '[ $rc -eq 0 ] && grep -q "status out" "$work/term.txt"'
[ $fail -eq 0 ] && echo "run_sensor_test: ok"
exit $fail
