#pragma once
/// \file
/// Euclidean distance from a point to a posed hand solid (capsule, sphere, oriented box), for
/// deciding whether a cloud point belongs to the hand's own body.
/// O(1), no memory, no allocation.

#include <Eigen/Core>

#include "kinematics/forward_kinematics.h"

namespace gw {

/// Distance from p to the solid `s` (0 when p is inside or on it), exact for every ShapeType:
/// capsule = |p - nearest point of segment ab| - radius, sphere = |p - a| - radius, box =
/// |max(|p_local| - half_extents, 0)| with p_local = camera_T_shape^-1 p; all clamped at 0.
/// camera_T_shape must be rigid (as ForwardKinematics produces). Never fails.
[[nodiscard]] float DistanceToShape(const PosedShape& s, const Eigen::Vector3f& p);

/// Axis-aligned bounds [lo, hi] of the solid `s` grown by `grow` (m): every point within `grow`
/// of the solid lies inside them (a box is bounded by the sphere of its half diagonal), so a
/// point outside them is farther than `grow` from it: six compares before DistanceToShape.
/// Not finite when the shape is not. O(1).
void ShapeBounds(const PosedShape& s, float grow, Eigen::Vector3f* lo, Eigen::Vector3f* hi);

}  // namespace gw
