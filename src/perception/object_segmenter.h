#pragma once
/// \file
/// The seam for object segmentation (paper Sec. 3.3: supervoxels, seed cluster nearest the
/// workspace centroid, merge connected clusters -> P^O). `EuclideanSegmenter` is the first
/// backend; a `SupervoxelSegmenter` (VCCS) and the particle-filter tracker plug in here later.

#include <Eigen/Core>
#include <span>

#include "core/fixed_vector.h"
#include "core/status.h"
#include "geometry/point.h"

namespace gw {

class ObjectSegmenter {
 public:
  /// Fills `object` with the points of the object nearest `seed` (camera frame). Errors:
  /// kUnavailable when `scene` is empty or no cluster is big enough; kResourceExhausted when
  /// `object` fills up (it then holds a prefix of the cluster).
  [[nodiscard]] virtual Status Segment(std::span<const Point> scene, const Eigen::Vector3f& seed,
                                       Vector<Point>& object) = 0;

 protected:
  ~ObjectSegmenter() = default;
};

}  // namespace gw
