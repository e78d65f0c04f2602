#!/usr/bin/env bash
# The run loop and the can.log joints end to end through the CLI (issue #4):
#  - `graspwatch sim` writes can.log (the joints as GW_JOINTS frames, one sample per frame);
#  - `replay --joints can` (joints from can.log) gives the same events as the joints.csv replay;
#  - `run --session` (the session's can.log on a loopback bus) and `run --can-log` put the same
#    events on the bus, decoded by canmatrix with graspwatch.dbc; the heartbeat is >= 10 Hz;
#  - a can.log whose joints stop: replay skips the stale frames, run flags joints-stale.
# Usage: run_cli_test.sh GRASPWATCH WORK_DIR
set -euo pipefail
gw="$1"; work="$2"
dbc="$(dirname "$0")/../../protocol/graspwatch.dbc"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$gw" sim --quiet --no-rgb --out "$work/s" --object sponge --frames 140 --seed 7
[ -f "$work/s/can.log" ] || fail "sim wrote no can.log"
# 16 Allegro joints = 6 GW_JOINTS frames per sample, 140 samples.
[ "$(grep -c ' can0 048#' "$work/s/can.log")" -eq $((140 * 6)) ] || fail "can.log: 840 GW_JOINTS frames expected"

"$gw" replay --quiet "$work/s" --events "$work/csv.events"
"$gw" replay --quiet "$work/s" --joints can --events "$work/can.events" 2> "$work/can.err"
[ -s "$work/csv.events" ] || fail "the sponge should raise an event by frame 140"
# The same events (time, frame, kind); the levels may differ in the last digits: the wire carries
# the joints at 1e-4 rad, joints.csv at float precision.
[ "$(cut -d' ' -f1-3 "$work/csv.events")" = "$(cut -d' ' -f1-3 "$work/can.events")" ] ||
  fail "replay --joints can: events differ from the joints.csv replay"
paste -d'\n' "$work/csv.events" "$work/can.events" | sed 's/^/  /' 
! grep -q "not processed" "$work/can.err" || fail "replay --joints can skipped frames: $(cat "$work/can.err")"

"$gw" run --quiet --session "$work/s" --tx-log "$work/run.log"
"$gw" run --quiet --session "$work/s" --can-log "$work/s/can.log" --tx-log "$work/run_log.log"
"$gw" run --quiet --sim --object sponge --seed 7 --frames 140 --tx-log "$work/run_sim.log"

# Joints that stop after frame 69 (t = 2.3 s): frames 71.. are stale (2 frame periods > 50 ms).
mkdir -p "$work/stale"
cp -r "$work/s/." "$work/stale/"
awk '{ t = substr($1, 2, length($1) - 2) + 0; if (t < 2.31) print }' "$work/s/can.log" > "$work/stale/can.log"
"$gw" replay --quiet "$work/stale" --joints can --events "$work/stale.events" 2> "$work/stale.err"
grep -q "69 frames not processed" "$work/stale.err" || fail "stale replay: $(cat "$work/stale.err")"
"$gw" run --quiet --session "$work/stale" --tx-log "$work/run_stale.log"

/usr/bin/python3 - "$work" "$dbc" <<'PY'
import re, sys
import canmatrix, canmatrix.formats
work, dbc = sys.argv[1:3]
db = canmatrix.formats.loadp_flat(dbc)
kinds = {1: "deformed", 2: "contact-lost", 3: "object-fell", 4: "tracking-lost", 5: "calibration-drift"}

import time

def decode(path):
    events, status, meas = [], [], 0
    t0 = None
    for line in open(path):
        m = re.match(r"\((\d+\.\d+)\) can0 ([0-9A-F]{3})#([0-9A-F]*)$", line.strip())
        assert m, line
        t, ident, data = float(m.group(1)), int(m.group(2), 16), bytes.fromhex(m.group(3))
        # Epoch times (the run's wall clock), as candump -l writes; below, times from the start.
        if t0 is None:
            t0 = t
            assert abs(t0 - time.time()) < 3600, (path, "log does not start at the wall clock", t0)
        t -= t0
        d = db.frame_by_id(canmatrix.ArbitrationId(ident)).decode(data)
        if ident == 0x040:
            events.append((int(d["EventFrameIndex"].raw_value), kinds[int(d["EventKind"].raw_value)]))
        elif ident == 0x041:
            bits = {k: int(d[k].raw_value) for k in d if k.startswith("StatusErr")}
            status.append((t, bits))
        elif ident == 0x400:
            meas += 1
    return events, status, meas

