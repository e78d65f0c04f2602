#include "tracking/alias_sampler.h"

#include <doctest/doctest.h>

#include <cstddef>
#include <vector>

namespace gw {
namespace {

struct Fixture {
  std::vector<std::byte> mem = std::vector<std::byte>(1 << 16);
  Arena arena{mem};
  AliasSampler sampler;
  Fixture() { REQUIRE(sampler.Init(1000, arena).ok()); }
};

// Pearson's chi-square of `draws` samples against the weights (zero-weight entries must never
// be drawn and are left out of the degrees of freedom).
double ChiSquare(AliasSampler& s, const std::vector<double>& w, int draws, std::uint64_t seed,
                 int* zero_hits) {
  Pcg32 rng(seed);
  std::vector<int> counts(w.size(), 0);
  for (int i = 0; i < draws; ++i) ++counts[s.Sample(rng)];
  double sum = 0.0;
  for (double x : w) sum += x;
  double chi2 = 0.0;
  *zero_hits = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i] == 0.0) {
      *zero_hits += counts[i];
      continue;
    }
    const double e = draws * w[i] / sum;
    chi2 += (counts[i] - e) * (counts[i] - e) / e;
  }
  return chi2;
}

TEST_CASE("AliasSampler: frequencies match the weights (chi-square at a fixed seed)") {
  Fixture f;
  const std::vector<double> w = {1.0, 2.0, 3.0, 4.0, 0.0, 10.0, 0.5, 0.25, 7.0, 0.0, 1e-3, 30.0};
  REQUIRE(f.sampler.Build(w).ok());
  int zero_hits = -1;
  const double chi2 = ChiSquare(f.sampler, w, 200000, 17u, &zero_hits);
  CHECK(zero_hits == 0);
  CHECK(chi2 < 29.59);  // 10 degrees of freedom, p = 0.001
  // The same draws scored against uniform weights must fail: the test can tell.
  const std::vector<double> uniform(w.size(), 1.0);
  REQUIRE(f.sampler.Build(uniform).ok());
  int dummy = 0;
  CHECK(ChiSquare(f.sampler, uniform, 200000, 17u, &dummy) < 32.91);  // 11 dof, p = 0.001
  REQUIRE(f.sampler.Build(w).ok());
  Pcg32 rng(17u);
  std::vector<int> counts(w.size(), 0);
  for (int i = 0; i < 200000; ++i) ++counts[f.sampler.Sample(rng)];
  double wrong = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const double e = 200000.0 / w.size();
    wrong += (counts[i] - e) * (counts[i] - e) / e;
  }
  CHECK(wrong > 1000.0);
}

TEST_CASE("AliasSampler: many near-equal particle weights, as after a likelihood update") {
  Fixture f;
  std::vector<double> w(500);
  Pcg32 g(3u);
  for (double& x : w) x = 0.5 + g.Uniform01();
  REQUIRE(f.sampler.Build(w).ok());
  int zero_hits = 0;
  const double chi2 = ChiSquare(f.sampler, w, 500000, 11u, &zero_hits);
  CHECK(chi2 < 603.4);  // 499 degrees of freedom, p = 0.001
}

TEST_CASE("AliasSampler: one non-zero weight is always drawn") {
  Fixture f;
  const std::vector<double> w = {0.0, 0.0, 5.0, 0.0};
  REQUIRE(f.sampler.Build(w).ok());
  Pcg32 rng(1u);
  for (int i = 0; i < 1000; ++i) REQUIRE(f.sampler.Sample(rng) == 2u);
}

TEST_CASE("AliasSampler::Build rejects bad weights and keeps the table") {
  Fixture f;
  const std::vector<double> good = {1.0, 3.0};
  REQUIRE(f.sampler.Build(good).ok());
  const std::vector<double> negative = {1.0, -1.0};
  const std::vector<double> zero = {0.0, 0.0};
  const std::vector<double> nan = {1.0, 0.0 / 0.0};
  const std::vector<double> too_many(1001, 1.0);
  CHECK(f.sampler.Build(negative).code() == StatusCode::kInvalidArgument);
  CHECK(f.sampler.Build(zero).code() == StatusCode::kInvalidArgument);
  CHECK(f.sampler.Build(nan).code() == StatusCode::kInvalidArgument);
  CHECK(f.sampler.Build(too_many).code() == StatusCode::kInvalidArgument);
  CHECK(f.sampler.Build({}).code() == StatusCode::kInvalidArgument);
  CHECK(f.sampler.size() == 2u);
}

}  // namespace
}  // namespace gw
