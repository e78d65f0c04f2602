#!/usr/bin/env bash
# Coverage-guided fuzzing of every decoder with libFuzzer (clang; the `fuzz` preset): builds the
# fuzz targets, then runs each (nproc at a time) for SECONDS (default 20) from a copy of its seed corpus, under
# ASan + UBSan. A crash leaves the reproducer in build/fuzz/artifacts/ and fails the script.
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-20}"; shift || true
source scripts/build-env.sh  # compiler cache (ccache)
cmake --preset fuzz "${gw_cmake_args[@]}" >/dev/null
cmake --build --preset fuzz -j "$(nproc)"
work=build/fuzz/work; art=build/fuzz/artifacts
mkdir -p "$art"
# Runs targets $(nproc) at a time (each libFuzzer process is single-threaded).
run_one() {
  local target="$1" corpora="$2" dir="$work/$1" log="$work/$1.log"
  rm -rf "$dir"; mkdir -p "$dir"
  for c in ${corpora//;/ }; do
    if [ -d "$c" ]; then find "$c" -type f -exec cp {} "$dir"/ \; ; elif [ -f "$c" ]; then cp "$c" "$dir"/; fi
  done
  if build/fuzz/bin/"$target" "$dir" -max_total_time="$seconds" -rss_limit_mb=2048 -max_len=1048576 \
       -artifact_prefix="$art/$target-" -print_final_stats=1 >"$log" 2>&1; then
    echo "fuzz: $target: $(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$') runs in ${seconds}s, no crash"
  else
    echo "fuzz: $target: FAILED (see $log)"; tail -n 30 "$log"; return 1
  fi
}
failed=0; ran=0; running=0; par="$(nproc)"
while IFS='|' read -r target corpora; do
  [ -n "$target" ] || continue
  if [ "$#" -gt 0 ] && [[ " $* " != *" $target "* ]]; then continue; fi
  if [ "$running" -ge "$par" ]; then
    wait -n || failed=$((failed + 1)); running=$((running - 1))
  fi
  run_one "$target" "$corpora" &
  running=$((running + 1)); ran=$((ran + 1))
done < build/fuzz/fuzz_targets.txt
while [ "$running" -gt 0 ]; do
  wait -n || failed=$((failed + 1)); running=$((running - 1))
done
echo "fuzz: $ran targets, $failed failed"
[ "$failed" -eq 0 ]
