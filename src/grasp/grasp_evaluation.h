#pragma once
/// \file
/// GraspEvaluation: turns the per-frame measurements (the paper's Sec. 4: volumes H, O, I of
/// Eq. 12–14, the deformation level and the FSM state of Fig. 10) into typed grasp events.
///
/// Rules (each event kind fires at most once per grasp, i.e. until Reset; ratio = I/O clamped to
/// [0, 1], the share of the object's (visible) hull inside the grasping hand's hull H, see
/// HandHull in grasp/object_hull.h; "measured" = object_found with finite I, O and O > 0):
///  - kDeformed: on the frame where `fsm` becomes kDeformed (previous frame's state was not),
///    carrying that frame's deformation_level and intersection level. No contact needed.
///  - Contact (the paper's: the object inside the hand's hull, I/O; not the fingertip touch
///    latch, FingertipContact::touched): kContactEntryFrames consecutive measured frames with
///    ratio > contact_on put the grasp in contact (a grasp holds for many frames; one frame of a
///    segmentation glitch — part of the hand or table taken into P^O as the hand approaches —
///    is no grasp, and the contact loss it would arm is false). In contact,
///    lost_frames consecutive measured frames with ratio < contact_off (hysteresis) fire
///    kContactLost on the last of them and leave contact. With lost_frames = 1 the event comes
///    on the first frame where I drops to 0. A later ratio > contact_on re-enters contact (no
///    second kContactLost). Only frames that SEE the object count: in contact, a frame whose O
///    is below kMinSeenFraction of the largest O seen since contact (the fingers of a closing
///    hand covering most of it: O and I collapse together while it is held) neither counts
///    towards nor resets the run — a released object stays in view and moves out of H. Nor
///    does a frame in which at least kHeldTips fingertips are on the object (their spheres
///    within contact.touch_gap of O(t), FrameMeasurements::tips_on_object): two opposed
///    contacts hold it, whatever I says (a hull H of few fingers can miss the visible part of a
///    tall object, so I = 0 while every tip presses it); a released or falling object leaves the
///    tips within a frame or two (free fall: 5 mm in the first frame at 30 Hz, 22 mm by the
///    second), so a real release still reads as I → 0 once they clear it.
///    Or, in contact, on a frame with grip_released: the fingers an object held back move on
///    (finger_stall.h), so it no longer holds them — a release the I/O rule sees only once the
///    object is out of H.
///  - kObjectFell: after a contact loss and while not back in contact: on a frame where the
///    object centroid is farther than fall_distance from the hand centroid, or when the object
///    has been missing (object_found false) for fall_missing_frames consecutive frames.
///  - kTrackingLost: object_found false for tracking_lost_frames consecutive frames while in
///    contact (the grasp state is then unknown; contact is kept until a measured frame).
/// Found-but-unmeasured frames (degenerate hull, O = 0) neither count towards nor reset the
/// contact-loss run; they do reset the missing-object runs.
/// Events of one frame come in kind order (kDeformed, kContactLost, kObjectFell, kTrackingLost).
/// Memory: a few bytes. Complexity O(1) per frame. Allocation-free.

#include <Eigen/Core>
#include <cstdint>

#include "core/fixed_vector.h"
#include "core/status.h"
#include "grasp/deformation_fsm.h"
#include "grasp/finger_stall.h"
#include "grasp/grasp_cycle.h"

