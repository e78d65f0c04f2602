#!/usr/bin/python3
"""Cross-check of CandumpLogBus against python-can (Debian python3-can, /usr/bin/python3).

Runs the C++ writer (candump_pycan_writer), which writes a candump log through CandumpLogBus and
a plain list of the frames it sent; reads the log with can.CanutilsLogReader, an independent
parser, and checks every frame's timestamp, id, flags (extended, RTR, FD, BRS, ESI, error) and
data against the list. Exit 0 when all agree.

Usage: pycan_crosscheck_test.py <candump_pycan_writer> <work dir>
"""
import os
import subprocess
import sys

import can


def main():
    writer, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    log = os.path.join(work, "pycan.log")
    expected = os.path.join(work, "pycan_expected.txt")
    subprocess.run([writer, log, expected], check=True)
    want = []
    with open(expected) as f:
        for line in f:
            t, i, ext, rtr, fd, brs, esi, err, n, data = line.split()
            want.append(dict(t=int(t), id=int(i, 16), ext=ext == "1", rtr=rtr == "1", fd=fd == "1",
                             brs=brs == "1", esi=esi == "1", err=err == "1", len=int(n),
                             data=b"" if data == "-" else bytes.fromhex(data)))
    got = list(can.CanutilsLogReader(log))
    problems = []
    if len(got) != len(want):
        problems.append(f"python-can read {len(got)} frames, the writer sent {len(want)}")
    kinds = set()
    for k, (m, w) in enumerate(zip(got, want)):
        where = f"frame {k} (line {k + 1})"
        if round(m.timestamp * 1e6) != w["t"]:
            problems.append(f"{where}: timestamp {m.timestamp!r} != {w['t']} us")
        if w["err"]:
            kinds.add("error")
            if not m.is_error_frame:
                problems.append(f"{where}: expected an error frame")
            continue
        if m.is_error_frame:
            problems.append(f"{where}: unexpected error frame")
        kinds.add("fd" if w["fd"] else "rtr" if w["rtr"] else "ext" if w["ext"] else "std")
        checks = [("id", m.arbitration_id, w["id"]), ("extended", m.is_extended_id, w["ext"]),
                  ("rtr", m.is_remote_frame, w["rtr"]), ("fd", m.is_fd, w["fd"]),
                  ("brs", m.bitrate_switch, w["brs"]), ("esi", m.error_state_indicator, w["esi"]),
                  ("dlc", m.dlc, w["len"])]
        if not w["rtr"]:
            checks.append(("data", bytes(m.data), w["data"]))
        if m.channel != "vcan0":
            problems.append(f"{where}: channel {m.channel!r}")
        for name, a, b in checks:
            if a != b:
                problems.append(f"{where}: {name} {a!r} != {b!r}")
    if kinds != {"std", "ext", "rtr", "fd", "error"}:
        problems.append(f"not every kind was checked: {sorted(kinds)}")
    for p in problems[:20]:
        print(p)
    print(f"python-can cross-check: {len(got)} frames, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
