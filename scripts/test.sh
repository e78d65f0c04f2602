#!/usr/bin/env bash
# Builds and runs every test:
#   1. host preset (release + debug info): every doctest suite, the fuzz targets' corpus +
#      seeded-mutation replays, the session CLI test, and the evaluation suite (16 simulated
#      sessions scored like the paper's Table 1; the table is printed at the end);
#   2. asan preset (ASan + UBSan): the same but the slow tests (simulator-heavy);
#   3. firmware: firmware_link cross-built for Cortex-M4F (scripts/firmware.sh), sizes printed;
#      board: graspwatch cross-built for arm64 (the `board` preset) on an emulated board
#      (qemu-system-aarch64, Debian's arm64 kernel, real SocketCAN: scripts/board.sh), and its
#      instructions-per-frame figure (scripts/board.sh --icount), and the .deb packages of both
#      (scripts/package.sh; GW_BOARD=0 skips these);
#   4. cross: the doctest suites built for aarch64 (all but `slow`) and armhf (the core, protocol/,
#      drivers/ and the fuzz replays: the 32-bit check) and run under qemu-user, and
#      firmware_link's golden test on an emulated Cortex-M4 (scripts/cross.sh; GW_CROSS=0 skips);
#   5. fuzz: clang + libFuzzer, every decoder's fuzz target for GW_FUZZ_SECONDS (default 10) s.
# Usage: scripts/test.sh                         (everything)
#        GW_PRESETS="host" GW_FUZZ_SECONDS=0 scripts/test.sh   (a subset)
set -euo pipefail
cd "$(dirname "$0")/.."
# Wall time per stage, printed at the end (CI's limit is 90 minutes; the goal is <= 45 cold).
stage_names=(); stage_secs=(); stage_now=""; stage_start=$SECONDS; run_start=$SECONDS
stage() {
  [ -z "$stage_now" ] || { stage_names+=("$stage_now"); stage_secs+=($((SECONDS - stage_start))); }
  stage_now="$1"; stage_start=$SECONDS
}
stage "deps"
bash scripts/deps.sh
source scripts/build-env.sh  # compiler cache (ccache)
[ -z "${CCACHE_DIR:-}" ] || ccache --zero-stats >/dev/null
jobs=$(nproc)
total_pass=0; total_fail=0
for preset in ${GW_PRESETS:-host asan}; do
  stage "preset $preset (build + ctest)"
  echo "=== preset $preset ==="
  cmake --preset "$preset" "${gw_cmake_args[@]}" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  log=$(mktemp)
  if ctest --preset "$preset" 2>&1 | tee "$log"; then :; fi
  p=$(grep -oE '[0-9]+ tests failed out of [0-9]+' "$log" | awk '{print $6-$1}' || true)
  f=$(grep -oE '[0-9]+ tests failed out of [0-9]+' "$log" | awk '{print $1}' || true)
  total_pass=$((total_pass + ${p:-0})); total_fail=$((total_fail + ${f:-1}))
  rm -f "$log"
done
if [[ " ${GW_PRESETS:-host asan} " == *" host "* ]]; then
  stage "firmware"
  echo "=== firmware (firmware_link for Cortex-M4F, arm-none-eabi) ==="
  if bash scripts/firmware.sh; then total_pass=$((total_pass + 1)); else total_fail=$((total_fail + 1)); fi
  if [ "${GW_BOARD:-1}" != 0 ]; then
    stage "board"
    echo "=== board (graspwatch for arm64 on an emulated board with real SocketCAN: scripts/board.sh) ==="
    if GW_HOST_GRASPWATCH=build/host/bin/graspwatch bash scripts/board.sh; then
      total_pass=$((total_pass + 1)); else total_fail=$((total_fail + 1)); fi
    stage "packages"
    echo "=== packages (the amd64 and arm64 .deb: files, Depends, unit, udev rules: scripts/package.sh) ==="
    if bash scripts/package.sh build/host build/aarch64; then
      total_pass=$((total_pass + 1)); else total_fail=$((total_fail + 1)); fi
    stage "board benchmark"
    echo "=== board benchmark (aarch64 instructions per frame: scripts/board.sh --icount; a figure, not a test) ==="
    GW_HOST_GRASPWATCH=build/host/bin/graspwatch bash scripts/board.sh --icount || echo "board benchmark: did not run"
  fi
fi
if [[ " ${GW_PRESETS:-host asan} " == *" host "* ]] && [ "${GW_CROSS:-1}" != 0 ]; then
  stage "cross"
  echo "=== cross (aarch64 and armhf suites under qemu-user, firmware_link on qemu mps2-an386: scripts/cross.sh) ==="
  log=$(mktemp)
  if bash scripts/cross.sh aarch64 armhf cortex-m4 2>&1 | tee "$log"; then :; fi
  line=$(grep -E '^cross: [0-9]+ passed, [0-9]+ failed' "$log" | tail -1 || true)
  if [ -n "$line" ]; then
    total_pass=$((total_pass + $(echo "$line" | awk '{print $2}')))
    total_fail=$((total_fail + $(echo "$line" | awk '{print $4}')))
  else
    echo "cross: no summary" >&2; total_fail=$((total_fail + 1))
  fi
  rm -f "$log"
fi
fuzz_seconds="${GW_FUZZ_SECONDS:-10}"
if [ "$fuzz_seconds" -gt 0 ]; then
  stage "fuzz"
  echo "=== fuzz (libFuzzer, ${fuzz_seconds} s per target) ==="
  if bash scripts/fuzz.sh "$fuzz_seconds"; then total_pass=$((total_pass + 1)); else total_fail=$((total_fail + 1)); fi
fi
if [ -f build/host/suite/table.txt ]; then
  echo "=== evaluation suite (build/host/suite/table.txt) ==="
  cat build/host/suite/table.txt
fi
if [ -n "${CCACHE_DIR:-}" ]; then
  echo "=== compiler cache ==="
  ccache --show-stats 2>/dev/null | grep -E "Hits|Misses|Cache size" || true
fi
stage ""
echo "=== wall time per stage ==="
for i in "${!stage_names[@]}"; do
  printf '%-32s %4d min %02d s\n' "${stage_names[$i]}" $((stage_secs[i] / 60)) $((stage_secs[i] % 60))
done
printf '%-32s %4d min %02d s\n' "all" $(((SECONDS - run_start) / 60)) $(((SECONDS - run_start) % 60))
echo "total: ${total_pass} passed, ${total_fail} failed"
[ "$total_fail" -eq 0 ]
