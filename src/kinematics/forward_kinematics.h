#pragma once
/// \file
/// Forward kinematics of a HandModel: joint values -> fingertip, palm and bone positions and the
/// posed <collision> solids in the camera frame, for cropping the hand out of the point cloud
/// (the hand's own points are not object points; see "kinematics/shape_distance.h").
///
/// Frames: `camera_T_base` maps the model's root link (the hand base: forearm for the Shadow
/// Hand, palm for the Allegro Hand) into the camera frame; see "kinematics/rig.h" (paper Eq. 3 /
/// Eq. 15). Every output is camera_T_link = camera_T_base * prod(origin_j * motion_j(q_j)) along
/// the chain, with motion = rotation about `axis` (revolute/continuous), translation along
/// `axis` (prismatic) or identity (fixed).
/// Complexity O(links + shapes). Memory: the output only (sizeof(HandPose) is about 13 KB); no
/// allocation, no Eigen heap.

#include <cstddef>
#include <cstdint>
#include <span>

#include <Eigen/Geometry>

#include "core/fixed_vector.h"
#include "core/status.h"
#include "kinematics/hand_model.h"

namespace gw {

/// A bone: from a link's origin to a child link's origin (camera frame, metres).
struct LinkSegment {
  Eigen::Vector3f a = Eigen::Vector3f::Zero();
  Eigen::Vector3f b = Eigen::Vector3f::Zero();
  bool finger = false;  ///< The child link is a finger link (HandModel::finger_link).
};

/// A HandModel LinkShape placed in the camera frame (metres).
struct PosedShape {
  ShapeType type = ShapeType::kSphere;
  /// kCapsule: the axis end points (a at the shape's local z = -half_length, b at +half_length).
  /// kSphere and kBox: a = b = the centre.
  Eigen::Vector3f a = Eigen::Vector3f::Zero();
  Eigen::Vector3f b = Eigen::Vector3f::Zero();
  float radius = 0.0f;  ///< kCapsule, kSphere; 0 for kBox.
  /// camera_T_link * link_T_shape, for every type (boxes need it).
  Eigen::Isometry3f camera_T_shape = Eigen::Isometry3f::Identity();
  Eigen::Vector3f half_extents = Eigen::Vector3f::Zero();  ///< kBox; zero for the others.
  std::int16_t link = -1;  ///< Index into HandModel::links() of the shape's link.
  bool finger = false;     ///< The shape's link is a finger link (HandModel::finger_link).
};

struct HandPose {
  FixedVector<Eigen::Vector3f, kMaxTips> fingertips;  ///< Origins of the tip links, in SetKeyLinks order.
  Eigen::Vector3f palm = Eigen::Vector3f::Zero();     ///< Origin of the palm link.
  /// Every parent->child origin segment longer than kMinSegmentLength, in joint order.
  FixedVector<LinkSegment, kMaxJoints> segments;
  FixedVector<Eigen::Isometry3f, kMaxLinks> link_poses;  ///< camera_T_link, index = link index.
  /// The model's shapes() posed, same order and count.
  FixedVector<PosedShape, kMaxShapes> shapes;
};

/// Segments shorter than this (coincident joint origins such as Shadow J4/J3) are omitted.
inline constexpr float kMinSegmentLength = 1e-6f;

/// q: one value (rad, or metres for prismatic) per actuated joint, in the model's actuated order.
/// Values outside [lower, upper] are clamped; *clamped (may be null) receives how many were.
/// Mimic joints follow mimic_multiplier * clamped master + mimic_offset (not clamped themselves).
/// Errors: kInvalidArgument if q.size() != num_actuated(), a q value is non-finite or
/// camera_T_base is non-finite; kFailedPrecondition for an empty model. On error `out` and
/// *clamped are untouched. O(links). No allocation.
[[nodiscard]] Status ForwardKinematics(const HandModel& model, std::span<const float> q,
                                       const Eigen::Isometry3f& camera_T_base, HandPose& out,
                                       int* clamped = nullptr);

/// How far an actuated joint's value may lie beyond its URDF limits before CheckJointLimits
/// refuses it: 0.1 rad (5.7°) for a revolute joint, 5 mm for a prismatic one — encoder offsets
/// and calibration put a real hand's readings a few degrees past its nominal limits, while a
/// corrupt or misconfigured sample is far out (and ForwardKinematics would clamp it to a limit:
/// a hand closed or open that is not).
inline constexpr float kJointLimitMarginRad = 0.1f;
inline constexpr float kJointLimitMarginM = 0.005f;

/// kInvalidArgument naming the first actuated joint (index and name) whose value in q is not
/// finite or lies beyond [lower, upper] by more than the margin above (continuous joints: any
/// finite value), or when q.size() != num_actuated(). O(actuated joints). No allocation.
[[nodiscard]] Status CheckJointLimits(const HandModel& model, std::span<const float> q);

}  // namespace gw
