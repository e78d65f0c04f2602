#pragma once
/// \file
/// The camera -> hand-base transform, camera_T_base, that places the hand model in the camera
/// frame (input of ForwardKinematics).
///
/// Frames (all right-handed, metres):
///  - camera: the depth camera's optical frame, x right, y down, z along the optical axis (the
///    frame of the point cloud).
///  - base: the root link of the hand URDF (Shadow Hand: `forearm`; Allegro Hand: `palm`).
///  - robot: the base of the arm that carries the hand.
///  - endeffector: the arm's flange (tool frame) as reported by the arm controller.
/// Notation a_T_b maps coordinates in frame b to frame a: p_a = a_T_b * p_b.
///
/// Paper Eq. 3: with a fixed rig (hand and camera both static), camera_T_base is a constant
/// measured once (FromRowMajor / FromPositionQuaternion from the calibration file).
/// Paper Eq. 15: with the hand on an arm, camera_T_base = camera_T_robot * robot_T_endeffector *
/// endeffector_T_base, re-evaluated whenever the arm reports a new flange pose (ComposeArmRig).
/// All functions O(1), no allocation.

#include <span>

#include <Eigen/Geometry>

#include "core/status.h"

namespace gw {

/// Tolerance of the rotation checks: max |R^T R - I| element and |det R - 1|.
inline constexpr float kRotationTolerance = 1e-4f;

/// A 4x4 homogeneous matrix given row by row (m[0..3] = first row, m[12..15] = 0 0 0 1).
/// Errors (kInvalidArgument): non-finite entries; upper-left 3x3 not a rotation (not orthonormal
/// within kRotationTolerance, or a reflection); last row not 0 0 0 1 (within 1e-6).
[[nodiscard]] Result<Eigen::Isometry3f> FromRowMajor(std::span<const float, 16> m);

/// Translation plus unit quaternion (Eigen order: w, x, y, z given to the Quaternionf
/// constructor explicitly by the caller). The quaternion is renormalised.
/// Errors (kInvalidArgument): non-finite input; |q| not within 1e-3 of 1 (a sign that the
/// components were mis-ordered or are not a rotation).
[[nodiscard]] Result<Eigen::Isometry3f> FromPositionQuaternion(const Eigen::Vector3f& position,
                                                               const Eigen::Quaternionf& q);

/// Paper Eq. 15: camera_T_base = camera_T_robot * robot_T_endeffector * endeffector_T_base.
/// (Eq. 3 is the special case of a constant camera_T_base.)
[[nodiscard]] Eigen::Isometry3f ComposeArmRig(const Eigen::Isometry3f& camera_T_robot,
                                              const Eigen::Isometry3f& robot_T_endeffector,
                                              const Eigen::Isometry3f& endeffector_T_base);

}  // namespace gw
