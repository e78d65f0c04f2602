#pragma once
/// \file
/// Welford's running mean and standard deviation (Welford 1962): the paper's Γ(t) = μ + σ of
/// the particle counts γ(1..t) (Sec. 3.4), in O(1) time and memory per sample, no heap, without
/// the cancellation of the sum-of-squares formula.

#include <cmath>
#include <cstdint>

namespace gw {

class RunningStats {
 public:
  void Add(double x) {
    ++n_;
    const double d = x - mean_;
    mean_ += d / static_cast<double>(n_);
    m2_ += d * (x - mean_);
  }
  void Reset() { *this = RunningStats(); }

  [[nodiscard]] std::uint64_t count() const { return n_; }
  /// 0 before the first sample.
  [[nodiscard]] double mean() const { return mean_; }
  /// Sample standard deviation (n - 1 in the denominator); 0 below two samples.
  [[nodiscard]] double stddev() const {
    return n_ < 2 ? 0.0 : std::sqrt(m2_ / static_cast<double>(n_ - 1));
  }

 private:
  std::uint64_t n_ = 0;
  double mean_ = 0.0;
  double m2_ = 0.0;
};

}  // namespace gw
