#include "tracking/running_stats.h"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

namespace gw {
namespace {

TEST_CASE("RunningStats matches the two-pass mean and sample deviation") {
  const std::vector<double> xs = {120, 95, 300, 250, 251, 87, 500, 499, 133, 180};
  RunningStats s;
  CHECK(s.stddev() == 0.0);
  double sum = 0.0;
  for (double x : xs) {
    s.Add(x);
    sum += x;
  }
  const double mean = sum / xs.size();
  double ss = 0.0;
  for (double x : xs) ss += (x - mean) * (x - mean);
  CHECK(s.count() == xs.size());
  CHECK(s.mean() == doctest::Approx(mean).epsilon(1e-14));
  CHECK(s.stddev() == doctest::Approx(std::sqrt(ss / (xs.size() - 1))).epsilon(1e-13));
}

TEST_CASE("RunningStats: no cancellation around a large offset") {
  RunningStats s;
  for (int i = 0; i < 1000; ++i) s.Add(1e9 + (i % 2 == 0 ? 1.0 : -1.0));
  CHECK(s.mean() == doctest::Approx(1e9));
  CHECK(s.stddev() == doctest::Approx(std::sqrt(1000.0 / 999.0)).epsilon(1e-9));
  s.Reset();
  CHECK(s.count() == 0);
}

}  // namespace
}  // namespace gw
