#include "recording/png_io.h"

#include <doctest/doctest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "core/alloc_counter.h"

namespace gw::rec {
namespace {

// ---- an independent PNG writer (stored deflate blocks), to check the decoder against the spec

std::uint32_t Crc32(const std::uint8_t* p, std::size_t n, std::uint32_t crc = 0) {
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

void Put32(std::vector<std::uint8_t>& v, std::uint32_t x) {
  for (int s = 24; s >= 0; s -= 8) v.push_back(static_cast<std::uint8_t>(x >> s));
}

void Chunk(std::vector<std::uint8_t>& png, const char* type, const std::vector<std::uint8_t>& data) {
  Put32(png, static_cast<std::uint32_t>(data.size()));
  std::vector<std::uint8_t> body(type, type + 4);
  body.insert(body.end(), data.begin(), data.end());
  png.insert(png.end(), body.begin(), body.end());
  Put32(png, Crc32(body.data(), body.size()));
}

// `raw`: the scanlines, each with its filter byte.
std::vector<std::uint8_t> HandPng(std::uint32_t w, std::uint32_t h, std::uint8_t depth, std::uint8_t type,
                                  const std::vector<std::uint8_t>& raw) {
  std::vector<std::uint8_t> png = {137, 80, 78, 71, 13, 10, 26, 10};
  std::vector<std::uint8_t> ihdr;
  Put32(ihdr, w);
  Put32(ihdr, h);
  ihdr.insert(ihdr.end(), {depth, type, 0, 0, 0});
  Chunk(png, "IHDR", ihdr);
  std::vector<std::uint8_t> z = {0x78, 0x01, 0x01};  // zlib header, one final stored block
  const auto len = static_cast<std::uint16_t>(raw.size());
  z.insert(z.end(), {static_cast<std::uint8_t>(len & 0xFF), static_cast<std::uint8_t>(len >> 8),
                     static_cast<std::uint8_t>(~len & 0xFF), static_cast<std::uint8_t>((~len >> 8) & 0xFF)});
  z.insert(z.end(), raw.begin(), raw.end());
  std::uint32_t a = 1, b = 0;
  for (const std::uint8_t c : raw) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  Put32(z, b << 16 | a);
  Chunk(png, "IDAT", z);
  Chunk(png, "IEND", {});
  return png;
}

std::vector<std::uint16_t> Pattern(int w, int h) {
  std::vector<std::uint16_t> d(static_cast<std::size_t>(w * h));
  const std::uint16_t special[] = {0, 1, 255, 256, 65535, 65534, 0x1234, 0x8000};
  for (std::size_t i = 0; i < d.size(); ++i) {
    d[i] = i < 8 ? special[i] : static_cast<std::uint16_t>(i * 2654435761u >> 7);
  }
  return d;
}

// Offset just past the IDAT chunk's CRC.
std::size_t IdatEnd(const std::vector<std::uint8_t>& png) {
  std::size_t at = 8;
  while (at + 8 <= png.size()) {
    const std::uint32_t len = std::uint32_t{png[at]} << 24 | std::uint32_t{png[at + 1]} << 16 |
                              std::uint32_t{png[at + 2]} << 8 | png[at + 3];
    const bool idat = std::memcmp(&png[at + 4], "IDAT", 4) == 0;
    at += 12 + len;
    if (idat) return at;
  }
  return 0;
}

}  // namespace

TEST_CASE("PNG: the decoder reads a hand-built 16-bit gray PNG big-endian, as the spec says") {
  // 3x2, filter 0 per row; samples 0x0102, 0xFF00, 0x0001 / 0x8000, 0x00FF, 0xFFFF.
  const std::vector<std::uint8_t> raw = {0, 0x01, 0x02, 0xFF, 0x00, 0x00, 0x01,
                                         0, 0x80, 0x00, 0x00, 0xFF, 0xFF, 0xFF};
  const auto png = HandPng(3, 2, 16, 0, raw);
  std::vector<std::uint16_t> d;
  REQUIRE(DecodeDepthPng(png, 3, 2, d).ok());
  CHECK(d == std::vector<std::uint16_t>{0x0102, 0xFF00, 0x0001, 0x8000, 0x00FF, 0xFFFF});
  // The same file as colour: 16-bit gray scaled to 8 bits and replicated.
  std::vector<std::uint8_t> rgb;
  REQUIRE(DecodeRgbPng(png, 3, 2, rgb).ok());
  REQUIRE(rgb.size() == 18);
  CHECK(rgb[0] == 0x01);
  CHECK(rgb[1] == 0x01);
  CHECK(rgb[3] == 0xFF);
  CHECK(rgb[15] == 0xFF);
}

TEST_CASE("PNG: the decoder reads hand-built 8-bit RGB and gray PNGs") {
  const std::vector<std::uint8_t> raw_rgb = {0, 1, 2, 3, 4, 5, 6, 0, 7, 8, 9, 250, 251, 252};
  std::vector<std::uint8_t> rgb;
  REQUIRE(DecodeRgbPng(HandPng(2, 2, 8, 2, raw_rgb), 2, 2, rgb).ok());
  CHECK(rgb == std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 250, 251, 252});
  const std::vector<std::uint8_t> raw_gray = {0, 10, 200};
  REQUIRE(DecodeRgbPng(HandPng(2, 1, 8, 0, raw_gray), 2, 1, rgb).ok());
  CHECK(rgb == std::vector<std::uint8_t>{10, 10, 10, 200, 200, 200});
}

TEST_CASE("PNG: 16-bit depth round trip is exact (0, 1, 255, 256, 65535 ...)") {
  for (const auto& [w, h] : {std::pair{7, 5}, std::pair{1, 1}, std::pair{64, 3}, std::pair{16, 12}}) {
    const auto d = Pattern(w, h);
    std::vector<std::uint8_t> png;
    REQUIRE(EncodeDepthPng(d, w, h, png).ok());
    std::vector<std::uint16_t> back;
    REQUIRE(DecodeDepthPng(png, w, h, back).ok());
    CHECK(back == d);
  }
}

TEST_CASE("PNG: 8-bit RGB round trip is exact") {
  std::mt19937 rng(7);
  std::vector<std::uint8_t> rgb(9 * 4 * 3);
  for (auto& c : rgb) c = static_cast<std::uint8_t>(rng());
  std::vector<std::uint8_t> png, back;
  REQUIRE(EncodeRgbPng(rgb, 9, 4, png).ok());
  REQUIRE(DecodeRgbPng(png, 9, 4, back).ok());
  CHECK(back == rgb);
}

TEST_CASE("PNG: size and type mismatches name both") {
  std::vector<std::uint8_t> png;
  REQUIRE(EncodeDepthPng(Pattern(7, 5), 7, 5, png).ok());
  std::vector<std::uint16_t> d(3, 1);
  Status s = DecodeDepthPng(png, 8, 5, d);
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(std::string(s.message()) == "PNG is 7x5, expected 8x5");
  CHECK(d.empty());

  std::vector<std::uint8_t> rgb_png;
  REQUIRE(EncodeRgbPng(std::vector<std::uint8_t>(7 * 5 * 3, 9), 7, 5, rgb_png).ok());
  s = DecodeDepthPng(rgb_png, 7, 5, d);
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(std::string(s.message()) == "depth PNG must be 16-bit grayscale, got 8-bit RGB");

  s = DecodeDepthPng(png, 0, 5, d);
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(!EncodeDepthPng(Pattern(7, 5), 7, 4, png).ok());
  CHECK(!EncodeRgbPng(std::vector<std::uint8_t>(5), 1, 1, png).ok());
  CHECK(!EncodeDepthPng(std::vector<std::uint16_t>(1), 9000, 0, png).ok());
}

TEST_CASE("PNG: larger than the limit -> the size is still named") {
  const auto png = HandPng(9000, 1, 16, 0, {0, 0, 0});  // header only matters
  std::vector<std::uint16_t> d;
  const Status s = DecodeDepthPng(png, 16, 12, d);
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(std::string(s.message()) == "PNG is 9000x1, expected 16x12");
}

TEST_CASE("PNG: every truncation and corrupt bytes are errors") {
  std::vector<std::uint8_t> png;
  REQUIRE(EncodeDepthPng(Pattern(16, 12), 16, 12, png).ok());
  const std::size_t idat_end = IdatEnd(png);
  REQUIRE(idat_end > 40);
  std::vector<std::uint16_t> d;
  // Every cut up to the IEND chunk's own CRC (libspng does not read that one: nothing follows).
  for (std::size_t n = 0; n < png.size() - 4; ++n) {
    const Status s = DecodeDepthPng(std::span(png).first(n), 16, 12, d);
    CHECK_MESSAGE(!s.ok(), "truncated to " << n);
    CHECK(s.message()[0] != '\0');
    CHECK(d.empty());
  }
  auto bad = png;
  bad[0] ^= 0xFF;  // signature
  CHECK(DecodeDepthPng(bad, 16, 12, d).code() == StatusCode::kDataLoss);
  bad = png;
  bad[idat_end - 10] ^= 0x55;  // inside IDAT: CRC mismatch
  CHECK(DecodeDepthPng(bad, 16, 12, d).code() == StatusCode::kDataLoss);
  // Valid CRC, corrupt zlib data: an independent PNG whose adler32 is wrong.
  auto hand = HandPng(3, 1, 16, 0, {0, 1, 2, 3, 4, 5, 6});
  const std::size_t adler = hand.size() - 12 - 4 - 4;  // IEND (12), IDAT CRC (4), adler (4)
  hand[adler] ^= 1;
  const std::size_t idat_type = 8 + 25 + 4;
  const std::uint32_t crc = Crc32(&hand[idat_type], adler + 4 - idat_type);
  for (int k = 0; k < 4; ++k) hand[adler + 4 + k] = static_cast<std::uint8_t>(crc >> (24 - 8 * k));
  CHECK(DecodeDepthPng(hand, 3, 1, d).code() == StatusCode::kDataLoss);
}

TEST_CASE("PNG: decoding same-sized images allocates nothing once warmed up") {
  std::vector<std::uint8_t> depth_png, rgb_png;
  REQUIRE(EncodeDepthPng(Pattern(64, 48), 64, 48, depth_png).ok());
  REQUIRE(EncodeRgbPng(std::vector<std::uint8_t>(64 * 48 * 3, 77), 64, 48, rgb_png).ok());
  std::vector<std::uint16_t> d;
  std::vector<std::uint8_t> rgb;
  REQUIRE(DecodeDepthPng(depth_png, 64, 48, d).ok());
  REQUIRE(DecodeRgbPng(rgb_png, 64, 48, rgb).ok());
  alloc::Scope scope;
  for (int i = 0; i < 5; ++i) {
    REQUIRE(DecodeDepthPng(depth_png, 64, 48, d).ok());
    REQUIRE(DecodeRgbPng(rgb_png, 64, 48, rgb).ok());
  }
  CHECK(scope.allocations() == 0);
  CHECK(d == Pattern(64, 48));
}

}  // namespace gw::rec
