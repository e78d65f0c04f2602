#include "grasp/delta_modulator.h"

#include <doctest/doctest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/alloc_counter.h"

namespace gw {
namespace {

DeltaConfig Cfg(float delta, int alpha, StaircaseStart start = StaircaseStart::kFirstSample) {
  DeltaConfig c;
  c.delta = delta;
  c.alpha = alpha;
  c.start = start;
  return c;
}

std::string Bits(const BitString& b) {
  std::string s;
  for (std::size_t i = 0; i < b.size(); ++i) s += b.Get(i) ? '1' : '0';
  return s;
}

std::string Modulate(const std::vector<float>& x, const DeltaConfig& c) {
  BitString b;
  DeltaModulator dm;
  REQUIRE(dm.Modulate(x, c, b).ok());
  return Bits(b);
}

// All values below are multiples of 1/8 and δ = 1/4: exact in binary, so the hand-derived
// sequences (comments: s_k before each decision) do not depend on rounding.
TEST_CASE("constant signal gives 1010... (staircase started on it)") {
  CHECK(Modulate(std::vector<float>(9, 0.5f), Cfg(0.25f, 1)) == "101010101");
  // Even grid, δ = 1/4: levels 1/8 + 2j/4; x = 0.5 -> s_0 = 5/8 (nearest), above x: 0101...
  CHECK(Modulate(std::vector<float>(6, 0.5f), Cfg(0.25f, 1, StaircaseStart::kEvenGrid)) ==
        "010101");
  // x = 0.3 -> s_0 = 1/8 (nearest grid point), below x: 1010...
  CHECK(Modulate(std::vector<float>(6, 0.3f), Cfg(0.25f, 1, StaircaseStart::kEvenGrid)) ==
        "101010");
}

TEST_CASE("ramp: half a step per sample gives 1 0 then (1 1 1 0) repeated") {
  // x_k = k/8: s = 0 .25 0 .25 .5 .75 .5 .75 1 1.25 1 ...
  std::vector<float> x;
  for (int k = 0; k < 14; ++k) x.push_back(0.125f * k);
  CHECK(Modulate(x, Cfg(0.25f, 1)) == "10111011101110");
  // Slope overload: x_k = k (4 steps per sample) -> all ones.
  std::vector<float> steep;
  for (int k = 0; k < 10; ++k) steep.push_back(static_cast<float>(k));
  CHECK(Modulate(steep, Cfg(0.25f, 1)) == "1111111111");
  // Falling ramp, overloaded downwards: the first bit is 1 (tie), then zeros.
  std::vector<float> down;
  for (int k = 0; k < 6; ++k) down.push_back(-static_cast<float>(k));
  CHECK(Modulate(down, Cfg(0.25f, 1)) == "100000");
}

TEST_CASE("step") {
  // x = 0 0 0 1 1 1 1 1 1 1; s = 0 .25 0 .25 .5 .75 1 1.25 1 1.25
  CHECK(Modulate({0, 0, 0, 1, 1, 1, 1, 1, 1, 1}, Cfg(0.25f, 1)) == "1011111010");
  // Even grid: s_0 = 1/8 (levels 1/8 + j/2), x_0 = 0 < 1/8 -> 0 first.
  // s = .125 -.125 .125 -.125 .125 .375 .625 .875 1.125 .875
  CHECK(Modulate({0, 0, 0, 0, 1, 1, 1, 1, 1, 1}, Cfg(0.25f, 1, StaircaseStart::kEvenGrid)) ==
        "0101111101");
}

TEST_CASE("alpha interpolates alpha samples per bin") {
  CHECK(DeltaModulator::SampleCount(3, 2) == 5);
  CHECK(DeltaModulator::SampleCount(1, 8) == 1);
  CHECK(DeltaModulator::SampleCount(0, 8) == 0);
  CHECK(DeltaModulator::SampleCount(32, 8) == 249);
  // Samples 0 .25 .5 .25 0; s = 0 .25 .5 .75 .5
  CHECK(Modulate({0.0f, 0.5f, 0.0f}, Cfg(0.25f, 2)) == "11100");
  // alpha 4 on a ramp of slope 1/2 per bin = 1/8 per sample: as the alpha-1 ramp of slope 1/8.
  std::vector<float> coarse = {0.0f, 0.5f, 1.0f, 1.5f};
  std::vector<float> fine;
  for (int k = 0; k <= 12; ++k) fine.push_back(0.125f * k);
  CHECK(Modulate(coarse, Cfg(0.25f, 4)) == Modulate(fine, Cfg(0.25f, 1)));
}

TEST_CASE("even-grid start is on the grid, within delta of x0, and independent of noise in x0") {
  const DeltaConfig c = Cfg(0.01f, 1, StaircaseStart::kEvenGrid);
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 1000; ++i) {
    const float x0 = u(rng);
    const double s0 = DeltaModulator::StartValue(x0, c);
    const double d = static_cast<double>(0.01f);
    CHECK(std::fabs(s0 - x0) <= d + 1e-9);
    const double j = (s0 - d / 2) / (2 * d);
    CHECK(std::fabs(j - std::round(j)) < 1e-6);
  }
  CHECK(DeltaModulator::StartValue(0.3f, Cfg(0.01f, 1)) == static_cast<double>(0.3f));
  DeltaConfig shifted = Cfg(0.25f, 1, StaircaseStart::kEvenGrid);
  shifted.grid_offset = 0.25f;  // grid (1/4 + 2j)/4 = 1/16 + j/2
  CHECK(DeltaModulator::StartValue(0.35f, shifted) == 0.5625);
  CHECK(DeltaModulator::StartValue(0.3f, shifted) == 0.0625);
  CHECK(DeltaModulator::StartValue(-0.3f, shifted) == -0.4375);
  shifted.grid_offset = 1.0f;
  BitString bits;
  CHECK(DeltaModulator().Modulate(std::vector<float>(3, 0.0f), shifted, bits).code() ==
        StatusCode::kInvalidArgument);
  // Two copies of one signal whose first values differ by 0.01 (noise): with the first-sample
  // start the flat tail's 1010 phase flips (every tail bit differs); on the even grid the bits
  // are identical.
  std::vector<float> a(24, 0.0f), b(24, 0.0f);
  a[0] = 0.5f;
  b[0] = 0.51f;
  BitString ba, bb;
  DeltaModulator dm;
  REQUIRE(dm.Modulate(a, Cfg(0.25f, 1), ba).ok());
  REQUIRE(dm.Modulate(b, Cfg(0.25f, 1), bb).ok());
  // a: s = .5 .75 .5 .25 0 .25 0 ...  -> 1 0 0 0 | 1 0 1 0 ...
  // b: s = .51 .76 .51 .26 .01 -.24   -> 1 0 0 0 | 0 1 0 1 ...
  CHECK(*ba.Hamming(bb) == 20);
  REQUIRE(dm.Modulate(a, Cfg(0.25f, 1, StaircaseStart::kEvenGrid), ba).ok());
  REQUIRE(dm.Modulate(b, Cfg(0.25f, 1, StaircaseStart::kEvenGrid), bb).ok());
  CHECK(*ba.Hamming(bb) == 0);
}

TEST_CASE("staircase rebuilt from the bits tracks a slowly varying signal within delta + slope") {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0.0f, 6.28f);
  for (StaircaseStart start : {StaircaseStart::kFirstSample, StaircaseStart::kEvenGrid}) {
    for (int trial = 0; trial < 20; ++trial) {
      const float delta = 0.01f;
      const float ph = u(rng);
      std::vector<float> x(128);
      for (int i = 0; i < 128; ++i) x[i] = 0.2f + 0.1f * std::sin(0.07f * i + ph);  // |dx| < 0.007
      for (int alpha : {1, 3}) {
        const DeltaConfig c = Cfg(delta, alpha, start);
        BitString b;
        DeltaModulator dm;
        REQUIRE(dm.Modulate(x, c, b).ok());
        REQUIRE(b.size() == DeltaModulator::SampleCount(128, alpha));
        double s = DeltaModulator::StartValue(x[0], c);
        double max_dx = 0.0, max_err = 0.0;
        for (std::size_t k = 0; k < b.size(); ++k) {
          const std::size_t i = k / alpha, r = k % alpha;
          const double xk = r == 0 ? x[i] : x[i] + (double(r) / alpha) * (double(x[i + 1]) - x[i]);
          if (k + 1 < b.size()) {
            const std::size_t i1 = (k + 1) / alpha, r1 = (k + 1) % alpha;
            const double xk1 =
                r1 == 0 ? x[i1] : x[i1] + (double(r1) / alpha) * (double(x[i1 + 1]) - x[i1]);
            max_dx = std::max(max_dx, std::fabs(xk1 - xk));
          }
          max_err = std::max(max_err, std::fabs(xk - s));
          CHECK(b.Get(k) == (xk >= s));  // the bit is the comparison with the rebuilt staircase
          s += b.Get(k) ? delta : -delta;
        }
        CHECK(max_dx < delta);
        CHECK(max_err <= delta + max_dx + 1e-6);
      }
    }
  }
}

