#pragma once
/// \file
/// The exponential and logarithm maps between rotation vectors (axis × angle, radians) and unit
/// quaternions, shared by the particle filter (process noise, KLD bins, the particle covariance)
/// and the pose refiner (its rotation step). Pure functions, O(1), no allocation.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace gw {

/// exp map: the unit quaternion rotating by |w| about w / |w| (w.w() >= 0). Below 1e-12 rad the
/// first-order quaternion (1, w/2), normalised. Never fails; a non-finite w gives non-finite
/// coefficients.
[[nodiscard]] Eigen::Quaterniond QuatFromRotationVector(const Eigen::Vector3d& w);

/// log map: the rotation vector of q (angle in [0, π]; q and -q give the same vector). q is
/// expected unit; below a vector part of 1e-12 the first-order 2·vec(q).
[[nodiscard]] Eigen::Vector3d RotationVectorOf(Eigen::Quaterniond q);

}  // namespace gw
