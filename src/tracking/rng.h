#pragma once
/// \file
/// The tracker's seeded random generator: PCG32 (O'Neill 2014, pcg32 "XSH RR" 64/32, the
/// reference pcg-c-basic stream), with uniform and normal deviates whose algorithms are fixed
/// here, so the same seed gives bit-identical sequences on every compiler and libc
/// (std::normal_distribution's algorithm is implementation-defined).
///
/// Memory: 32 bytes, no heap. Complexity: O(1) per draw (Normal: Marsaglia's polar method, an
/// expected 1.27 pairs of uniforms per two deviates). No errors.

#include <cstdint>

namespace gw {

class Pcg32 {
 public:
  /// Seeded as pcg32_srandom_r(state, sequence) of the reference implementation.
  explicit Pcg32(std::uint64_t seed = 0x853c49e6748fea9bULL,
                 std::uint64_t sequence = 0xda3e39cb94b95bdbULL) {
    Seed(seed, sequence);
  }

  /// Restarts the stream (and drops a cached normal deviate).
  void Seed(std::uint64_t seed, std::uint64_t sequence = 0xda3e39cb94b95bdbULL);

  /// The next 32 uniform bits.
  std::uint32_t NextU32();

  /// Uniform integer in [0, n), unbiased (Lemire's multiply-and-reject). n == 0 returns 0.
  std::uint32_t UniformBelow(std::uint32_t n);

  /// Uniform double in [0, 1) with 53 random bits (two 32-bit draws).
  double Uniform01();

  /// Standard normal deviate N(0, 1) by Marsaglia's polar method: u, v uniform in (-1, 1),
  /// rejected unless 0 < s = u² + v² < 1; returns u·sqrt(-2 ln s / s) and caches v·(same)
  /// for the next call.
  double Normal();

 private:
  std::uint64_t state_ = 0;
  std::uint64_t inc_ = 1;
  double cached_ = 0.0;
  bool has_cached_ = false;
};

}  // namespace gw
