#include "tracking/rng.h"

#include <cmath>

namespace gw {

void Pcg32::Seed(std::uint64_t seed, std::uint64_t sequence) {
  state_ = 0;
  inc_ = (sequence << 1u) | 1u;
  NextU32();
  state_ += seed;
  NextU32();
  has_cached_ = false;
  cached_ = 0.0;
}

std::uint32_t Pcg32::NextU32() {
  const std::uint64_t old = state_;
  state_ = old * 6364136223846793005ULL + inc_;
  const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
  const auto rot = static_cast<std::uint32_t>(old >> 59u);
  return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
}

std::uint32_t Pcg32::UniformBelow(std::uint32_t n) {
  if (n == 0) return 0;
  // Lemire 2019: the high word of x·n is uniform once the low word's biased region is rejected.
  std::uint64_t m = std::uint64_t{NextU32()} * n;
  auto low = static_cast<std::uint32_t>(m);
  if (low < n) {
    const std::uint32_t threshold = (0u - n) % n;
    while (low < threshold) {
      m = std::uint64_t{NextU32()} * n;
      low = static_cast<std::uint32_t>(m);
    }
  }
  return static_cast<std::uint32_t>(m >> 32u);
}

double Pcg32::Uniform01() {
  const std::uint32_t a = NextU32() >> 5u;  // 27 bits
  const std::uint32_t b = NextU32() >> 6u;  // 26 bits
  return (static_cast<double>(a) * 67108864.0 + static_cast<double>(b)) *
         (1.0 / 9007199254740992.0);
}

double Pcg32::Normal() {
  if (has_cached_) {
    has_cached_ = false;
    return cached_;
  }
  double u = 0.0, v = 0.0, s = 0.0;
  do {
    u = 2.0 * Uniform01() - 1.0;
    v = 2.0 * Uniform01() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double m = std::sqrt(-2.0 * std::log(s) / s);
  cached_ = v * m;
  has_cached_ = true;
  return u * m;
}

}  // namespace gw
