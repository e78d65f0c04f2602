#include "sim/mt19937.h"

#include <doctest/doctest.h>

#include <cstdint>
#include <random>

namespace gw::sim {
namespace {

TEST_CASE("Mt19937: the standard's check value and std::mt19937's sequence for any seed") {
  // The C++ standard ([rand.predef]): the 10000th draw of a default-constructed mt19937.
  Mt19937 standard;
  std::uint32_t v = 0;
  for (int i = 0; i < 10000; ++i) v = standard();
  CHECK(v == 4123659995u);
  // std::mt19937 (libstdc++'s own implementation) as the oracle, across several refills.
  for (std::uint32_t seed : {0u, 1u, 5489u, 0x9E3779B9u, 0xFFFFFFFFu}) {
    CAPTURE(seed);
    Mt19937 ours(seed);
    std::mt19937 theirs(seed);
    int differ = 0;
    for (int i = 0; i < 5 * 624 + 17; ++i) differ += ours() != static_cast<std::uint32_t>(theirs());
    CHECK(differ == 0);
  }
  // Re-seeding starts the sequence over.
  Mt19937 a(7);
  const std::uint32_t first = a();
  for (int i = 0; i < 1000; ++i) (void)a();
  a.Seed(7);
  CHECK(a() == first);
}

}  // namespace
}  // namespace gw::sim