TEST_CASE("BitString: Hamming and XOR against a brute-force reference") {
  std::mt19937 rng(4);
  std::bernoulli_distribution coin(0.5);
  for (std::size_t n : {std::size_t{1}, std::size_t{63}, std::size_t{64}, std::size_t{65},
                        std::size_t{500}, BitString::kCapacity}) {
    BitString a, b, x;
    std::vector<bool> va, vb;
    for (std::size_t i = 0; i < n; ++i) {
      va.push_back(coin(rng));
      vb.push_back(coin(rng));
      REQUIRE(a.PushBack(va.back()));
      REQUIRE(b.PushBack(vb.back()));
    }
    std::size_t ref = 0, ones = 0;
    for (std::size_t i = 0; i < n; ++i) {
      ref += va[i] != vb[i];
      ones += va[i];
      CHECK(a.Get(i) == va[i]);
    }
    CHECK(*a.Hamming(b) == ref);
    CHECK(a.Count() == ones);
    REQUIRE(a.Xor(b, x).ok());
    CHECK(x.Count() == ref);
    CHECK(x.size() == n);
    CHECK_FALSE(a.Get(n));  // out of range reads false
  }
  BitString full;
  for (std::size_t i = 0; i < BitString::kCapacity; ++i) REQUIRE(full.PushBack(true));
  CHECK_FALSE(full.PushBack(true));
  CHECK(full.size() == BitString::kCapacity);
  BitString small;
  REQUIRE(small.PushBack(true));
  const Result<std::size_t> h = small.Hamming(full);
  CHECK(h.status().code() == StatusCode::kInvalidArgument);
  BitString out;
  CHECK(small.Xor(full, out).code() == StatusCode::kInvalidArgument);
  BitString same;
  REQUIRE(same.PushBack(true));
  CHECK(same == small);
  full.Clear();
  CHECK(full.empty());
  CHECK(full.Count() == 0);
}

