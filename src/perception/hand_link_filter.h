#pragma once
/// \file
/// Finds the points that belong to the hand itself (paper Sec. 3.2: points near the hand's links).
/// The hand's body is the model's collision geometry posed by forward kinematics
/// (`HandPose::shapes`: capsules, spheres, boxes); a point within `margin` of that solid is the
/// hand's. A model without collision geometry falls back to capsules of `bone_radius` around the
/// bones and spheres of the same radius at the fingertips.
///
/// Points are marked (valid = kPointHand), not removed, so that segmentation still knows where
/// the fingers are. In place. O(points × shapes) at worst; per-axis slab masks over the solids'
/// bounding boxes (1.5 KiB of stack) leave each point only the few solids near it. No allocation.

#include <cstddef>

#include "core/fixed_vector.h"
#include "geometry/point.h"
#include "kinematics/forward_kinematics.h"

namespace gw {

struct HandFilterConfig {
  float margin = 0.008f;       ///< m beyond the hand's surface (sensor noise + veil pixels)
  float bone_radius = 0.010f;  ///< m; only for models without collision geometry
};

/// Squared distance from p to the segment [a, b] (a == b allowed).
[[nodiscard]] float SegmentDistanceSquared(const Eigen::Vector3f& p, const Eigen::Vector3f& a,
                                           const Eigen::Vector3f& b);

/// Marks kPointHand every point of `points` that belongs to the hand; other points keep their
/// `valid`. Returns how many were marked.
std::size_t MarkHandPoints(const HandPose& pose, const HandFilterConfig& cfg, Vector<Point>& points);

}  // namespace gw
