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
jobs="${GW_SUITE_JOBS:-$(nproc)}"
printf '%s\n' "${specs[@]}" | xargs -P "$jobs" -L 1 bash -c '
  gw="$0"; out="$1"; object="$2"; kind="$3"; grasp="$4"; seed="$5"
  "$gw" sim --quiet --out "$out/${object}_${kind}_g${grasp}_s${seed}" --object "$object" --kind "$kind" \
      --grasp "$grasp" --seed "$seed"' "$gw" "$out"
sessions=("$out"/*_s*)
echo "suite: ${#sessions[@]} sessions in $out ($(du -sh "$out" | cut -f1))"
"$gw" evaluate --rule both --json-file "$out/evaluation.json" "${sessions[@]}" 2>"$out/evaluate.log" |
  tee "$out/table.txt"
# Regression floor: every session scored; no false deformation or contact-loss event anywhere;
# no deformed state before the truth (specificity 1.0 per object, to 3 decimals); every release
# detected, at most 2 frames after I -> 0; and per-object accuracy no lower than measured when the floor was last raised (the
# goal is >= 0.95 on all three metrics; the README's table says how far each object is).
/usr/bin/python3 - "$out/evaluation.json" "${#sessions[@]}" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
floor_accuracy = {"sponge": 0.95, "brick": 0.60, "glass": 0.80, "insole": 0.55}
problems = []
if len(e["sessions"]) != int(sys.argv[2]):
    problems.append(f"{len(e['sessions'])} of {sys.argv[2]} sessions scored")
for name, o in e["objects"].items():
    if o["false_deformation_events"] or o["false_contact_loss_events"]:
        problems.append(f"{name}: false alarms {o['false_deformation_events']} + {o['false_contact_loss_events']}")
    if o["specificity"] is None or o["specificity"] < 0.999:
        problems.append(f"{name}: specificity {o['specificity']}")
    if o["contact_loss_detected"] != o["releases"]:
        problems.append(f"{name}: {o['contact_loss_detected']} of {o['releases']} releases detected")
    late = o["contact_loss_after_i_zero_max_frames"]
    if late is not None and late > 2:
        problems.append(f"{name}: contact loss reported {late} frames after I -> 0 (goal <= 2)")
    if o["accuracy"] is None or o["accuracy"] < floor_accuracy.get(name, 0.95):
        problems.append(f"{name}: accuracy {o['accuracy']} below the floor {floor_accuracy.get(name, 0.95)}")
for p in problems:
    print("suite: REGRESSION:", p)
print("suite: regression floor", "FAILED" if problems else "holds")
sys.exit(1 if problems else 0)
PY
