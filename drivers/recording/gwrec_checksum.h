#pragma once
/// \file
/// The checksum trailer of a `.gwrec`: the FlatBuffers buffer is cut into sections of
/// `section_bytes` (the writer uses kGwrecSectionBytes, 1 MiB) and the CRC-32 of each section is
/// stored after the buffer, so a flipped, zeroed or truncated byte anywhere in the file is found
/// on open and named by its section's byte range. CRC-32 is zlib's (ISO-HDLC: poly 0x04C11DB7
/// reflected, init and xor-out 0xFFFFFFFF, check value 0xCBF43926 over "123456789"), so any
/// tool with zlib (`python3 -c "import zlib"`) can verify a file independently.
///
/// File layout (all integers little-endian):
///   [0, buffer_bytes)                   the FlatBuffers buffer (identifier "GWRC")
///   [buffer_bytes, +4*sections)         uint32 CRC-32 of section k = bytes
///                                       [k*section_bytes, min((k+1)*section_bytes, buffer_bytes))
///   footer, the last 32 bytes:
///     uint64 buffer_bytes   uint32 section_bytes   uint32 sections
///     uint32 trailer_version (1)   uint32 trailer_crc   char magic[8] = "GWRCSUMS"
///   trailer_crc is the CRC-32 of the section CRCs followed by the footer's first 20 bytes.
/// sections = ceil(buffer_bytes / section_bytes), and the file is exactly
/// buffer_bytes + 4*sections + 32 bytes long.
///
/// Pure: no I/O, no allocation (the caller owns every buffer).

#include <cstddef>
#include <cstdint>
#include <span>

#include "core/status.h"

namespace gw::rec {

inline constexpr std::size_t kGwrecSectionBytes = std::size_t{1} << 20;
inline constexpr std::size_t kGwrecFooterBytes = 32;
/// Smallest and largest section size a trailer may state (the reader refuses others).
inline constexpr std::size_t kGwrecMinSectionBytes = 64;
inline constexpr std::size_t kGwrecMaxSectionBytes = std::size_t{1} << 26;

/// CRC-32 (zlib's) of `bytes`, continuing from `crc` (0 to start). O(n).
[[nodiscard]] std::uint32_t Crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0);

/// Size of the trailer for a buffer of `buffer_bytes` cut into `section_bytes` sections.
[[nodiscard]] std::size_t GwrecTrailerBytes(std::size_t buffer_bytes,
                                            std::size_t section_bytes = kGwrecSectionBytes);

/// Writes the trailer of `buffer` into `out`, which must be exactly
/// GwrecTrailerBytes(buffer.size(), section_bytes) long. O(buffer size).
/// Errors: kInvalidArgument if section_bytes is outside kGwrecMinSectionBytes..
/// kGwrecMaxSectionBytes or `out` has the wrong size.
[[nodiscard]] Status WriteGwrecTrailer(std::span<const std::uint8_t> buffer,
                                       std::size_t section_bytes, std::span<std::uint8_t> out);

/// What the end of a file says about its trailer.
enum class GwrecTrailerKind {
  kAbsent,   ///< the file does not end with the footer's magic (a file written without one)
  kPresent,  ///< a footer is there (it may still be inconsistent: see VerifyGwrecTrailer)
};
[[nodiscard]] GwrecTrailerKind FindGwrecTrailer(std::span<const std::uint8_t> file);

/// Checks the trailer at the end of `file` and every section's CRC; on success `buffer_bytes`
/// is the length of the FlatBuffers buffer at the start of the file. O(file size), reads every
/// byte once. Errors (kDataLoss, the message names the byte offset or range and the field):
/// no footer; a footer whose sizes do not add up to the file's length, whose section size is
/// out of range, or whose own CRC fails ("checksum trailer at byte T corrupt"); a section whose
/// CRC differs ("bytes A..B corrupt (CRC-32 of section k/n)"), the first such section.
[[nodiscard]] Status VerifyGwrecTrailer(std::span<const std::uint8_t> file,
                                        std::size_t& buffer_bytes);

}  // namespace gw::rec
