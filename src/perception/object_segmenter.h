#pragma once
/// \file
/// The seam for object segmentation (paper Sec. 3.3: supervoxels, seed cluster nearest the
/// workspace centroid, merge connected clusters -> P^O). Backends: `EuclideanSegmenter`
/// (Euclidean clusters) and `SupervoxelSegmenter` (VCCS supervoxels), chosen by segmenter.kind.

#include <Eigen/Core>
#include <span>

#include "core/fixed_vector.h"
#include "core/status.h"
#include "geometry/point.h"
#include "kinematics/forward_kinematics.h"

namespace gw {

/// What the segmenter may know about the hand this frame (camera frame).
struct SegmentationHints {
  Eigen::Vector3f seed = Eigen::Vector3f::Zero();  ///< workspace centroid (fingertips + palm)
  std::span<const LinkSegment> hand_segments;      ///< bones of the hand
  std::span<const Eigen::Vector3f> fingertips;
};

class ObjectSegmenter {
 public:
  /// Fills `object` with the points of the object nearest `hints.seed`. Points marked
  /// kPointHand are never part of the object. Errors: kUnavailable when `scene` has no object
  /// point or no cluster is big enough; kResourceExhausted when `object` fills up (it then holds
  /// a prefix of the object).
  [[nodiscard]] virtual Status Segment(std::span<const Point> scene, const SegmentationHints& hints,
                                       Vector<Point>& object) = 0;

 protected:
  ~ObjectSegmenter() = default;
};

}  // namespace gw
