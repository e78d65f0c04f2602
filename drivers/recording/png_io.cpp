#include "recording/png_io.h"

#include <spng.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>

namespace gw::rec {
namespace {

// libspng (and the zlib it drives) allocate a context, the inflate state and window, and row
// buffers for every image. Its allocator hooks are plain C functions without a user pointer,
// hence a thread-local bump arena: reset at the start of every image, grown after an image
// whose demand did not fit, so the steady state of a replay (same-sized images) is
// allocation-free. Blocks that do not fit come from malloc and are freed normally.
class SpngArena {
 public:
  static constexpr std::size_t kAlign = alignof(std::max_align_t);
  static constexpr std::size_t kHeader = kAlign;  // holds the payload size
  static constexpr std::size_t kMaxBlock = std::size_t{64} << 20;

  void Reset() {
    if (demand_ > capacity_bytes() && demand_ <= kMaxBlock) {
      block_.assign((demand_ + demand_ / 4) / sizeof(std::max_align_t) + 1, std::max_align_t{});
    }
    used_ = 0;
    demand_ = 0;
  }

  void* Malloc(std::size_t n) {
    if (n > std::numeric_limits<std::size_t>::max() / 2) return nullptr;
    const std::size_t need = (n + kHeader + kAlign - 1) / kAlign * kAlign;
    demand_ += need;
    unsigned char* h;
    if (used_ + need <= capacity_bytes()) {
      h = base() + used_;
      used_ += need;
    } else {
      h = static_cast<unsigned char*>(std::malloc(need));
      if (h == nullptr) return nullptr;
    }
    std::memcpy(h, &n, sizeof(n));
    return h + kHeader;
  }

  void* Calloc(std::size_t count, std::size_t size) {
    if (size != 0 && count > std::numeric_limits<std::size_t>::max() / 2 / size) return nullptr;
    void* p = Malloc(count * size);
    if (p != nullptr) std::memset(p, 0, count * size);
    return p;
  }

  void* Realloc(void* p, std::size_t n) {
    if (p == nullptr) return Malloc(n);
    std::size_t old;
    std::memcpy(&old, static_cast<unsigned char*>(p) - kHeader, sizeof(old));
    void* q = Malloc(n);
    if (q == nullptr) return nullptr;  // realloc semantics: p stays valid
    std::memcpy(q, p, std::min(old, n));
    Free(p);
    return q;
  }

  void Free(void* p) {
    if (p == nullptr) return;
    unsigned char* h = static_cast<unsigned char*>(p) - kHeader;
    if (h >= base() && h < base() + capacity_bytes()) return;  // reclaimed at the next Reset
    std::free(h);
  }

 private:
  unsigned char* base() { return reinterpret_cast<unsigned char*>(block_.data()); }
  std::size_t capacity_bytes() const { return block_.size() * sizeof(std::max_align_t); }

  std::vector<std::max_align_t> block_;
  std::size_t used_ = 0;
  std::size_t demand_ = 0;  // bytes the current image asked for, fitted or not
};

thread_local SpngArena t_arena;

void* ArenaMalloc(std::size_t n) { return t_arena.Malloc(n); }
void* ArenaRealloc(void* p, std::size_t n) { return t_arena.Realloc(p, n); }
void* ArenaCalloc(std::size_t c, std::size_t s) { return t_arena.Calloc(c, s); }
void ArenaFree(void* p) { t_arena.Free(p); }

spng_alloc kArenaAlloc = {ArenaMalloc, ArenaRealloc, ArenaCalloc, ArenaFree};

// One libspng context for one image; the arena is reset first (no earlier context is alive).
class Context {
 public:
  explicit Context(int flags) {
    t_arena.Reset();
    ctx_ = spng_ctx_new2(&kArenaAlloc, flags);
  }
  ~Context() { spng_ctx_free(ctx_); }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  spng_ctx* get() const { return ctx_; }

