#pragma once
/// \file
/// Mt19937: the 32-bit Mersenne Twister (Matsumoto & Nishimura 1998), the same sequence as
/// std::mt19937 for the same 32-bit seed, with 32-bit words. libstdc++'s std::mt19937 keeps its
/// state in uint_fast32_t (64-bit words on x86-64 and aarch64), so its state refill moves twice
/// the memory and is not vectorised; this refill is three plain loops over uint32_t, the first of
/// which (227 of the 624 words) GCC 12 vectorises at -O2 (-fopt-info-vec). It is the simulator's
/// noise generator (kinect_noise.cpp: about 700,000 draws per 640×480 frame).
/// Memory: 2.5 kB of state. Complexity: O(1) amortised per draw (one refill per 624 draws).

#include <array>
#include <cstddef>
#include <cstdint>

namespace gw::sim {

class Mt19937 {
 public:
  static constexpr std::size_t kN = 624;
  static constexpr std::size_t kM = 397;

  explicit Mt19937(std::uint32_t seed = 5489u) { Seed(seed); }

  /// std::mt19937's seeding: x[0] = seed, x[i] = 1812433253 (x[i-1] ^ (x[i-1] >> 30)) + i.
  void Seed(std::uint32_t seed) {
    state_[0] = seed;
    for (std::uint32_t i = 1; i < kN; ++i) {
      state_[i] = 1812433253u * (state_[i - 1] ^ (state_[i - 1] >> 30)) + i;
    }
    next_ = kN;  // the first draw refills, as std::mt19937's does
  }

  /// The next 32-bit output.
  std::uint32_t operator()() {
    if (next_ >= kN) Refill();
    std::uint32_t y = state_[next_++];
    y ^= y >> 11;
    y ^= (y << 7) & 0x9d2c5680u;
    y ^= (y << 15) & 0xefc60000u;
    y ^= y >> 18;
    return y;
  }

 private:
  static std::uint32_t Twist(std::uint32_t upper, std::uint32_t lower, std::uint32_t far) {
    const std::uint32_t y = (upper & 0x80000000u) | (lower & 0x7fffffffu);
    return far ^ (y >> 1) ^ ((y & 1u) * 0x9908b0dfu);
  }

  void Refill() {
    std::uint32_t* x = state_.data();
    for (std::size_t i = 0; i < kN - kM; ++i) x[i] = Twist(x[i], x[i + 1], x[i + kM]);
    for (std::size_t i = kN - kM; i < kN - 1; ++i) x[i] = Twist(x[i], x[i + 1], x[i + kM - kN]);
    x[kN - 1] = Twist(x[kN - 1], x[0], x[kM - 1]);
    next_ = 0;
  }

  std::array<std::uint32_t, kN> state_{};
  std::size_t next_ = kN;
};

}  // namespace gw::sim
