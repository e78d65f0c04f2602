#include "tracking/rng.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>

namespace gw {
namespace {

TEST_CASE("Pcg32: the reference pcg32 stream (pcg32-demo, seed 42, sequence 54)") {
  Pcg32 rng(42u, 54u);
  const std::uint32_t expected[] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u,
                                    0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
  for (std::uint32_t e : expected) CHECK(rng.NextU32() == e);
}

TEST_CASE("Pcg32: reseeding restarts the stream, including the cached normal") {
  Pcg32 a(7u), b(7u);
  double first = a.Normal();
  a.Seed(7u);
  CHECK(a.Normal() == first);
  CHECK(b.Normal() == first);
  CHECK(a.Normal() == b.Normal());
}

TEST_CASE("Pcg32: Uniform01 in [0,1), mean 1/2, variance 1/12") {
  Pcg32 rng(123u);
  const int n = 200000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform01();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  // 5 standard errors: sd(mean) = sqrt(1/12 / n) = 6.5e-4.
  CHECK(std::fabs(mean - 0.5) < 3.3e-3);
  CHECK(std::fabs(var - 1.0 / 12.0) < 1.5e-3);
}

TEST_CASE("Pcg32: UniformBelow covers [0,n) evenly and never reaches n") {
  Pcg32 rng(99u);
  int counts[7] = {};
  const int n = 70000;
  for (int i = 0; i < n; ++i) {
    const std::uint32_t x = rng.UniformBelow(7u);
    REQUIRE(x < 7u);
    ++counts[x];
  }
  double chi2 = 0.0;
  for (int c : counts) chi2 += (c - 10000.0) * (c - 10000.0) / 10000.0;
  CHECK(chi2 < 22.46);  // chi-square, 6 degrees of freedom, p = 0.001
  CHECK(rng.UniformBelow(0u) == 0u);
  CHECK(rng.UniformBelow(1u) == 0u);
}

TEST_CASE("Pcg32: Normal has mean 0, variance 1, and normal tails") {
  Pcg32 rng(2016u);
  const int n = 400000;
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  int beyond2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    if (std::fabs(x) > 2.0) ++beyond2;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean, kurt = sum4 / n;
  // Standard errors: mean 1/sqrt(n) = 1.6e-3; variance sqrt(2/n) = 2.2e-3; E[x^4] = 3,
  // sd sqrt(96/n) = 0.015; P(|x| > 2) = 0.0455, sd 3.3e-4. Bounds at ~5 standard errors.
  CHECK(std::fabs(mean) < 8e-3);
  CHECK(std::fabs(var - 1.0) < 0.011);
  CHECK(std::fabs(kurt - 3.0) < 0.08);
  CHECK(std::fabs(static_cast<double>(beyond2) / n - 0.0455) < 1.7e-3);
}

}  // namespace
}  // namespace gw
