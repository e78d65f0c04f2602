#pragma once
/// \file
/// CanFrame: one classic CAN frame as the protocol codecs see it (no timestamp, no interface),
/// and the little-endian (Intel, DBC `@1`) bit-field access every graspwatch frame uses.
///
/// Bit numbering is the DBC one for Intel signals: bit k is bit (k % 8) of data[k / 8], and a
/// field starting at bit s of width w occupies bits s .. s+w-1 with its least significant bit
/// at s. Helpers are constexpr, O(1), allocation-free; they never fail (callers check lengths).

#include <cstdint>

namespace gw::can {

struct CanFrame {
  std::uint32_t id = 0;        ///< 11-bit (standard) or 29-bit (extended) identifier
  std::uint8_t len = 0;        ///< data bytes, 0..8 (classic CAN)
  bool extended = false;       ///< 29-bit identifier
  std::uint8_t data[8] = {};
};

inline constexpr std::uint32_t kMaxStandardId = 0x7FF;

/// The 8 data bytes as one little-endian 64-bit word (bytes past `len` are read as stored).
constexpr std::uint64_t LoadLe64(const CanFrame& f) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | f.data[i];
  return v;
}

constexpr void StoreLe64(std::uint64_t v, CanFrame& f) {
  for (int i = 0; i < 8; ++i) {
    f.data[i] = static_cast<std::uint8_t>(v & 0xFFu);
    v >>= 8;
  }
}

/// Unsigned field of `width` (1..32) bits starting at bit `start` (start + width <= 64).
constexpr std::uint32_t GetBits(std::uint64_t word, unsigned start, unsigned width) {
  const std::uint64_t mask = (width >= 64) ? ~0ull : ((1ull << width) - 1u);
  return static_cast<std::uint32_t>((word >> start) & mask);
}

/// Two's-complement signed field of `width` (2..32) bits.
constexpr std::int32_t GetSignedBits(std::uint64_t word, unsigned start, unsigned width) {
  const std::uint32_t u = GetBits(word, start, width);
  const std::uint32_t sign = 1u << (width - 1u);
  return static_cast<std::int32_t>(static_cast<std::int64_t>(u ^ sign) - static_cast<std::int64_t>(sign));
}

/// Writes the low `width` bits of `value` at `start`; other bits unchanged.
constexpr void SetBits(std::uint64_t& word, unsigned start, unsigned width, std::uint32_t value) {
  const std::uint64_t mask = ((1ull << width) - 1u) << start;
  word = (word & ~mask) | ((static_cast<std::uint64_t>(value) << start) & mask);
}

/// Writes a signed value as a `width`-bit two's-complement field (caller range-checks).
constexpr void SetSignedBits(std::uint64_t& word, unsigned start, unsigned width, std::int32_t value) {
  SetBits(word, start, width, static_cast<std::uint32_t>(value));
}

}  // namespace gw::can
