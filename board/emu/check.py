#!/usr/bin/env python3
"""The board test's checks (scripts/board.sh): reads what the guest left in OUT (bus logs from
candump -L, graspwatch run / handsim output, exit codes) and prints one line per check,
`PASS name: detail` or `FAIL name: detail`. Bus logs are decoded with the host's
`graspwatch monitor` (E2E CRCs and counters); the events on the bus are compared with the host's
`graspwatch replay` of the same session: same kinds in the same order, frame index within +-1,
deformation and intersection levels within LEVEL_TOL."""
import argparse
import os
import re
import statistics
import subprocess

LEVEL_TOL = 0.05       # deformation / intersection level, absolute
FRAME_TOL = 1          # frame index
HAND_PERIOD_MS = 3.0   # Allegro v4
PERIOD_TOL = 0.15      # mean period within 15 % of 3 ms
CPU_FLOOD_FACTOR = 1.5  # CPU of run under the flood <= this x without
STALE_GRACE_S = 0.05 + 0.25  # stale timeout + a frame that was in progress

results = []


def check(name, ok, detail):
    results.append(ok)
    print(f"{'PASS' if ok else 'FAIL'} {name}: {detail}", flush=True)


def read(path, default=""):
    try:
        with open(path, errors="replace") as f:
            return f.read()
    except OSError:
        return default


def rc(out, name):
    t = read(os.path.join(out, name)).strip()
    return int(t) if t.lstrip("-").isdigit() else None


LINE = re.compile(r"^t=([0-9.]+) 0x([0-9A-F]{3}) (\S+)(.*)$")


def monitor(gw, log):
    p = subprocess.run([gw, "monitor", log], capture_output=True, text=True)
    frames, summary, samples, ids = [], {}, {}, {}
    for line in p.stdout.splitlines():
        m = LINE.match(line)
        if m:
            frames.append((float(m.group(1)), int(m.group(2), 16), m.group(3), m.group(4)))
        elif line.startswith("summary:"):
            summary = dict(kv.split("=") for kv in line.split() if "=" in kv)
        elif line.strip().startswith("samples:"):
            samples = dict(kv.split("=") for kv in line.split() if "=" in kv)
        else:
            m2 = re.match(r"^\s+0x([0-9A-F]{3}) (\S+)\s+frames=(\d+) errors=(\d+)", line)
            if m2:
                ids[int(m2.group(1), 16)] = (int(m2.group(3)), int(m2.group(4)))
    return {"rc": p.returncode, "frames": frames, "summary": summary, "samples": samples, "ids": ids,
            "result": "clean" if "result: clean" in p.stdout else "errors"}


def kv_line(text, prefix):
    for line in text.splitlines():
        if line.startswith(prefix):
            return dict(kv.split("=", 1) for kv in line[len(prefix):].split() if "=" in kv)
    return {}


def run_summary(text):
    s = {}
    m = re.search(r"graspwatch run: (\d+) frames, (\d+) processed, (\d+) stale", text)
    if m:
        s["frames"], s["processed"], s["stale"] = map(int, m.groups())
    m = re.search(r"status errors seen: (\S+)", text)
    s["errors_seen"] = m.group(1) if m else "?"
    m = re.search(r"joints: (\d+) samples, (\d+) decode errors", text)
    if m:
        s["samples"], s["joint_decode_errors"] = map(int, m.groups())
    m = re.search(r"bus \S+: rx (\d+), tx (\d+), rx dropped (\d+), tx dropped (\d+), error frames (\d+) "
                  r"\(bus-off (\d+), passive (\d+), warning (\d+), overflow (\d+), restarted (\d+)\)(?:, reopened (\d+))?; "
                  r"cpu ([0-9.]+) s in ([0-9.]+) s", text)
    if m:
        g = m.groups()
        keys = ["rx", "tx", "rx_dropped", "tx_dropped", "error_frames", "bus_off", "passive", "warning", "overflow",
                "restarted", "reopened"]
        for k, v in zip(keys, g[:11]):
            s[k] = int(v) if v is not None else 0
        s["cpu"], s["wall"] = float(g[11]), float(g[12])
    return s


def expected_events(path):
    ev = []
    for line in read(path).splitlines():
        m = re.search(r"frame=(\d+) event=(\S+) deformation_level=([0-9.]+) intersection_level=([0-9.]+)", line)
        if m:
            ev.append((m.group(2), int(m.group(1)), float(m.group(3)), float(m.group(4))))
    return ev


def bus_events(mon):
    ev = []
    for t, fid, name, rest in mon["frames"]:
        if name == "GW_EVENT":
            m = re.search(r"kind=(\S+) level=([0-9.]+) I/O=([0-9.]+) frame=(\d+)", rest)
            if m:
                ev.append((m.group(1), int(m.group(4)), float(m.group(2)), float(m.group(3))))
    return ev


