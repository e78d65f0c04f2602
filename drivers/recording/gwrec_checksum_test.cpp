// The .gwrec checksum trailer: CRC-32 against its published check value, the layout byte by
// byte against the format in gwrec_checksum.h, every corruption named by its byte range.
#include "recording/gwrec_checksum.h"

#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "testing/says.h"

namespace {

using ::gw::testing::Says;

using gw::StatusCode;
using gw::rec::Crc32;
using gw::rec::GwrecTrailerBytes;
using gw::rec::VerifyGwrecTrailer;
using gw::rec::WriteGwrecTrailer;

std::vector<std::uint8_t> Pattern(std::size_t n) {
  std::vector<std::uint8_t> v(n);
  std::uint32_t x = 12345;
  for (auto& b : v) {
    x = x * 1103515245u + 12345u;
    b = static_cast<std::uint8_t>(x >> 24);
  }
  return v;
}

// buffer + trailer with `section` bytes per section.
std::vector<std::uint8_t> WithTrailer(const std::vector<std::uint8_t>& buffer, std::size_t section) {
  std::vector<std::uint8_t> file = buffer;
  std::vector<std::uint8_t> trailer(GwrecTrailerBytes(buffer.size(), section));
  REQUIRE(WriteGwrecTrailer(buffer, section, trailer).ok());
  file.insert(file.end(), trailer.begin(), trailer.end());
  return file;
}

std::uint32_t Le32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24;
}

}  // namespace

TEST_CASE("CRC-32: the ISO-HDLC check value, and continuation") {
  const std::string check = "123456789";
  const auto* p = reinterpret_cast<const std::uint8_t*>(check.data());
  CHECK(Crc32({p, 9}) == 0xCBF43926u);
  CHECK(Crc32({p, 0}) == 0u);
  CHECK(Crc32({p + 4, 5}, Crc32({p, 4})) == 0xCBF43926u);
}

TEST_CASE("gwrec trailer: the layout of gwrec_checksum.h, byte by byte") {
  const std::string check = "123456789";
  const std::vector<std::uint8_t> buffer(check.begin(), check.end());
  const std::vector<std::uint8_t> file = WithTrailer(buffer, 64);
  REQUIRE(file.size() == 9 + 4 + 32);
  const std::uint8_t* t = file.data() + 9;
  CHECK(Le32(t) == 0xCBF43926u);           // the one section's CRC
  const std::uint8_t* f = t + 4;
  CHECK(Le32(f) == 9u);                    // buffer bytes, low word
  CHECK(Le32(f + 4) == 0u);                // high word
  CHECK(Le32(f + 8) == 64u);               // section bytes
  CHECK(Le32(f + 12) == 1u);               // sections
  CHECK(Le32(f + 16) == 1u);               // trailer version
  CHECK(Le32(f + 20) == Crc32({t, 24}));   // CRCs + the footer's first 20 bytes
  CHECK(std::memcmp(f + 24, "GWRCSUMS", 8) == 0);
  std::size_t n = 0;
  REQUIRE(VerifyGwrecTrailer(file, n).ok());
  CHECK(n == 9);
}

TEST_CASE("gwrec trailer: sections, a partial last one, and every flip named by its range") {
  const std::vector<std::uint8_t> buffer = Pattern(1000);
  const std::vector<std::uint8_t> file = WithTrailer(buffer, 64);
  CHECK(file.size() == 1000 + 4 * 16 + 32);  // ceil(1000 / 64) = 16 sections
  std::size_t n = 0;
  REQUIRE(VerifyGwrecTrailer(file, n).ok());
  CHECK(n == 1000);
  for (std::size_t at = 0; at < file.size(); ++at) {
    CAPTURE(at);
    std::vector<std::uint8_t> bad = file;
    bad[at] ^= 0x10;
    const gw::Status s = VerifyGwrecTrailer(bad, n);
    REQUIRE(!s.ok());
    CHECK(s.code() == StatusCode::kDataLoss);
    if (at < 1000) {
      const std::size_t k = at / 64;
      const std::size_t end = std::min<std::size_t>(k * 64 + 63, 999);
      const std::string want = "bytes " + std::to_string(k * 64) + ".." + std::to_string(end) +
                               " corrupt (CRC-32 of section " + std::to_string(k + 1) + "/16)";
      CHECK_MESSAGE(Says(s, want), s.message());
    } else {
      CHECK_MESSAGE(Says(s, "checksum trailer"), s.message());
    }
  }
}

TEST_CASE("gwrec trailer: cut, extended or missing files are refused") {
  const std::vector<std::uint8_t> file = WithTrailer(Pattern(300), 128);
  std::size_t n = 0;
  for (std::size_t cut = 1; cut < file.size(); ++cut) {
    CAPTURE(cut);
    const std::vector<std::uint8_t> shorter(file.begin(), file.end() - static_cast<long>(cut));
    CHECK(!VerifyGwrecTrailer(shorter, n).ok());
  }
  std::vector<std::uint8_t> longer = file;
  longer.push_back(0);
  CHECK(Says(VerifyGwrecTrailer(longer, n), "checksum trailer missing"));
  // Extra bytes in front: the footer's sizes no longer add up.
  std::vector<std::uint8_t> shifted(8, 0);
  shifted.insert(shifted.end(), file.begin(), file.end());
  CHECK(Says(VerifyGwrecTrailer(shifted, n), "states 300 bytes in 3 sections of 128"));
  CHECK(gw::rec::FindGwrecTrailer(Pattern(300)) == gw::rec::GwrecTrailerKind::kAbsent);
  CHECK(gw::rec::FindGwrecTrailer(file) == gw::rec::GwrecTrailerKind::kPresent);
}

TEST_CASE("gwrec trailer: the writer refuses a section size out of range or the wrong room") {
  const std::vector<std::uint8_t> buffer = Pattern(100);
  std::vector<std::uint8_t> out(GwrecTrailerBytes(100, 64));
  CHECK(WriteGwrecTrailer(buffer, 32, out).code() == StatusCode::kInvalidArgument);
  CHECK(WriteGwrecTrailer(buffer, std::size_t{1} << 27, out).code() == StatusCode::kInvalidArgument);
  std::vector<std::uint8_t> small(out.size() - 1);
  CHECK(WriteGwrecTrailer(buffer, 64, small).code() == StatusCode::kInvalidArgument);
  CHECK(WriteGwrecTrailer(buffer, 64, out).ok());
  // An empty buffer: no sections, the footer alone.
  std::vector<std::uint8_t> footer(GwrecTrailerBytes(0, 64));
  CHECK(footer.size() == 32);
  CHECK(WriteGwrecTrailer({}, 64, footer).ok());
}
