#pragma once
/// \file
/// HandAnimator: a robot hand (gw::HandModel from a URDF) closing from an open to a closed
/// pose, turned into per-frame joint vectors, ForwardKinematics poses and render capsules.
///
/// Trajectory: q(s) = q_open + s (q_closed - q_open), linear in joint space; s(frame) from
/// ClosureAt (0 before the onset, then a constant-acceleration ease-in over ease_fraction of
/// the closing time, then constant speed, 1 after onset + closing_frames). Fingers can be
/// stopped individually (the sequence does that when a fingertip reaches the object's
/// stiffness limit): Joints(s_tip, ...) takes one closure per fingertip; the joints that move
/// only one fingertip belong to that finger (found numerically at Init by perturbing each joint
/// in FK), the others (wrist) follow the shared closure.
/// Render model: the hand model's own body, HandModel::shapes() from the URDF's <collision>
/// elements as posed by ForwardKinematics (HandPose::shapes): each capsule (a URDF cylinder) and
/// each sphere becomes one render Capsule, so the rendered hand and the pipeline's hand model are
/// the same solids. Boxes are not rendered (the scene has no box primitive for hands): a model
/// with a box shape is rejected at Init. The fingertip radius (contact probe) is the radius of
/// the sphere every tip link carries at its origin. Colour dark grey.
/// Errors are Status values (file unreadable, URDF/link names wrong, joint names unknown, body
/// shapes unsupported or missing).
/// Memory: std::vector members sized at Init; HandModel is held by value (~16 KB).

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"
#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_model.h"
#include "sim/primitives.h"

namespace gw::sim {

enum class HandKind : std::uint8_t { kAllegro = 0, kShadow = 1, kThreeFinger = 2 };
/// "allegro", "shadow", "three_finger".
const char* HandKindName(HandKind kind);
Result<HandKind> ParseHandKind(std::string_view name);

struct JointValue {
  std::string name;
  float value = 0.0f;  ///< rad
};

struct HandSetup {
  std::string urdf_path;               ///< absolute path of the URDF file
  std::vector<std::string> tip_links;  ///< order as in board/hands/README.md (thumb first)
  std::string palm_link;
  std::size_t thumb = 0;               ///< index into tip_links of the thumb
  std::vector<JointValue> open, closed; ///< joints not listed: 0 (clamped into the limits)
  Rgb colour{60, 60, 65};
};

/// Setup for the project's hands, URDFs under <source>/board/hands/. The Allegro closes into
/// a pinch with the thumb coming up under the three fingers; the Shadow hand likewise with
/// FF/MF/RF (LF follows) against the thumb; the three-finger gripper (Robotiq 3-Finger,
/// robotiq_3f_gripper.urdf) closes finger_1 and finger_2 against finger_middle, its thumb.
HandSetup DefaultHandSetup(HandKind kind);

/// Whole file as a string; kUnavailable if it cannot be opened.
Result<std::string> ReadTextFile(const std::string& path);

struct ClosingProfile {
  float onset_frame = 30.0f;     ///< first frame with motion
  float closing_frames = 180.0f; ///< frames from onset to s = 1
  float ease_fraction = 0.15f;   ///< share of closing_frames spent accelerating
};
/// Closure s in [0, 1] at (fractional) `frame`: C1, monotone, 0 up to the onset.
float ClosureAt(const ClosingProfile& p, float frame);

class HandAnimator {
 public:
  /// Parses `urdf_xml`, sets the key links, resolves the open/closed joint names and assigns
  /// joints to fingertips. Errors from HandModel::Parse / SetKeyLinks; kInvalidArgument for an
  /// unknown joint name, no tips, thumb >= tips, a <collision> box in the model, or a tip link
  /// without a sphere centred at its origin (or tip spheres of different radii).
  [[nodiscard]] Status Init(const HandSetup& setup, std::string_view urdf_xml);
  /// The same, reading setup.urdf_path.
  [[nodiscard]] Status Init(const HandSetup& setup);

  [[nodiscard]] const HandModel& model() const { return model_; }
  [[nodiscard]] const HandSetup& setup() const { return setup_; }
  [[nodiscard]] std::size_t num_joints() const { return model_.num_actuated(); }
  [[nodiscard]] std::size_t num_tips() const { return model_.num_tips(); }
  [[nodiscard]] std::size_t thumb() const { return setup_.thumb; }
  /// m, radius of the fingertip spheres of the model (the contact probe).
  [[nodiscard]] float tip_radius() const { return tip_radius_; }
  [[nodiscard]] std::span<const float> q_open() const { return q_open_; }
  [[nodiscard]] std::span<const float> q_closed() const { return q_closed_; }
  /// Fingertip that actuated joint i moves alone, or -1 (moves several / none).
  [[nodiscard]] int tip_of_joint(std::size_t i) const { return joint_tip_[i]; }

  /// q for a closure per fingertip (s_tip.size() == num_tips()) and `s_shared` for the other
  /// joints. q.size() must be num_joints() (else kInvalidArgument).
  [[nodiscard]] Status Joints(std::span<const float> s_tip, float s_shared, std::span<float> q) const;
  /// All joints at closure s.
  [[nodiscard]] Status Joints(float s, std::span<float> q) const;
  /// ForwardKinematics of q with the hand placed at camera_T_base.
  [[nodiscard]] Status Pose(std::span<const float> q, const Eigen::Isometry3f& camera_T_base,
                            HandPose& out) const;
  /// Render capsules of a pose, in the pose's frame: pose.shapes in order (capsules as they
  /// are, spheres as capsules with a == b).
  void Capsules(const HandPose& pose, std::vector<Capsule>& out) const;
  /// Convenience for one frame of the plain closing motion: q, pose and capsules.
  [[nodiscard]] Status Frame(const ClosingProfile& profile, float frame,
                             const Eigen::Isometry3f& camera_T_base, std::vector<float>& q,
                             HandPose& pose, std::vector<Capsule>& capsules) const;

 private:
  HandSetup setup_;
  HandModel model_;
  std::vector<float> q_open_, q_closed_;
  std::vector<int> joint_tip_;
  float tip_radius_ = 0.0f;
};

}  // namespace gw::sim
