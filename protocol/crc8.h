#pragma once
/// \file
/// CRC-8, non-reflected, in its parametric form (Rocksoft model: poly, init, xorout; refin =
/// refout = false), with the presets the protocol documents:
///   - CRC-8/SAE-J1850: poly 0x1D, init 0xFF, xorout 0xFF, check("123456789") = 0x4B. This is
///     AUTOSAR's Crc_CalculateCRC8 for one call (IsFirstCall = TRUE).
///   - kCrc8E2eP01: poly 0x1D, init 0x00, xorout 0x00, check("123456789") = 0x37 (the catalogue
///     calls these parameters CRC-8/GSM-A). AUTOSAR E2E Profile 1 chains Crc_CalculateCRC8 calls
///     with IsFirstCall = FALSE (internal register = start ^ 0xFF, result = register ^ 0xFF),
///     starts at 0xFF and XORs the end result with 0xFF: the XORs cancel, which leaves exactly
///     this CRC over the concatenated bytes. Used by protocol/e2e.h.
///   - CRC-8/AUTOSAR (8H2F): poly 0x2F, init 0xFF, xorout 0xFF, check("123456789") = 0xDF
///     (AUTOSAR Profile 2's polynomial), provided for deployments that want it.
/// Incremental use: `c = Crc8Begin(p); c = Crc8Update(c, a, p); c = Crc8Update(c, b, p);
/// crc = Crc8Finish(c, p)` equals `Crc8(a ++ b, p)`.
/// Complexity O(n) (poly 0x1D: one table lookup per byte, the 256-byte table is constexpr in
/// flash; other polynomials: 8 shifts per byte). No memory, never fails.

#include <cstddef>
#include <cstdint>
#include <span>

namespace gw::can {

struct Crc8Params {
  std::uint8_t poly;
  std::uint8_t init;
  std::uint8_t xorout;
};

inline constexpr Crc8Params kCrc8SaeJ1850{0x1D, 0xFF, 0xFF};
inline constexpr Crc8Params kCrc8E2eP01{0x1D, 0x00, 0x00};
inline constexpr Crc8Params kCrc8Autosar{0x2F, 0xFF, 0xFF};

[[nodiscard]] constexpr std::uint8_t Crc8Begin(const Crc8Params& p) { return p.init; }
[[nodiscard]] std::uint8_t Crc8Update(std::uint8_t crc, std::span<const std::uint8_t> bytes,
                                      const Crc8Params& p);
[[nodiscard]] constexpr std::uint8_t Crc8Finish(std::uint8_t crc, const Crc8Params& p) {
  return static_cast<std::uint8_t>(crc ^ p.xorout);
}
/// One-shot CRC of `bytes`.
[[nodiscard]] std::uint8_t Crc8(std::span<const std::uint8_t> bytes, const Crc8Params& p = kCrc8SaeJ1850);

}  // namespace gw::can
