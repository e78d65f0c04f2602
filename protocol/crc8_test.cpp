#include "protocol/crc8.h"

#include <doctest/doctest.h>

#include <cstdint>
#include <random>
#include <string_view>
#include <vector>

namespace gw::can {
namespace {

std::vector<std::uint8_t> Bytes(std::string_view s) { return {s.begin(), s.end()}; }

// Independent slow reference: polynomial long division over the message bits, MSB first.
std::uint8_t ReferenceCrc(const std::vector<std::uint8_t>& msg, Crc8Params p) {
  std::uint16_t reg = p.init;
  for (std::uint8_t byte : msg) {
    for (int bit = 7; bit >= 0; --bit) {
      const bool top = ((reg >> 7) & 1u) != (((byte >> bit) & 1u) != 0);
      reg = static_cast<std::uint16_t>((reg << 1) & 0xFFu);
      if (top) reg ^= p.poly;
    }
  }
  return static_cast<std::uint8_t>(reg ^ p.xorout);
}

TEST_CASE("published check values of \"123456789\"") {
  const auto msg = Bytes("123456789");
  CHECK(Crc8(msg, kCrc8SaeJ1850) == 0x4B);  // CRC-8/SAE-J1850
  CHECK(Crc8(msg, kCrc8Autosar) == 0xDF);   // CRC-8/AUTOSAR
  CHECK(Crc8(msg) == 0x4B);                 // the default is SAE-J1850
  // Other published catalogue entries, as a check of the parametric form:
  CHECK(Crc8(msg, kCrc8E2eP01) == 0x37);                   // CRC-8/GSM-A parameters
  CHECK(Crc8(msg, Crc8Params{0x07, 0x00, 0x00}) == 0xF4);  // CRC-8/SMBUS
}

TEST_CASE("empty input is init ^ xorout") {
  CHECK(Crc8({}, kCrc8SaeJ1850) == 0x00);
  CHECK(Crc8({}, Crc8Params{0x1D, 0xA5, 0x0F}) == (0xA5 ^ 0x0F));
}

TEST_CASE("table and bitwise paths equal the long-division reference; incremental == one-shot") {
  std::mt19937 rng(42);
  const Crc8Params params[] = {kCrc8SaeJ1850, kCrc8Autosar, {0x07, 0x00, 0x00}, {0x9B, 0x12, 0x34}};
  for (const Crc8Params& p : params) {
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<std::uint8_t> msg(rng() % 20);
      for (auto& b : msg) b = static_cast<std::uint8_t>(rng());
      const std::uint8_t one = Crc8(msg, p);
      CHECK(one == ReferenceCrc(msg, p));
      const std::size_t cut = msg.empty() ? 0 : rng() % msg.size();
      std::uint8_t c = Crc8Begin(p);
      c = Crc8Update(c, std::span<const std::uint8_t>(msg.data(), cut), p);
      c = Crc8Update(c, std::span<const std::uint8_t>(msg.data() + cut, msg.size() - cut), p);
      CHECK(Crc8Finish(c, p) == one);
    }
  }
}

// AUTOSAR's Crc_CalculateCRC8(ptr, len, start, IsFirstCall = FALSE), written from its
// definition with the long-division reference: register = start ^ 0xFF, SAE-J1850 over the
// bytes from that register, result = register ^ 0xFF.
std::uint8_t AutosarCrc8(const std::vector<std::uint8_t>& bytes, std::uint8_t start) {
  return ReferenceCrc(bytes, Crc8Params{0x1D, static_cast<std::uint8_t>(start ^ 0xFFu), 0xFF});
}

TEST_CASE("kCrc8E2eP01 equals Profile 1's chain of Crc_CalculateCRC8 calls") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const std::uint8_t id_lo = static_cast<std::uint8_t>(rng());
    const std::uint8_t id_hi = static_cast<std::uint8_t>(rng());
    std::vector<std::uint8_t> data(rng() % 8);
    for (auto& b : data) b = static_cast<std::uint8_t>(rng());
    // E2E_P01 (DataIDMode BOTH): start 0xFF, low byte, high byte, data; final ^ 0xFF.
    std::uint8_t c = AutosarCrc8({id_lo}, 0xFF);
    c = AutosarCrc8({id_hi}, c);
    c = AutosarCrc8(data, c);
    c = static_cast<std::uint8_t>(c ^ 0xFFu);
    std::vector<std::uint8_t> all = {id_lo, id_hi};
    all.insert(all.end(), data.begin(), data.end());
    CHECK(Crc8(all, kCrc8E2eP01) == c);
    CHECK(Crc8(all, kCrc8SaeJ1850) != Crc8(all, kCrc8E2eP01));  // init 0xFF vs 0x00 always differ
  }
}

TEST_CASE("detects every single-bit error in a 9-byte E2E input") {
  std::vector<std::uint8_t> msg = {0x01, 0x47, 0x23, 0xD0, 0x87, 0x3E, 0x56, 0x34, 0x12};
  const std::uint8_t good = Crc8(msg, kCrc8E2eP01);
  for (std::size_t i = 0; i < msg.size() * 8; ++i) {
    msg[i / 8] ^= static_cast<std::uint8_t>(1u << (i % 8));
    CHECK(Crc8(msg, kCrc8E2eP01) != good);
    msg[i / 8] ^= static_cast<std::uint8_t>(1u << (i % 8));
  }
}

}  // namespace
}  // namespace gw::can
