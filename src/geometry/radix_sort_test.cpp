#include "geometry/radix_sort.h"

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include <doctest/doctest.h>

namespace gw {
namespace {

struct Rec {
  std::uint64_t key;
  std::uint32_t id;
};

// Against std::stable_sort on random keys of every width, with bytes all keys share (skipped
// passes) and many equal keys (stability), and the result in either buffer.
TEST_CASE("RadixSort: the order of std::stable_sort, for every key width") {
  std::mt19937_64 rng(7);
  for (int bits = 0; bits <= 64; ++bits) {
    CAPTURE(bits);
    for (std::size_t n : {0u, 1u, 2u, 37u, 1000u}) {
      std::vector<Rec> data(n), scratch(n);
      const std::uint64_t mask = bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
      // Keys from a few values, shifted so the low byte is shared when bits > 8.
      for (std::size_t i = 0; i < n; ++i) {
        std::uint64_t k = rng() & mask;
        if (bits > 8) k = (k & ~std::uint64_t{0xFF}) | 0x5A;
        if (i % 3 == 0 && i > 0) k = data[i - 1].key;  // runs of equal keys
        data[i] = Rec{k & mask, static_cast<std::uint32_t>(i)};
      }
      std::vector<Rec> expect = data;
      std::stable_sort(expect.begin(), expect.end(), [](const Rec& a, const Rec& b) { return a.key < b.key; });
      const std::span<Rec> out =
          RadixSort(std::span<Rec>(data), std::span<Rec>(scratch), bits, [](const Rec& r) { return r.key; });
      REQUIRE(out.size() == n);
      CHECK((out.data() == data.data() || out.data() == scratch.data()));
      for (std::size_t i = 0; i < n; ++i) {
        CHECK(out[i].key == expect[i].key);
        CHECK(out[i].id == expect[i].id);
      }
    }
  }
}

}  // namespace
}  // namespace gw
