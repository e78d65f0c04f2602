#!/usr/bin/env bash
# Cross-builds firmware_link/ (gwlink, C99 freestanding) for Cortex-M4F with the `firmware`
# preset (toolchains/arm-none-eabi-cortex-m4.cmake, GW_FIRMWARE_ONLY=ON) and prints what it
# costs the firmware: size(1) of the library objects and of gwlink_size.elf (a minimal image
# calling every API function), then "gwlink firmware size: flash N B ..., RAM M B ...".
# Usage: scripts/firmware.sh        (build dir: build/firmware)
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset firmware >/dev/null
# Rebuild from clean objects so the POST_BUILD size lines are printed on every run.
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! cmake --build --preset firmware --clean-first >"$log" 2>&1; then
  cat "$log"
  exit 1
fi
grep -vE '^\[[0-9]+/[0-9]+\] |^Cleaning' "$log" || true
# The deepest library function's own frame (none recurses; arm_pose calls libgcc's soft-double
# routines, which add a few words).
su=$(cat build/firmware/firmware_link/CMakeFiles/gw_firmware_link.dir/src/*.su | sort -t$'\t' -k2 -n | tail -1)
echo "gwlink worst stack frame: $(echo "$su" | awk -F'\t' '{print $2 " B in " $1 " (" $3 ")"}')"
