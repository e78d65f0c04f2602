#include "grasp/signature.h"

#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <vector>

#include "core/alloc_counter.h"

namespace gw {
namespace {

SignatureConfig Hist(int bins, float lo, float hi) {
  SignatureConfig c;
  c.bins = bins;
  c.c_min = lo;
  c.c_max = hi;
  c.polynomial = false;
  c.cumulative = false;
  return c;
}

// Independent reference: bin by exact rational comparison of the edges, in a std::map.
std::map<int, int> BruteCounts(const std::vector<float>& c, int bins, double lo, double hi) {
  std::map<int, int> m;
  const double w = (hi - lo) / bins;
  for (float v : c) {
    if (!std::isfinite(v)) continue;
    int b = 0;
    while (b < bins - 1 && static_cast<double>(v) >= lo + (b + 1) * w) ++b;
    ++m[b];
  }
  return m;
}

TEST_CASE("histogram matches a brute-force binning, with NaN/inf ignored and clamping") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-0.02f, 0.12f);
  std::vector<float> c;
  for (int i = 0; i < 5000; ++i) c.push_back(u(rng));
  c.push_back(std::numeric_limits<float>::quiet_NaN());
  c.push_back(std::numeric_limits<float>::infinity());
  c.push_back(-std::numeric_limits<float>::infinity());
  c.push_back(0.1f);   // exactly c_max -> last bin
  c.push_back(-1.0f);  // below c_min -> bin 0
  Signature s;
  const SignatureConfig cfg = Hist(20, 0.0f, 0.1f);
  REQUIRE(s.Compute(c, cfg).ok());
  CHECK(s.bins() == 20);
  CHECK(s.ignored() == 3);
  CHECK(s.count() == c.size() - 3);
  const auto ref = BruteCounts(c, 20, 0.0, 0.1);
  double sum = 0.0, mean = 0.0;
  for (int b = 0; b < 20; ++b) {
    const int n = ref.count(b) ? ref.at(b) : 0;
    CHECK(s.values()[b] == doctest::Approx(static_cast<double>(n) / s.count()).epsilon(1e-6));
    sum += s.values()[b];
  }
  CHECK(sum == doctest::Approx(1.0).epsilon(1e-6));
  for (float v : c) {
    if (std::isfinite(v)) mean += v;
  }
  CHECK(s.mean() == doctest::Approx(mean / s.count()).epsilon(1e-5));
}

TEST_CASE("cumulative signature is the prefix sum and ends exactly at 1") {
  std::mt19937 rng(3);
  std::gamma_distribution<float> g(6.0f, 0.02f / 6.0f);
  std::vector<float> c(1234);
  for (float& v : c) v = g(rng);
  SignatureConfig dens = Hist(32, 0.0f, 0.1f);
  SignatureConfig cum = dens;
  cum.cumulative = true;
  Signature a, b;
  REQUIRE(a.Compute(c, dens).ok());
  REQUIRE(b.Compute(c, cum).ok());
  double acc = 0.0;
  for (int i = 0; i < 32; ++i) {
    acc += a.values()[i];
    CHECK(b.values()[i] == doctest::Approx(acc).epsilon(1e-5));
    if (i > 0) CHECK(b.values()[i] >= b.values()[i - 1]);
  }
  CHECK(b.values()[31] == 1.0f);
}

TEST_CASE("polynomial fit reproduces an exactly quadratic histogram") {
  // Bin counts n_b = 5 + 3b + b^2 -> the normalised histogram is a quadratic in the bin centre.
  const int bins = 16;
  std::vector<float> c;
  for (int b = 0; b < bins; ++b) {
    const int n = 5 + 3 * b + b * b;
    for (int k = 0; k < n; ++k) c.push_back((b + 0.5f) / bins * 0.1f);
  }
  SignatureConfig cfg = Hist(bins, 0.0f, 0.1f);
  Signature h;
  REQUIRE(h.Compute(c, cfg).ok());
  cfg.polynomial = true;
  cfg.poly_degree = 2;
  Signature p;
  REQUIRE(p.Compute(c, cfg).ok());
  for (int b = 0; b < bins; ++b) {
    CHECK(p.values()[b] == doctest::Approx(h.values()[b]).epsilon(1e-5));
  }
  cfg.cumulative = true;  // fit then CDF
  Signature pc;
  REQUIRE(pc.Compute(c, cfg).ok());
  CHECK(pc.values()[bins - 1] == doctest::Approx(1.0).epsilon(1e-5));
}

