#pragma once
/// \file
/// Table plane out (paper Sec. 3.3): RANSAC plane on the cropped cloud; the plane is oriented
/// towards the camera and every point on it (within the RANSAC threshold + `keep_above`) or
/// behind it is removed.
///
/// The fit is accepted as "the table" only if it holds at least min_fraction of the points,
/// so that a large object face in a crop without table is not mistaken for it. O(iterations ×
/// points) + O(points). In place; no allocation.

#include <cstddef>

#include "core/fixed_vector.h"
#include "core/status.h"
#include "geometry/plane_ransac.h"

namespace gw {

struct TableConfig {
  RansacConfig ransac;          ///< iterations, inlier threshold (m), seed, min inliers
  float min_fraction = 0.15f;   ///< the plane must hold this fraction of the crop to count
  float keep_above = 0.004f;    ///< m: extra band above the plane that is removed too
  /// The table is static: after a fit, the next `reuse_frames` frames cut its points already in
  /// the crop (CutPlane) and skip RANSAC; then it is fitted again. 0 = fit every frame.
  int reuse_frames = 10;
};

struct TableResult {
  bool found = false;
  Plane plane;               ///< oriented so the camera (origin) is on the positive side
  std::size_t removed = 0;
};

/// Removes the table from `points`. No table (too few inliers) is not an error: found = false and
/// nothing removed. Errors: kInvalidArgument for a bad config.
[[nodiscard]] Result<TableResult> RemoveTable(const TableConfig& cfg, Vector<Point>& points);

[[nodiscard]] Status ValidateTableConfig(const TableConfig& cfg);

}  // namespace gw