 private:
  spng_ctx* ctx_ = nullptr;
};

std::uint32_t Be32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
}

const char* ColourTypeName(std::uint8_t t) {
  switch (t) {
    case SPNG_COLOR_TYPE_GRAYSCALE: return "grayscale";
    case SPNG_COLOR_TYPE_TRUECOLOR: return "RGB";
    case SPNG_COLOR_TYPE_INDEXED: return "palette";
    case SPNG_COLOR_TYPE_GRAYSCALE_ALPHA: return "grayscale+alpha";
    case SPNG_COLOR_TYPE_TRUECOLOR_ALPHA: return "RGBA";
    default: return "unknown";
  }
}

Status CheckRequestedSize(int width, int height) {
  if (width < 1 || height < 1 || width > kMaxPngSide || height > kMaxPngSide) {
    return InvalidArgument("PNG: image size %dx%d outside 1..%d", width, height, kMaxPngSide);
  }
  return Status::Ok();
}

// Sets the input and reads the header, then checks it is width x height.
Status OpenDecoder(const Context& c, std::span<const std::uint8_t> png, int width, int height,
                   spng_ihdr& ihdr) {
  if (c.get() == nullptr) return Internal("PNG: libspng could not create a decoder");
  spng_ctx* ctx = c.get();
  if (spng_set_image_limits(ctx, kMaxPngSide, kMaxPngSide) != 0 ||
      spng_set_chunk_limits(ctx, kMaxPngChunk, kMaxPngChunk) != 0) {
    return Internal("PNG: libspng rejected the limits");
  }
  int e = spng_set_png_buffer(ctx, png.data(), png.size());
  if (e == 0) e = spng_get_ihdr(ctx, &ihdr);
  if ((e == SPNG_EUSER_WIDTH || e == SPNG_EUSER_HEIGHT) && png.size() >= 24) {
    // Beyond libspng's limit: the header is well-formed enough to name its size.
    return InvalidArgument("PNG is %ux%u, expected %dx%d", Be32(png.data() + 16),
                           Be32(png.data() + 20), width, height);
  }
  if (e != 0) return DataLoss("PNG: %s", spng_strerror(e));
  if (ihdr.width != static_cast<std::uint32_t>(width) ||
      ihdr.height != static_cast<std::uint32_t>(height)) {
    return InvalidArgument("PNG is %ux%u, expected %dx%d", ihdr.width, ihdr.height, width, height);
  }
  return Status::Ok();
}

Status Decode(spng_ctx* ctx, void* out, std::size_t bytes, int fmt) {
  std::size_t len = 0;
  int e = spng_decoded_image_size(ctx, fmt, &len);
  if (e != 0) return DataLoss("PNG: %s", spng_strerror(e));
  if (len != bytes) return Internal("PNG: decoded size %zu, expected %zu", len, bytes);
  e = spng_decode_image(ctx, out, len, fmt, 0);
  // libspng stops at the end of the zlib stream; reading on to IEND also checks the last IDAT's
  // CRC, so a file cut anywhere is an error, not only one cut inside the pixel data.
  if (e == 0) e = spng_decode_chunks(ctx);
  if (e != 0) return DataLoss("PNG: %s", spng_strerror(e));
  return Status::Ok();
}

int AppendToVector(spng_ctx*, void* user, void* src, std::size_t length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(user);
  const auto* p = static_cast<const std::uint8_t*>(src);
  try {
    out->insert(out->end(), p, p + length);
  } catch (...) {  // never through libspng's C frames
    return SPNG_IO_ERROR;
  }
  return 0;
}

// The public functions' vectors may fail to grow: that is a Status too.
template <typename F>
Status NoThrow(F&& f) {
  try {
    return f();
  } catch (const std::bad_alloc&) {
    return ResourceExhausted("PNG: out of memory");
  }
}

Status Encode(const void* image, std::size_t bytes, int width, int height, std::uint8_t bit_depth,
              std::uint8_t colour_type, std::vector<std::uint8_t>& out) {
  out.clear();
  Context c(SPNG_CTX_ENCODER);
  spng_ctx* ctx = c.get();
  if (ctx == nullptr) return Internal("PNG: libspng could not create an encoder");
  spng_ihdr ihdr = {};
  ihdr.width = static_cast<std::uint32_t>(width);
  ihdr.height = static_cast<std::uint32_t>(height);
  ihdr.bit_depth = bit_depth;
  ihdr.color_type = colour_type;
  int e = spng_set_png_stream(ctx, AppendToVector, &out);
  if (e == 0) e = spng_set_ihdr(ctx, &ihdr);
  // Speed over size: a session is hundreds of frames. zlib level 3 with the "up" filter alone
  // (measured on a simulated 640x480 depth + rgb session) encodes ~2.5x faster than libspng's
  // defaults for ~35 % more bytes (0.22 MB per frame pair instead of 0.16).
  if (e == 0) e = spng_set_option(ctx, SPNG_IMG_COMPRESSION_LEVEL, 3);
  if (e == 0) e = spng_set_option(ctx, SPNG_FILTER_CHOICE, SPNG_FILTER_CHOICE_UP);
  if (e == 0) e = spng_encode_image(ctx, image, bytes, SPNG_FMT_RAW, SPNG_ENCODE_FINALIZE);
  if (e != 0) {
    out.clear();
    return Internal("PNG: libspng could not encode: %s", spng_strerror(e));
  }
  return Status::Ok();
}

Status DecodeDepthPngImpl(std::span<const std::uint8_t> png, int width, int height,
                          std::vector<std::uint16_t>& out) {
  out.clear();
  GW_RETURN_IF_ERROR(CheckRequestedSize(width, height));
  Context c(0);
  spng_ihdr ihdr = {};
  GW_RETURN_IF_ERROR(OpenDecoder(c, png, width, height, ihdr));
  if (ihdr.bit_depth != 16 || ihdr.color_type != SPNG_COLOR_TYPE_GRAYSCALE) {
    return InvalidArgument("depth PNG must be 16-bit grayscale, got %u-bit %s",
                           unsigned{ihdr.bit_depth}, ColourTypeName(ihdr.color_type));
  }
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  out.resize(n);
  // SPNG_FMT_RAW keeps the file's big-endian samples; convert them here so the byte order is
  // explicit rather than a property of the libspng version.
  const Status s = Decode(c.get(), out.data(), n * 2, SPNG_FMT_RAW);
  if (!s.ok()) {
    out.clear();
    return s;
  }
  auto* bytes = reinterpret_cast<const std::uint8_t*>(out.data());
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t hi = bytes[2 * i], lo = bytes[2 * i + 1];
    out[i] = static_cast<std::uint16_t>(hi << 8 | lo);
  }
  return Status::Ok();
}

