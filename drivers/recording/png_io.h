#pragma once
/// \file
/// PNG images of a TUM-style session, decoded from and encoded to memory with libspng.
///
/// Depth images are 16-bit grayscale (TUM: 5000 units per metre, 0 = no reading); colour images
/// are 8-bit RGB, interleaved, row-major. The caller always states the size it expects, so a
/// hostile file cannot choose how much memory is allocated: the header is checked against that
/// size before any pixel buffer is touched, and libspng's own limits (image side <= kMaxPngSide,
/// any chunk and the ancillary-chunk cache <= kMaxPngChunk) bound what it allocates internally.
///
/// Memory: libspng's internal allocations (context, zlib state, row buffers) come from a
/// thread-local scratch block that grows to the largest decode seen and is then reused, so
/// decoding same-sized images into vectors that already have the capacity allocates nothing.
/// Thread-safe (one scratch block per thread); not reentrant.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/status.h"

namespace gw::rec {

/// Largest image side accepted (pixels), for decoding and encoding.
inline constexpr int kMaxPngSide = 8192;
/// Largest PNG chunk, and largest total of cached ancillary chunks, libspng may hold (bytes).
inline constexpr std::size_t kMaxPngChunk = std::size_t{16} << 20;

/// Decodes a 16-bit grayscale PNG (`png`, the whole file) into `out` (width*height samples,
/// row-major, host byte order; resized, capacity reused).
/// Errors: kInvalidArgument if width/height is outside 1..kMaxPngSide, if the image is not
/// width x height (the message gives both sizes) or not 16-bit grayscale (it gives the bit depth
/// and colour type); kDataLoss for a corrupt or truncated file (libspng's reason). On error
/// `out` is empty (capacity kept).
/// Complexity: O(file size + width*height).
[[nodiscard]] Status DecodeDepthPng(std::span<const std::uint8_t> png, int width, int height,
                                    std::vector<std::uint16_t>& out);

/// Decodes a PNG of any colour type and bit depth to 8-bit RGB (`out`: width*height*3 bytes,
/// resized, capacity reused; alpha is dropped, 16-bit samples are scaled to 8 bits, palettes
/// expanded). Errors and complexity as DecodeDepthPng.
[[nodiscard]] Status DecodeRgbPng(std::span<const std::uint8_t> png, int width, int height,
                                  std::vector<std::uint8_t>& out);

/// Encodes `depth` (width*height samples, host order) as a 16-bit grayscale PNG into `out`
/// (replaced). Errors: kInvalidArgument if the size is outside 1..kMaxPngSide or `depth` does
/// not hold width*height samples; kInternal if libspng fails. Complexity: O(width*height).
/// Memory: a temporary big-endian copy of the image.
[[nodiscard]] Status EncodeDepthPng(std::span<const std::uint16_t> depth, int width, int height,
                                    std::vector<std::uint8_t>& out);

/// Encodes `rgb` (width*height*3 bytes) as an 8-bit RGB PNG into `out` (replaced).
/// Errors and complexity as EncodeDepthPng.
[[nodiscard]] Status EncodeRgbPng(std::span<const std::uint8_t> rgb, int width, int height,
                                  std::vector<std::uint8_t>& out);

}  // namespace gw::rec
