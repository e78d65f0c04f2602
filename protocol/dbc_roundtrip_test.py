#!/usr/bin/python3
"""protocol/graspwatch.dbc as stock tools read it: canmatrix round trips lose nothing.

Usage: dbc_roundtrip_test.py GRASPWATCH_DBC WORK_DIR   (run with /usr/bin/python3: Debian's
python3-canmatrix and python3-lxml, which its ARXML and KCD formats need)

Checks, on the DBC as canmatrix (Debian 0.9.5) reads it:
  1. no signal name is used twice on the bus (ARXML keys types, compu methods and units by
     signal name: a reused name made canmatrix give one message's start bit, length and scale
     to another's signal);
  2. every signal's [min|max] is encodable: raw_min * factor + offset <= min <= max <=
     raw_max * factor + offset, in exact decimal arithmetic;
  3. DBC -> ARXML -> DBC and DBC -> KCD -> DBC keep every message (id, extended, size) and
     every signal (name, start bit, length, byte order, signedness, factor, offset, min, max,
     unit), each through the DBC writer and reader again at the end.

What is excluded, and why (all of it canmatrix 0.9.5's writers or readers, not the DBC):
  ARXML (canmatrix writes AUTOSAR 3.2.3; its AUTOSAR 4 reader raises on the UNIT-REF its own
  AUTOSAR 4 writer emits, so 4.x cannot round-trip at all):
    - signedness, min, max: the 3.2.3 writer emits INTEGER-TYPEs without LOWER-LIMIT /
      UPPER-LIMIT (marked TODO in canmatrix), so the reader has no limits and no sign; it
      derives an unsigned raw range. Not compared.
    - unit: the UNIT elements are written, but no COMPU-METHOD refers to them ("missing:
      UNIT-REF" in canmatrix), so the reader finds none. Not compared.
    - factor and offset are written with "%g" (6 significant digits): compared against the
      DBC's value rounded to 6 significant digits (the quaternion's 1/8191 and the Allegro's
      333.3/65536 need more).
    - frame names: the reader names a frame after its FRAME-TRIGGERING, "FRAME_<name>";
      compared with that prefix removed. Messages are matched by CAN id.
  KCD:
    - factor ("slope") is written with "%g": compared to 6 significant digits, as above.
    - max is not written when it is 0 or 1 (canmatrix treats those as the format's default)
      and min not when 0; the reader then derives them from the raw range. For those signals
      the bound is not compared; every other min / max is written with 16 significant digits
      and compared at that precision.
Everything else is compared exactly.
"""
import decimal
import logging
import os
import sys
import warnings

warnings.filterwarnings("ignore")
logging.disable(logging.CRITICAL)
import canmatrix  # noqa: E402
import canmatrix.formats  # noqa: E402

D = decimal.Decimal


def sig6(x):
    return D("%g" % D(x))


def sig16(x):
    return D("{:.16g}".format(D(x)))


def raw_range(s):
    if s.is_signed:
        return -(1 << (s.size - 1)), (1 << (s.size - 1)) - 1
    return 0, (1 << s.size) - 1


def frames_by_id(db):
    return {(f.arbitration_id.id, f.arbitration_id.extended): f for f in db.frames}


