#include "grasp/signature.h"

#include <cmath>
#include <cstdint>

#include "geometry/solve_augmented.h"

namespace gw {

Status ValidateSignatureConfig(const SignatureConfig& config) {
  if (config.bins < 1 || config.bins > static_cast<int>(kMaxBins)) {
    return InvalidArgument("signature.bins must be in [1, %d], got %d", static_cast<int>(kMaxBins),
                           config.bins);
  }
  if (!std::isfinite(config.c_min) || !std::isfinite(config.c_max) ||
      !(config.c_max > config.c_min)) {
    return InvalidArgument("signature needs finite c_min < c_max, got [%g, %g]",
                           static_cast<double>(config.c_min), static_cast<double>(config.c_max));
  }
  if (config.polynomial &&
      (config.poly_degree < 0 || config.poly_degree > kMaxPolyDegree ||
       config.poly_degree >= config.bins)) {
    return InvalidArgument("signature.poly_degree must be in [0, min(%d, bins-1)], got %d",
                           kMaxPolyDegree, config.poly_degree);
  }
  return Status::Ok();
}

Status FitPolynomial(std::span<const float> y, int degree, std::span<float> out) {
  const std::size_t n = y.size();
  if (degree < 0 || degree > kMaxPolyDegree) {
    return InvalidArgument("polynomial degree must be in [0, %d], got %d", kMaxPolyDegree, degree);
  }
  if (static_cast<std::size_t>(degree) >= n) {
    return InvalidArgument("polynomial degree %d needs more than %zu samples", degree, n);
  }
  if (out.size() != n) {
    return InvalidArgument("polynomial output has %zu slots for %zu samples", out.size(), n);
  }
  for (float v : y) {
    if (!std::isfinite(v)) return InvalidArgument("polynomial input is not finite");
  }
  constexpr int kM = kMaxPolyDegree + 1;
  const int m = degree + 1;
  // Normal equations (VᵀV) a = Vᵀy, V the Vandermonde matrix in x ∈ [-1, 1]. Row-major with the
  // right-hand side as column m (an augmented matrix).
  double a[kM][kM + 1] = {};
  double pw[2 * kM - 1];
  for (std::size_t i = 0; i < n; ++i) {
    const double x = (2.0 * static_cast<double>(i) + 1.0) / static_cast<double>(n) - 1.0;
    pw[0] = 1.0;
    for (int k = 1; k < 2 * m - 1; ++k) pw[k] = pw[k - 1] * x;
    for (int r = 0; r < m; ++r) {
      for (int c = 0; c < m; ++c) a[r][c] += pw[r + c];
      a[r][m] += pw[r] * static_cast<double>(y[i]);
    }
  }
  double coef[kM] = {};
  if (!SolveAugmented<kM>(a, m, 1e-300, coef)) return Internal("polynomial normal equations singular");
  for (std::size_t i = 0; i < n; ++i) {
    const double x = (2.0 * static_cast<double>(i) + 1.0) / static_cast<double>(n) - 1.0;
    double v = 0.0;
    for (int k = m - 1; k >= 0; --k) v = v * x + coef[k];  // Horner
    out[i] = static_cast<float>(v);
  }
  return Status::Ok();
}

void Signature::Clear() {
  bins_ = 0;
  count_ = 0;
  ignored_ = 0;
  mean_ = 0.0f;
}

Status Signature::Compute(std::span<const float> curvature, const SignatureConfig& config) {
  Clear();
  GW_RETURN_IF_ERROR(ValidateSignatureConfig(config));
  const std::size_t bins = static_cast<std::size_t>(config.bins);
  std::array<std::size_t, kMaxBins> counts{};
  const double lo = static_cast<double>(config.c_min);
  const double scale = static_cast<double>(bins) / (static_cast<double>(config.c_max) - lo);
  double sum = 0.0;
  std::size_t used = 0;
  std::size_t ignored = 0;
  for (float c : curvature) {
    if (!std::isfinite(c)) {
      ++ignored;
      continue;
    }
    const double pos = (static_cast<double>(c) - lo) * scale;
    std::size_t b = 0;
    if (pos >= static_cast<double>(bins)) {
      b = bins - 1;
    } else if (pos > 0.0) {
      b = static_cast<std::size_t>(pos);  // floor for pos > 0
    }
    ++counts[b];
    sum += static_cast<double>(c);
    ++used;
  }
  ignored_ = ignored;
  if (used == 0) {
    return Unavailable("signature: no finite curvature among %zu values", curvature.size());
  }
  const double inv = 1.0 / static_cast<double>(used);
  if (config.polynomial) {
    for (std::size_t b = 0; b < bins; ++b) {
      values_[b] = static_cast<float>(static_cast<double>(counts[b]) * inv);
    }
    const std::span<float> v(values_.data(), bins);
    GW_RETURN_IF_ERROR(FitPolynomial(v, config.poly_degree, v));
    if (config.cumulative) {
      double acc = 0.0;
      for (std::size_t b = 0; b < bins; ++b) {
        acc += static_cast<double>(values_[b]);
        values_[b] = static_cast<float>(acc);
      }
    }
  } else if (config.cumulative) {
    // From the integer counts, so the CDF ends exactly at 1 and equal inputs give equal bits.
    std::size_t acc = 0;
    for (std::size_t b = 0; b < bins; ++b) {
      acc += counts[b];
      values_[b] = static_cast<float>(static_cast<double>(acc) * inv);
    }
  } else {
    for (std::size_t b = 0; b < bins; ++b) {
      values_[b] = static_cast<float>(static_cast<double>(counts[b]) * inv);
    }
  }
  bins_ = bins;
  count_ = used;
  mean_ = static_cast<float>(sum * inv);
  return Status::Ok();
}

Status Signature::Assign(std::span<const float> values) {
  Clear();
  if (values.empty() || values.size() > kMaxBins) {
    return InvalidArgument("signature needs 1..%zu values, got %zu", kMaxBins, values.size());
  }
  for (float v : values) {
    if (!std::isfinite(v)) return InvalidArgument("signature values must be finite");
  }
  for (std::size_t i = 0; i < values.size(); ++i) values_[i] = values[i];
  bins_ = values.size();
  return Status::Ok();
}

}  // namespace gw