def compare_events(name, expected, got):
    fmt = lambda evs: ", ".join(f"{k}@{f} ({l:.3f}/{i:.3f})" for k, f, l, i in evs) or "none"
    ok = len(expected) == len(got) and len(expected) > 0
    worst_f, worst_l = 0, 0.0
    if ok:
        for (k1, f1, l1, i1), (k2, f2, l2, i2) in zip(expected, got):
            worst_f = max(worst_f, abs(f1 - f2))
            worst_l = max(worst_l, abs(l1 - l2), abs(i1 - i2))
            if k1 != k2 or abs(f1 - f2) > FRAME_TOL or abs(l1 - l2) > LEVEL_TOL or abs(i1 - i2) > LEVEL_TOL:
                ok = False
    check(f"{name}: events on the bus match host replay", ok,
          f"board {fmt(got)}; host {fmt(expected)}; worst frame diff {worst_f}, level diff {worst_l:.3f} "
          f"(tolerance frame +-{FRAME_TOL}, levels +-{LEVEL_TOL})")


def hand_stream(name, mon, hand):
    idx = [t for t, fid, n, r in mon["frames"] if fid == 0x080]
    periods = [b - a for a, b in zip(idx, idx[1:])]
    mean = statistics.mean(periods) * 1e3 if periods else float("nan")
    p99 = sorted(periods)[int(len(periods) * 0.99)] * 1e3 if periods else float("nan")
    on_bus = sum(mon["ids"].get(i, (0, 0))[0] for i in (0x080, 0x084, 0x088, 0x08C))
    sent = int(hand.get("frames_sent", -1))
    ok = (sent == on_bus and int(hand.get("dropped", 1)) == 0 and mon["samples"].get("allegro_overwritten") == "0"
          and abs(mean - HAND_PERIOD_MS) <= HAND_PERIOD_MS * PERIOD_TOL)
    check(f"{name}: hand streams every {HAND_PERIOD_MS:g} ms, no joint frame missed", ok,
          f"sent {sent}, on the bus {on_bus}, dropped {hand.get('dropped')}, overwritten "
          f"{mon['samples'].get('allegro_overwritten')}; INDEX period mean {mean:.2f} ms, p99 {p99:.2f} ms; "
          f"late periods {hand.get('late_ticks')} of {hand.get('ticks')} (max {hand.get('max_late_us')} us)")


def case_stream(name, out, gw, expected, need_events=True):
    mon = monitor(gw, os.path.join(out, f"{name}_bus.log"))
    run_txt = read(os.path.join(out, f"{name}_run.txt"))
    run = run_summary(run_txt)
    hand = kv_line(read(os.path.join(out, f"{name}_hand.txt")), "handsim: ")
    check(f"{name}: graspwatch run and handsim exit 0", rc(out, f"{name}_rc") == 0 and rc(out, f"{name}_hand_rc") == 0,
          f"run {rc(out, f'{name}_rc')}, handsim {rc(out, f'{name}_hand_rc')}; "
          f"{run.get('processed')}/{run.get('frames')} frames processed, {run.get('stale')} stale, "
          f"errors seen {run.get('errors_seen')}")
    s = mon["summary"]
    check(f"{name}: bus log clean (graspwatch monitor)", mon["rc"] == 0 and mon["result"] == "clean",
          f"frames {s.get('frames')}, crc_errors {s.get('crc_errors')}, sequence_errors {s.get('sequence_errors')}, "
          f"losses {s.get('losses')}, malformed {s.get('malformed')}")
    if need_events:
        compare_events(name, expected, bus_events(mon))
    hand_stream(name, mon, hand)
    return mon, run, hand


def case_stale(out, gw, scale):
    mon = monitor(gw, os.path.join(out, "stale_bus.log"))
    run = run_summary(read(os.path.join(out, "stale_run.txt")))
    poses = [t for t, fid, n, r in mon["frames"] if 0x080 <= fid <= 0x08F]
    if not poses:
        check("stale: joint stream stops", False, "no FINGER_POSE frame on vcan0")
        return
    stop = poses[-1]
    after = [(t, n, r) for t, fid, n, r in mon["frames"] if t > stop + STALE_GRACE_S]
    status = [r for t, n, r in after if n == "GW_STATUS"]
    flagged = [r for r in status if re.search(r"errors=\S*joints-stale", r)]
    ours = [n for t, n, r in after if n in ("GW_EVENT", "GW_MEASUREMENT")]
    check("stale: heartbeats flag joints-stale after the stream stops", len(status) >= 3 and len(flagged) == len(status),
          f"{len(flagged)} of {len(status)} heartbeats later than {STALE_GRACE_S:.2f} s after the last pose flag it")
    check("stale: no events or measurements after the stream stops", not ours and run.get("stale", 0) > 0
          and rc(out, "stale_rc") == 0,
          f"{len(ours)} event/measurement frames after; run: {run.get('processed')} processed, {run.get('stale')} stale, "
          f"exit {rc(out, 'stale_rc')}")


