#include "recording/gwrec_checksum.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <limits>

namespace gw::rec {
namespace {

constexpr char kMagic[8] = {'G', 'W', 'R', 'C', 'S', 'U', 'M', 'S'};
constexpr std::uint32_t kTrailerVersion = 1;

void Put32(std::uint8_t* p, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) p[k] = static_cast<std::uint8_t>(v >> (8 * k));
}
void Put64(std::uint8_t* p, std::uint64_t v) {
  for (int k = 0; k < 8; ++k) p[k] = static_cast<std::uint8_t>(v >> (8 * k));
}
std::uint32_t Get32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | p[k];
  return v;
}
std::uint64_t Get64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int k = 7; k >= 0; --k) v = (v << 8) | p[k];
  return v;
}

std::size_t Sections(std::size_t buffer_bytes, std::size_t section_bytes) {
  return (buffer_bytes + section_bytes - 1) / section_bytes;
}

}  // namespace

std::uint32_t Crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc) {
  // zlib takes uInt lengths: feed at most 1 GiB a call.
  const std::uint8_t* p = bytes.data();
  std::size_t left = bytes.size();
  uLong c = crc;
  while (left > 0) {
    const std::size_t n = std::min<std::size_t>(left, std::size_t{1} << 30);
    c = crc32(c, p, static_cast<uInt>(n));
    p += n;
    left -= n;
  }
  return static_cast<std::uint32_t>(c);
}

std::size_t GwrecTrailerBytes(std::size_t buffer_bytes, std::size_t section_bytes) {
  if (section_bytes == 0) return kGwrecFooterBytes;
  return 4 * Sections(buffer_bytes, section_bytes) + kGwrecFooterBytes;
}

Status WriteGwrecTrailer(std::span<const std::uint8_t> buffer, std::size_t section_bytes,
                         std::span<std::uint8_t> out) {
  if (section_bytes < kGwrecMinSectionBytes || section_bytes > kGwrecMaxSectionBytes)
    return InvalidArgument("gwrec trailer: section size %zu outside %zu..%zu", section_bytes,
                           kGwrecMinSectionBytes, kGwrecMaxSectionBytes);
  const std::size_t n = Sections(buffer.size(), section_bytes);
  if (out.size() != 4 * n + kGwrecFooterBytes)
    return InvalidArgument("gwrec trailer: %zu bytes of room, %zu needed", out.size(),
                           4 * n + kGwrecFooterBytes);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t begin = k * section_bytes;
    const std::size_t len = std::min(section_bytes, buffer.size() - begin);
    Put32(out.data() + 4 * k, Crc32(buffer.subspan(begin, len)));
  }
  std::uint8_t* f = out.data() + 4 * n;
  Put64(f, buffer.size());
  Put32(f + 8, static_cast<std::uint32_t>(section_bytes));
  Put32(f + 12, static_cast<std::uint32_t>(n));
  Put32(f + 16, kTrailerVersion);
  Put32(f + 20, Crc32(out.first(4 * n + 20)));
  std::memcpy(f + 24, kMagic, sizeof kMagic);
  return Status::Ok();
}

GwrecTrailerKind FindGwrecTrailer(std::span<const std::uint8_t> file) {
  if (file.size() < kGwrecFooterBytes) return GwrecTrailerKind::kAbsent;
  return std::memcmp(file.data() + file.size() - sizeof kMagic, kMagic, sizeof kMagic) == 0
             ? GwrecTrailerKind::kPresent
             : GwrecTrailerKind::kAbsent;
}

Status VerifyGwrecTrailer(std::span<const std::uint8_t> file, std::size_t& buffer_bytes) {
  if (FindGwrecTrailer(file) != GwrecTrailerKind::kPresent)
    return DataLoss("checksum trailer missing: no \"GWRCSUMS\" at the end (byte %zu): cut short?",
                    file.size());
  const std::size_t footer_at = file.size() - kGwrecFooterBytes;
  const std::uint8_t* f = file.data() + footer_at;
  const std::uint64_t fb_bytes = Get64(f);
  const std::uint32_t section_bytes = Get32(f + 8);
  const std::uint32_t sections = Get32(f + 12);
  const std::uint32_t version = Get32(f + 16);
  const std::uint32_t stored_crc = Get32(f + 20);
  // The footer's own CRC first: a flipped size field is reported as what it is.
  const std::size_t crc_bytes = std::size_t{sections} * 4;
  if (crc_bytes > footer_at)
    return DataLoss("checksum trailer at byte %zu corrupt: %u sections do not fit",
                    footer_at, sections);
  const std::size_t trailer_at = footer_at - crc_bytes;
  const std::uint32_t trailer_crc =
      Crc32(file.subspan(footer_at, 20), Crc32(file.subspan(trailer_at, crc_bytes)));
  if (trailer_crc != stored_crc)
    return DataLoss("checksum trailer at byte %zu corrupt: CRC-32 0x%08x, stored 0x%08x",
                    trailer_at, trailer_crc, stored_crc);
  if (version != kTrailerVersion)
    return DataLoss("checksum trailer at byte %zu: version %u, this build reads %u",
                    trailer_at, version, kTrailerVersion);
  if (section_bytes < kGwrecMinSectionBytes || section_bytes > kGwrecMaxSectionBytes)
    return DataLoss("checksum trailer at byte %zu: section size %u outside %zu..%zu", trailer_at,
                    section_bytes, kGwrecMinSectionBytes, kGwrecMaxSectionBytes);
  if (fb_bytes != trailer_at || Sections(trailer_at, section_bytes) != sections)
    return DataLoss("checksum trailer at byte %zu: states %llu bytes in %u sections of %u",
                    trailer_at, static_cast<unsigned long long>(fb_bytes), sections,
                    section_bytes);
  for (std::size_t k = 0; k < sections; ++k) {
    const std::size_t begin = k * section_bytes;
    const std::size_t len = std::min<std::size_t>(section_bytes, trailer_at - begin);
    const std::uint32_t crc = Crc32(file.subspan(begin, len));
    const std::uint32_t stored = Get32(file.data() + trailer_at + 4 * k);
    if (crc != stored)
      return DataLoss("bytes %zu..%zu corrupt (CRC-32 of section %zu/%u)", begin,
                      begin + len - 1, k + 1, sections);
  }
  buffer_bytes = trailer_at;
  return Status::Ok();
}

}  // namespace gw::rec