TEST_CASE("errors") {
  DeltaModulator dm;
  BitString b;
  const std::vector<float> x(4, 0.1f);
  CHECK(dm.Modulate({}, DeltaConfig{}, b).code() == StatusCode::kInvalidArgument);
  CHECK(dm.Modulate(x, Cfg(0.0f, 1), b).code() == StatusCode::kInvalidArgument);
  CHECK(dm.Modulate(x, Cfg(-0.1f, 1), b).code() == StatusCode::kInvalidArgument);
  CHECK(dm.Modulate(x, Cfg(std::numeric_limits<float>::infinity(), 1), b).code() ==
        StatusCode::kInvalidArgument);
  CHECK(dm.Modulate(x, Cfg(0.1f, 0), b).code() == StatusCode::kInvalidArgument);
  CHECK(dm.Modulate(x, Cfg(0.1f, kMaxDeltaAlpha + 1), b).code() == StatusCode::kInvalidArgument);
  std::vector<float> nan = x;
  nan[2] = std::numeric_limits<float>::quiet_NaN();
  CHECK(dm.Modulate(nan, DeltaConfig{}, b).code() == StatusCode::kInvalidArgument);
  const std::vector<float> big(128, 0.1f);
  CHECK(dm.Modulate(big, Cfg(0.1f, 8), b).ok());  // 1017 bits
  CHECK(b.size() == 1017);
  CHECK(dm.Modulate(big, Cfg(0.1f, 9), b).code() == StatusCode::kResourceExhausted);
  CHECK(b.empty());
}

TEST_CASE("Modulate allocates nothing") {
  std::vector<float> x(128);
  for (int i = 0; i < 128; ++i) x[i] = 0.05f * std::sin(0.1f * i);
  DeltaModulator dm;
  BitString b, r;
  REQUIRE(dm.Modulate(x, DeltaConfig{}, r).ok());
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope scope;
  bool ok = dm.Modulate(x, DeltaConfig{}, b).ok();
  const Result<std::size_t> h = b.Hamming(r);
  const auto allocations = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(ok);
  CHECK(*h == 0);
  CHECK(allocations == 0);
}

}  // namespace
}  // namespace gw