def compare(fmt, ref, back, excluded, problems):
    """Compares `back` (after the round trip) with `ref`; `excluded(attr, signal)` says which
    attributes the format cannot carry (see the module comment)."""
    a, b = frames_by_id(ref), frames_by_id(back)
    if set(a) != set(b):
        problems.append("%s: messages %s, after the round trip %s" % (fmt, sorted(a), sorted(b)))
    compared = 0
    for key, fa in a.items():
        fb = b.get(key)
        if fb is None:
            continue
        name_b = fb.name[len("FRAME_"):] if fmt == "arxml" and fb.name.startswith("FRAME_") else fb.name
        if name_b != fa.name or fb.size != fa.size:
            problems.append("%s: 0x%X %s (%d bytes) came back as %s (%d bytes)"
                            % (fmt, key[0], fa.name, fa.size, fb.name, fb.size))
        sa = {s.name: s for s in fa.signals}
        sb = {s.name: s for s in fb.signals}
        if set(sa) != set(sb):
            problems.append("%s: %s signals %s, after the round trip %s" % (fmt, fa.name, sorted(sa), sorted(sb)))
        for name, s in sa.items():
            t = sb.get(name)
            if t is None:
                continue
            checks = [("start_bit", s.start_bit, t.start_bit), ("size", s.size, t.size),
                      ("is_little_endian", s.is_little_endian, t.is_little_endian),
                      ("is_signed", s.is_signed, t.is_signed),
                      ("factor", D(s.factor), D(t.factor)), ("offset", D(s.offset), D(t.offset)),
                      ("min", D(s.min), D(t.min)), ("max", D(s.max), D(t.max)),
                      ("unit", s.unit or "", t.unit or "")]
            for attr, want, have in checks:
                rule = excluded(attr, s)
                if rule == "skip":
                    continue
                if rule is not None:
                    want = rule(want)
                compared += 1
                if want != have:
                    problems.append("%s: %s.%s %s: %r, after the round trip %r" % (fmt, fa.name, name, attr, want, have))
    return compared


def arxml_excluded(attr, s):
    if attr in ("is_signed", "min", "max", "unit"):
        return "skip"
    if attr in ("factor", "offset"):
        return sig6
    return None


def kcd_excluded(attr, s):
    if attr == "factor":
        return sig6
    if attr == "max":
        return "skip" if D(s.max) in (0, 1) else sig16
    if attr == "min":
        return "skip" if D(s.min) == 0 else sig16
    return None


def main():
    dbc, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    problems = []
    db = canmatrix.formats.loadp_flat(dbc)
    signals = [(f.name, s) for f in db.frames for s in f.signals]
    if len(db.frames) < 10 or len(signals) < 55:
        problems.append("only %d messages, %d signals read from %s" % (len(db.frames), len(signals), dbc))

    # 1. Unique signal names.
    seen = {}
    for frame, s in signals:
        if s.name in seen:
            problems.append("signal name %s in both %s and %s" % (s.name, seen[s.name], frame))
        seen.setdefault(s.name, frame)

    # 2. Encodable ranges.
    for frame, s in signals:
        lo, hi = raw_range(s)
        f, o = D(s.factor), D(s.offset)
        enc_lo, enc_hi = min(lo * f + o, hi * f + o), max(lo * f + o, hi * f + o)
        if not (enc_lo <= D(s.min) <= D(s.max) <= enc_hi):
            problems.append("%s.%s: [%s|%s] outside the encodable [%s|%s]" % (frame, s.name, s.min, s.max, enc_lo, enc_hi))

    # 3. Round trips, back to DBC at the end.
    counts = {}
    for fmt, options, excluded in (("arxml", {}, arxml_excluded), ("kcd", {}, kcd_excluded)):
        path = os.path.join(work, "graspwatch." + fmt)
        canmatrix.formats.dumpp({"": db}, path, **options)
        back_dbc = os.path.join(work, "graspwatch_from_%s.dbc" % fmt)
        canmatrix.formats.dumpp({"": canmatrix.formats.loadp_flat(path)}, back_dbc)
        back = canmatrix.formats.loadp_flat(back_dbc)
        counts[fmt] = compare(fmt, db, back, excluded, problems)
    # The comparison itself can fail: the DBC writer and reader alone keep everything.
    plain = os.path.join(work, "graspwatch_again.dbc")
    canmatrix.formats.dumpp({"": db}, plain)
    counts["dbc"] = compare("dbc", db, canmatrix.formats.loadp_flat(plain), lambda attr, s: None, problems)

    for p in problems:
        print("FAIL:", p)
    print("dbc round trips: %d messages, %d signals, unique names; values compared: arxml %d, kcd %d, dbc %d; "
          "%d problems" % (len(db.frames), len(signals), counts["arxml"], counts["kcd"], counts["dbc"], len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
