#!/usr/bin/env bash
# The GENERALISATION suite (issue #16 item 5): simulated sessions under conditions the detector
# was never tuned on. Per session, a seeded RNG (python's random.Random(seed)) draws the hand,
# the camera (distance 0.5-1.2 m, elevation 20-70 deg, any azimuth, focal 500-600 px, principal
# point offsets +-20 px), the object's size scale (0.7-1.3) and stiffness (0.5-1.5 x its
# indentation limit) and the grasp variant; objects go round the six (sponge brick glass insole
# and the rigid controls block and can), kinds are mostly grasp, SLIPS slip and NO_CONTACT
# no_contact sessions. Two seed sets, strictly apart:
#   scripts/gen_suite.sh dev      seeds 1000-1039: development, tune and diagnose on these
#                                 (dev2: seeds 3000-3039, a second development set);
#   scripts/gen_suite.sh heldout  seeds 2000-2047: scoring only, never for tuning.
# A draw the simulator cannot stage (`graspwatch sim --plan-only` fails: no hand placement
# above the table, or the camera cannot see the whole object) is drawn again from the same
# session RNG (at most 20 times); the rejections are listed in OUT/rejected.txt. Sessions have
# 200 frames (slip 230: contact comes at frame ~50-160 depending on hand and size, the slip
# 20 + 25 frames later), rendered GW_SUITE_JOBS (default 2) at a time; the render time is
# printed. Scored by `graspwatch evaluate --rule both` (OUT/table.txt: both rules; the JSON and
# the summary use the truth rule), then summarised PER OBJECT and PER HAND: sensitivity,
# specificity, accuracy (pooled frames), deformed events, early and false deformed events, false
# contact-loss events, the median of (first deformed event - truth's first deformed frame).
# Writes OUT/manifest.csv (the draws), OUT/evaluation.json, OUT/summary.txt.
# Usage: scripts/gen_suite.sh dev|heldout [GRASPWATCH_BINARY] [OUT_DIR] [-- extra evaluate args]
# GW_GEN_KEEP=1 keeps already rendered sessions (re-scores only); GW_GEN_LIMIT=N stages and
# renders only the set's first N sessions (a quick check of the script, not a score).
# Exit status: non-zero only if a session cannot be drawn, rendered or scored; a low score is
# reported, not an error (the detector is being reworked).
set -euo pipefail

HANDS=(allegro shadow three_finger)  # three_finger is used only if the binary accepts it
OBJECTS=(sponge brick glass insole block can)
SLIPS=4
NO_CONTACT=2

root="$(cd "$(dirname "$0")/.." && pwd)"
set_name="${1:-}"
case "$set_name" in
  dev) first=1000; count=40 ;;
  dev2) first=3000; count=40 ;;  # a second development set (more draws to diagnose on)
  heldout) first=2000; count=48 ;;
  *) echo "usage: $0 dev|dev2|heldout [GRASPWATCH_BINARY] [OUT_DIR] [-- extra evaluate args]" >&2; exit 2 ;;
