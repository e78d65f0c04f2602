#!/usr/bin/env bash
# graspwatch service without a module: the field list, and every usage or bus error is a clear
# message with exit status 2 (this kernel has no SocketCAN: the open fails and says why). The
# exchange with a module is service_client_test (in process) and the emulated board (live).
# Usage: service_cli_test.sh GRASPWATCH
set -uo pipefail
gw="$1"
fail=0
expect() {  # expect STATUS|nz PATTERN -- ARGS...   (nz: any failure, CLI11's own parse errors)
  local want="$1" pattern="$2"; shift 3
  local out rc
  out=$("$gw" service "$@" 2>&1); rc=$?
  if { [ "$want" = nz ] && [ "$rc" -eq 0 ]; } || { [ "$want" != nz ] && [ "$rc" -ne "$want" ]; } || ! grep -qE -- "$pattern" <<<"$out"; then
    echo "FAIL: graspwatch service $* -> status $rc (want $want), output: $out"; fail=1
  else
    echo "ok: graspwatch service $* -> $rc"
  fi
}
# Every writable field, by its YAML key, once, with its kind.
fields=$("$gw" service fields) || { echo "FAIL: fields"; exit 1; }
n=$(wc -l <<<"$fields")
[ "$n" -ge 60 ] || { echo "FAIL: only $n fields"; fail=1; }
[ "$(awk '{print $1}' <<<"$fields" | sort | uniq -d | wc -l)" -eq 0 ] || { echo "FAIL: duplicate keys"; fail=1; }
grep -qE '^curvature\.radius +real +\(field 60\)$' <<<"$fields" || { echo "FAIL: curvature.radius row"; fail=1; }
grep -qE '^fsm\.hold_frames +integer' <<<"$fields" || { echo "FAIL: fsm.hold_frames row"; fail=1; }
expect 2 "--can IFACE is required" -- get-config
expect 2 "unknown action 'frob'" -- --can can0 frob
expect 2 "expected on or off" -- --can can0 maintenance maybe
expect 2 "'abc' is not a finite number" -- --can can0 set curvature.radius=abc
expect 2 "'x' is not an integer" -- --can can0 set fsm.hold_frames=x
expect 2 "unknown field 'nosuch'" -- --can can0 set nosuch=1
expect 2 "expected KEY=VALUE" -- --can can0 set curvature.radius
expect 2 "1\.\.16 KEY=VALUE pairs, got 0" -- --can can0 set
expect 2 "socketcan can0|no such device|Address family" -- --can can0 get-config
expect nz "--request-id: Value 0x800 not in range 0 to 2047" -- --can can0 --request-id 0x800 get-config
[ "$fail" -eq 0 ] && echo "service_cli_test: ok"
exit "$fail"
