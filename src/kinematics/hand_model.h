#pragma once
/// \file
/// HandModel: the kinematic tree of a robot hand (links, joints, limits), held in fixed-size
/// arrays so it can be copied and queried without heap. Built once at start-up from URDF text
/// (HandModel::Parse, implemented in "kinematics/urdf_parser.cpp"), then read-only: forward
/// kinematics ("kinematics/forward_kinematics.h") walks joints() in one pass.
///
/// Conventions (URDF): a joint's `origin` is parent_link_T_joint (xyz in metres, rpy in radians,
/// R = Rz(yaw) * Ry(pitch) * Rx(roll)); the child link frame is the joint frame moved by the
/// joint value along/around `axis` (unit vector in the joint frame).
/// Body geometry: the links' URDF <collision> shapes (cylinders, spheres, boxes), stored per link
/// in the link frame (shapes()); ForwardKinematics poses them in the camera frame.
/// Memory: sizeof(HandModel) is about 20 KB, all inline. Queries are O(1) or O(links) (Find*).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include <Eigen/Geometry>

#include "core/status.h"

namespace gw {

inline constexpr std::size_t kMaxLinks = 64;
inline constexpr std::size_t kMaxJoints = 64;
inline constexpr std::size_t kMaxNameLen = 48;  ///< Including the terminating NUL.
inline constexpr std::size_t kMaxTips = 6;
inline constexpr std::size_t kMaxShapes = 64;  ///< <collision> shapes of the whole hand.

/// A fixed, NUL-terminated name (at most kMaxNameLen - 1 characters).
struct Name {
  char s[kMaxNameLen] = {};
  [[nodiscard]] std::string_view view() const;
  /// Copies `v` in; false (and leaves *this empty) if it does not fit.
  bool Assign(std::string_view v);
};

enum class JointType : std::uint8_t { kFixed, kRevolute, kContinuous, kPrismatic };

/// Name of a joint type as written in URDF ("fixed", "revolute", ...). Never null.
const char* JointTypeName(JointType type);

struct Joint {
  Name name;
  JointType type = JointType::kFixed;
  std::int16_t parent_link = -1;  ///< Index into HandModel::links().
  std::int16_t child_link = -1;   ///< Index into HandModel::links().
  /// parent_link_T_joint from <origin xyz rpy>, R = Rz(yaw) Ry(pitch) Rx(roll).
  Eigen::Isometry3f origin = Eigen::Isometry3f::Identity();
  Eigen::Vector3f axis = Eigen::Vector3f::UnitX();  ///< Unit vector, joint frame (URDF default x).
  /// Limits (rad or m). Continuous joints: -inf/+inf. Fixed joints: 0/0.
  float lower = 0.0f;
  float upper = 0.0f;
  /// Position in the actuated vector q, or -1 for fixed and mimic joints.
  std::int16_t actuated_index = -1;
  /// <mimic joint= multiplier= offset=>: index into HandModel::joints() of the (actuated) joint
  /// this one follows, value = mimic_multiplier * q[master] + mimic_offset; -1 if not a mimic.
  std::int16_t mimic_of = -1;
  float mimic_multiplier = 1.0f;
  float mimic_offset = 0.0f;
};

struct Link {
  Name name;
  std::int16_t parent_joint = -1;  ///< Index into HandModel::joints(); -1 for the root.
};

enum class ShapeType : std::uint8_t { kCapsule, kSphere, kBox };

/// Name of a shape type ("capsule", "sphere", "box"). Never null.
const char* ShapeTypeName(ShapeType type);

/// One <collision> solid of a link, in the link frame.
/// A URDF <cylinder radius length> is modelled as a CAPSULE of the same radius whose axis
/// segment has the cylinder's length: conservative (it contains the cylinder; the hemispherical
/// caps add up to `radius` beyond each flat end). The hands in board/hands/ are written for that.
struct LinkShape {
  std::int16_t link = -1;  ///< Index into HandModel::links().
  ShapeType type = ShapeType::kSphere;
  /// link_T_shape from <collision><origin xyz rpy>, R = Rz(yaw) Ry(pitch) Rx(roll).
  Eigen::Isometry3f origin = Eigen::Isometry3f::Identity();
  /// kCapsule: (radius, half_length, 0), axis = the shape frame's z from -half_length to
  /// +half_length. kSphere: (radius, 0, 0), centred at the shape origin. kBox: half extents
  /// along the shape frame's x, y, z (URDF size / 2), centred at the shape origin.
  Eigen::Vector3f size = Eigen::Vector3f::Zero();
};

class HandModel {
 public:
  /// Parses URDF XML (robot/link/joint/origin/axis/limit/mimic and link/collision/origin/
  /// geometry with cylinder/sphere/box; visual, inertial, transmission, gazebo... are ignored;
  /// collision <mesh> is skipped and counted in skipped_meshes()) into `out`. Joints are stored in topological order
  /// (a joint's parent link is the root or the child of an earlier joint); the actuated order
  /// is URDF document order. The palm link defaults to the root and there are no tips until
  /// SetKeyLinks.
  /// Errors (kInvalidArgument, message names the element/attribute and its line): malformed
  /// XML, root element not <robot>, missing/duplicate/too long link or joint name, missing
  /// joint type, unsupported joint type (floating, planar) or unknown type, missing parent/child,
  /// unknown parent/child link, a link with two parents, cycles, no or more than one root,
  /// bad numbers (non-numeric, wrong count, non-finite), zero axis, lower > upper, missing
  /// <limit> on revolute/prismatic, bad mimic (unknown, fixed or mimic master); a <collision>
  /// without <geometry> or with an empty/unknown geometry, missing or malformed size attributes,
  /// radius <= 0, negative or non-finite length / box size (these name the link and the line of
  /// the geometry element).
  /// kResourceExhausted: "more than 64 links" / "more than 64 joints" / "more than 64 collision
  /// shapes".
  /// On error `out` is left as an empty model. Start-up only: tinyxml2 allocates internally.
  /// Complexity O(J^2 + L*J) with J joints, L links (both <= 64).
  [[nodiscard]] static Status Parse(std::string_view urdf_xml, HandModel& out);