esac
shift
gw="${1:-$root/build/host/bin/graspwatch}"
out="${2:-$root/build/host/gen_suite_$set_name}"
shift $(( $# > 2 ? 2 : $# ))
[[ "${1:-}" == "--" ]] && shift
extra=("$@")
[[ -x "$gw" ]] || { echo "gen suite: no graspwatch binary at $gw" >&2; exit 2; }
[[ "${GW_GEN_KEEP:-0}" == 1 ]] || rm -rf "$out"
mkdir -p "$out"

# Hands the binary knows (a parse error names the option; a placement error does not).
hands=()
for h in "${HANDS[@]}"; do
  if msg="$("$gw" sim --plan-only --object brick --hand "$h" 2>&1)" || ! grep -q -- '--hand' <<<"$msg"; then
    hands+=("$h")
  else
    echo "gen suite: hand '$h' not accepted by $gw, left out"
  fi
done
echo "gen suite ($set_name): seeds $first-$((first + count - 1)), hands ${hands[*]}"

# Draw (and stage) every session: OUT/manifest.csv, one line of `graspwatch sim` arguments each.
/usr/bin/python3 - "$gw" "$out" "$first" "$count" "$SLIPS" "$NO_CONTACT" "${GW_GEN_LIMIT:-$count}" "${#hands[@]}" "${hands[@]}" \
  "${OBJECTS[@]}" <<'PY'
import csv, random, re, subprocess, sys
gw, out, first, count, slips, none, limit, nh = sys.argv[1], sys.argv[2], *map(int, sys.argv[3:9])
hands, objects = sys.argv[9:9 + nh], sys.argv[9 + nh:]
seeds = list(range(first, first + count))
# The set's own RNG places the slip and no-contact sessions and orders the objects.
set_rng = random.Random(first)
kinds = ["slip"] * slips + ["no_contact"] * none + ["grasp"] * (count - slips - none)
set_rng.shuffle(kinds)
order = objects[:]
set_rng.shuffle(order)
fields = ["name", "seed", "object", "kind", "hand", "grasp", "frames", "camera_distance", "camera_elevation",
          "camera_azimuth", "focal", "principal_offset_u", "principal_offset_v", "size_scale", "stiffness",
          "planned_contact", "planned_deformed", "draws"]
rows, rejected = [], []
for i, seed in enumerate(seeds[:limit]):
    rng = random.Random(seed)
    obj, kind = order[i % len(order)], kinds[i]
    for draw in range(1, 21):
        r = {"seed": seed, "object": obj, "kind": kind, "hand": rng.choice(hands), "grasp": rng.randint(0, 2),
             "frames": 230 if kind == "slip" else 200,
             "camera_distance": round(rng.uniform(0.5, 1.2), 3), "camera_elevation": round(rng.uniform(20, 70), 1),
             "camera_azimuth": round(rng.uniform(-180, 180), 1), "focal": round(rng.uniform(500, 600), 1),
             "principal_offset_u": round(rng.uniform(-20, 20), 1), "principal_offset_v": round(rng.uniform(-20, 20), 1),
             "size_scale": round(rng.uniform(0.7, 1.3), 3), "stiffness": round(rng.uniform(0.5, 1.5), 3)}
        args = ["--object", obj, "--kind", kind, "--hand", r["hand"], "--grasp", str(r["grasp"]),
                "--frames", str(r["frames"]), "--seed", str(seed),
                "--camera-distance", str(r["camera_distance"]), "--camera-elevation", str(r["camera_elevation"]),
                "--camera-azimuth", str(r["camera_azimuth"]), "--focal", str(r["focal"]),
                "--principal-offset", str(r["principal_offset_u"]), str(r["principal_offset_v"]),
                "--size-scale", str(r["size_scale"]), "--stiffness", str(r["stiffness"])]
        p = subprocess.run([gw, "sim", "--plan-only", *args], capture_output=True, text=True)
        if p.returncode == 0:
            m = re.search(r"contact (-?\d+), deformed \(>= 3 mm\) from (-?\d+)", p.stdout)
            if not m:
                sys.exit(f"gen suite: cannot read the plan of seed {seed}: {p.stdout!r}")
            r["planned_contact"], r["planned_deformed"] = int(m.group(1)), int(m.group(2))
            r["draws"] = draw
            r["name"] = f"{obj}_{kind}_{r['hand']}_s{seed}"
            r["args"] = args
            rows.append(r)
            break
        rejected.append(f"seed {seed} draw {draw}: {' '.join(args)}: {(p.stderr or p.stdout).strip()}")
    else:
        sys.exit(f"gen suite: seed {seed} ({obj} {kind}): 20 draws in a row cannot be staged; see {out}/rejected.txt")
with open(f"{out}/rejected.txt", "w") as f:
    f.write("".join(line + "\n" for line in rejected))
with open(f"{out}/manifest.csv", "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
    w.writeheader()
    w.writerows(rows)
with open(f"{out}/render.args", "w") as f:
    for r in rows:
        f.write(" ".join([r["name"], *r["args"]]) + "\n")
print(f"gen suite: {len(rows)} sessions drawn, {len(rejected)} draws rejected by --plan-only "
      f"(see {out}/rejected.txt)")
PY

# Render, GW_SUITE_JOBS at a time (default 2: this is a shared 2-core machine).
t0=$(date +%s.%N)
xargs -P "${GW_SUITE_JOBS:-2}" -L 1 bash -c '
  gw="$0"; out="$1"; name="$2"; shift 2
  dir="$out/$name"
  [[ -f "$dir/truth.csv" ]] && exit 0
  rm -rf "$dir"
  "$gw" sim --quiet --out "$dir" "$@" || { echo "gen suite: cannot render $name" >&2; exit 255; }' \
  "$gw" "$out" <"$out/render.args"
t1=$(date +%s.%N)
frames=$(awk -F, 'NR > 1 { n += $7 } END { print n }' "$out/manifest.csv")
render_s=$(/usr/bin/python3 -c "print(f'{$t1 - $t0:.0f}')")
echo "gen suite: rendered $(($(wc -l <"$out/manifest.csv") - 1)) sessions, $frames frames in ${render_s} s" \
     "(${GW_SUITE_JOBS:-2} in parallel; $(du -sh "$out" | cut -f1))"

sessions=()
while read -r name _; do sessions+=("$out/$name"); done <"$out/render.args"
t0=$(date +%s.%N)
status=0
"$gw" evaluate --rule both --json-file "$out/evaluation.json" "${extra[@]}" "${sessions[@]}" \
  2>"$out/evaluate.log" >"$out/table.txt" || status=$?
t1=$(date +%s.%N)
echo "gen suite: scored in $(/usr/bin/python3 -c "print(f'{$t1 - $t0:.0f}')") s"
if [[ $status -ne 0 && ! -s "$out/evaluation.json" ]]; then
  echo "gen suite: graspwatch evaluate failed (exit $status), see $out/evaluate.log" >&2
  exit 1
fi

/usr/bin/python3 - "$out/evaluation.json" "$out/manifest.csv" "$out" "$set_name" <<'PY' | tee "$out/summary.txt"
import csv, json, statistics, sys
e = json.load(open(sys.argv[1]))
manifest = {r["name"]: r for r in csv.DictReader(open(sys.argv[2]))}
out, set_name = sys.argv[3], sys.argv[4]
by_name = {}
for s in e["sessions"]:
    name = s["path"].rstrip("/").split("/")[-1]
    by_name[name] = s
missing = sorted(set(manifest) - set(by_name))
if missing:
    print("gen suite: NOT SCORED:", " ".join(missing))
    sys.exit(1)
def pool(names):
    ss = [by_name[n] for n in names]
    tp, tn, fp, fn = (sum(s[k] for s in ss) for k in ("tp", "tn", "fp", "fn"))
    ratio = lambda a, b: a / b if b else None
    lat = [s["deformation_event_latency_frames"] for s in ss if s["deformation_event_latency_frames"] is not None]
    rl = [s["contact_loss_latency_frames"] for s in ss if s["contact_loss_latency_frames"] is not None]
    return {"sessions": len(ss), "sens": ratio(tp, tp + fn), "spec": ratio(tn, tn + fp),
            "acc": ratio(tp + tn, tp + tn + fp + fn),
            "events": sum(s["deformation_events"] for s in ss),
            "early": sum(s["early_deformation_events"] for s in ss),
            "false": sum(s["false_deformation_events"] for s in ss),
            "false_loss": sum(s["false_contact_loss_events"] for s in ss),
            "releases": sum(s["release_frame"] is not None for s in ss),
            "found": sum(s["release_frame"] is not None and not s["missed_contact_loss"] for s in ss),
            "rel_lat": statistics.median(rl) if rl else None,
            "lat": statistics.median(lat) if lat else None, "lat_n": len(lat)}
f = lambda v: "   -  " if v is None else f"{v:6.3f}"
def table(title, groups):
    print(f"{title:12s} {'n':>3s} {'sens':>6s} {'spec':>6s} {'acc':>6s} {'def.ev':>6s} {'early':>5s} {'false':>5s}"
          f" {'f.loss':>6s} {'latency median (n)':>18s} {'releases':>8s} {'rel.lat':>7s}")
    for key, names in groups:
        p = pool(names)
        lat = "-" if p["lat"] is None else f"{p['lat']:+.1f} ({p['lat_n']})"
        rel = f"{p['found']}/{p['releases']}" if p["releases"] else "-"
        rel_lat = "-" if p["rel_lat"] is None else f"{p['rel_lat']:+.1f}"
        print(f"{key:12s} {p['sessions']:3d} {f(p['sens'])} {f(p['spec'])} {f(p['acc'])} {p['events']:6d}"
              f" {p['early']:5d} {p['false']:5d} {p['false_loss']:6d} {lat:>18s} {rel:>8s} {rel_lat:>7s}")
    print()
names = list(manifest)
print(f"generalisation suite '{set_name}', rule {e['rule']}: {len(names)} sessions")
table("object", [(o, [n for n in names if manifest[n]["object"] == o])
                 for o in sorted({manifest[n]["object"] for n in names})])
table("hand", [(h, [n for n in names if manifest[n]["hand"] == h]) for h in sorted({manifest[n]["hand"] for n in names})])
table("kind", [(k, [n for n in names if manifest[n]["kind"] == k]) for k in sorted({manifest[n]["kind"] for n in names})])
table("all", [("overall", names)])
# The report's own per-object pooling must agree with the one above (same frames).
for o, p in e["objects"].items():
    mine = pool([n for n in names if manifest[n]["object"] == o])
    for k, mk in (("sensitivity", "sens"), ("specificity", "spec"), ("accuracy", "acc")):
        if (p[k] is None) != (mine[mk] is None) or (p[k] is not None and abs(p[k] - mine[mk]) > 6e-4):
            print(f"gen suite: pooling mismatch for {o} {k}: report {p[k]}, summary {mine[mk]}")
            sys.exit(1)
rigid = [n for n in names if manifest[n]["object"] in ("block", "can")]
if rigid:
    print("rigid controls (never deformed in the truth): deformed events "
          + ", ".join(f"{o} {sum(by_name[n]['deformation_events'] for n in rigid if manifest[n]['object'] == o)}"
                      for o in ("block", "can")))
print("columns: sens/spec/acc pooled over frames (Eq. 16-18, truth rule); def.ev = deformed events; early = in "
      "contact before the truth; false = before any contact; f.loss = contact-loss events while the object was held "
      "(more than 2 frames before the truth's release, or in a session without one); latency = first "
      "deformed event - truth's first deformed frame (frames at 30 Hz), median over sessions with both; "
      "releases = truth releases a contact-lost or object-fell event reported / all; rel.lat = median of first "
      "contact-loss event - release (frames)")
print(f"tables of both rules: {out}/table.txt; per-session draws: {out}/manifest.csv")
PY
