#pragma once
/// \file
/// Walker's alias table built by Vose's method (Vose 1991): O(1) draws from a discrete
/// distribution given by non-negative weights, used to resample the particle set.
///
/// Memory: from the start-up Arena at Init, per entry one double and three uint32 (prob, alias,
/// two work lists): 20·max_n bytes. No heap.
/// Complexity: Build O(n); Sample O(1) (one UniformBelow and one Uniform01 draw).
/// Errors: Init kInvalidArgument (max_n 0 or > 2^31), kResourceExhausted (arena too small);
/// Build kInvalidArgument (empty, more than max_n weights, a weight negative or not finite, or
/// a zero sum), the table unchanged.

#include <cstddef>
#include <cstdint>
#include <span>

#include "core/arena.h"
#include "core/status.h"
#include "tracking/rng.h"

namespace gw {

class AliasSampler {
 public:
  [[nodiscard]] Status Init(std::size_t max_n, Arena& arena);

  /// Builds the table for P(i) = weights[i] / sum(weights).
  [[nodiscard]] Status Build(std::span<const double> weights);

  /// An index in [0, size()) drawn with the built probabilities. Precondition: Build succeeded.
  std::uint32_t Sample(Pcg32& rng) const;

  [[nodiscard]] std::size_t size() const { return n_; }

 private:
  std::span<double> prob_;
  std::span<std::uint32_t> alias_;
  std::span<std::uint32_t> small_;
  std::span<std::uint32_t> large_;
  std::size_t n_ = 0;
};

}  // namespace gw
