#include "core/small_median.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace gw {
namespace {

TEST_CASE("SmallMedian: odd and even n against a sorted copy; v left sorted") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-5.0f, 5.0f);
  for (int n = 1; n <= 15; ++n) {
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<float> v(static_cast<std::size_t>(n));
      for (float& x : v) x = trial % 4 == 0 ? static_cast<float>(static_cast<int>(u(rng))) : u(rng);  // ties too
      std::vector<float> s = v;
      std::sort(s.begin(), s.end());
      const std::size_t h = static_cast<std::size_t>(n / 2);
      const float want = n % 2 == 1 ? s[h] : 0.5f * (s[h - 1] + s[h]);
      CHECK(SmallMedian(v.data(), n) == want);
      CHECK(v == s);
    }
  }
  float one = 2.5f;
  CHECK(SmallMedian(&one, 1) == 2.5f);
  float two[2] = {4.0f, 1.0f};
  CHECK(SmallMedian(two, 2) == 2.5f);
}

}  // namespace
}  // namespace gw
