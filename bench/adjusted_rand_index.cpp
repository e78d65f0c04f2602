#include "bench/adjusted_rand_index.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace gw::bench {
namespace {

double Pairs(std::size_t k) { return 0.5 * static_cast<double>(k) * static_cast<double>(k > 0 ? k - 1 : 0); }

// Σ C(count, 2) over the runs of equal values of a sorted sequence.
template <typename T>
double SumPairsOfRuns(const std::vector<T>& sorted) {
  double s = 0.0;
  for (std::size_t i = 0; i < sorted.size();) {
    std::size_t j = i;
    while (j < sorted.size() && sorted[j] == sorted[i]) ++j;
    s += Pairs(j - i);
    i = j;
  }
  return s;
}

}  // namespace

Result<double> AdjustedRandIndex(std::span<const std::uint32_t> a, std::span<const std::uint32_t> b) {
  if (a.size() != b.size()) return InvalidArgument("adjusted Rand index: the labelings differ in length");
  std::vector<std::pair<std::uint32_t, std::uint32_t>> joint(a.size());
  std::vector<std::uint32_t> sa(a.begin(), a.end()), sb(b.begin(), b.end());
  for (std::size_t i = 0; i < a.size(); ++i) joint[i] = {a[i], b[i]};
  std::sort(joint.begin(), joint.end());
  std::sort(sa.begin(), sa.end());
  std::sort(sb.begin(), sb.end());
  const double index = SumPairsOfRuns(joint);
  const double rows = SumPairsOfRuns(sa), cols = SumPairsOfRuns(sb);
  const double total = Pairs(a.size());
  const double expected = total > 0.0 ? rows * cols / total : 0.0;
  const double max_index = 0.5 * (rows + cols);
  if (max_index - expected == 0.0) {
    // Both trivial (one class each, or singletons each): equal partitions agree fully.
    return (index == rows && index == cols) ? 1.0 : 0.0;
  }
  return (index - expected) / (max_index - expected);
}

}  // namespace gw::bench
