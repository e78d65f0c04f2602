#pragma once
/// \file
/// Removes the points that belong to the hand itself (paper Sec. 3.2): every point closer than
/// `margin` to one of the hand's link segments (a capsule per bone, from forward kinematics) or to a
/// fingertip.
///
/// In place, order-preserving. O(points × segments); no allocation.

#include <cstddef>

#include "core/fixed_vector.h"
#include "geometry/point.h"
#include "kinematics/forward_kinematics.h"

namespace gw {

/// Squared distance from p to the segment [a, b] (a == b allowed).
[[nodiscard]] float SegmentDistanceSquared(const Eigen::Vector3f& p, const Eigen::Vector3f& a,
                                           const Eigen::Vector3f& b);

/// Compacts `points` to those farther than `margin` (m) from every segment and fingertip of
/// `pose`. Returns how many were removed.
std::size_t RemoveHandPoints(const HandPose& pose, float margin, Vector<Point>& points);

}  // namespace gw
