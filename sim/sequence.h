#pragma once
/// \file
/// A whole synthetic grasp sequence: a hand (HandAnimator) closes on one of the paper's
/// objects in front of a Kinect-like camera (Scene), with per-frame ground truth.
///
/// Kinds:
///  - kGrasp: the fingers close on the object; each fingertip stops when its penetration into
///    the undeformed object reaches the object's indentation limit (a stand-in for the finger
///    force limit against the object's stiffness: sponge 18 mm, brick 6 mm, glass 8 mm,
///    insole 1.5 mm by default, times `stiffness`; 0 for the rigid block and can, whose
///    surface stops the fingertips), so the deformation grows after contact and then holds.
///  - kSlip: as kGrasp, then `slip_delay` frames after the first contact the object slides out
///    of the hand along world +x (0.15 m with a 30 deg turn, accelerating, over slip_frames):
///    contact and in-hand go back to 0; released fingers resume closing at the nominal speed.
///  - kNoContact: the hand is placed 0.2 m to the side of the object and closes in the air.
/// Hand placement (camera_T_base): the closure s_c at which the thumb-to-fingers distance equals
/// the object's width along the closing axis plus two fingertip radii is found on the hand's
/// trajectory; the hand is posed so that the midpoint between thumb and fingers at s_c lies on
/// the object's grasp point, with the closing axis along world +y (fingers on the camera side,
/// thumb behind) tilted about world x by the smallest angle that keeps every capsule above the
/// table throughout the motion, palm up. Grasp variants: 0 nominal; 1 turned 12 deg about the
/// vertical and shifted 1 cm along x; 2 tilted 8 deg more, 8 mm higher and 1 cm towards -x.
/// Placement is done in the world frame: the camera pose only changes the view; the grasp point
/// and widths scale with size_scale. Init fails (kFailedPrecondition) if the object's bounding
/// box leaves the image in any frame before a slip starts (a camera too close or too steep
/// for the object; once it slips out of the hand the object may leave the view).
/// Ground truth per frame: hand_moving = frame >= onset; in_contact = some fingertip sphere
/// penetrates the undeformed object (with an indentation limit of 0, e.g. a rigid object: comes
/// within kTouchClearance of it); in_hand = the thumb and another fingertip do; deformed =
/// from the first frame whose MaxDisplacement >= deform_threshold on (latched).
/// Init simulates all frames' joints, contacts and truth (no rendering, a few ms); Render(i)
/// renders frame i in any order, deterministically (noise seeded with (seed, i)).
/// Memory: std::vectors sized at Init (per-frame joints and contacts); a FrameBuffers per call.

#include <cstdint>
#include <span>
#include <vector>

#include "core/status.h"
#include "sim/hand_animator.h"
#include "sim/objects.h"
#include "sim/scene.h"

namespace gw::sim {

enum class SequenceKind : std::uint8_t { kGrasp = 0, kSlip = 1, kNoContact = 2 };
/// "grasp", "slip", "no_contact".
const char* SequenceKindName(SequenceKind kind);
Result<SequenceKind> ParseSequenceKind(std::string_view name);

struct SequenceSpec {
  ObjectKind object = ObjectKind::kSponge;
  int grasp = 0;                 ///< variant 0..2
  SequenceKind kind = SequenceKind::kGrasp;
  int frames = 250;
  int onset_frame = 30;          ///< first frame of hand motion
  int closing_frames = 180;      ///< onset to fully closed (if nothing stops the fingers)
  std::uint32_t seed = 1;
  bool noise = true;
  int width = 640, height = 480;
  float fps = 30.0f;
  float depth_scale = 5000.0f;
  float deform_threshold = 0.003f;  ///< m
  float max_indentation = -1.0f;    ///< m; < 0: the object's default x stiffness (file comment)
  float stiffness = 1.0f;           ///< multiplies the default indentation limit (0.05..20)
  float size_scale = 1.0f;          ///< object dimensions x size_scale (0.1..10)
  int slip_delay = 20;              ///< frames after the first contact
  int slip_frames = 25;
  HandKind hand = HandKind::kAllegro;
  SceneConfig scene;  ///< camera / noise settings; object, seed, noise, size, fps, object_scale
                      ///< are overwritten
};

/// Truth contact tolerance when the indentation limit is 0: the finger stop leaves the tip a
/// hair (bisection) outside the surface, which still counts as touching (m).
inline constexpr float kTouchClearance = 3e-4f;

struct GroundTruth {
  bool hand_moving = false;
  bool in_contact = false;
  bool in_hand = false;
  bool deformed = false;
  float max_displacement = 0.0f;  ///< m, DeformableObject::MaxDisplacement()
  int num_contacts = 0;
  float closure = 0.0f;           ///< commanded s in [0, 1]
};

struct SequenceFrame {
  int index = 0;
  FrameBuffers image;            ///< depth, rgb (+ ideal depth, labels)
  std::vector<float> joints;     ///< rad, the model's actuated order
  GroundTruth truth;
  Eigen::Isometry3f world_T_object = Eigen::Isometry3f::Identity();
};

class SequenceGenerator {
 public:
  /// Loads the default setup of spec.hand (URDF from the source tree).
  [[nodiscard]] Status Init(const SequenceSpec& spec);
  /// Errors: kInvalidArgument for frames <= 0, grasp outside 0..2, onset outside the sequence,
  /// stiffness or size_scale out of range; kFailedPrecondition if the hand cannot close to the
  /// object's width (no placement) or the object leaves the image; errors of
  /// HandAnimator::Init / Scene::Init.
  [[nodiscard]] Status Init(const SequenceSpec& spec, const HandSetup& hand);

