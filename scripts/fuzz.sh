#!/usr/bin/env bash
# Coverage-guided fuzzing of every decoder with libFuzzer (clang; the `fuzz` preset), under
# ASan + UBSan. Two modes:
#   short (CI): each target for SECONDS (default 20) from a copy of its seed corpus, nproc at a time.
#   long:       each target until GW_FUZZ_RUNS executions (default 10,000,000) or
#               GW_FUZZ_MAX_SECONDS (default 3600), whichever comes first, GW_FUZZ_PAR at a time
#               (default nproc); its corpus grows in GW_FUZZ_LONG_DIR/<target> (default
#               /var/cache/graspwatch/fuzz-long, outside the clone, so it carries over to later
#               runs and clones on this machine; the seed corpus is merged in each time). Writes
#               one row per target, appended as it finishes, to GW_FUZZ_LONG_DIR/report.md
#               (and a copy in build/fuzz/long-report.md): executions, seconds,
#               executions/s, coverage (libFuzzer's edge counters `cov` and features `ft`),
#               corpus units, peak RSS, findings.
# A crash leaves the reproducer in build/fuzz/artifacts/ and fails the script; a fixed finding
# belongs in tests/fuzz/corpus/<target>/ as a regression input (replayed by every ctest run).
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]
#        scripts/fuzz.sh --long [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
long=0
if [ "${1:-}" = "--long" ]; then long=1; shift; seconds=0; else seconds="${1:-20}"; shift || true; fi
runs_cap="${GW_FUZZ_RUNS:-10000000}"
time_cap="${GW_FUZZ_MAX_SECONDS:-3600}"
source scripts/build-env.sh  # compiler cache (ccache)
cmake --preset fuzz "${gw_cmake_args[@]}" >/dev/null
cmake --build --preset fuzz -j "$(nproc)"
work=build/fuzz/work; art=build/fuzz/artifacts
long_dir="${GW_FUZZ_LONG_DIR:-/var/cache/graspwatch/fuzz-long}"; report="$long_dir/report.md"
mkdir -p "$art" "$work"
if [ "$long" = 1 ]; then
  mkdir -p "$long_dir"
  if [ ! -f "$report" ]; then
    {
      echo "| target | executions | seconds | exec/s | cov | ft | corpus | peak RSS MB | findings |"
      echo "|---|---|---|---|---|---|---|---|---|"
    } > "$report"
  fi
fi

# A number from libFuzzer's log: the final stats line `stat::NAME: N`.
stat_of() { grep -oE "stat::$1: *[0-9]+" "$2" | grep -oE '[0-9]+$' | tail -1; }

run_one() {
  local target="$1" corpora="$2" log="$work/$1.log" dir
  if [ "$long" = 1 ]; then dir="$long_dir/$target"; else dir="$work/$target"; rm -rf "$dir"; fi
  mkdir -p "$dir"
  for c in ${corpora//;/ }; do
    if [ -d "$c" ]; then find "$c" -type f -exec cp {} "$dir"/ \; ; elif [ -f "$c" ]; then cp "$c" "$dir"/; fi
  done
  local limits=(-max_total_time="$seconds")
  [ "$long" = 1 ] && limits=(-runs="$runs_cap" -max_total_time="$time_cap")
  local start=$SECONDS rc=0
  build/fuzz/bin/"$target" "$dir" "${limits[@]}" -rss_limit_mb=2048 -max_len=1048576 \
    -artifact_prefix="$art/$target-" -print_final_stats=1 >"$log" 2>&1 || rc=$?
  local secs=$((SECONDS - start)) execs
  execs=$(stat_of number_of_executed_units "$log")
  if [ "$long" = 1 ]; then
    # Coverage of the last status line (`#N ... cov: C ft: F corp: U/...`).
    local last cov ft corp rss findings
    last=$(grep -E '^#[0-9]+' "$log" | tail -1)
    cov=$(echo "$last" | grep -oE 'cov: [0-9]+' | grep -oE '[0-9]+' || echo "?")
    ft=$(echo "$last" | grep -oE 'ft: [0-9]+' | grep -oE '[0-9]+' || echo "?")
    corp=$(find "$dir" -type f | wc -l)
    rss=$(stat_of peak_rss_mb "$log")
    findings=0; [ "$rc" = 0 ] || findings="1 (see $log)"
    local rate=$(( ${execs:-0} / (secs > 0 ? secs : 1) ))
    echo "| $target | ${execs:-?} | $secs | $rate | $cov | $ft | $corp | ${rss:-?} | $findings |" >> "$report"
  fi
  if [ "$rc" = 0 ]; then
    echo "fuzz: $target: ${execs:-?} runs in ${secs}s, no crash"
  else
    echo "fuzz: $target: FAILED (see $log)"; tail -n 30 "$log"; return 1
  fi
}
# The targets: all, in the build's order, or those named, in the order named.
declare -A corpus_of=(); order=()
while IFS='|' read -r target corpora; do
  [ -n "$target" ] || continue
  corpus_of[$target]="$corpora"; order+=("$target")
done < build/fuzz/fuzz_targets.txt
if [ "$#" -gt 0 ]; then
  for t in "$@"; do [ -n "${corpus_of[$t]+x}" ] || { echo "fuzz: no target $t" >&2; exit 2; }; done
  order=("$@")
fi
failed=0; ran=0; running=0; par="${GW_FUZZ_PAR:-$(nproc)}"
for target in "${order[@]}"; do
  corpora="${corpus_of[$target]}"
  if [ "$running" -ge "$par" ]; then
    wait -n || failed=$((failed + 1)); running=$((running - 1))
  fi
  run_one "$target" "$corpora" &
  running=$((running + 1)); ran=$((ran + 1))
done
while [ "$running" -gt 0 ]; do
  wait -n || failed=$((failed + 1)); running=$((running - 1))
done
echo "fuzz: $ran targets, $failed failed"
if [ "$long" = 1 ]; then cp "$report" build/fuzz/long-report.md; echo "fuzz: long-mode table in $report"; fi
[ "$failed" -eq 0 ]
