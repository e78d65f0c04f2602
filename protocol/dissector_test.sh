#!/usr/bin/env bash
# protocol_dissector: the Wireshark dissector protocol/graspwatch.lua, run by tshark, decodes
# the frames of protocol/golden/can_vectors.txt (encoded by the C++ codecs) to the values the
# C++ decoders read back, flags the corrupted frames' CRC (expert info), the repeated counters and
# the counter 15 that AUTOSAR E2E Profile 1 does not allow.
# Two captures of the same frames: the candump -l log itself (tshark 4.0 reads those) and a pcap
# with LINKTYPE_CAN_SOCKETCAN (227), as `tcpdump -i can0` or Wireshark would record.
# Usage: dissector_test.sh graspwatch.lua can_vectors.txt. Exit 77 (skipped) without tshark.
set -euo pipefail
lua=$1
vectors=$2
if ! command -v tshark >/dev/null 2>&1; then
  echo "SKIP: tshark not installed"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

/usr/bin/python3 - "$vectors" "$work" <<'EOF'
import struct, sys
vectors, work = sys.argv[1], sys.argv[2]
log = open(work + "/frames.log", "w")
pcap = open(work + "/frames.pcap", "wb")
pcap.write(struct.pack("<IHHiIII", 0xA1B2C3D4, 2, 4, 0, 0, 65535, 227))  # LINKTYPE_CAN_SOCKETCAN
for line in open(vectors):
    if line.startswith(("#", "@")) or not line.strip():
        continue
    ts, iface, frame = line.split()[:3]
    log.write("%s %s %s\n" % (ts, iface, frame))
    can_id, data = frame.split("#")
    data = bytes.fromhex(data)
    sec, usec = ts.strip("()").split(".")
    # SocketCAN header: can_id in network byte order, length, 3 reserved bytes, 8 data bytes.
    rec = struct.pack(">IB3x", int(can_id, 16), len(data)) + data.ljust(8, b"\0")
    pcap.write(struct.pack("<IIII", int(sec), int(usec), len(rec), len(rec)) + rec)
EOF

/usr/bin/python3 - "$vectors" "$lua" "$work" <<'EOF'
import re, subprocess, sys
vectors, lua, work = sys.argv[1:4]
expected = []  # per frame: (message, outcome, {signal: value})
for line in open(vectors):
    if line.startswith(("#", "@")) or not line.strip():
        continue
    parts = line.split()
    expected.append((parts[3], parts[4], dict(p.split("=", 1) for p in parts[5:])))
signals = sorted({(m, k) for m, _, kv in expected for k in kv})
cols = ["frame.number", "graspwatch.message", "graspwatch.e2e.crc_status", "graspwatch.e2e.repeated",
        "graspwatch.e2e.counter_invalid"]
cols += ["graspwatch.%s.%s" % mk for mk in signals]
# Quaternions: the C++ decoder renormalizes, the DBC (and the dissector) give raw / 8191.
tolerance = lambda name, v: 1.0 / 8191 if name.startswith("ArmOriQ") else 1e-6 * max(1.0, abs(v))
failures = []
for capture in ("frames.log", "frames.pcap"):
    cmd = ["tshark", "-X", "lua_script:" + lua, "-r", work + "/" + capture, "-T", "fields", "-E", "separator=\t",
           "-E", "occurrence=f"]
    for c in cols:
        cmd += ["-e", c]
    run = subprocess.run(cmd, capture_output=True, text=True)
    errors = [l for l in run.stderr.splitlines() if "Running as user" not in l and l.strip()]
    if run.returncode != 0 or errors:
        failures.append("%s: tshark exit %d: %s" % (capture, run.returncode, "; ".join(errors)))
        continue
    rows = [l.split("\t") for l in run.stdout.splitlines()]
    if len(rows) != len(expected):
        failures.append("%s: %d frames dissected, %d expected" % (capture, len(rows), len(expected)))
        continue
    checked = 0
    for row, (msg, outcome, kv) in zip(rows, expected):
        got = dict(zip(cols, row))
        where = "%s frame %s (%s %s)" % (capture, got["frame.number"], msg, outcome)
        if got["graspwatch.message"] != msg:
            failures.append("%s: message %r" % (where, got["graspwatch.message"]))
            continue
        if msg in ("GW_EVENT", "GW_STATUS", "GW_MEASUREMENT"):
            want_crc = "0" if outcome == "crc" else "1"
            if got["graspwatch.e2e.crc_status"] != want_crc:
                failures.append("%s: crc_status %r, want %s" % (where, got["graspwatch.e2e.crc_status"], want_crc))
            rep = got["graspwatch.e2e.repeated"] in ("1", "True", "TRUE")
            if rep != (outcome == "repeated"):
                failures.append("%s: repeated flag %r" % (where, got["graspwatch.e2e.repeated"]))
            # The vectors' only invalid E2E frames carry counter 15 with a correct CRC.
            bad = got["graspwatch.e2e.counter_invalid"] in ("1", "True", "TRUE")
            if bad != (outcome == "invalid"):
                failures.append("%s: counter_invalid flag %r" % (where, got["graspwatch.e2e.counter_invalid"]))
        for name, value in kv.items():
            have = got["graspwatch.%s.%s" % (msg, name)]
            checked += 1
            if value == "none":
                if have != "":
                    failures.append("%s: %s = %r, want no joint" % (where, name, have))
            elif have == "":
                failures.append("%s: %s missing, want %s" % (where, name, value))
            else:
                h = float(int(have, 16)) if have.startswith("0x") else float(have)
                v = float(value)
                if abs(h - v) > tolerance(name, v):
                    failures.append("%s: %s = %s, C++ decoded %s" % (where, name, have, value))
    print("%s: %d frames, %d signal values compared" % (capture, len(rows), checked))
for f in failures:
    print("FAIL:", f)
print("dissector: %d failures" % len(failures))
sys.exit(1 if failures else 0)
EOF
