#!/usr/bin/env bash
# The demo: builds graspwatch if needed, then runs it on its embedded default (simulated sensor and
# simulated bus): a sponge grasp, events printed as they happen.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
if [ ! -f build/host/build.ninja ]; then cmake --preset host >/dev/null; fi
cmake --build --preset host --target graspwatch >/dev/null
exec build/host/bin/graspwatch demo "$@"
