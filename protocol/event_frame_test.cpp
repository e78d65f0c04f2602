#include "protocol/event_frame.h"

#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "testing/says.h"

namespace gw::can {
namespace {

using ::gw::testing::Says;

WireEvent Event(WireEventKind kind, float d, float io, std::uint32_t frame) {
  WireEvent e;
  e.kind = kind;
  e.deformation_level = d;
  e.intersection_level = io;
  e.frame = frame;
  return e;
}

// contact lost, counter 3, d 0.5 (2000 = 0x7D0), I/O 0.25 (1000 = 0x3E8), frame 0x123456.
// byte1 = kind 2 << 4 | counter 3; bytes 2..4 = 0x3E8 << 12 | 0x7D0 = D0 87 3E; E2E Profile 1
// CRC (crcmod: CRC-8 poly 0x1D, init 0, no xorout) of 01 47 23 D0 87 3E 56 34 12 = 0x03.
const CanFrame kGolden{0x040, 8, false, {0x03, 0x23, 0xD0, 0x87, 0x3E, 0x56, 0x34, 0x12}};

TEST_CASE("golden event frame") {
  CanFrame f;
  REQUIRE(EncodeEvent(Event(WireEventKind::kContactLost, 0.5f, 0.25f, 0x123456), 3, 0x040, f).ok());
  CHECK(f.id == 0x040);
  CHECK(f.len == 8);
  for (int i = 0; i < 8; ++i) CHECK(f.data[i] == kGolden.data[i]);
  E2eReceiver rx;
  EventMessage m;
  REQUIRE(DecodeEvent(kGolden, 0x040, rx, m).ok());
  CHECK(m.event.kind == WireEventKind::kContactLost);
  CHECK(m.event.deformation_level == doctest::Approx(0.5f));
  CHECK(m.event.intersection_level == doctest::Approx(0.25f));
  CHECK(m.event.frame == 0x123456);
  CHECK(m.e2e.counter == 3);
}

TEST_CASE("round trip of every kind and level grid; frame index mod 2^24") {
  E2eSender tx;
  E2eReceiver rx;
  const WireEventKind kinds[] = {WireEventKind::kDeformed, WireEventKind::kContactLost, WireEventKind::kObjectFell,
                             WireEventKind::kTrackingLost, WireEventKind::kCalibrationDrift};
  int n = 0;
  for (WireEventKind k : kinds) {
    for (int i = 0; i <= 40; ++i) {
      const float d = i / 40.0f;
      const float io = 1.0f - d * 0.999f;
      const std::uint32_t frame = 0x01000000u + static_cast<std::uint32_t>(n * 977);
      CanFrame f;
      REQUIRE(EncodeEvent(Event(k, d, io, frame), tx.Next(), 0x040, f).ok());
      EventMessage m;
      REQUIRE(DecodeEvent(f, 0x040, rx, m).ok());
      CHECK(m.event.kind == k);
      CHECK(std::abs(m.event.deformation_level - d) <= 0.000125f + 1e-6f);
      CHECK(std::abs(m.event.intersection_level - io) <= 0.000125f + 1e-6f);
      CHECK(m.event.frame == (frame & 0xFFFFFFu));
      CHECK(m.e2e.lost_before == 0);
      ++n;
    }
  }
  CHECK(rx.counters().accepted == static_cast<std::uint32_t>(n));
}

TEST_CASE("wrong len, bad CRC, counter jump, repeat, ranges: each reported") {
  E2eReceiver rx;
  EventMessage m;
  CanFrame f = kGolden;
  f.len = 7;
  CHECK(Says(DecodeEvent(f, 0x040, rx, m), "len 7"));
  f = kGolden;
  f.id = 0x041;
  CHECK(Says(DecodeEvent(f, 0x040, rx, m), "expected 0x040"));
  f = kGolden;
  f.data[6] ^= 0x01;
  const Status crc = DecodeEvent(f, 0x040, rx, m);
  CHECK(crc.code() == StatusCode::kDataLoss);
  CHECK(Says(crc, "CRC"));
  CHECK(rx.counters().crc_errors == 1);
  REQUIRE(DecodeEvent(kGolden, 0x040, rx, m).ok());  // counter 3
  CHECK(Says(DecodeEvent(kGolden, 0x040, rx, m), "repeated"));
  CanFrame j;
  REQUIRE(EncodeEvent(Event(WireEventKind::kDeformed, 0.1f, 0.2f, 9), 6, 0x040, j).ok());
  REQUIRE(DecodeEvent(j, 0x040, rx, m).ok());
  CHECK(m.e2e.lost_before == 2);  // 4 and 5 lost
  CHECK(rx.counters().lost_frames == 2);
  // A validly protected frame with an unknown kind / a level above 4000 counts.
  CanFrame r = kGolden;
  r.data[1] = 0x74;  // kind 7, counter 4
  E2eProtect(kDataIdEvent, 7, r);
  CHECK(Says(DecodeEvent(r, 0x040, rx, m), "kind 7"));
  r = kGolden;
  r.data[2] = 0xFF;
  r.data[3] = 0x8F;  // d = 0xFFF
  E2eProtect(kDataIdEvent, 7, r);
  CHECK(Says(DecodeEvent(r, 0x040, rx, m), "deformation level 4095"));
  CHECK(rx.counters().accepted == 2);  // rejected frames left the sequence state alone
  // Encoder ranges.
  CHECK(EncodeEvent(Event(WireEventKind::kDeformed, 1.01f, 0, 0), 0, 0x040, f).code() == StatusCode::kInvalidArgument);
  CHECK(EncodeEvent(Event(WireEventKind::kDeformed, 0, NAN, 0), 0, 0x040, f).code() == StatusCode::kInvalidArgument);
  CHECK(EncodeEvent(Event(static_cast<WireEventKind>(0), 0, 0, 0), 0, 0x040, f).code() == StatusCode::kInvalidArgument);
  CHECK(EncodeEvent(Event(static_cast<WireEventKind>(6), 0, 0, 0), 0, 0x040, f).code() == StatusCode::kInvalidArgument);
  CHECK(std::string(WireEventKindName(WireEventKind::kCalibrationDrift)) == "calibration-drift");
}

}  // namespace
}  // namespace gw::can
