#include "tracking/kld_bound.h"

#include <doctest/doctest.h>

namespace gw {
namespace {

// Reference values computed independently with Python 3's statistics.NormalDist (inv_cdf, cdf)
// and the formula typed anew: (k-1)/(2e) * (1 - a + sqrt(a) z)^3, a = 2/(9(k-1)).
TEST_CASE("NormalQuantile / NormalCdf against Python's statistics.NormalDist") {
  CHECK(NormalQuantile(0.99) == doctest::Approx(2.3263478740408408).epsilon(1e-12));
  CHECK(NormalQuantile(0.975) == doctest::Approx(1.9599639845400536).epsilon(1e-12));
  CHECK(NormalQuantile(0.95) == doctest::Approx(1.6448536269514715).epsilon(1e-12));
  CHECK(NormalQuantile(0.001) == doctest::Approx(-3.090232306167813).epsilon(1e-12));
  CHECK(NormalQuantile(0.5) == doctest::Approx(0.0).epsilon(1e-15));
  CHECK(NormalCdf(0.99) == doctest::Approx(0.8389129404891691).epsilon(1e-12));
  CHECK(KldZ(0.99, KldZMode::kFox) == doctest::Approx(2.3263478740408408).epsilon(1e-12));
  CHECK(KldZ(0.99, KldZMode::kPcl) == doctest::Approx(0.8389129404891691).epsilon(1e-12));
}

TEST_CASE("KldBound: k = 10, epsilon = 0.2 -> 54.2 (Fox) and 30.5 (PCL's z)") {
  const double fox = KldBound(10, 0.2, KldZ(0.99, KldZMode::kFox));
  const double pcl = KldBound(10, 0.2, KldZ(0.99, KldZMode::kPcl));
  CHECK(fox == doctest::Approx(54.241513283183586).epsilon(1e-9));
  CHECK(pcl == doctest::Approx(30.53371596681557).epsilon(1e-9));
}

TEST_CASE("KldBound: a table over k and epsilon, both modes") {
  struct Row {
    std::size_t k;
    double eps, fox, pcl;
  };
  const Row rows[] = {
      {2, 0.05, 65.85773096926759, 16.14976774853563},
      {2, 0.2, 16.464432742316898, 4.037441937133908},
      {3, 0.05, 92.20505345319924, 31.911390831740384},
      {3, 0.2, 23.05126336329981, 7.977847707935096},
      {10, 0.05, 216.96605313273434, 122.13486386726228},
      {50, 0.2, 187.34396873564566, 142.60475329376797},
      {100, 0.05, 1346.5503645393544, 1105.6079111698955},
      {100, 0.2, 336.6375911348386, 276.4019777924739},
      {1000, 0.2, 2764.8037182814833, 2590.7160009410127},
  };
  const double zf = KldZ(0.99, KldZMode::kFox), zp = KldZ(0.99, KldZMode::kPcl);
  for (const Row& r : rows) {
    CAPTURE(r.k);
    CAPTURE(r.eps);
    CHECK(KldBound(r.k, r.eps, zf) == doctest::Approx(r.fox).epsilon(1e-9));
    CHECK(KldBound(r.k, r.eps, zp) == doctest::Approx(r.pcl).epsilon(1e-9));
  }
}

TEST_CASE("KldBound: one bin or none asks for nothing; the bound grows with k") {
  CHECK(KldBound(0, 0.2, 2.3) == 0.0);
  CHECK(KldBound(1, 0.2, 2.3) == 0.0);
  double prev = 0.0;
  for (std::size_t k = 2; k < 200; ++k) {
    const double n = KldBound(k, 0.2, 2.3263478740408408);
    CHECK(n > prev);
    prev = n;
  }
}

}  // namespace
}  // namespace gw
