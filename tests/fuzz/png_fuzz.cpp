// Fuzz target: the session PNG decoders (drivers/recording/png_io.h). Any input decodes or fails
// with a message and an empty image; a decoded image has exactly the requested size, encodes and
// decodes back to the same pixels, and is rejected at any other requested size.
#include <cstdint>
#include <span>
#include <vector>

#include "recording/png_io.h"

namespace {

// The size to ask for: the header's when plausible (so valid files decode), else 8x6.
void RequestedSize(const std::uint8_t* data, std::size_t size, int& w, int& h) {
  w = 8;
  h = 6;
  if (size < 24) return;
  const auto be32 = [&](std::size_t at) {
    return std::uint32_t{data[at]} << 24 | std::uint32_t{data[at + 1]} << 16 | std::uint32_t{data[at + 2]} << 8 |
           data[at + 3];
  };
  const std::uint32_t iw = be32(16), ih = be32(20);
  if (iw >= 1 && ih >= 1 && iw <= 256 && ih <= 256) {
    w = static_cast<int>(iw);
    h = static_cast<int>(ih);
  }
}

// A copy of the input with every chunk's CRC recomputed, so that mutations reach the decoder
// past libspng's CRC checks.
std::vector<std::uint8_t> FixCrcs(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> png(data, data + size);
  std::size_t at = 8;
  while (at + 12 <= png.size()) {
    const std::size_t len = std::size_t{png[at]} << 24 | std::size_t{png[at + 1]} << 16 |
                            std::size_t{png[at + 2]} << 8 | png[at + 3];
    if (len > png.size() - at - 12) break;
    std::uint32_t crc = 0xFFFFFFFFu;
    for (std::size_t i = at + 4; i < at + 8 + len; ++i) {
      crc ^= png[i];
      for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    crc = ~crc;
    for (int k = 0; k < 4; ++k) png[at + 8 + len + k] = static_cast<std::uint8_t>(crc >> (24 - 8 * k));
    at += 12 + len;
  }
  return png;
}

template <typename T, typename Decode, typename Encode>
void Check(std::span<const std::uint8_t> png, int w, int h, std::size_t channels, Decode decode, Encode encode) {
  static std::vector<T> image, again;
  static std::vector<std::uint8_t> encoded;
  const gw::Status s = decode(png, w, h, image);
  if (!s.ok()) {
    if (s.message()[0] == '\0' || !image.empty()) __builtin_trap();
    return;
  }
  if (image.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * channels) __builtin_trap();
  if (decode(png, w + 1, h, again).ok() || decode(png, w, h + 1, again).ok()) __builtin_trap();
  if (!encode(image, w, h, encoded).ok()) __builtin_trap();
  if (!decode(encoded, w, h, again).ok() || again != image) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> png(data, size);
  int w = 0, h = 0;
  RequestedSize(data, size, w, h);
  const std::vector<std::uint8_t> fixed = FixCrcs(data, size);
  for (const std::span<const std::uint8_t> in : {png, std::span<const std::uint8_t>(fixed)}) {
    Check<std::uint16_t>(in, w, h, 1, gw::rec::DecodeDepthPng, gw::rec::EncodeDepthPng);
    Check<std::uint8_t>(in, w, h, 3, gw::rec::DecodeRgbPng, gw::rec::EncodeRgbPng);
  }
  return 0;
}
