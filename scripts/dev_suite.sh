#!/usr/bin/env bash
# The DEVELOPMENT suite: the same kinds of sessions as scripts/suite.sh, on seeds 1..9 only.
# Tune and diagnose the detector on these; scripts/suite.sh's held-out seeds (101..116) are for
# scoring only (issue #3: "do not tune the detector to the suite's seeds"), never for
# development. Sessions: every object (sponge, brick, glass, insole) x grasp variants 0, 1, 2 x
# 3 seeds (variant g uses seeds 3g+1..3g+3, so each object sees all nine), 2 slip/fall (sponge,
# brick), 2 no-contact (sponge, glass): 40 sessions. Scored with `graspwatch evaluate` (truth
# rule); writes OUT/table.txt, OUT/evaluation.json and prints the table plus one line per object
# (sensitivity/specificity/accuracy, false and early events) and the no-contact check.
# Usage: scripts/dev_suite.sh [GRASPWATCH_BINARY] [OUT_DIR] [-- extra evaluate args, e.g. -c FILE]
# GW_DEV_KEEP=1 keeps already rendered sessions (re-scores only; the renders depend only on the
# simulator, not on the detector). Exit status: non-zero if a session cannot be rendered or
# scored, or a no-contact session has an event.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
gw="${1:-$root/build/host/bin/graspwatch}"
out="${2:-$root/build/host/dev_suite}"
shift $(( $# > 2 ? 2 : $# ))
[[ "${1:-}" == "--" ]] && shift
extra=("$@")
[[ "${GW_DEV_KEEP:-0}" == 1 ]] || rm -rf "$out"
mkdir -p "$out"
specs=()
for object in sponge brick glass insole; do
  for grasp in 0 1 2; do
    for k in 1 2 3; do specs+=("$object grasp $grasp $((3 * grasp + k))"); done
  done
done
specs+=("sponge slip 0 1" "brick slip 1 2" "sponge no_contact 0 3" "glass no_contact 1 4")
source "$root/scripts/render_sessions.sh"
render_sessions "$gw" "$out" "${specs[@]}"
sessions=("$out"/*_s*)
echo "dev suite: ${#sessions[@]} sessions in $out"
"$gw" evaluate --rule truth --json-file "$out/evaluation.json" "${extra[@]}" "${sessions[@]}" \
  2>"$out/evaluate.log" >"$out/table.txt"
/usr/bin/python3 - "$out/evaluation.json" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
bad = 0
for name, o in sorted(e["objects"].items()):
    f = lambda v: "None" if v is None else f"{v:.3f}"
    print(f"{name:7s} sens {f(o['sensitivity'])} spec {f(o['specificity'])} acc {f(o['accuracy'])}"
          f"  false {o['false_deformation_events']}+{o['false_contact_loss_events']}"
          f" early {o.get('early_deformation_events')}")
for s in e["sessions"]:
    if s["scenario"] == "no_contact" and (s["false_deformation_events"] or s["early_deformation_events"]
                                          or s["false_contact_loss_events"]):
        print("dev suite: events in a no-contact session:", s["path"]); bad = 1
sys.exit(bad)
PY
