#pragma once
/// \file
/// Voxel-grid down-sampling: one centroid per occupied cubic voxel.

#include <cstddef>
#include <cstdint>
#include <span>

#include "core/arena.h"
#include "core/fixed_vector.h"
#include "core/status.h"
#include "geometry/point.h"

namespace gw {

/// Averages points per cubic voxel (centroid and mean colour).
///
/// Voxel of a point: i = floor((x - min_x) / leaf) per axis, computed in double, where min is the
/// min corner of the bounding box of the points used. Output order is ascending key =
/// lexicographic (ix, iy, iz): the key packs them side by side, each in as many bits as the
/// bounding box needs (at most 21 per axis), so the radix sort makes one pass per key byte.
/// Centroid = float(sum in double / n), summed in input order; colour = round-half-up mean of
/// each channel. Points with valid == 0 or a non-finite coordinate are ignored.
/// Memory: Init carves 2 * 16 * max_points bytes (key/index pairs + radix-sort scratch).
/// Complexity: Filter is O(n) (LSD radix sort, passes whose byte is constant are skipped).
class VoxelGrid {
 public:
  static constexpr int kBitsPerAxis = 21;
  static constexpr std::int64_t kMaxCellsPerAxis = std::int64_t{1} << kBitsPerAxis;

  /// Carves the working arrays for up to `max_points` valid input points per Filter call.
  /// Errors: kInvalidArgument if max_points >= 2^32; arena errors (kResourceExhausted).
  [[nodiscard]] Status Init(Arena& arena, std::size_t max_points);

  /// Averages the valid points of `in` per cubic voxel of edge `leaf` (metres): centroid and mean
  /// colour. 64-bit keys (21 bits per axis, relative to the min corner of the input's bounding
  /// box) so a 0.5 mm leaf over 5 m works (PCL's 32-bit index overflows there). Output order is
  /// deterministic: ascending key. Errors: leaf <= 0 or non-finite -> kInvalidArgument;
  /// extent/leaf > 2^21 per axis -> kInvalidArgument (message says so); more than max_points
  /// valid inputs -> processes the first max_points, returns kResourceExhausted, dropped() tells
  /// how many were not used; out full -> kResourceExhausted and dropped count. Output points have
  /// valid=1. in.size() >= 2^32 -> kInvalidArgument.
  ///
  /// `out` is cleared first. When `out` fills up, the remaining voxels are counted in
  /// out.dropped() and their points added to dropped(). Before Init: kFailedPrecondition.
  /// On kInvalidArgument/kFailedPrecondition `out` is left empty.
  [[nodiscard]] Status Filter(std::span<const Point> in, float leaf, Vector<Point>& out);

  /// Input points (valid ones) that did not contribute to an output point in the last Filter.
  [[nodiscard]] std::size_t dropped() const { return dropped_; }

  [[nodiscard]] std::size_t max_points() const { return max_points_; }

  struct Entry {
    std::uint64_t key;
    std::uint32_t index;
  };

 private:

  std::span<Entry> entries_;
  std::span<Entry> scratch_;
  std::size_t max_points_ = 0;
  std::size_t dropped_ = 0;
  bool initialized_ = false;
};

}  // namespace gw
