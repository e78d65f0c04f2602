#include "protocol/e2e.h"

#include <doctest/doctest.h>

#include <fstream>
#include <sstream>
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

TEST_CASE("E2eCrc equals the Profile 1 vectors computed with crcmod (protocol/golden/e2e_p01_vectors.txt)") {
  std::ifstream in(GW_SOURCE_DIR "/protocol/golden/e2e_p01_vectors.txt");
  REQUIRE(in.good());
  std::string line;
  int vectors = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    INFO(line);
    std::istringstream ls(line);
    std::string id_hex;
    std::string data_hex;
    ls >> id_hex >> data_hex;
    REQUIRE(id_hex.size() == 4);
    REQUIRE(data_hex.size() == 16);
    const auto data_id = static_cast<std::uint16_t>(std::stoul(id_hex, nullptr, 16));
    CanFrame f;
    f.len = 8;
    for (int i = 0; i < 8; ++i) {
      f.data[i] = static_cast<std::uint8_t>(std::stoul(data_hex.substr(2 * static_cast<std::size_t>(i), 2), nullptr, 16));
    }
    CHECK(E2eCrc(data_id, f) == f.data[0]);
    // Protect writes the same bytes from the payload and the counter.
    CanFrame p = f;
    p.data[0] = 0;
    E2eProtect(data_id, f.data[1] & 0x0F, p);
    for (int i = 0; i < 8; ++i) CHECK(p.data[i] == f.data[i]);
    // A fresh receiver accepts it as its initial frame.
    E2eReceiver rx;
    E2eInfo info;
    CHECK(rx.Check(data_id, f, info).ok());
    CHECK(info.counter == (f.data[1] & 0x0F));
    ++vectors;
  }
  CHECK(vectors >= 45);
}

TEST_CASE("E2eCrc is CRC-8 poly 0x1D init 0 over the data ID (low, high) then data[1..7], not SAE-J1850") {
  CanFrame f = Payload(3);
  const std::uint8_t in[9] = {0x01, 0x47, f.data[1], f.data[2], f.data[3], f.data[4], f.data[5], f.data[6], f.data[7]};
  CHECK(E2eCrc(kDataIdEvent, f) == Crc8(in, kCrc8E2eP01));
  CHECK(E2eCrc(kDataIdEvent, f) != Crc8(in, kCrc8SaeJ1850));  // the scheme this replaced
  // Hand-worked in the vector file's header: data id 0x4701, all-zero frame -> 0xBB.
  const CanFrame z{0x040, 8, false, {0, 0, 0, 0, 0, 0, 0, 0}};
  CHECK(E2eCrc(kDataIdEvent, z) == 0xBB);
  CHECK(E2eCrc(kDataIdStatus, z) != 0xBB);  // the data ID matters
}

TEST_CASE("protect writes the counter nibble (mod 15) and the CRC, keeps the high nibble") {
  CanFrame f = Payload(1);
  f.data[1] = 0xA0;
  E2eProtect(kDataIdStatus, 18, f);  // 18 mod 15 = 3
  CHECK(f.data[1] == 0xA3);
  CHECK(f.data[0] == E2eCrc(kDataIdStatus, f));
  E2eProtect(kDataIdStatus, 15, f);  // never sends 15
  CHECK(f.data[1] == 0xA0);
}

TEST_CASE("sender counts 0..14 and wraps 14 -> 0") {
  E2eSender s;
  for (int i = 0; i < 40; ++i) CHECK(s.Next() == i % 15);
}

TEST_CASE("receiver: in sequence, wrap, jump, repeat, CRC error, counter 15") {
  E2eReceiver rx;
  E2eSender tx;
  E2eInfo info;
  for (int i = 0; i < 20; ++i) {  // crosses the 14 -> 0 wrap
    CanFrame f = Payload(static_cast<std::uint8_t>(i));
    E2eProtect(kDataIdEvent, tx.Next(), f);
    REQUIRE(rx.Check(kDataIdEvent, f, info).ok());
    CHECK(info.counter == i % 15);
    CHECK(info.lost_before == 0);
  }
  CHECK(rx.counters().accepted == 20);
  // Counter jump: 4 -> 8 (last accepted was 19 % 15 = 4): 3 frames lost, frame still accepted.
  CanFrame j = Payload(50);
  E2eProtect(kDataIdEvent, 8, j);
  REQUIRE(rx.Check(kDataIdEvent, j, info).ok());
  CHECK(info.counter == 8);
  CHECK(info.lost_before == 3);
  CHECK(rx.counters().counter_jumps == 1);
  CHECK(rx.counters().lost_frames == 3);
  // The same counter again: rejected, nothing but the counter changes.
  Status s = rx.Check(kDataIdEvent, j, info);
  CHECK(s.code() == StatusCode::kDataLoss);
  CHECK(std::string(s.message()).find("repeated") != std::string::npos);
  CHECK(rx.counters().repeated == 1);
  // A flipped payload bit: CRC error, state unchanged (9 still follows 8).
  CanFrame bad = Payload(51);
  E2eProtect(kDataIdEvent, 9, bad);
  bad.data[5] ^= 0x10;
  s = rx.Check(kDataIdEvent, bad, info);
  CHECK(s.code() == StatusCode::kDataLoss);
  CHECK(std::string(s.message()).find("CRC") != std::string::npos);
  CHECK(rx.counters().crc_errors == 1);
  bad.data[5] ^= 0x10;
  REQUIRE(rx.Check(kDataIdEvent, bad, info).ok());
  CHECK(info.lost_before == 0);
  // Counter 15 with a correct CRC: not a Profile 1 value, rejected and counted, state unchanged.
  CanFrame c15 = Payload(53);
  c15.data[1] = static_cast<std::uint8_t>(c15.data[1] | 0x0F);
  c15.data[0] = E2eCrc(kDataIdEvent, c15);
  s = rx.Check(kDataIdEvent, c15, info);
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(rx.counters().invalid_counter == 1);
  CHECK(rx.counters().accepted == 22);
  // Wrap 14 -> 0 after a gap: 9 -> 1 is delta (1 - 9) mod 15 = 7, 6 lost.
  CanFrame w = Payload(54);
  E2eProtect(kDataIdEvent, 1, w);
  REQUIRE(rx.Check(kDataIdEvent, w, info).ok());
  CHECK(info.lost_before == 6);
  // Checked under another data ID (a frame parsed as the wrong kind): CRC error.
  CanFrame other = Payload(52);
  E2eProtect(kDataIdEvent, 2, other);
  CHECK(rx.Check(kDataIdMeasurement, other, info).code() == StatusCode::kDataLoss);
  // Resync: the next counter is accepted as initial, without a loss.
  rx.Resync();
  E2eProtect(kDataIdEvent, 12, other);
  REQUIRE(rx.Check(kDataIdEvent, other, info).ok());
  CHECK(info.lost_before == 0);
}

}  // namespace
}  // namespace gw::can
