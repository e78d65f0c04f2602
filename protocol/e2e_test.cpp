#include "protocol/e2e.h"

#include <doctest/doctest.h>

#include <string>

#include "protocol/crc8.h"

namespace gw::can {
namespace {

CanFrame Payload(std::uint8_t seed) {
  CanFrame f;
  f.id = 0x040;
  f.len = 8;
  for (int i = 1; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(seed * 31 + i * 7);
  f.data[1] &= 0xF0;
  return f;
}

TEST_CASE("E2eCrc is CRC-8/SAE-J1850 over the data ID (low, high) then data[1..7]") {
  CanFrame f = Payload(3);
  const std::uint8_t in[9] = {0x01, 0x47, f.data[1], f.data[2], f.data[3], f.data[4], f.data[5], f.data[6], f.data[7]};
  CHECK(E2eCrc(kDataIdEvent, f) == Crc8(in, kCrc8SaeJ1850));
  // Golden (hand-computed, see event_frame_test): event payload 23 D0 87 3E 56 34 12 -> 0x7F.
  const CanFrame g{0x040, 8, false, {0x00, 0x23, 0xD0, 0x87, 0x3E, 0x56, 0x34, 0x12}};
  CHECK(E2eCrc(kDataIdEvent, g) == 0x7F);
  CHECK(E2eCrc(kDataIdStatus, g) != 0x7F);  // the data ID matters
}

TEST_CASE("protect writes the counter nibble and the CRC, keeps the high nibble") {
  CanFrame f = Payload(1);
  f.data[1] = 0xA0;
  E2eProtect(kDataIdStatus, 19, f);  // 19 mod 16 = 3
  CHECK(f.data[1] == 0xA3);
  CHECK(f.data[0] == E2eCrc(kDataIdStatus, f));
}

TEST_CASE("sender counts 0..15 and wraps") {
  E2eSender s;
  for (int i = 0; i < 40; ++i) CHECK(s.Next() == i % 16);
}

TEST_CASE("receiver: in sequence, wrap, jump, repeat, CRC error") {
  E2eReceiver rx;
  E2eSender tx;
  E2eInfo info;
  for (int i = 0; i < 20; ++i) {  // crosses the 15 -> 0 wrap
    CanFrame f = Payload(static_cast<std::uint8_t>(i));
    E2eProtect(kDataIdEvent, tx.Next(), f);
    REQUIRE(rx.Check(kDataIdEvent, f, info).ok());
    CHECK(info.counter == i % 16);
    CHECK(info.lost_before == 0);
  }
  CHECK(rx.counters().accepted == 20);
  // Counter jump: 3 -> 7 (last accepted was 19 % 16 = 3): 3 frames lost, frame still accepted.
  CanFrame j = Payload(50);
  E2eProtect(kDataIdEvent, 7, j);
  REQUIRE(rx.Check(kDataIdEvent, j, info).ok());
  CHECK(info.counter == 7);
  CHECK(info.lost_before == 3);
  CHECK(rx.counters().counter_jumps == 1);
  CHECK(rx.counters().lost_frames == 3);
  // The same counter again: rejected, nothing but the counter changes.
  Status s = rx.Check(kDataIdEvent, j, info);
  CHECK(s.code() == StatusCode::kDataLoss);
  CHECK(std::string(s.message()).find("repeated") != std::string::npos);
  CHECK(rx.counters().repeated == 1);
  // A flipped payload bit: CRC error, state unchanged (8 still follows 7).
  CanFrame bad = Payload(51);
  E2eProtect(kDataIdEvent, 8, bad);
  bad.data[5] ^= 0x10;
  s = rx.Check(kDataIdEvent, bad, info);
  CHECK(s.code() == StatusCode::kDataLoss);
  CHECK(std::string(s.message()).find("CRC") != std::string::npos);
  CHECK(rx.counters().crc_errors == 1);
  bad.data[5] ^= 0x10;
  REQUIRE(rx.Check(kDataIdEvent, bad, info).ok());
  CHECK(info.lost_before == 0);
  // Checked under another data ID (a frame parsed as the wrong kind): CRC error.
  CanFrame other = Payload(52);
  E2eProtect(kDataIdEvent, 9, other);
  CHECK(rx.Check(kDataIdMeasurement, other, info).code() == StatusCode::kDataLoss);
  // Resync: the next counter is accepted as initial, without a loss.
  rx.Resync();
  E2eProtect(kDataIdEvent, 2, other);
  REQUIRE(rx.Check(kDataIdEvent, other, info).ok());
  CHECK(info.lost_before == 0);
}

}  // namespace
}  // namespace gw::can