namespace gw {

/// In contact, frames whose O is below this share of the largest O since contact are not
/// evidence of a contact loss (see the file comment).
inline constexpr float kMinSeenFraction = 0.3f;
/// Consecutive measured frames with I/O > contact_on that put a grasp in contact (0.1 s at
/// 30 Hz): 2 frames sooner would take a one-frame glitch for a grasp (see the file comment).
inline constexpr int kContactEntryFrames = 3;
// kHeldTips, the fingertips on the object that hold it: grasp/finger_stall.h (shared with the
// fingers' release).

enum class EventKind : std::uint8_t {
  kDeformed = 1,
  kContactLost = 2,
  kObjectFell = 3,
  kTrackingLost = 4,
};

/// "deformed", "contact-lost", "object-fell", "tracking-lost". Never null.
const char* EventKindName(EventKind kind);

struct GraspEvent {
  EventKind kind = EventKind::kDeformed;
  std::uint32_t frame = 0;
  float deformation_level = 0.0f;   ///< d(t), 0..1, of the event's frame
  float intersection_level = 0.0f;  ///< I/O, 0..1 (last measured value if not measured)
};

struct FrameMeasurements {
  std::uint32_t frame = 0;
  bool object_found = false;
  double hand_volume = 0.0;          ///< H (m³)
  double object_volume = 0.0;        ///< O (m³)
  double intersection_volume = 0.0;  ///< I (m³)
  Eigen::Vector3f object_centroid = Eigen::Vector3f::Zero();  ///< camera frame, m
  Eigen::Vector3f hand_centroid = Eigen::Vector3f::Zero();    ///< camera frame, m
  float deformation_level = 0.0f;
  FsmState fsm = FsmState::kUndeformed;
  /// Fingertips whose sphere is within contact.touch_gap of O(t) this frame (FingertipContact's
  /// surface gaps): kHeldTips or more are evidence that the object is held.
  int tips_on_object = 0;
  /// The fingers the object held back move on (FingerStall::released, finger_stall.h): in
  /// contact, a contact loss on this frame whatever I/O says.
  bool grip_released = false;
};

struct GraspEvaluationConfig {
  /// I/O above this: in contact (2 % of the object inside the hand). Fractions of the object's
  /// volume O, so their meaning does not depend on how much of the hand H covers: a held object
  /// lies well inside H (I/O ~0.1 for the thin insole, 0.5-0.9 for the others in the simulator's
  /// grasps), a released one leaves it (I -> 0).
  float contact_on = 0.02f;
  float contact_off = 0.005f;  ///< I/O below this (after contact): losing contact; < contact_on
  /// Consecutive measured frames below contact_off -> kContactLost, >= 1. 2: one frame of I = 0
  /// is no evidence that the object left (a few fragments of a hidden object, seen outside H
  /// between two frames that see it inside, with every tip on it); a released one stays out of
  /// H, and is reported one frame after I → 0, within the 2 frames a release must be.
  int lost_frames = 2;
  float fall_distance = 0.05f; ///< m: object–hand centroid distance after contact loss -> fell
  int fall_missing_frames = 1; ///< frames without object after contact loss -> fell, >= 1
  int tracking_lost_frames = 3;  ///< frames without object while in contact -> tracking lost
  /// Frames with the hand opened and off the object that end a grasp and re-arm every event for
  /// the next (GraspCycle, grasp_cycle.h; 0 = never). 30 = 1 s at 30 Hz: longer than an object
  /// released in the air takes to fall fall_distance (0.1 s for 5 cm), so its fall is reported
  /// first; shorter than the pause between two grasps of a pick-and-place cycle.
  int rearm_frames = 30;
  /// m (0 = off): a fingertip stopped against the object that moves on by more than this over
  /// kStallFrames frames has lost it; when fewer than two stay stopped, the contact is lost
  /// (finger_stall.h). The pipeline's FingerStall takes it; checked here with the section.
  float release_distance = kDefaultReleaseDistance;
};

/// kInvalidArgument naming the bad field (0 <= contact_off < contact_on <= 1, counts >= 1,
/// fall_distance finite > 0, rearm_frames in [0, kMaxRearmFrames], release_distance as
/// ValidateReleaseDistance).
[[nodiscard]] Status ValidateGraspEvaluationConfig(const GraspEvaluationConfig& config);

class GraspEvaluation {
 public:
  GraspEvaluation() = default;
  /// Validates and stores the config, then Resets. On error the previous config is kept.
  [[nodiscard]] Status Configure(const GraspEvaluationConfig& config);
  /// A new grasp: all events re-armed, no contact. Always OK.
  [[nodiscard]] Status Reset();
  /// Processes one frame; `events` is cleared and receives this frame's events (at most 4).
  void Update(const FrameMeasurements& m, FixedVector<GraspEvent, 4>& events);
  /// The tracker's likelihood collapsed this frame (tracking/pose_particle_filter.h): the
  /// tracking-lost event, once per grasp as the others, while the grasp is in contact.
  void TrackingCollapsed(const FrameMeasurements& m, FixedVector<GraspEvent, 4>& events);

  [[nodiscard]] bool in_contact() const { return in_contact_; }
  /// True once contact was lost after having been established (until Reset).
  [[nodiscard]] bool contact_lost() const { return contact_lost_; }
  [[nodiscard]] bool fired(EventKind kind) const {
    return (fired_ & (1u << static_cast<unsigned>(kind))) != 0;
  }
  /// Last measured I/O (0 before any).
  [[nodiscard]] float intersection_level() const { return ratio_; }
  [[nodiscard]] const GraspEvaluationConfig& config() const { return config_; }

 private:
  void Fire(EventKind kind, const FrameMeasurements& m, FixedVector<GraspEvent, 4>& events);

  GraspEvaluationConfig config_;
  FsmState prev_fsm_ = FsmState::kUndeformed;
  bool in_contact_ = false;
  bool contact_lost_ = false;
  unsigned fired_ = 0;
  int below_ = 0;
  int above_ = 0;  // consecutive measured frames above contact_on while not in contact
  int missing_ = 0;
  float ratio_ = 0.0f;
  double held_volume_ = 0.0;  // largest O seen since entering contact (m³)
};

}  // namespace gw
