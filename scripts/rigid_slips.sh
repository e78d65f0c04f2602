#!/usr/bin/env bash
# Development set for issue #16 item 3 (rigid motion never reads as deformation): the rigid
# controls (block, can) slipping out of each hand (Allegro, Shadow, three-finger), each grasp
# variant, one camera per session (distance 0.55-1.13 m, elevation 25-64 deg, azimuth spread by
# 73 deg steps), seeds 5001-5018 (apart from the generalisation suite's 1000-1039, 2000-2047 and
# 3000-3039). Renders the 18 sessions into OUT (kept if already there), replays them and prints
# per session the events and, for the rigid objects, whether a `deformed` event came (it never
# should) and the frames from it to the first contact loss. Development only: tune on these,
# score on the held-out suite.
# Usage: scripts/rigid_slips.sh [GRASPWATCH_BINARY] [OUT_DIR] [-- replay args, e.g. -c CONFIG]
# Exit status: non-zero only if a session cannot be rendered or replayed.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
gw="${1:-$root/build/host/bin/graspwatch}"
out="${2:-$root/build/host/rigid_slips}"
shift $(( $# > 2 ? 2 : $# ))
[[ "${1:-}" == "--" ]] && shift
extra=("$@")
[[ -x "$gw" ]] || { echo "rigid slips: no graspwatch binary at $gw" >&2; exit 2; }
mkdir -p "$out"
i=0; deformed=0; n=0
for obj in block can; do
  for hand in allegro shadow three_finger; do
    for g in 0 1 2; do
      i=$((i + 1))
      name="${obj}_${hand}_g${g}"
      az=$(( (i * 73) % 360 )); el=$(( 25 + (i * 17) % 40 ))
      dist=$(awk -v i="$i" 'BEGIN { printf "%.3f", 0.55 + (i * 0.037) - 0.6 * int((i * 0.037) / 0.6) }')
      if [ ! -f "$out/$name/session.yaml" ]; then
        rm -rf "$out/$name"
        "$gw" sim --object "$obj" --kind slip --grasp "$g" --hand "$hand" --seed $((5000 + i)) --frames 230 \
          --camera-distance "$dist" --camera-elevation "$el" --camera-azimuth "$az" -o "$out/$name" \
          >/dev/null 2>"$out/$name.render.log" || { cat "$out/$name.render.log" >&2; exit 1; }
      fi
      "$gw" replay -q "${extra[@]}" --events "$out/$name.events" "$out/$name"
      n=$((n + 1))
      first_def=$(grep -m1 'event=deformed' "$out/$name.events" | sed 's/.*frame=\([0-9]*\).*/\1/' || true)
      first_loss=$(grep -m1 -E 'event=(contact-lost|object-fell)' "$out/$name.events" | sed 's/.*frame=\([0-9]*\).*/\1/' || true)
      events=$(sed 's/.*frame=\([0-9]*\) event=\([a-z-]*\).*/\2@\1/' "$out/$name.events" | tr '\n' ' ')
      if [ -n "$first_def" ]; then
        deformed=$((deformed + 1))
        printf '%-26s DEFORMED at %s (%s frames before the first contact loss) | %s\n' "$name" "$first_def" \
          "$([ -n "$first_loss" ] && echo $((first_loss - first_def)) || echo "no")" "$events"
      else
        printf '%-26s ok | %s\n' "$name" "$events"
      fi
    done
  done
done
echo "rigid slips: $deformed of $n rigid sessions called deformed (goal 0)"
