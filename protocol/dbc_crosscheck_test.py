#!/usr/bin/python3
"""Independent cross-check of the C++ codecs against protocol/graspwatch.dbc.

Usage: dbc_crosscheck_test.py PROTOCOL_GOLDEN GRASPWATCH_DBC

Runs protocol_golden (frames encoded by the project, one JSON object per line: candump line,
the values given to the encoder, the values the project's decoder read back), decodes each
candump line with canmatrix (Debian python3-canmatrix) using the DBC, and asserts:
  - canmatrix's physical value of every signal equals the C++ decoder's (the quaternion within
    one count: the C++ decoder renormalizes it),
  - it is within half a count (the signal factor / 2) of the value given to the encoder,
  - every DBC signal of the frame was compared, every DBC message was exercised,
  - for E2E frames (attribute GwE2eDataId) the AUTOSAR E2E Profile 1 CRC recomputed here with
    crcmod (Debian python3-crcmod: CRC-8 poly 0x1D, init 0, no xorout) over [data id LE,
    bytes 1..7] equals byte 0 and the counter is 0..14.
Run with /usr/bin/python3: the python3 on PATH may not see Debian's packages.
"""
import json
import re
import subprocess
import sys
import warnings

warnings.filterwarnings("ignore")
import canmatrix  # noqa: E402
import canmatrix.formats  # noqa: E402
import crcmod  # noqa: E402

CANDUMP = re.compile(r"^\((\d+\.\d+)\) (\S+) ([0-9A-F]{3}|[0-9A-F]{8})#([0-9A-F]*)$")


P01_CRC = crcmod.mkCrcFun(0x11D, initCrc=0, rev=False, xorOut=0)


def main():
    golden, dbc_path = sys.argv[1], sys.argv[2]
    assert P01_CRC(b"123456789") == 0x37
    db = canmatrix.formats.loadp_flat(dbc_path)
    out = subprocess.run([golden], check=True, capture_output=True, text=True).stdout
    failures = []
    seen = set()
    frames = 0
    for line in out.splitlines():
        rec = json.loads(line)
        m = CANDUMP.match(rec["candump"])
        if not m:
            failures.append("not a candump line: %r" % rec["candump"])
            continue
        can_id = int(m.group(3), 16)
        data = bytes.fromhex(m.group(4))
        frame = db.frame_by_id(canmatrix.ArbitrationId(can_id))
        if frame is None:
            failures.append("0x%03X: not in the DBC" % can_id)
            continue
        frames += 1
        seen.add(frame.name)
        if len(data) != frame.size:
            failures.append("%s: %d bytes, DBC says %d" % (frame.name, len(data), frame.size))
        decoded = frame.decode(data)
        signals = {s.name: s for s in frame.signals}
        if set(rec["decoded"]) != set(signals):
            failures.append("%s: C++ gave %s, DBC has %s" % (frame.name, sorted(rec["decoded"]), sorted(signals)))
        for name, cpp in rec["decoded"].items():
            if name not in decoded:
                continue
            phys = float(decoded[name].phys_value)
            factor = float(signals[name].factor)
            tol = factor if name.startswith("ArmOriQ") else 1e-6 * max(1.0, abs(phys))
            if abs(phys - cpp) > tol:
                failures.append("%s.%s: canmatrix %r != C++ %r" % (frame.name, name, phys, cpp))
        for name, given in rec["input"].items():
            phys = float(decoded[name].phys_value)
            factor = float(signals[name].factor)
            if abs(phys - given) > factor / 2 + 1e-6 * max(1.0, abs(given)):
                failures.append("%s.%s: canmatrix %r, encoder was given %r" % (frame.name, name, phys, given))
        data_id = frame.attributes.get("GwE2eDataId")
        if data_id is not None:
            did = int(data_id)
            crc = P01_CRC(bytes([did & 0xFF, did >> 8]) + data[1:8])
            crc_signal = [s.name for s in frame.signals if s.name.endswith("Crc") and s.start_bit == 0]
            if len(crc_signal) != 1 or crc != data[0] or int(decoded[crc_signal[0]].raw_value) != crc:
                failures.append("%s: CRC byte 0x%02X, recomputed 0x%02X" % (frame.name, data[0], crc))
            if data[1] & 0x0F > 14:
                failures.append("%s: E2E counter %d, Profile 1 counts 0..14" % (frame.name, data[1] & 0x0F))
    missing = {f.name for f in db.frames} - seen
    if missing:
        failures.append("DBC messages never exercised: %s" % sorted(missing))
    for f in failures:
        print("FAIL:", f)
    print("dbc cross-check: %d frames of %d DBC messages decoded by canmatrix, %d failures"
          % (frames, len(seen), len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
