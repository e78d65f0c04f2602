#include "bench/adjusted_rand_index.h"

#include <doctest/doctest.h>

#include <cstdint>
#include <random>
#include <vector>

namespace {

using gw::bench::AdjustedRandIndex;

// The pair-counting form (Steinley 2004), independent of the contingency-table form under test:
// over all item pairs, n11 = together in both, n00 = apart in both, n10 / n01 = together in one.
// ARI = 2 (n00 n11 − n01 n10) / ((n00 + n01)(n01 + n11) + (n00 + n10)(n10 + n11)).
double PairCountingAri(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
  double n11 = 0, n00 = 0, n10 = 0, n01 = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = i + 1; j < a.size(); ++j) {
      const bool sa = a[i] == a[j], sb = b[i] == b[j];
      if (sa && sb) n11 += 1; else if (!sa && !sb) n00 += 1; else if (sa) n10 += 1; else n01 += 1;
    }
  }
  return 2.0 * (n00 * n11 - n01 * n10) / ((n00 + n01) * (n01 + n11) + (n00 + n10) * (n10 + n11));
}

}  // namespace

TEST_CASE("adjusted Rand index: a worked example (Hubert & Arabie's formula by hand)") {
  // Contingency {{2,1,0},{0,1,2}}: Σ C(n_ij,2) = 2, rows 6, columns 3, C(6,2) = 15:
  // (2 − 6·3/15) / (4.5 − 1.2) = 0.8 / 3.3.
  const std::vector<std::uint32_t> a{0, 0, 0, 1, 1, 1}, b{0, 0, 1, 1, 2, 2};
  auto r = AdjustedRandIndex(a, b);
  REQUIRE(r.ok());
  CHECK(*r == doctest::Approx(0.8 / 3.3).epsilon(1e-12));
}

TEST_CASE("adjusted Rand index: the same partition under other label values is 1") {
  const std::vector<std::uint32_t> a{5, 5, 7, 7, 7, 9, 0xFFFFFFFFu}, b{1, 1, 0, 0, 0, 2, 3};
  auto r = AdjustedRandIndex(a, b);
  REQUIRE(r.ok());
  CHECK(*r == doctest::Approx(1.0));
  // Merging two classes lowers it.
  const std::vector<std::uint32_t> c{1, 1, 1, 1, 1, 2, 3};
  auto m = AdjustedRandIndex(a, c);
  REQUIRE(m.ok());
  CHECK(*m < 0.9);
}

TEST_CASE("adjusted Rand index: equals the pair-counting form on random labelings") {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const std::size_t n = 20 + static_cast<std::size_t>(trial) * 7;
    std::uniform_int_distribution<std::uint32_t> la(0, 2 + static_cast<std::uint32_t>(trial % 5));
    std::uniform_int_distribution<std::uint32_t> lb(0, 3 + static_cast<std::uint32_t>(trial % 3));
    std::vector<std::uint32_t> a(n), b(n);
    for (std::size_t i = 0; i < n; ++i) {
      a[i] = la(rng);
      // Half the items copy a's label, so the index is well above 0.
      b[i] = (i % 2 == 0) ? a[i] : lb(rng);
    }
    auto r = AdjustedRandIndex(a, b);
    REQUIRE(r.ok());
    CHECK(*r == doctest::Approx(PairCountingAri(a, b)).epsilon(1e-9));
  }
}

TEST_CASE("adjusted Rand index: independent labelings score near 0") {
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::uint32_t> l(0, 9);
  std::vector<std::uint32_t> a(4000), b(4000);
  for (std::size_t i = 0; i < a.size(); ++i) { a[i] = l(rng); b[i] = l(rng); }
  auto r = AdjustedRandIndex(a, b);
  REQUIRE(r.ok());
  CHECK(*r == doctest::Approx(0.0).epsilon(0.01));
}

TEST_CASE("adjusted Rand index: trivial partitions and bad input") {
  const std::vector<std::uint32_t> one{4, 4, 4}, other{8, 8, 8}, single{0, 1, 2};
  CHECK(*AdjustedRandIndex(one, other) == 1.0);
  CHECK(*AdjustedRandIndex(one, single) == 0.0);
  CHECK(*AdjustedRandIndex(std::vector<std::uint32_t>{}, std::vector<std::uint32_t>{}) == 1.0);
  const std::vector<std::uint32_t> shorter{1, 2};
  auto bad = AdjustedRandIndex(one, shorter);
  CHECK(bad.status().code() == gw::StatusCode::kInvalidArgument);
}