text = []
for line in open(f"{work}/csv.events"):
    f = dict(kv.split("=") for kv in line.split())
    text.append((int(f["frame"]), f["event"]))

for name in ("run.log", "run_log.log", "run_sim.log"):
    events, status, meas = decode(f"{work}/{name}")
    assert events == text, (name, events, text)
    assert meas == 140, (name, meas)
    span = status[-1][0] - status[0][0]
    rate = (len(status) - 1) / span
    assert rate >= 10.0 - 1e-6, (name, rate)
    gaps = max(b[0] - a[0] for a, b in zip(status, status[1:]))
    assert gaps <= 0.1 + 1e-6, (name, gaps)
    stale = [t for t, b in status if any(v for k, v in b.items() if "Stale" in k)]
    assert not stale, (name, "joints stale at", stale[:3])
    print(f"{name}: {len(events)} events as the replay, {meas} measurements, heartbeat {rate:.1f} Hz")

events, status, meas = decode(f"{work}/run_stale.log")
assert meas == 71, meas  # frames 0..70 (70 is 33 ms after the last sample)
stale = [t for t, b in status if any(v for k, v in b.items() if "Stale" in k)]
assert stale and min(stale) > 2.3 + 0.05 and len(stale) >= 10, stale
assert all(f <= 70 for f, _ in events), events
print(f"run_stale.log: {meas} measurements, joints-stale from t={min(stale):.1f} s in {len(stale)} status frames")
PY
# can-utils read the logs: log2asc writes one header dated at the first frame's epoch second and
# times relative to it; asc2log reads them back. can-utils 2020.11's asc2log cannot parse the
# date line log2asc writes ("Not able to determine original log file date"), so the absolute
# time is checked in the header and the round trip checks ids, data and every interval (µs).
TZ=UTC log2asc -I "$work/run.log" -O "$work/run.asc" can0
asc2log -I "$work/run.asc" -O "$work/run_back.log" 2>/dev/null
/usr/bin/python3 - "$work/run.log" "$work/run.asc" "$work/run_back.log" <<'PY'
import re, sys, time
log, asc, back = sys.argv[1:4]
def frames(path):
    out = []
    for line in open(path):
        m = re.match(r"\((\d+)\.(\d{6})\) can\d ([0-9A-F]+)#([0-9A-F]*)", line.strip())
        assert m, line
        out.append((int(m.group(1)) * 1000000 + int(m.group(2)), int(m.group(3), 16), m.group(4)))
    return out
a, b = frames(log), frames(back)
assert len(a) == len(b) and len(a) > 100, (len(a), len(b))
assert [(i, d) for _, i, d in a] == [(i, d) for _, i, d in b], "ids or data changed"
assert [t - a[0][0] for t, _, _ in a] == [t - b[0][0] for t, _, _ in b], "intervals changed"
head = [l for l in open(asc) if l.startswith("date ")]
assert len(head) == 1, head
want = time.strftime("%a %b %d %H:%M:%S %Y", time.gmtime(a[0][0] // 1000000))
assert head[0].split(None, 1)[1].strip() == want, (head[0], want)
rel = [float(l.split()[0]) for l in open(asc) if re.match(r"\s+\d+\.\d+ \d", l)]
assert len(rel) == len(a) and rel[0] == 0.0, (len(rel), rel[:2])
assert all(abs(r - (t - a[0][0]) * 1e-6) < 5e-7 for r, (t, _, _) in zip(rel, a)), "asc times"
print(f"log2asc/asc2log: {len(a)} frames, one header ({want} UTC), every interval kept")
PY
echo "run CLI test: OK"
