#pragma once
/// \file
/// The adjusted Rand index (Hubert & Arabie 1985) of two labelings of the same items: how far two
/// segmentations agree beyond chance. 1 when they are the same partition (whatever the label
/// values), about 0 for independent random labelings, negative below chance.
///
///   ARI = (Σ_ij C(n_ij, 2) − Σ_i C(a_i, 2)·Σ_j C(b_j, 2) / C(n, 2))
///         / (½ (Σ_i C(a_i, 2) + Σ_j C(b_j, 2)) − Σ_i C(a_i, 2)·Σ_j C(b_j, 2) / C(n, 2))
///
/// n_ij = items with label i in `a` and j in `b`; a_i, b_j the row and column sums. Every label
/// value is a class of its own (an "unlabelled" value too: pass it as any other).
/// Errors: kInvalidArgument when the spans differ in length. With fewer than two items, or when
/// both labelings put everything in one class (or each item in its own), the index is 0/0: it is
/// defined here as 1 when the two partitions are equal, else 0.
/// Complexity O(n log n) (the pairs are sorted); memory O(n) (a tool's helper: it allocates).

#include <cstdint>
#include <span>

#include "core/status.h"

namespace gw::bench {

[[nodiscard]] Result<double> AdjustedRandIndex(std::span<const std::uint32_t> a, std::span<const std::uint32_t> b);

}  // namespace gw::bench
