#include "protocol/crc8.h"

#include <array>

namespace gw::can {
namespace {

constexpr std::uint8_t Step(std::uint8_t crc, std::uint8_t poly) {
  for (int bit = 0; bit < 8; ++bit) {
    crc = (crc & 0x80u) ? static_cast<std::uint8_t>((crc << 1) ^ poly) : static_cast<std::uint8_t>(crc << 1);
  }
  return crc;
}

constexpr std::array<std::uint8_t, 256> MakeTable(std::uint8_t poly) {
  std::array<std::uint8_t, 256> t{};
  for (unsigned i = 0; i < 256; ++i) t[i] = Step(static_cast<std::uint8_t>(i), poly);
  return t;
}

constexpr std::array<std::uint8_t, 256> kSaeJ1850Table = MakeTable(kCrc8SaeJ1850.poly);

}  // namespace

std::uint8_t Crc8Update(std::uint8_t crc, std::span<const std::uint8_t> bytes, const Crc8Params& p) {
  if (p.poly == kCrc8SaeJ1850.poly) {
    for (const std::uint8_t b : bytes) crc = kSaeJ1850Table[static_cast<std::uint8_t>(crc ^ b)];
  } else {
    for (const std::uint8_t b : bytes) crc = Step(static_cast<std::uint8_t>(crc ^ b), p.poly);
  }
  return crc;
}

std::uint8_t Crc8(std::span<const std::uint8_t> bytes, const Crc8Params& p) {
  return Crc8Finish(Crc8Update(Crc8Begin(p), bytes, p), p);
}

}  // namespace gw::can
