#!/usr/bin/env bash
# End to end through the CLI on a short simulated session: sim -> replay (CSV, events) ->
# convert to .gwrec -> replay again (the same frames must give the same CSV, byte for byte) ->
# evaluate (JSON checked against the CSV) -> report (a PNG) -> convert back to a folder; and
# bad input (missing folder, truncated .gwrec, missing camera.yaml) fails with a message.
# Usage: session_cli_test.sh GRASPWATCH WORK_DIR
set -euo pipefail
gw="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$gw" sim --quiet --out "$work/s" --object sponge --frames 140 --seed 7
[ -f "$work/s/camera.yaml" ] && [ -f "$work/s/truth.csv" ] || fail "sim wrote no session"
[ "$(grep -vc '^#' "$work/s/depth.txt")" -eq 140 ] || fail "depth.txt should list 140 frames"

"$gw" replay --quiet "$work/s" --csv "$work/a.csv" --events "$work/a.events"
[ "$(wc -l < "$work/a.csv")" -eq 141 ] || fail "replay CSV: header + 140 rows expected"
head -1 "$work/a.csv" | grep -q '^frame,timestamp,H,O,I,O_minus_I,curvature_mean,deformation_level' ||
  fail "replay CSV header"

# The bus view of the same replay: canmatrix (an independent DBC decoder) reads the candump log
# and must agree with the event lines and the CSV.
"$gw" replay --quiet "$work/s" --events "$work/a2.events" --candump "$work/bus.log"
/usr/bin/python3 - "$work/bus.log" "$work/a2.events" "$work/a.csv" "$(dirname "$0")/../../protocol/graspwatch.dbc" <<'PY'
import csv, re, sys
import canmatrix, canmatrix.formats
log, events, table, dbc = sys.argv[1:5]
db = canmatrix.formats.loadp_flat(dbc)
kinds = {1: "deformed", 2: "contact-lost", 3: "object-fell", 4: "tracking-lost", 5: "calibration-drift"}
rows = list(csv.DictReader(open(table)))
bus_events, measurements = [], []
import time
stamps = []
for line in open(log):
    m = re.match(r"\((\d+\.\d+)\) can0 ([0-9A-F]{3})#([0-9A-F]*)$", line.strip())
    assert m, line
    stamps.append(float(m.group(1)))
    ident, data = int(m.group(2), 16), bytes.fromhex(m.group(3))
    d = db.frame_by_id(canmatrix.ArbitrationId(ident)).decode(data)
    if ident == 0x040:
        bus_events.append((int(d["EventFrameIndex"].raw_value), kinds[int(d["EventKind"].raw_value)],
                           float(d["EventDeformationLevel"].phys_value)))
    elif ident == 0x400:
        measurements.append(int(d["MeasFsmState"].raw_value))
text_events = []
for line in open(events):
    f = dict(kv.split("=") for kv in line.split())
    text_events.append((int(f["frame"]), f["event"], float(f["deformation_level"])))
# The simulated session starts at 0 s: the log is on epoch time from the replay's wall clock,
# each measurement at its frame's session time after the first.
assert abs(stamps[0] - time.time()) < 3600, ("log not on epoch time", stamps[0])
meas_t = [t for t, l in zip(stamps, open(log)) if " 400#" in l]
assert all(abs((t - meas_t[0]) - (float(r["timestamp"]) - float(rows[0]["timestamp"]))) < 2e-6
           for t, r in zip(meas_t, rows)), "measurement times != session times"
assert len(measurements) == len(rows), (len(measurements), len(rows))
assert measurements == [int(r["fsm_state"]) for r in rows], "FSM state on the bus != CSV"
assert [(a, b) for a, b, _ in bus_events] == [(a, b) for a, b, _ in text_events], (bus_events, text_events)
# The text has 3 decimals (±0.0005), the bus 0.00025 steps (±0.000125).
assert all(abs(x[2] - y[2]) <= 0.000625 + 1e-9 for x, y in zip(bus_events, text_events))
assert bus_events, "the sponge should raise an event by frame 140"
print("candump log decoded by canmatrix agrees:", len(measurements), "measurements,", len(bus_events), "events")
PY

"$gw" convert --quiet "$work/s" "$work/s.gwrec"
"$gw" replay --quiet "$work/s.gwrec" --csv "$work/b.csv"
cmp "$work/a.csv" "$work/b.csv" || fail "folder and .gwrec replays differ"
"$gw" convert --quiet "$work/s.gwrec" "$work/back"
"$gw" replay --quiet "$work/back" --csv "$work/c.csv"
cmp "$work/a.csv" "$work/c.csv" || fail "folder -> gwrec -> folder replay differs"

