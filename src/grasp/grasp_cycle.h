#pragma once
/// \file
/// GraspCycle: when one grasp is over and the next may begin. Each grasp event fires at most
/// once per grasp (grasp_evaluation.h) and the deformation reference is taken before t0, the
/// fingertip latch (fingertip_contact.h): a hand that supervises grasp after grasp needs both
/// re-armed once the hand has let go of the object, or it reports its first grasp only.
///
/// Rule: a grasp has started once a fingertip touched the object (the latch, t0) or a contact
/// (I/O) was lost — not on I/O alone: an object standing in the open hand's hull has it before
/// any finger moves. The hand's aperture A (the mean fingertip–palm distance) on that frame is
/// the start's. The grasp is over after `rearm_frames` consecutive frames in
/// which no fingertip touches the object (or none is seen) and the hand is open beyond the
/// start, A > A_start + kRearmOpening: the fingers have let go of the object. Update returns
/// true on that frame; the pipeline then resets its grasp state (Pipeline::Reset): the next
/// grasp takes its own reference, t0 and events.
/// Why the aperture and not I/O or the touch alone: a held object hidden by the fingers (no
/// object, so no touch) or one a closing hand has lost (it slipped out, the fingers close on
/// air) is not a grasp the hand has let go of — its fingers are at or inside where they first
/// touched — and an object left standing in the opened hand's hull (I/O > 0: a tall glass) is.
/// rearm_frames 0: never (one grasp until Reset).
/// Memory: two ints and a float. Complexity O(1). Never allocates.

#include <Eigen/Core>
#include <span>

#include "core/status.h"

namespace gw {

/// Most re-arm frames accepted (1000 frames: 33 s at 30 Hz).
inline constexpr int kMaxRearmFrames = 1000;
/// m: how far beyond the start's aperture the hand must open. At the start the tips were within
/// contact.touch_gap (3 mm) of the surface; 5 mm more on the mean puts them clear of it, and is
/// 10x the forward kinematics' change from the joint encoders' quantisation.
inline constexpr float kRearmOpening = 0.005f;

/// kInvalidArgument "evaluation.rearm_frames ..." unless in [0, kMaxRearmFrames].
[[nodiscard]] Status ValidateRearmFrames(int rearm_frames);

class GraspCycle {
 public:
  /// Validates and stores the count (see ValidateRearmFrames), then Resets. On error the
  /// previous count is kept.
  [[nodiscard]] Status Configure(int rearm_frames);
  /// A new grasp: not started.
  void Reset() {
    idle_ = 0;
    start_aperture_ = -1.0f;
  }
  /// One frame: `started` (the latch or a contact loss so far this grasp), `touching` (a fingertip
  /// touches the object this frame), `aperture` (m, this frame's mean fingertip–palm distance:
  /// HandAperture). True on the frame that ends the grasp (then call Reset, as Pipeline::Reset
  /// does).
  [[nodiscard]] bool Update(bool started, bool touching, float aperture);
  /// Consecutive frames of the current run with the hand off the object (0 before the start).
  [[nodiscard]] int idle_frames() const { return idle_; }
  [[nodiscard]] int rearm_frames() const { return rearm_frames_; }
  /// The aperture on the grasp's first frame (m; < 0 before the start).
  [[nodiscard]] float start_aperture() const { return start_aperture_; }

 private:
  int rearm_frames_ = 30;
  int idle_ = 0;
  float start_aperture_ = -1.0f;
};

/// The mean distance of `fingertips` to `palm` (m; 0 without fingertips). O(tips).
[[nodiscard]] float HandAperture(std::span<const Eigen::Vector3f> fingertips, const Eigen::Vector3f& palm);

}  // namespace gw
