# Sourced by scripts/suite.sh and scripts/dev_suite.sh: renders simulated sessions in parallel.
# render_sessions GRASPWATCH OUT_DIR SPEC...   SPEC = "object kind grasp seed" (one argument);
# each goes to OUT_DIR/<object>_<kind>_g<grasp>_s<seed>; a session whose truth.csv exists is
# kept (the renders depend only on the simulator). GW_SUITE_JOBS sets the parallelism (nproc);
# GW_RENDER_RGB=0 renders depth only (for a configuration that reads no colour).
# Fails if any render fails.
render_sessions() {
  local gw="$1" out="$2"
  shift 2
  printf '%s\n' "$@" | xargs -P "${GW_SUITE_JOBS:-$(nproc)}" -L 1 bash -c '
    gw="$0"; out="$1"; object="$2"; kind="$3"; grasp="$4"; seed="$5"
    dir="$out/${object}_${kind}_g${grasp}_s${seed}"
    [[ -f "$dir/truth.csv" ]] && exit 0
    rgb=(); [[ "${GW_RENDER_RGB:-1}" == 0 ]] && rgb=(--no-rgb)
    "$gw" sim --quiet --out "$dir" --object "$object" --kind "$kind" --grasp "$grasp" --seed "$seed" "${rgb[@]}"' \
    "$gw" "$out"
}
