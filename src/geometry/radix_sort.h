#pragma once
/// \file
/// RadixSort: a stable LSD radix sort of records by an unsigned integer key of at most 64 bits,
/// a byte a pass. Passes whose byte every key shares are skipped; one pass over the records
/// builds every pass's histogram (8 KiB on the stack). The voxel grid's and the supervoxels'
/// voxel order (geometry/voxel_grid.h, perception/supervoxel_segmenter.h).
/// Memory: `scratch`, at least as large as `data`, from the caller. Complexity O(n · passes).
/// Never allocates.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace gw {
namespace radix_detail {

// Byte histograms of the low `P` bytes of every key, one pass over the records.
template <int P, typename T, typename KeyFn>
void Histograms(const T* e, std::size_t n, KeyFn key, std::array<std::array<std::uint32_t, 256>, 8>& hist) {
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t k = key(e[i]);
    for (int b = 0; b < P; ++b) ++hist[static_cast<std::size_t>(b)][(k >> (8 * b)) & 0xFFu];
  }
}

}  // namespace radix_detail

/// Sorts `data` by key(record) (an unsigned value below 2^key_bits, key_bits in [0, 64]),
/// stably. Returns the span that holds the result: `data` or the first data.size() records of
/// `scratch` (the other one is overwritten). scratch.size() >= data.size() is the caller's.
template <typename T, typename KeyFn>
std::span<T> RadixSort(std::span<T> data, std::span<T> scratch, int key_bits, KeyFn key) {
  const std::size_t n = data.size();
  const int passes = (key_bits + 7) / 8;
  std::array<std::array<std::uint32_t, 256>, 8> hist{};
  switch (passes) {
    case 0: break;
    case 1: radix_detail::Histograms<1>(data.data(), n, key, hist); break;
    case 2: radix_detail::Histograms<2>(data.data(), n, key, hist); break;
    case 3: radix_detail::Histograms<3>(data.data(), n, key, hist); break;
    case 4: radix_detail::Histograms<4>(data.data(), n, key, hist); break;
    case 5: radix_detail::Histograms<5>(data.data(), n, key, hist); break;
    case 6: radix_detail::Histograms<6>(data.data(), n, key, hist); break;
    case 7: radix_detail::Histograms<7>(data.data(), n, key, hist); break;
    default: radix_detail::Histograms<8>(data.data(), n, key, hist); break;
  }
  T* src = data.data();
  T* dst = scratch.data();
  for (int b = 0; b < passes && b < 8; ++b) {
    auto& h = hist[static_cast<std::size_t>(b)];
    // A byte equal for all keys leaves the order unchanged: skip the pass.
    bool trivial = false;
    for (std::uint32_t c : h) trivial = trivial || c == n;
    if (trivial) continue;
    std::uint32_t sum = 0;
    for (std::uint32_t& c : h) {
      const std::uint32_t count = c;
      c = sum;
      sum += count;
    }
    const int shift = 8 * b;
    for (std::size_t i = 0; i < n; ++i) dst[h[(key(src[i]) >> shift) & 0xFFu]++] = src[i];
    T* t = src;
    src = dst;
    dst = t;
  }
  return {src, n};
}

}  // namespace gw
