#!/usr/bin/env bash
# Builds and runs every test: host (release + debug info) and asan (ASan + UBSan) presets.
# Usage: scripts/test.sh            (everything)
#        GW_PRESETS="host" scripts/test.sh   (a subset)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
jobs=$(nproc)
total_pass=0; total_fail=0
for preset in ${GW_PRESETS:-host asan}; do
  echo "=== preset $preset ==="
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  log=$(mktemp)
  if ctest --preset "$preset" 2>&1 | tee "$log"; then :; fi
  p=$(grep -oE '[0-9]+ tests failed out of [0-9]+' "$log" | awk '{print $6-$1}' || true)
  f=$(grep -oE '[0-9]+ tests failed out of [0-9]+' "$log" | awk '{print $1}' || true)
  total_pass=$((total_pass + ${p:-0})); total_fail=$((total_fail + ${f:-1}))
  rm -f "$log"
done
echo "total: ${total_pass} passed, ${total_fail} failed"
[ "$total_fail" -eq 0 ]
