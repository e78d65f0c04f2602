#!/usr/bin/env bash
# Cross builds (issue #5): for each preset, prepares its target sysroot (scripts/cross-sysroot.sh,
# cached in build/cache/<arch>), configures, builds and runs its ctest preset under emulation:
#   aarch64    Debian arm64 (g++-aarch64-linux-gnu), tests under qemu-aarch64-static
#   armhf      Debian armhf (g++-arm-linux-gnueabihf), tests under qemu-arm-static
#   cortex-m4  firmware_link/ for Cortex-M4F (arm-none-eabi), golden test on qemu-system-arm
#              -M mps2-an386 with semihosting
# The Linux test presets skip label `slow` (simulator-heavy); armhf also skips label `long` (the
# long runs of the tracker, the detector and the allocation count, which aarch64 runs). Tests driven by host programs
# (python3/bash running a target binary) reach it through build/<preset>/emulated/<target>, a
# qemu wrapper (cmake/graspwatch.cmake).
# Prints `cross <preset>: N passed, M failed` per preset and `cross: N passed, M failed` overall
# (a failed configure or build counts as one failure); exit status 0 only when nothing failed.
# Usage: scripts/cross.sh [aarch64|armhf|cortex-m4 ...]     (default: all three)
#        GW_JOBS=1 scripts/cross.sh aarch64                 (build parallelism, default nproc)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh  # host side: cross compilers, qemu (target libraries: cross-sysroot.sh)
source scripts/build-env.sh  # compiler cache (ccache), shared with the host presets and clones
presets=("$@")
((${#presets[@]})) || presets=(aarch64 armhf cortex-m4)
jobs=${GW_JOBS:-$(nproc)}
total_pass=0; total_fail=0
summary=()
for preset in "${presets[@]}"; do
  echo "=== cross $preset ==="
  start=$SECONDS
  case "$preset" in
    aarch64) sysroot_arch=arm64 ;;
    armhf) sysroot_arch=armhf ;;
    cortex-m4) sysroot_arch="" ;;
    *) echo "cross: unknown preset $preset (aarch64, armhf, cortex-m4)" >&2; exit 2 ;;
  esac
  pass=0; fail=0
  if [ -n "$sysroot_arch" ] && ! bash scripts/cross-sysroot.sh "$sysroot_arch" >/dev/null; then
    echo "cross $preset: sysroot preparation failed" >&2
    fail=1
  elif ! cmake --preset "$preset" "${gw_cmake_args[@]}" >/dev/null; then
    echo "cross $preset: configure failed" >&2
    fail=1
  else
    # -k 0: build everything that can be built, and still run the tests that were (a test whose
    # executable is missing fails in ctest); the failed build itself counts as one failure.
    build_fail=0
    if ! cmake --build --preset "$preset" -j "$jobs" -- -k 0; then
      echo "cross $preset: build failed (the tests that were built still run)" >&2
      build_fail=1
    fi
    log=$(mktemp)
    if ctest --preset "$preset" 2>&1 | tee "$log"; then :; fi
    counts=$(grep -oE '[0-9]+ tests failed out of [0-9]+' "$log" | tail -1 || true)
    if [ -n "$counts" ]; then
      fail=$(echo "$counts" | awk '{print $1}')
      pass=$(echo "$counts" | awk '{print $6 - $1}')
    else
      echo "cross $preset: no ctest summary" >&2
      fail=1
    fi
    fail=$((fail + build_fail))
    rm -f "$log"
  fi
  line="cross $preset: $pass passed, $fail failed"
  echo "$line ($((SECONDS - start)) s)"
  summary+=("$line")
  total_pass=$((total_pass + pass)); total_fail=$((total_fail + fail))
done
echo "=== cross summary ==="
printf '%s\n' "${summary[@]}"
echo "cross: $total_pass passed, $total_fail failed"
[ "$total_fail" -eq 0 ]
