#pragma once
/// \file
/// Signature: the object's curvature histogram of one frame (the paper's Sec. 4.2 "signature":
/// the distribution of the PCA curvature c = λ0/(λ0+λ1+λ2) of Eq. 9–10 over the object points).
///
/// Pipeline of one Compute:  curvature values ─▶ histogram (normalised to sum 1)
///   ─▶ [polynomial=true] least-squares polynomial of degree poly_degree at the bin centres
///   ─▶ [cumulative=true] running sum over bins (the CDF; last value 1 without the polynomial).
/// Binning: bin b covers [c_min + b·w, c_min + (b+1)·w), w = (c_max − c_min)/bins; values below
/// c_min go to bin 0, values at or above c_max to the last bin. Non-finite values (NaN, ±inf)
/// are ignored and counted in ignored().
/// Memory: inline, kMaxBins floats; no heap. Complexity: O(n + bins) plus O(bins·d + d³) for the
/// polynomial of degree d.

#include <array>
#include <cstddef>
#include <span>

#include "core/status.h"

namespace gw {

inline constexpr std::size_t kMaxBins = 128;
inline constexpr int kMaxPolyDegree = 10;

struct SignatureConfig {
  int bins = 32;          ///< 1..kMaxBins
  float c_min = 0.0f;     ///< lower edge of bin 0
  float c_max = 0.1f;     ///< upper edge of the last bin (> c_min)
  /// Replace the histogram by its polynomial fit (the paper's option). On by default: it removes
  /// most per-bin sampling noise (with 1000 noisy points the detector's d' roughly doubles, see
  /// deformation_detector.h).
  bool polynomial = true;
  int poly_degree = 4;    ///< 0..kMaxPolyDegree, and < bins (4 beat 6 and 8 in simulation)
  bool cumulative = false;  ///< CDF instead of the density (less per-bin noise)
};

/// kInvalidArgument naming the first bad field (bins range, non-finite or empty [c_min,c_max),
/// poly_degree range when polynomial is set).
[[nodiscard]] Status ValidateSignatureConfig(const SignatureConfig& config);

/// Least-squares polynomial of degree `degree` through (x_i, y_i), x_i the centres of
/// y.size() equal bins mapped to [-1, 1] (conditioning), evaluated back at the x_i into `out`.
/// Solves the normal equations in double (Gaussian elimination with partial pivoting, fixed
/// (kMaxPolyDegree+1)² storage). Because the basis holds the constant, sum(out) == sum(y) up to
/// rounding. Errors: kInvalidArgument if degree is outside [0, kMaxPolyDegree], degree >=
/// y.size(), out.size() != y.size() or y has non-finite values; kInternal if the system is
/// singular (cannot happen for degree < y.size()). Complexity O(n·d + d³). `out` may alias `y`.
[[nodiscard]] Status FitPolynomial(std::span<const float> y, int degree, std::span<float> out);

class Signature {
 public:
  /// Builds the signature of one frame. On error the signature is empty (values() is empty,
  /// count() 0). Errors: bad config -> kInvalidArgument; no finite value in `curvature` ->
  /// kUnavailable (ignored() still counts the rejected values).
  [[nodiscard]] Status Compute(std::span<const float> curvature, const SignatureConfig& config);
  /// Sets the values directly (tests, replay of recorded signatures). count() becomes 0 and
  /// mean() 0. Errors: kInvalidArgument if empty, longer than kMaxBins or not finite.
  [[nodiscard]] Status Assign(std::span<const float> values);
  /// Forgets everything (empty signature).
  void Clear();

  /// The bins() values (density, fit or CDF per the config). Empty before a successful Compute.
  [[nodiscard]] std::span<const float> values() const { return {values_.data(), bins_}; }
  [[nodiscard]] std::size_t bins() const { return bins_; }
  [[nodiscard]] bool empty() const { return bins_ == 0; }
  /// Finite inputs that went into the histogram.
  [[nodiscard]] std::size_t count() const { return count_; }
  /// Mean curvature of the finite inputs (including those clamped into the end bins).
  [[nodiscard]] float mean() const { return mean_; }
  /// Non-finite inputs skipped.
  [[nodiscard]] std::size_t ignored() const { return ignored_; }

 private:
  std::array<float, kMaxBins> values_{};
  std::size_t bins_ = 0;
  std::size_t count_ = 0;
  std::size_t ignored_ = 0;
  float mean_ = 0.0f;
};

}  // namespace gw