Status DecodeRgbPngImpl(std::span<const std::uint8_t> png, int width, int height,
                        std::vector<std::uint8_t>& out) {
  out.clear();
  GW_RETURN_IF_ERROR(CheckRequestedSize(width, height));
  Context c(0);
  spng_ihdr ihdr = {};
  GW_RETURN_IF_ERROR(OpenDecoder(c, png, width, height, ihdr));
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  const bool direct = (ihdr.color_type == SPNG_COLOR_TYPE_TRUECOLOR && ihdr.bit_depth == 8) ||
                      ihdr.color_type == SPNG_COLOR_TYPE_INDEXED;
  if (direct) {
    out.resize(n * 3);
    const Status s = Decode(c.get(), out.data(), n * 3, SPNG_FMT_RGB8);
    if (!s.ok()) out.clear();
    return s;
  }
  // libspng converts every colour type and bit depth to RGBA8; drop the alpha in place.
  out.resize(n * 4);
  const Status s = Decode(c.get(), out.data(), n * 4, SPNG_FMT_RGBA8);
  if (!s.ok()) {
    out.clear();
    return s;
  }
  for (std::size_t i = 0; i < n; ++i) {
    out[3 * i] = out[4 * i];
    out[3 * i + 1] = out[4 * i + 1];
    out[3 * i + 2] = out[4 * i + 2];
  }
  out.resize(n * 3);
  return Status::Ok();
}

Status EncodeDepthPngImpl(std::span<const std::uint16_t> depth, int width, int height,
                          std::vector<std::uint8_t>& out) {
  out.clear();
  GW_RETURN_IF_ERROR(CheckRequestedSize(width, height));
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (depth.size() != n) {
    return InvalidArgument("PNG: depth image has %zu samples, expected %dx%d = %zu", depth.size(),
                           width, height, n);
  }
  std::vector<std::uint8_t> be(n * 2);
  for (std::size_t i = 0; i < n; ++i) {
    be[2 * i] = static_cast<std::uint8_t>(depth[i] >> 8);
    be[2 * i + 1] = static_cast<std::uint8_t>(depth[i] & 0xFF);
  }
  return Encode(be.data(), be.size(), width, height, 16, SPNG_COLOR_TYPE_GRAYSCALE, out);
}

Status EncodeRgbPngImpl(std::span<const std::uint8_t> rgb, int width, int height,
                        std::vector<std::uint8_t>& out) {
  out.clear();
  GW_RETURN_IF_ERROR(CheckRequestedSize(width, height));
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (rgb.size() != n * 3) {
    return InvalidArgument("PNG: RGB image has %zu bytes, expected %dx%dx3 = %zu", rgb.size(),
                           width, height, n * 3);
  }
  return Encode(rgb.data(), rgb.size(), width, height, 8, SPNG_COLOR_TYPE_TRUECOLOR, out);
}

}  // namespace

Status DecodeDepthPng(std::span<const std::uint8_t> png, int width, int height,
                      std::vector<std::uint16_t>& out) {
  return NoThrow([&] { return DecodeDepthPngImpl(png, width, height, out); });
}

Status DecodeRgbPng(std::span<const std::uint8_t> png, int width, int height,
                    std::vector<std::uint8_t>& out) {
  return NoThrow([&] { return DecodeRgbPngImpl(png, width, height, out); });
}

Status EncodeDepthPng(std::span<const std::uint16_t> depth, int width, int height,
                      std::vector<std::uint8_t>& out) {
  return NoThrow([&] { return EncodeDepthPngImpl(depth, width, height, out); });
}

Status EncodeRgbPng(std::span<const std::uint8_t> rgb, int width, int height,
                    std::vector<std::uint8_t>& out) {
  return NoThrow([&] { return EncodeRgbPngImpl(rgb, width, height, out); });
}

}  // namespace gw::rec
