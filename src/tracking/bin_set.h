#pragma once
/// \file
/// The KLD-sampling histogram: a fixed open-addressing hash set of 6-D integer bin keys (three
/// position bins, three rotation bins), cleared in O(1) by a generation stamp.
///
/// Memory: from the start-up Arena at Init, capacity = the smallest power of two >= 2·max_keys
/// slots of 28 bytes (key + stamp), so the load factor stays <= 1/2. No heap.
/// Complexity: Insert expected O(1) (linear probing at load <= 1/2); Clear O(1), except once
/// every 2^32 clears when the stamps are zeroed (O(capacity)).
/// Errors: Init kInvalidArgument (max_keys 0 or > 2^24), kResourceExhausted (arena too small).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/arena.h"
#include "core/status.h"

namespace gw {

/// One bin: 6 signed bin indices.
struct BinKey {
  std::int32_t c[6] = {};
  friend bool operator==(const BinKey& a, const BinKey& b) {
    for (int i = 0; i < 6; ++i)
      if (a.c[i] != b.c[i]) return false;
    return true;
  }
};

/// The bin of coordinate x for bins of width `size` (> 0): floor(x / size), so -0.1 mm falls in
/// bin -1, not in bin 0 with +0.1 mm as truncation toward zero would have it. Saturates at the
/// int32 range; NaN maps to INT32_MIN.
inline std::int32_t BinIndex(double x, double size) {
  const double f = std::floor(x / size);
  if (!(f > -2147483648.0)) return INT32_MIN;
  if (f > 2147483647.0) return INT32_MAX;
  return static_cast<std::int32_t>(f);
}

enum class BinInsert : std::uint8_t {
  kNew,      ///< The key was not in the set; it is now.
  kPresent,  ///< Already there; nothing changed.
  kFull,     ///< max_keys keys are held; nothing changed.
};

class BinSet {
 public:
  /// Carves the table for up to `max_keys` keys from `arena` (sizing arenas only count).
  [[nodiscard]] Status Init(std::size_t max_keys, Arena& arena);

  /// Empties the set (O(1): bumps the generation stamp).
  void Clear();

  /// Adds `key` if absent (see BinInsert). Precondition: Init succeeded on a real arena.
  BinInsert Insert(const BinKey& key);

  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t max_keys() const { return max_keys_; }
  [[nodiscard]] std::size_t slots() const { return keys_.size(); }

 private:
  friend struct BinSetTestPeer;  // bin_set_test.cpp: drives the generation to its wrap-around
  std::span<BinKey> keys_;
  std::span<std::uint32_t> stamps_;  // slot is occupied iff stamps_[i] == generation_
  std::size_t mask_ = 0;
  std::size_t max_keys_ = 0;
  std::size_t size_ = 0;
  std::uint32_t generation_ = 1;
};

}  // namespace gw
