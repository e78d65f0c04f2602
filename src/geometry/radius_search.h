#pragma once
/// \file
/// Fixed-radius neighbour search over a hashed uniform grid (no kd-tree).

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/arena.h"
#include "core/status.h"
#include "geometry/point.h"

namespace gw {

/// Points are binned into cubic cells of edge `cell`: cell coordinate c = floor(x / cell) per
/// axis (double). A counting sort puts the point indices of a cell contiguously, in index order.
/// Cells are numbered densely over the box of occupied cells (x fastest) when that box has few
/// enough cells (at most kDenseCellsPerPoint per indexed point + kDenseMinCells, and within the
/// table): a query then reads one contiguous slot range per (z, y) row of its cells. Otherwise
/// they are hashed into a power-of-two table, the slots of a bucket next to their cell
/// coordinates.
///
/// Collisions (hashed mode): a bucket may hold points of several cells (distinct cells with the
/// same hash). A query visits each cell of the ring once and reports only the slots whose stored
/// cell coordinates equal the visited cell, so each point is reported at most once even when two
/// cells of the ring share a bucket. Either way a point is reported only if |p - q|^2 <= r^2
/// (float), and in the same order. The result is exactly the brute-force set
/// {i : (p_i - q).squaredNorm() <= r * r} over indexed points.
/// Indexed points: those with valid != 0 (or valid == the `only` value given to Build) and finite
/// coordinates (others are never reported but keep their index: size() == points.size()).
/// Memory (Init): 4 * (T + 1) + 32 * max_points bytes, T = power of two >= 2 * max_points.
class RadiusSearch {
 public:
  /// Dense cell numbering while the occupied box has at most this many cells per indexed point
  /// (plus kDenseMinCells): its build cost (zeroing and summing the counts) stays O(points).
  static constexpr std::size_t kDenseCellsPerPoint = 64;
  static constexpr std::size_t kDenseMinCells = 4096;

  /// Carves the table for up to `max_points` points per Build.
  /// Errors: kInvalidArgument if max_points >= 2^31; arena errors.
  /// Table size derived (power of two >= 2*max_points).
  [[nodiscard]] Status Init(Arena& arena, std::size_t max_points);

  /// Indexes `points` (kept by reference: the span must outlive queries) with cell edge `cell` (>0).
  /// `only` != 0: index only the points whose `valid` equals it (e.g. kPointValid: a segmenter
  /// that never links through the hand's points need not scan them); 0: every valid != 0.
  /// Errors: kFailedPrecondition before Init; kInvalidArgument if cell is not finite and > 0 or an
  /// indexed point's |x / cell| >= 2^30 (cell too small for the extent); kResourceExhausted if
  /// points.size() > max_points. On error the index is empty (size() == 0).
  /// Complexity O(points.size() + cells or table), both O(indexed points).
  [[nodiscard]] Status Build(std::span<const Point> points, float cell, std::uint8_t only = 0);

  /// Calls f(std::uint32_t index, float squared_distance) for every indexed point with
  /// |p-q| <= r.
  /// r may be larger than cell (visits ceil(r/cell) rings). O(points in the visited cells).
  /// The visited cell range is clipped to the cells occupied at Build, so a huge r costs at most
  /// the occupied box. r < 0, NaN r or a non-finite q report nothing. Order: by cell (z, y, x
  /// outer to inner), then by index within a cell.
  template <typename F>
  void ForEachNeighbor(const Eigen::Vector3f& q, float r, F&& f) const;

  /// Number of points of the last successful Build (indexed or not).
  [[nodiscard]] std::size_t size() const { return points_.size(); }
  /// Number of points actually indexed (valid and finite).
  [[nodiscard]] std::size_t indexed() const { return n_indexed_; }
  /// Whether the last Build numbered its cells densely (else it hashed them).
  [[nodiscard]] bool dense() const { return dense_; }
  [[nodiscard]] std::span<const Point> points() const { return points_; }
  [[nodiscard]] float cell() const { return cell_; }

  // The position is copied next to its cell key: a query then streams through contiguous
  // slots instead of chasing an index into the caller's cloud for every candidate. The cell
  // coordinates are only filled (and compared) in hashed mode.
  struct Slot {
    std::int32_t cx, cy, cz;
    std::uint32_t index;
    Eigen::Vector3f p;
  };

