#pragma once
/// \file
/// Delta modulation (DM) of a signature (the paper's Sec. 4.3): a staircase approximation s_k
/// follows the signal x_k; each sample emits one bit
///     b_k = 1 if x_k >= s_k (then s_{k+1} = s_k + δ),  b_k = 0 otherwise (s_{k+1} = s_k − δ).
/// Ties count as "above" so that a constant signal gives 1010… from a staircase started on it.
///
/// Sampling (α): the signal's values sit at integer positions 0..N−1 (bin indices); the
/// modulator takes α samples per bin interval, linearly interpolating between neighbours, i.e.
/// samples at positions k/α for k = 0..(N−1)·α: M = (N−1)·α + 1 samples and bits. α = 1 uses
/// the signal values themselves. The paper's "sampling interval" is 1/α bins.
///
/// Staircase start:
///  - kFirstSample (the paper): s_0 = x_0.
///  - kEvenGrid: s_0 = the point of the grid {(φ + 2j)·δ : j ∈ ℤ} nearest to x_0, φ =
///    grid_offset (default 1/2). Then every staircase, for any signal, lives on the same levels
///    (φ + L)·δ with L ≡ k (mod 2) at sample k. Two close signals then make the same
///    decisions except where they straddle a level, and a local disagreement heals within a few
///    samples. With kFirstSample the level grid moves
///    with x_0, so the 1010… phase of flat regions flips with noise in x_0 and XOR distances
///    between noisy copies of one signal become large and erratic (see deformation_detector.h).
///    φ = 1/2 keeps exact values 0 and 1 (empty bins, CDF tail when 1/δ is an integer) half a
///    step away from a level; other φ shift the level grid (deformation_detector.h averages
///    several).
/// The staircase is computed as s_0 + L·δ in double from the integer level L (no drift).
/// Memory: BitString is 1024 bits inline. Complexity O(M).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/status.h"

namespace gw {

enum class StaircaseStart : std::uint8_t { kFirstSample, kEvenGrid };

inline constexpr int kMaxDeltaAlpha = 64;

struct DeltaConfig {
  /// Step δ (> 0), in signature units. It must exceed the frame-to-frame noise of the
  /// signature's values, else the XOR of two noisy copies saturates near 1/2 of the bits and no
  /// threshold separates a deformation: with 32 polynomial-fitted density bins from a few
  /// hundred curvature samples that noise is ~0.01-0.03 per bin (δ = 0.01 gave calibrated
  /// thresholds of 0.45-0.5 in simulation, δ = 0.03 gives 0.1-0.3).
  float delta = 0.03f;
  /// Samples per bin interval, 1..kMaxDeltaAlpha (sampling interval 1/α). 8 (249 bits for 32
  /// bins) avoids slope overload on the signature's peak and averages the XOR over more decisions.
  int alpha = 8;
  StaircaseStart start = StaircaseStart::kEvenGrid;  ///< see the file comment
  float grid_offset = 0.5f;  ///< φ in [0, 1): kEvenGrid levels at (φ + L)·δ
};

/// kInvalidArgument naming the bad field.
[[nodiscard]] Status ValidateDeltaConfig(const DeltaConfig& config);

/// A bit sequence of up to kCapacity bits in 64-bit words. Bits past size() are kept 0.
class BitString {
 public:
  static constexpr std::size_t kCapacity = 1024;

  void Clear();
  /// Appends a bit; false (and nothing changes) when full.
  bool PushBack(bool bit);
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  /// Bit i; false for i >= size().
  [[nodiscard]] bool Get(std::size_t i) const;
  /// Number of positions where the two strings differ (popcount of the XOR).
  /// Errors: kInvalidArgument when the sizes differ.
  [[nodiscard]] Result<std::size_t> Hamming(const BitString& other) const;
  /// out = this XOR other (the paper's deformation pulse train). kInvalidArgument on size
  /// mismatch. `out` may be `*this` or `other`.
  [[nodiscard]] Status Xor(const BitString& other, BitString& out) const;
  /// Number of 1 bits.
  [[nodiscard]] std::size_t Count() const;
  bool operator==(const BitString& other) const;

 private:
  static constexpr std::size_t kWords = kCapacity / 64;
  std::array<std::uint64_t, kWords> words_{};
  std::size_t size_ = 0;
};

class DeltaModulator {
 public:
  /// Number of samples (and bits) for an n-value signal: (n−1)·α + 1, 0 for n = 0.
  [[nodiscard]] static std::size_t SampleCount(std::size_t n, int alpha);
  /// The staircase's first value s_0 for a signal starting at x0 (see the file comment).
  [[nodiscard]] static double StartValue(float x0, const DeltaConfig& config);

  /// Replaces `out` with the DM bits of `signal`. Errors: kInvalidArgument for a bad config, an
  /// empty or non-finite signal; kResourceExhausted if SampleCount > BitString::kCapacity
  /// (`out` is then empty). Allocation-free.
  [[nodiscard]] Status Modulate(std::span<const float> signal, const DeltaConfig& config,
                                BitString& out) const;
};

}  // namespace gw
