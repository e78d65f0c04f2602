#pragma once
/// \file
/// The simulated RGB-D camera: pinhole intrinsics and its pose in the world (table) frame.
///
/// Frames: camera x right, y down, z forward (the pipeline's convention). The world frame is
/// the scene's own: table top at z = 0, z up. Pixel rays are built with an UNNORMALISED
/// direction d = ((u - cx)/fx, (v - cy)/fy, 1) in the camera frame, so a hit at ray parameter t
/// has depth z = t exactly; world rays use the same parameter (the direction is only rotated).
/// All functions are O(1), no memory.

#include <Eigen/Geometry>

#include "geometry/point.h"

namespace gw::sim {

/// A ray o + t d, t >= 0. d need not be unit length.
struct Ray {
  Eigen::Vector3f o = Eigen::Vector3f::Zero();
  Eigen::Vector3f d = Eigen::Vector3f::UnitZ();
};

struct Camera {
  Intrinsics k;  ///< fx = fy = 525, cx = 319.5, cy = 239.5, 640x480 by default.
  Eigen::Isometry3f world_T_camera = Eigen::Isometry3f::Identity();

  /// Camera at `eye` looking at `target`, image x axis as close to `right_hint` as possible
  /// (y = z x x points "down" when right_hint is horizontal and z looks down or level).
  /// Precondition: target != eye and right_hint not parallel to the view direction.
  static Camera LookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                       const Eigen::Vector3f& right_hint, const Intrinsics& k = {});

  /// The same camera at another resolution (focal lengths and principal point scaled by
  /// width/k.width and height/k.height; cx, cy kept at pixel centres).
  [[nodiscard]] Camera Resized(int width, int height) const;

  /// Camera-frame ray through pixel centre (u, v) (integers are pixel centres): o = 0.
  [[nodiscard]] Ray PixelRayCamera(float u, float v) const {
    return Ray{Eigen::Vector3f::Zero(), Eigen::Vector3f((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0f)};
  }
  /// The same ray in the world frame (same parameter t = camera depth).
  [[nodiscard]] Ray PixelRayWorld(float u, float v) const {
    const Ray c = PixelRayCamera(u, v);
    return Ray{world_T_camera.translation(), world_T_camera.linear() * c.d};
  }
  /// Projects a camera-frame point; false if z <= 0.
  [[nodiscard]] bool Project(const Eigen::Vector3f& p_camera, float* u, float* v) const {
    if (!(p_camera.z() > 0.0f)) return false;
    *u = k.fx * p_camera.x() / p_camera.z() + k.cx;
    *v = k.fy * p_camera.y() / p_camera.z() + k.cy;
    return true;
  }
  [[nodiscard]] Eigen::Isometry3f camera_T_world() const { return world_T_camera.inverse(); }
};

}  // namespace gw::sim
