#!/usr/bin/env bash
# The evaluation suite of issue #3: 4 objects x 3 grasp variants + 2 slip/fall + 2 no-contact
# sequences, rendered by `graspwatch sim` (seeds 101..116; the detector was never tuned on
# these), replayed and scored by `graspwatch evaluate` (truth rule, then the paper's rule).
# Writes OUT/table.txt (both rules) and OUT/evaluation.json (truth rule); prints the tables.
# Usage: scripts/suite.sh [GRASPWATCH_BINARY] [OUT_DIR]
# Exit status: non-zero if a session cannot be rendered or evaluated, or a result falls below
# the regression floor at the end of this file.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
gw="${1:-$root/build/host/bin/graspwatch}"
out="${2:-$root/build/host/suite}"
rm -rf "$out"
mkdir -p "$out"
specs=()
seed=101
for object in sponge brick glass insole; do
  for grasp in 0 1 2; do
    specs+=("$object grasp $grasp $seed"); seed=$((seed + 1))
  done
done
specs+=("sponge slip 0 113" "brick slip 1 114" "sponge no_contact 0 115" "glass no_contact 1 116")
source "$root/scripts/render_sessions.sh"
# Depth only: the default configuration reads no colour (its replay CSVs are byte-identical with
# and without the RGB images), and the colour renders and PNGs are a sixth of the suite's time.
GW_RENDER_RGB=0 render_sessions "$gw" "$out" "${specs[@]}"
sessions=("$out"/*_s*)
echo "suite: ${#sessions[@]} sessions in $out ($(du -sh "$out" | cut -f1))"
"$gw" evaluate --rule both --json-file "$out/evaluation.json" "${sessions[@]}" 2>"$out/evaluate.log" |
  tee "$out/table.txt"
# Regression floor. Every session scored; no event at all in the no-contact sessions; every
# release detected, at most 2 frames after I -> 0; per object no false alarm (deformed before any
# contact) and NO EARLY deformed event (in contact, before the truth's 3 mm: the detector decides
# on displacement in millimetres since 2026-12-23, issue #16), and no lower sensitivity,
# specificity and accuracy than measured then (sponge 0.973/1.000/0.989, brick 0.978/1.000/0.991,
# glass 0.970/1.000/0.989, insole 0.980/1.000/0.992; the appearance channels it replaced scored
# 0.98-1.00 sensitivity here with 4 early events, and 0.85 overall on independent recordings).
/usr/bin/python3 - "$out/evaluation.json" "${#sessions[@]}" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
floor = {  # object: (max false alarms, min sensitivity, min specificity, min accuracy)
    "sponge": (0, 0.97, 0.999, 0.985), "brick": (0, 0.975, 0.999, 0.985), "glass": (0, 0.965, 0.999, 0.985),
    "insole": (0, 0.975, 0.999, 0.99)}
problems = []
if len(e["sessions"]) != int(sys.argv[2]):
    problems.append(f"{len(e['sessions'])} of {sys.argv[2]} sessions scored")
for s in e["sessions"]:
    if s["scenario"] == "no_contact" and (s["false_deformation_events"] or s["early_deformation_events"]
                                          or s["false_contact_loss_events"]):
        problems.append(f"{s['path']}: events in a no-contact session")
for name, o in e["objects"].items():
    alarms, sens, spec, acc = floor.get(name, (0, 0.95, 0.999, 0.95))
    if o.get("early_deformation_events"):
        problems.append(f"{name}: {o['early_deformation_events']} early deformed events (goal 0)")
    if o["false_deformation_events"] + o["false_contact_loss_events"] > alarms:
        problems.append(f"{name}: false alarms {o['false_deformation_events']} + {o['false_contact_loss_events']} > {alarms}")
    if o["sensitivity"] is None or o["sensitivity"] < sens:
        problems.append(f"{name}: sensitivity {o['sensitivity']} < {sens}")
    if o["specificity"] is None or o["specificity"] < spec:
        problems.append(f"{name}: specificity {o['specificity']} < {spec}")
    if o["accuracy"] is None or o["accuracy"] < acc:
        problems.append(f"{name}: accuracy {o['accuracy']} < {acc}")
    if o["contact_loss_detected"] != o["releases"]:
        problems.append(f"{name}: {o['contact_loss_detected']} of {o['releases']} releases detected")
    late = o["contact_loss_after_i_zero_max_frames"]
    if late is not None and late > 2:
        problems.append(f"{name}: contact loss reported {late} frames after I -> 0 (goal <= 2)")
for p in problems:
    print("suite: REGRESSION:", p)
print("suite: regression floor", "FAILED" if problems else "holds")
sys.exit(1 if problems else 0)
PY
