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
/// axis (double). Cells are hashed into a power-of-two table; a counting sort by bucket puts the
/// point indices of a bucket contiguously, next to their cell coordinates.
///
/// Collisions: a bucket may hold points of several cells (distinct cells with the same hash).
/// A query visits each cell of the ring once and reports only the slots whose stored cell
/// coordinates equal the visited cell, so each point is reported at most once even when two
/// cells of the ring share a bucket, and then only if |p - q|^2 <= r^2 (float). The result is
/// exactly the brute-force set {i : (p_i - q).squaredNorm() <= r * r} over indexed points.
/// Indexed points: those with valid != 0 and finite coordinates (others are never reported but
/// keep their index: size() == points.size()).
/// Memory (Init): 4 * (T + 1) + 20 * max_points bytes, T = power of two >= 2 * max_points.
class RadiusSearch {
 public:
  /// Carves the table for up to `max_points` points per Build.
  /// Errors: kInvalidArgument if max_points >= 2^31; arena errors.
  /// Table size derived (power of two >= 2*max_points).
  [[nodiscard]] Status Init(Arena& arena, std::size_t max_points);

  /// Indexes `points` (kept by reference: the span must outlive queries) with cell edge `cell` (>0).
  /// Errors: kFailedPrecondition before Init; kInvalidArgument if cell is not finite and > 0 or a
  /// point's |x / cell| >= 2^30 (cell too small for the extent); kResourceExhausted if
  /// points.size() > max_points. On error the index is empty (size() == 0).
  /// Complexity O(points.size() + T).
  [[nodiscard]] Status Build(std::span<const Point> points, float cell);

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
  [[nodiscard]] std::span<const Point> points() const { return points_; }
  [[nodiscard]] float cell() const { return cell_; }

  // The position is copied next to its cell key: a query then streams through contiguous
  // slots instead of chasing an index into the caller's cloud for every candidate.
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