 private:
  [[nodiscard]] std::uint32_t Bucket(std::int32_t cx, std::int32_t cy, std::int32_t cz) const;
  // Cell index range [lo, hi] of [v - r, v + r] on one axis, clipped to the occupied range;
  // false if empty. A relative margin makes it a superset under float rounding of the
  // distance test (the exact test decides membership).
  [[nodiscard]] bool AxisRange(float v, float r, int axis, std::int32_t* lo,
                               std::int32_t* hi) const;

  std::span<std::uint32_t> start_;  // T + 1 bucket offsets into slots_
  std::span<Slot> slots_;           // max_points
  std::span<std::uint32_t> hash_;   // max_points, per input point (scratch for the sort)
  std::span<const Point> points_;
  std::size_t max_points_ = 0;
  std::size_t n_indexed_ = 0;
  std::uint32_t mask_ = 0;
  float cell_ = 0.0f;
  double inv_cell_ = 0.0;
  std::int32_t cmin_[3] = {0, 0, 0};
  std::int32_t cmax_[3] = {-1, -1, -1};
  std::uint32_t nx_ = 0, nxy_ = 0;  // dense mode: cells per x row, per z slice
  bool dense_ = false;
  bool initialized_ = false;
};

inline std::uint32_t RadiusSearch::Bucket(std::int32_t cx, std::int32_t cy,
                                          std::int32_t cz) const {
  // Multiply-xor-shift mix of the three coordinates (odd 64-bit constants), top bits folded.
  std::uint64_t h =
      static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx)) * 0x9E3779B97F4A7C15ull;
  h ^= static_cast<std::uint64_t>(static_cast<std::uint32_t>(cy)) * 0xC2B2AE3D27D4EB4Full;
  h ^= static_cast<std::uint64_t>(static_cast<std::uint32_t>(cz)) * 0x165667B19E3779F9ull;
  h ^= h >> 29;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 32;
  return static_cast<std::uint32_t>(h) & mask_;
}

inline bool RadiusSearch::AxisRange(float v, float r, int axis, std::int32_t* lo,
                                    std::int32_t* hi) const {
  const double dv = v, dr = r;
  const double margin = 1e-6 * (std::abs(dv) + dr) + 1e-30;
  double a = std::floor((dv - dr - margin) * inv_cell_);
  double b = std::floor((dv + dr + margin) * inv_cell_);
  a = a < cmin_[axis] ? cmin_[axis] : a;
  b = b > cmax_[axis] ? cmax_[axis] : b;
  if (!(a <= b)) return false;
  *lo = static_cast<std::int32_t>(a);
  *hi = static_cast<std::int32_t>(b);
  return true;
}

template <typename F>
void RadiusSearch::ForEachNeighbor(const Eigen::Vector3f& q, float r, F&& f) const {
  if (n_indexed_ == 0 || !(r >= 0.0f) || !q.allFinite() || !std::isfinite(r)) return;
  std::int32_t lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    if (!AxisRange(q(a), r, a, &lo[a], &hi[a])) return;
  }
  const float r2 = r * r;
  if (dense_) {
    // Cells (lo..hi, cy, cz) are consecutive: one slot range per row, in the hashed mode's order.
    for (std::int32_t cz = lo[2]; cz <= hi[2]; ++cz) {
      for (std::int32_t cy = lo[1]; cy <= hi[1]; ++cy) {
        const std::uint32_t row = static_cast<std::uint32_t>(cz - cmin_[2]) * nxy_ +
                                  static_cast<std::uint32_t>(cy - cmin_[1]) * nx_;
        const std::uint32_t end = start_[row + static_cast<std::uint32_t>(hi[0] - cmin_[0]) + 1];
        for (std::uint32_t s = start_[row + static_cast<std::uint32_t>(lo[0] - cmin_[0])]; s < end; ++s) {
          const Slot& slot = slots_[s];
          const float d2 = (slot.p - q).squaredNorm();
          if (d2 <= r2) f(slot.index, d2);
        }
      }
    }
    return;
  }
  for (std::int32_t cz = lo[2]; cz <= hi[2]; ++cz) {
    for (std::int32_t cy = lo[1]; cy <= hi[1]; ++cy) {
      for (std::int32_t cx = lo[0]; cx <= hi[0]; ++cx) {
        const std::uint32_t b = Bucket(cx, cy, cz);
        const std::uint32_t end = start_[b + 1];
        for (std::uint32_t s = start_[b]; s < end; ++s) {
          const Slot& slot = slots_[s];
          if (slot.cx != cx || slot.cy != cy || slot.cz != cz) continue;
          const float d2 = (slot.p - q).squaredNorm();
          if (d2 <= r2) f(slot.index, d2);
        }
      }
    }
  }
}

}  // namespace gw