def case_link(out, gw):
    mon = monitor(gw, os.path.join(out, "link_bus.log"))
    run = run_summary(read(os.path.join(out, "link_run.txt")))
    marks = {r.strip(): t for t, fid, n, r in mon["frames"] if fid == 0x7EE}
    down = next((t for t, fid, n, r in mon["frames"] if fid == 0x7EE and "01" in r), None)
    upt = next((t for t, fid, n, r in mon["frames"] if fid == 0x7EE and "02" in r), None)
    if down is None or upt is None:
        check("link: can1 down and up", False, f"markers not on the bus ({marks})")
        return
    during = [n for t, fid, n, r in mon["frames"] if down + 0.01 < t < upt - 0.01 and n.startswith("GW_")]
    after_status = [r for t, fid, n, r in mon["frames"] if t > upt and n == "GW_STATUS"]
    after_meas = [t for t, fid, n, r in mon["frames"] if t > upt and n == "GW_MEASUREMENT"]
    can_flag = [r for r in after_status if re.search(r"errors=\S*can", r)]
    last_clean = bool(after_status) and not re.search(r"errors=\S*can", after_status[-1])
    s = mon["summary"]
    check("link: graspwatch run survives can1 down/up and resumes", rc(out, "link_rc") == 0 and len(after_status) >= 3
          and len(after_meas) >= 3 and not during,
          f"down {upt - down:.2f} s; {len(during)} frames of ours while down, {len(after_status)} heartbeats and "
          f"{len(after_meas)} measurements after up; run exit {rc(out, 'link_rc')}, "
          f"{run.get('processed')}/{run.get('frames')} processed")
    check("link: the outage is reported (can error bit) and clears", bool(can_flag) and last_clean
          and s.get("crc_errors") == "0",
          f"{len(can_flag)} heartbeats after up flag 'can', last one {'clean' if last_clean else 'still flagged'}; "
          f"frames lost while down (E2E counter gaps): {s.get('lost')}, crc_errors {s.get('crc_errors')}; "
          f"run: tx dropped {run.get('tx_dropped')}, errors seen {run.get('errors_seen')}")


def calibration(text):
    """camera_T_base (16 numbers) and the 'vs the session's rig' mm / deg from calibrate's output."""
    m = re.search(r"camera_T_base: \[([^\]]*)\]", text)
    values = [float(v) for v in m.group(1).replace(",", " ").split()] if m else []
    vs = re.search(r"vs the session's rig\.yaml camera_T_base: ([0-9.]+) mm, ([0-9.]+) deg", text)
    return values, (float(vs.group(1)), float(vs.group(2))) if vs else None


def case_calibrate(out, host_file):
    guest = read(os.path.join(out, "calibrate_out.txt"))
    got, vs = calibration(guest)
    want, _ = calibration(read(host_file))
    diff = max((abs(a - b) for a, b in zip(got, want)), default=None) if len(got) == 16 == len(want) else None
    check("calibrate: the board found by libapriltag on arm64, the rig within 2 mm / 0.3 deg of the truth",
          rc(out, "calibrate_rc") == 0 and vs is not None and vs[0] <= 2.0 and vs[1] <= 0.3,
          f"exit {rc(out, 'calibrate_rc')}, vs the session's rig: {vs[0] if vs else '?'} mm, {vs[1] if vs else '?'} deg")
    check("calibrate: the same camera_T_base as the host's", diff is not None and diff <= 1e-4,
          f"largest element difference {diff} (limit 1e-4; 16 elements each: {len(got)} / {len(want)})")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--expected", required=True)
    ap.add_argument("--guest-rc", required=True)
    ap.add_argument("--monitor", required=True, help="the host's graspwatch")
    ap.add_argument("--scale", type=float, default=1.0)
    ap.add_argument("--cases", default="main stale link flood calibrate")
    ap.add_argument("--host-calibrate", default="", help="the host's graspwatch calibrate output")
    a = ap.parse_args()
    cases = a.cases.split()
    check("boot: the guest ran every case", a.guest_rc == "0", f"guest exit {a.guest_rc} (98: no exit line)")
    expected = expected_events(a.expected)
    main_run = None
    if "main" in cases:
        _, main_run, _ = case_stream("main", a.out, a.monitor, expected)
    if "stale" in cases:
        case_stale(a.out, a.monitor, a.scale)
    if "link" in cases:
        case_link(a.out, a.monitor)
    if "calibrate" in cases:
        case_calibrate(a.out, a.host_calibrate)
    if "flood" in cases:
        _, run, hand = case_stream("flood", a.out, a.monitor, expected)
        joint_frames = 4 * run.get("samples", 0)
        foreign = max(0, run.get("rx", 0) - joint_frames)
        wall = run.get("wall", 0.0) or 1.0
        rate = foreign / wall
        ok = (main_run is not None and "cpu" in run and "cpu" in main_run
              and run["cpu"] <= CPU_FLOOD_FACTOR * main_run["cpu"] and run.get("rx_dropped", 1) == 0
              and run.get("overflow", 1) == 0)
        check("flood: CPU bounded, no receive drops", ok,
              f"run cpu {run.get('cpu')} s under the flood vs {main_run.get('cpu') if main_run else '?'} s without "
              f"(limit x{CPU_FLOOD_FACTOR}); ~{foreign} foreign frames received ({rate:.0f}/s, "
              f"{rate * 125 / 1e6 * 100:.0f}% of a 1 Mbit/s bus), rx dropped {run.get('rx_dropped')}, "
              f"overflow {run.get('overflow')}")


if __name__ == "__main__":
    main()
