#!/usr/bin/env bash
# The soak (issue #18): the run loop and the pipeline on a simulated clock for FRAMES depth
# frames (default 30 000, the CI test's; 2600000 is 24 h at 30 Hz), three simulated sessions
# cycled with stalls, stale and refused joints, CAN error frames and a full bus injected
# (tests/soak/soak_test.cpp). Prints a progress line every 50 000 frames and the figures at the
# end; exit status 0 when every check holds. Builds the host preset's soak_test if missing.
#   bash scripts/soak.sh [FRAMES]          e.g. nice -n 19 bash scripts/soak.sh 2600000
set -euo pipefail
cd "$(dirname "$0")/.."
frames="${1:-30000}"
[[ "$frames" =~ ^[0-9]+$ && "$frames" -gt 0 ]] || { echo "usage: soak.sh [FRAMES]" >&2; exit 2; }
bin="${GW_SOAK_BIN:-build/host/bin/soak_test}"  # GW_SOAK_BIN: another copy of the binary
if [ ! -x "$bin" ]; then
  source scripts/build-env.sh
  cmake --preset host "${gw_cmake_args[@]}" >/dev/null
  cmake --build --preset host -j2 --target soak_test
fi
start=$(date +%s)
echo "soak.sh: $frames frames, started $(date -u +%FT%TZ)"
status=0
GW_SOAK_FRAMES="$frames" "$bin" || status=$?
echo "soak.sh: wall $(( $(date +%s) - start )) s, exit $status"
exit "$status"
