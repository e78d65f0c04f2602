#pragma once
/// \file
/// Fox's KLD-sampling bound (Fox 2003, Eq. 9): the number of samples that keeps the
/// Kullback-Leibler distance between the sample-based and the true posterior below epsilon with
/// probability 1 - delta, given k occupied bins:
///   n = (k-1)/(2 epsilon) · {1 - 2/(9(k-1)) + sqrt(2/(9(k-1))) · z}³   (k >= 2; 0 for k <= 1)
/// where z = z_{1-delta} is the upper 1-delta quantile of the standard normal (2.326 for
/// delta = 0.99). PCL 1.13 (KLDAdaptiveParticleFilterTracker::calcBound) evaluates z as the
/// normal CDF at delta instead (0.839 for delta = 0.99), which asks for roughly half the
/// particles at small k; KldZMode::kPcl reproduces that.
///
/// All functions are pure, O(1), use no memory and cannot fail (inputs out of range are the
/// caller's: TrackerConfig::Validate checks them).

#include <cstddef>
#include <cstdint>

namespace gw {

enum class KldZMode : std::uint8_t {
  kFox = 0,  ///< z = Φ⁻¹(delta), the upper normal quantile (Fox 2003).
  kPcl = 1,  ///< z = Φ(delta), what PCL 1.13 computes.
};

/// Φ(x), the standard normal CDF, as 0.5·erfc(-x/√2).
double NormalCdf(double x);

/// Φ⁻¹(p) for 0 < p < 1: Acklam's rational approximation (relative error 1.15e-9) refined by one
/// Halley step on Φ, accurate to ~1e-15. Returns -inf/+inf at p <= 0 / p >= 1.
double NormalQuantile(double p);

/// The z of the bound for `delta` (e.g. 0.99) in the given mode.
double KldZ(double delta, KldZMode mode);

/// Fox's bound above, as a real number (callers compare the sample count against it).
double KldBound(std::size_t k, double epsilon, double z);

}  // namespace gw