  [[nodiscard]] int frames() const { return spec_.frames; }
  [[nodiscard]] const SequenceSpec& spec() const { return spec_; }
  [[nodiscard]] const Scene& scene() const { return scene_; }
  [[nodiscard]] const HandAnimator& hand() const { return hand_; }
  [[nodiscard]] const Intrinsics& intrinsics() const { return scene_.camera().k; }
  /// Where the hand base is (the pipeline's camera_T_base).
  [[nodiscard]] const Eigen::Isometry3f& camera_T_base() const { return camera_T_base_; }
  [[nodiscard]] const GroundTruth& truth(int frame) const { return truth_[static_cast<std::size_t>(frame)]; }
  [[nodiscard]] std::span<const float> joints(int frame) const;
  /// First frame with in_contact / deformed, -1 if none.
  [[nodiscard]] int first_contact_frame() const { return first_contact_; }
  [[nodiscard]] int deformed_frame() const { return deformed_frame_; }
  /// Designed closure of first contact (placement), for diagnostics.
  [[nodiscard]] float contact_closure() const { return s_contact_; }
  /// The fingertip indentation limit in use (m).
  [[nodiscard]] float indentation() const { return indentation_; }
  [[nodiscard]] const Eigen::Isometry3f& world_T_base() const { return world_T_base_; }

  /// Renders frame `frame` (0 <= frame < frames(), else kInvalidArgument).
  [[nodiscard]] Status Render(int frame, SequenceFrame& out);

 private:
  Status Place();
  Status Simulate();
  Eigen::Isometry3f SlipPose(int frame) const;
  Status TipProbe(std::span<const float> q, std::size_t tip, SurfaceContact* c, bool* hit);
  bool Touch(const Eigen::Vector3f& centre, std::size_t tip, SurfaceContact* c, float clearance = 0.0f) const;
  Status CheckInView() const;

  SequenceSpec spec_;
  HandAnimator hand_;
  Scene scene_;
  ClosingProfile profile_;
  Eigen::Isometry3f world_T_base_ = Eigen::Isometry3f::Identity();
  Eigen::Isometry3f camera_T_base_ = Eigen::Isometry3f::Identity();
  float indentation_ = 0.0f;
  float s_contact_ = 0.0f;
  int slip_start_ = -1;
  int first_contact_ = -1;
  int deformed_frame_ = -1;
  std::vector<int> sticky_;                            // per tip: face in contact or -1
  std::vector<float> q_;                                // frames x joints
  std::vector<std::vector<SurfaceContact>> contacts_;   // per frame, object frame
  std::vector<GroundTruth> truth_;
  std::vector<Eigen::Isometry3f> object_poses_;       // per frame, world_T_object
  HandPose pose_;
  std::vector<Capsule> capsules_;
};

}  // namespace gw::sim