"$gw" evaluate --json "$work/s" "$work/s.gwrec" > "$work/eval.json" 2>/dev/null
/usr/bin/python3 - "$work/eval.json" "$work/a.csv" <<'PY'
import csv, json, sys
e = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
# The independent count: FSM 'deformed' vs truth 'deformed', frame by frame (Eq. 16-18).
tp = sum(r["fsm"] == "deformed" and r["truth_deformed"] == "1" for r in rows)
tn = sum(r["fsm"] != "deformed" and r["truth_deformed"] == "0" for r in rows)
s = e["sessions"][0]
assert e["rule"] == "truth", e["rule"]
assert set(e["objects"]) == {"sponge"}, e["objects"].keys()
assert e["objects"]["sponge"]["sessions"] == 2
assert e["overall"]["tp"] == 2 * tp and e["overall"]["tn"] == 2 * tn, (e["overall"], tp, tn)
assert s["frames"] == 140 and s["scored"] == 140, s
assert tp > 0, "the sponge should be deformed by frame 140"
assert e["sessions"][0]["accuracy"] == e["sessions"][1]["accuracy"]
for k in ("sensitivity", "specificity", "accuracy", "onset_latency_frames", "false_deformation_events"):
    assert k in e["objects"]["sponge"], k
print("evaluate JSON agrees with the replay CSV: tp", tp, "tn", tn)
PY

"$gw" report "$work/s" -o "$work/r.png" > /dev/null
[ "$(head -c 4 "$work/r.png" | od -An -c | tr -d ' ')" = "211PNG" ] || fail "report did not write a PNG"
# With the tracker on: its panel (gamma, Gamma), and the CSV's tracker columns filled.
printf 'tracker:\n  enabled: true\n' > "$work/tracker.yaml"
"$gw" report -c "$work/tracker.yaml" "$work/s" -o "$work/t.png" > /dev/null
[ "$(head -c 4 "$work/t.png" | od -An -c | tr -d ' ')" = "211PNG" ] || fail "report with the tracker did not write a PNG"
awk -F, 'NR > 2 && $33 == "" { bad = 1 } END { exit bad }' "$work/t.csv" || fail "tracker columns empty after the first frame"

# Bad input: a clear message and a non-zero exit, never a crash.
if "$gw" replay "$work/nowhere" 2> "$work/err1"; then fail "replay of a missing folder succeeded"; fi
grep -q "nowhere" "$work/err1" || fail "missing-folder message should name it: $(cat "$work/err1")"
# A path longer than a status message: the message keeps the path's end, which names the folder.
deep="$work/$(printf 'deep-folder-%02d/' $(seq 1 12))nowhere"
if "$gw" replay "$deep" 2> "$work/err1b"; then fail "replay of a missing deep folder succeeded"; fi
grep -q "deep-folder-12/nowhere does not exist" "$work/err1b" ||
  fail "a long missing path's message should keep its end: $(cat "$work/err1b")"
# The checksum trailer, read by an independent implementation (Python's zlib, the layout of
# drivers/recording/gwrec_checksum.h); then one flipped byte in the middle is refused, named.
/usr/bin/python3 - "$work/s.gwrec" <<'PY'
import struct, sys, zlib
b = open(sys.argv[1], "rb").read()
assert b[-8:] == b"GWRCSUMS", "no trailer magic"
fb, sec, n, ver, tcrc = struct.unpack_from("<QIIII", b, len(b) - 32)
assert ver == 1 and len(b) == fb + 4 * n + 32 and n == (fb + sec - 1) // sec, (fb, sec, n, ver)
assert tcrc == zlib.crc32(b[fb:len(b) - 12]), "trailer CRC"
for k in range(n):
    (want,) = struct.unpack_from("<I", b, fb + 4 * k)
    assert zlib.crc32(b[k * sec:min((k + 1) * sec, fb)]) == want, "section %d" % k
assert b[4:8] == b"GWRC"
PY
cp "$work/s.gwrec" "$work/flip.gwrec"
size=$(stat -c %s "$work/flip.gwrec"); at=$((size / 2))
printf '\x5a' | dd of="$work/flip.gwrec" bs=1 seek=$at conv=notrunc status=none
if cmp -s "$work/s.gwrec" "$work/flip.gwrec"; then
  printf '\xa5' | dd of="$work/flip.gwrec" bs=1 seek=$at conv=notrunc status=none
fi
if "$gw" replay "$work/flip.gwrec" 2> "$work/err2f"; then fail "a .gwrec with a flipped byte replayed"; fi
grep -qE "flip.gwrec: bytes [0-9]+\.\.[0-9]+ corrupt \(CRC-32 of section [0-9]+/[0-9]+\)" "$work/err2f" ||
  fail "flipped byte not named by its section: $(cat "$work/err2f")"
head -c 5000 "$work/s.gwrec" > "$work/t.gwrec"
if "$gw" replay "$work/t.gwrec" 2> "$work/err2"; then fail "truncated .gwrec replayed"; fi
[ -s "$work/err2" ] || fail "no message for a truncated .gwrec"
cp -r "$work/s" "$work/nocam"; rm "$work/nocam/camera.yaml"
if "$gw" evaluate "$work/nocam" > /dev/null 2> "$work/err3"; then fail "evaluate without camera.yaml succeeded"; fi
grep -q "camera.yaml" "$work/err3" || fail "missing camera.yaml not named: $(cat "$work/err3")"
if "$gw" sim --out "$work/s" --frames 2 2> "$work/err4"; then fail "sim overwrote a non-empty folder"; fi
echo "session CLI: all checks passed"
rm -rf "$work"
