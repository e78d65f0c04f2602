#!/usr/bin/env bash
# The shipped configurations are valid and say what their comments say: board/graspwatch.yaml
# (the default: Euclidean segmentation, tracker off) and board/graspwatch-paper.yaml (the
# paper's supervoxels and tracker). Usage: config_files_test.sh GRASPWATCH SOURCE_DIR
set -euo pipefail
gw="$1"; src="$2"
fail() { echo "FAIL: $*" >&2; exit 1; }
check() {  # check FILE KIND TRACKER: graspwatch config --file FILE exits 0 and reports them
  local out
  out="$("$gw" config --file "$src/board/$1" 2>&1)" || fail "$1: graspwatch config exits non-zero: $out"
  grep -q "^# valid: " <<< "$out" || fail "$1: no '# valid' line"
  grep -qE "^  kind: $2 " <<< "$out" || fail "$1: segmenter.kind is not $2"
  awk '/^tracker:/ { t = 1; next } /^[a-z]/ { t = 0 } t && /^  enabled:/ { print $2 }' <<< "$out" | grep -qx "$3" ||
    fail "$1: tracker.enabled is not $3"
}
check graspwatch.yaml euclidean false
check graspwatch-paper.yaml supervoxel true
echo "config_files_test: ok"
