#pragma once
/// \file
/// The start-up arena: one caller-owned byte buffer, carved into typed spans while the
/// pipeline is built, never freed piecemeal, never touched per frame.
///
/// Two-pass use, so the composition root allocates exactly once:
///   Arena sizing;                       // no buffer: only counts bytes
///   Build(config, sizing);              // same code path as the real build
///   buffer = allocate(sizing.used());   // the only allocation, done by the caller
///   Arena arena(buffer); Build(config, arena);
/// Errors: Allocate returns kResourceExhausted when the buffer is too small (the sizing pass never
/// fails for size). Complexity O(n) per Allocate (value-initialises the elements).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <type_traits>

#include "core/status.h"

namespace gw {

class Arena {
 public:
  /// A sizing arena: Allocate returns empty spans of the right size bookkeeping only.
  Arena() = default;
  /// An arena over caller-owned memory.
  explicit Arena(std::span<std::byte> buffer) : buffer_(buffer), sizing_(false) {}

  [[nodiscard]] bool sizing() const { return sizing_; }
  /// Bytes handed out so far, including alignment padding.
  [[nodiscard]] std::size_t used() const { return used_; }
  [[nodiscard]] std::size_t capacity() const { return buffer_.size(); }

  /// `n` value-initialised elements of T. In sizing mode returns a null span of size 0 and only
  /// counts (callers must not touch it; Build code only stores the span).
  template <typename T>
  Result<std::span<T>> Allocate(std::size_t n) {
    static_assert(std::is_trivially_destructible_v<T>, "arena memory is never destroyed");
    const std::size_t align = alignof(T);
    const std::size_t start = (used_ + align - 1) / align * align;
    const std::size_t bytes = n * sizeof(T);
    if (n != 0 && bytes / n != sizeof(T)) return ResourceExhausted("arena: size overflow");
    if (sizing_) {
      // A type aligned beyond max_align_t (Eigen's fixed-size types on armhf: 16 > 8) may need
      // that much more padding in a buffer that is only max-aligned: counted here, so that
      // used() + kSlack always suffices.
      used_ = start + bytes + (align > kSlack ? align - kSlack : 0);
      return std::span<T>();
    }
    // The buffer base may be less aligned than T: align the absolute address.
    const auto base = reinterpret_cast<std::uintptr_t>(buffer_.data());
    const std::uintptr_t abs = (base + start + align - 1) / align * align;
    const std::size_t off = static_cast<std::size_t>(abs - base);
    if (off + bytes > buffer_.size()) {
      return ResourceExhausted("arena: %zu bytes requested, %zu of %zu left", bytes,
                               buffer_.size() - (off < buffer_.size() ? off : buffer_.size()),
                               buffer_.size());
    }
    T* p = reinterpret_cast<T*>(buffer_.data() + off);
    std::uninitialized_value_construct_n(p, n);
    used_ = off + bytes;
    return std::span<T>(p, n);
  }

  /// As Allocate<T>(n), storing the span in `out` (left unchanged on error), so Init code reads
  /// `GW_RETURN_IF_ERROR(arena.Allocate(n, buffer_));`.
  template <typename T>
  [[nodiscard]] Status Allocate(std::size_t n, std::span<T>& out) {
    Result<std::span<T>> r = Allocate<T>(n);
    if (!r.ok()) return r.status();
    out = *r;
    return Status::Ok();
  }

  /// Worst-case padding the caller should add to a sizing result when its buffer is not
  /// max-aligned.
  static constexpr std::size_t kSlack = alignof(std::max_align_t);

 private:
  std::span<std::byte> buffer_;
  bool sizing_ = true;
  std::size_t used_ = 0;
};

}  // namespace gw