  /// Chooses the fingertip links (in this order) and the palm link by name, and marks the finger
  /// links (finger_link()).
  /// Errors: kInvalidArgument naming the unknown link; kResourceExhausted if more than kMaxTips
  /// tips. On error the previous choice is kept. O(tips * links).
  [[nodiscard]] Status SetKeyLinks(std::span<const std::string_view> fingertip_links,
                                   std::string_view palm_link);

  /// <robot name=...>.
  [[nodiscard]] std::string_view name() const { return name_.view(); }
  /// Joints with a degree of freedom (revolute/continuous/prismatic, not mimic).
  [[nodiscard]] std::size_t num_actuated() const { return num_actuated_; }
  /// Name of actuated joint i ("" if i >= num_actuated()).
  [[nodiscard]] std::string_view actuated_name(std::size_t i) const;
  /// Index into joints() of actuated joint i (precondition i < num_actuated()).
  [[nodiscard]] int actuated_joint(std::size_t i) const { return actuated_[i]; }
  /// Actuated index of the joint named `joint_name`, -1 if none (or not actuated). O(joints).
  [[nodiscard]] int FindActuated(std::string_view joint_name) const;
  /// Index into joints() / links(), -1 if none. O(joints) / O(links).
  [[nodiscard]] int FindJoint(std::string_view joint_name) const;
  [[nodiscard]] int FindLink(std::string_view link_name) const;

  [[nodiscard]] std::span<const Joint> joints() const { return {joints_.data(), num_joints_}; }
  [[nodiscard]] std::span<const Link> links() const { return {links_.data(), num_links_}; }
  /// Index of the root link (the hand base), -1 for an empty model.
  [[nodiscard]] int root_link() const { return root_; }
  [[nodiscard]] std::size_t num_tips() const { return num_tips_; }
  /// Link index of fingertip i (precondition i < num_tips()).
  [[nodiscard]] int tip_link(std::size_t i) const { return tips_[i]; }
  /// Link index of the palm (the root until SetKeyLinks), -1 for an empty model.
  [[nodiscard]] int palm_link() const { return palm_; }
  /// True if link `i` is a finger link: it lies on the chain from the palm to one of the
  /// fingertip links (the tip link included) and is neither the palm link nor one of the palm
  /// link's ancestors (wrist, forearm, a mounting flange). With a palm link that is not on the
  /// chain (a leaf such as a palm-surface frame), the chain starts below the palm link's
  /// nearest ancestor on it. No link is one before SetKeyLinks; false for i >= links().size().
  /// These are the links of the grasping hand that HandHull encloses (grasp/object_hull.h). O(1).
  [[nodiscard]] bool finger_link(std::size_t i) const {
    return i < num_links_ && ((finger_links_ >> i) & 1u) != 0;
  }
  [[nodiscard]] bool empty() const { return num_links_ == 0; }
  /// The <collision> solids of all links, in document order (link by link, then element order).
  [[nodiscard]] std::span<const LinkShape> shapes() const { return {shapes_.data(), num_shapes_}; }
  /// Number of <collision><geometry><mesh> elements that were ignored (no mesh support).
  [[nodiscard]] std::size_t skipped_meshes() const { return skipped_meshes_; }

 private:
  friend Status ParseUrdf(std::string_view urdf_xml, HandModel& out);

  Name name_;
  std::array<Joint, kMaxJoints> joints_{};
  std::array<Link, kMaxLinks> links_{};
  std::array<std::int16_t, kMaxJoints> actuated_{};  // actuated index -> joint index
  std::array<std::int16_t, kMaxTips> tips_{};
  std::array<LinkShape, kMaxShapes> shapes_{};
  std::size_t num_shapes_ = 0;
  std::size_t skipped_meshes_ = 0;
  std::size_t num_joints_ = 0;
  std::size_t num_links_ = 0;
  std::size_t num_actuated_ = 0;
  std::size_t num_tips_ = 0;
  int root_ = -1;
  int palm_ = -1;
  static_assert(kMaxLinks <= 64, "finger_links_ has one bit per link");
  std::uint64_t finger_links_ = 0;  // bit i: link i is a finger link (SetKeyLinks)
};

}  // namespace gw
