#include "tracking/alias_sampler.h"

#include <cmath>

namespace gw {

Status AliasSampler::Init(std::size_t max_n, Arena& arena) {
  if (max_n == 0 || max_n > (std::size_t{1} << 31)) {
    return InvalidArgument("alias sampler: max_n must be in [1, 2^31], got %zu", max_n);
  }
  std::span<double> prob;
  std::span<std::uint32_t> alias, small, large;
  GW_RETURN_IF_ERROR(arena.Allocate(max_n, prob));
  GW_RETURN_IF_ERROR(arena.Allocate(max_n, alias));
  GW_RETURN_IF_ERROR(arena.Allocate(max_n, small));
  GW_RETURN_IF_ERROR(arena.Allocate(max_n, large));
  prob_ = prob;
  alias_ = alias;
  small_ = small;
  large_ = large;
  n_ = 0;
  return Status::Ok();
}

Status AliasSampler::Build(std::span<const double> weights) {
  const std::size_t n = weights.size();
  if (n == 0 || n > prob_.size()) {
    return InvalidArgument("alias sampler: %zu weights for a table of %zu", n, prob_.size());
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(weights[i] >= 0.0) || !std::isfinite(weights[i])) {
      return InvalidArgument("alias sampler: weight %zu is %g", i, weights[i]);
    }
    sum += weights[i];
  }
  if (!(sum > 0.0) || !std::isfinite(sum)) {
    return InvalidArgument("alias sampler: the weights sum to %g", sum);
  }
  // Vose: scale to mean 1, pair each "small" entry (< 1) with a "large" one that donates the
  // rest of its column; prob_ holds the scaled mass while the lists are built.
  const double scale = static_cast<double>(n) / sum;
  std::size_t ns = 0, nl = 0;
  for (std::size_t i = 0; i < n; ++i) {
    prob_[i] = weights[i] * scale;
    alias_[i] = static_cast<std::uint32_t>(i);
    if (prob_[i] < 1.0) {
      small_[ns++] = static_cast<std::uint32_t>(i);
    } else {
      large_[nl++] = static_cast<std::uint32_t>(i);
    }
  }
  while (ns > 0 && nl > 0) {
    const std::uint32_t s = small_[--ns];
    const std::uint32_t g = large_[--nl];
    alias_[s] = g;  // prob_[s] keeps s's own mass
    prob_[g] = (prob_[g] + prob_[s]) - 1.0;
    if (prob_[g] < 1.0) {
      small_[ns++] = g;
    } else {
      large_[nl++] = g;
    }
  }
  // What is left is 1 up to rounding (Vose's numerically stable ending).
  while (nl > 0) prob_[large_[--nl]] = 1.0;
  while (ns > 0) prob_[small_[--ns]] = 1.0;
  n_ = n;
  return Status::Ok();
}

std::uint32_t AliasSampler::Sample(Pcg32& rng) const {
  const std::uint32_t i = rng.UniformBelow(static_cast<std::uint32_t>(n_));
  return rng.Uniform01() < prob_[i] ? i : alias_[i];
}

}  // namespace gw
