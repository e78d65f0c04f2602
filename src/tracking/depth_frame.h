#pragma once
/// \file
/// What the tracker works on: a rigid pose of the object's reference cloud in the camera frame
/// (TrackedPose) and one organized depth frame with its masks and background plane
/// (DepthFrame). Shared by the particle filter (pose_particle_filter.h) and the pose refiner
/// (pose_refiner.h). Plain data: views, no ownership, no allocation.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <span>

#include "core/status.h"
#include "geometry/point.h"

namespace gw {

/// A rigid pose: x_cam = q·r + t.
struct TrackedPose {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

/// One organized depth frame, row-major width·height: depth in metres per pixel (0, NaN or
/// negative: no reading), or the sensor's raw frame (depth_raw, depth_scale units per metre,
/// 0: no reading; read in place, used when depth_m is empty); hand_mask empty or width·height
/// bytes, non-zero on hand pixels.
struct DepthFrame {
  std::span<const float> depth_m;
  std::span<const std::uint16_t> depth_raw;
  float depth_scale = 1000.0f;
  std::span<const std::uint8_t> hand_mask;
  Intrinsics intrinsics;
  /// A surface of the scene that is not the object, the table: n·x + d = 0 with |n| = 1 as
  /// (n, d), or all zero for none. A reference point whose pixel sees it (the observed point
  /// within background_tolerance_m of the plane) while the point itself lies farther from it
  /// is an outlier, whatever the depth difference: a face of the object laid onto the table
  /// explains nothing (without it the filter can slide a box's top face onto the table and
  /// score every point an inlier).
  Eigen::Vector4f background_plane = Eigen::Vector4f::Zero();
  float background_tolerance_m = 0.01f;
  /// Empty, or width·height bytes non-zero on the pixels of the segmented object P^O(t)
  /// (tracking/object_mask.h): a reference point whose pixel is neither the object's nor the
  /// hand's is an outlier, whatever its depth.
  std::span<const std::uint8_t> object_mask;
};

/// kInvalidArgument, "tracker: ..." naming what is wrong: neither or both depth forms, a depth or
/// mask size other than width·height, width or height 0, fx/fy not finite > 0, a principal point
/// not finite, depth_scale not finite > 0 (raw depth). O(1).
[[nodiscard]] Status ValidateDepthFrame(const DepthFrame& frame);

}  // namespace gw