TEST_CASE("FitPolynomial equals an Eigen QR least-squares fit (degrees 0..10)") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 0.2f);
  for (int n : {11, 32, 128}) {
    std::vector<float> y(n);
    for (float& v : y) v = u(rng);
    for (int d = 0; d <= 10 && d < n; ++d) {
      std::vector<float> out(n);
      REQUIRE(FitPolynomial(y, d, out).ok());
      Eigen::MatrixXd v(n, d + 1);
      Eigen::VectorXd yy(n);
      for (int i = 0; i < n; ++i) {
        const double x = (2.0 * i + 1.0) / n - 1.0;
        for (int k = 0; k <= d; ++k) v(i, k) = std::pow(x, k);
        yy(i) = y[i];
      }
      const Eigen::VectorXd coef = v.colPivHouseholderQr().solve(yy);
      const Eigen::VectorXd fit = v * coef;
      double sum_in = 0.0, sum_out = 0.0;
      for (int i = 0; i < n; ++i) {
        CHECK(out[i] == doctest::Approx(fit(i)).epsilon(1e-4).scale(0.2));
        sum_in += y[i];
        sum_out += out[i];
      }
      CHECK(sum_out == doctest::Approx(sum_in).epsilon(1e-5));  // constant in the basis
    }
  }
  std::vector<float> y(8, 1.0f), out(8);
  CHECK(FitPolynomial(y, 8, out).code() == StatusCode::kInvalidArgument);   // degree >= n
  CHECK(FitPolynomial(y, 11, out).code() == StatusCode::kInvalidArgument);  // > max degree
  CHECK(FitPolynomial(y, -1, out).code() == StatusCode::kInvalidArgument);
  std::vector<float> short_out(7);
  CHECK(FitPolynomial(y, 2, short_out).code() == StatusCode::kInvalidArgument);
  y[3] = std::numeric_limits<float>::quiet_NaN();
  CHECK(FitPolynomial(y, 2, out).code() == StatusCode::kInvalidArgument);
}

TEST_CASE("config validation and unavailable input") {
  CHECK(ValidateSignatureConfig(SignatureConfig{}).ok());
  SignatureConfig c;
  c.bins = 0;
  CHECK(ValidateSignatureConfig(c).code() == StatusCode::kInvalidArgument);
  c.bins = static_cast<int>(kMaxBins) + 1;
  CHECK(ValidateSignatureConfig(c).code() == StatusCode::kInvalidArgument);
  c = SignatureConfig{};
  c.c_max = c.c_min;
  CHECK(ValidateSignatureConfig(c).code() == StatusCode::kInvalidArgument);
  c = SignatureConfig{};
  c.c_max = std::numeric_limits<float>::quiet_NaN();
  CHECK(ValidateSignatureConfig(c).code() == StatusCode::kInvalidArgument);
  c = SignatureConfig{};
  c.polynomial = true;
  c.poly_degree = 11;
  CHECK(ValidateSignatureConfig(c).code() == StatusCode::kInvalidArgument);
  c.poly_degree = 4;
  c.bins = 4;
  CHECK(ValidateSignatureConfig(c).code() == StatusCode::kInvalidArgument);
  c.polynomial = false;  // the degree only matters with the polynomial
  CHECK(ValidateSignatureConfig(c).ok());

  Signature s;
  const float one = 0.01f;
  REQUIRE(s.Compute(std::span<const float>(&one, 1), SignatureConfig{}).ok());
  CHECK_FALSE(s.empty());
  SignatureConfig bad;
  bad.bins = -3;
  CHECK(s.Compute(std::span<const float>(&one, 1), bad).code() == StatusCode::kInvalidArgument);
  CHECK(s.empty());
  std::vector<float> nans(10, std::numeric_limits<float>::quiet_NaN());
  CHECK(s.Compute(nans, SignatureConfig{}).code() == StatusCode::kUnavailable);
  CHECK(s.ignored() == 10);
  CHECK(s.values().empty());
  CHECK(s.Compute({}, SignatureConfig{}).code() == StatusCode::kUnavailable);

  const float vals[3] = {0.1f, 0.2f, 0.7f};
  REQUIRE(s.Assign(vals).ok());
  CHECK(s.bins() == 3);
  CHECK(s.values()[2] == 0.7f);
  CHECK(s.Assign({}).code() == StatusCode::kInvalidArgument);
}

TEST_CASE("Compute allocates nothing") {
  std::mt19937 rng(5);
  std::gamma_distribution<float> g(6.0f, 0.02f / 6.0f);
  std::vector<float> c(3000);
  for (float& v : c) v = g(rng);
  Signature s;
  SignatureConfig cfg;  // polynomial by default
  SignatureConfig cum = cfg;
  cum.cumulative = true;
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope scope;
  bool ok = s.Compute(c, cfg).ok();
  ok = s.Compute(c, cum).ok() && ok;
  ok = s.Compute(c, Hist(64, 0.0f, 0.1f)).ok() && ok;
  const auto allocations = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(ok);
  CHECK(allocations == 0);
}

}  // namespace
}  // namespace gw
