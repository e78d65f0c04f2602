#pragma once
/// \file
/// FingerStall: the object leaving the hand, read from the fingers' own motion. A closing finger
/// that meets a firm surface stops against it; when that surface goes (the object slides out,
/// falls, or the hand opens) the finger moves again. The fingertips' positions come from the
/// joint readings (forward kinematics), so this sees a release the camera cannot: the object
/// behind the hand, its hull still inside H (I/O, grasp_evaluation.h, falls to 0 only once the
/// object is out of H: 4–11 frames after a rigid object slid out of the simulator's hands).
///
/// Per fingertip, in the palm's frame (the arm moving the whole hand is no finger motion), with
/// p(k) its position on frame k and S = kStallFrames:
///  - stopped on frame k, when the contact latch is set (FingertipContact::touched) and
///    |p(k) − p(k−j)| < kStallDistance for j = 1..S (it stands still) after
///    |p(k−S) − p(k−2S)| > kApproachDistance (it was closing: a hand at rest before it moves,
///    or a finger held back by the hand's motion plan in the air before contact, is no finger
///    stopped by an object);
///  - no longer stopped when |p(k) − p(k−S)| > release_distance: it moves again, faster than
///    release_distance / S (a finger pressing on into a yielding object by less than that, a
///    creep, stays stopped).
/// The grip: at least kHeldTips tips each stopped for kGripFrames frames or more (two
/// fingers held back by the object; a stop of a frame or two is a finger's own pause — on the
/// project's brick slip one stopped for 3 frames and went on while the object was still held).
/// released() is true on the frame the stopped tips fall below kHeldTips after a grip:
/// the object no longer holds two fingers back. It re-arms with the next grip.
/// What it cannot see: a soft object that never stops the fingers (a sponge squeezed at the
/// hand's full closing speed) gives no stopped tips, and nothing is reported from here (the
/// I/O rule still is); a grasp whose fingers stop and go on by design (a regrasp) reads as a
/// release.
/// Why the figures: a tip at rest reads within ~0.05 mm frame to frame (the joint encoders'
/// quantisation through the kinematics, grasp_cycle.h); 0.3 mm over three frames is 6× that.
/// The simulator's fingers close at 0.3–1.1 mm a frame and start again with 0.06–0.3 mm in the
/// first frame: release_distance 0.7 mm over three frames is reached 1–3 frames after a finger
/// starts again, and is 14× the quantisation.
/// Memory: inline (kMaxTips × (2S + 1) positions). Complexity O(tips × S) per frame. Never
/// allocates.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>

#include "core/status.h"
#include "kinematics/forward_kinematics.h"

namespace gw {

inline constexpr int kStallFrames = 3;             ///< S: frames a stopped tip stands still
inline constexpr float kStallDistance = 0.0003f;   ///< m it may move over each of them
inline constexpr float kApproachDistance = 0.0005f;///< m it moved over the S frames before
/// m: the default release_distance.
inline constexpr float kDefaultReleaseDistance = 0.0007f;
/// Fingertips that hold an object: a grip needs two opposed contacts (the simulator's own truth
/// of "in hand" is the thumb and one more tip touching). Stopped tips here; tips on O(t) in
/// GraspEvaluation (grasp_evaluation.h).
inline constexpr int kHeldTips = 2;
/// Frames each of them has been stopped for a grip (0.17 s at 30 Hz).
inline constexpr int kGripFrames = 5;

/// kInvalidArgument "evaluation.release_distance ..." unless 0 (off) or in [kStallDistance, 0.02] m.
[[nodiscard]] Status ValidateReleaseDistance(float release_distance);

class FingerStall {
 public:
  /// release_distance (m; 0 = off: nothing is ever stopped), then Resets. kInvalidArgument out of
  /// range (the previous value is kept).
  [[nodiscard]] Status Configure(float release_distance);
  /// A new grasp: no history, nothing stopped.
  void Reset();
  /// One frame: `pose` (fingertips and link_poses, camera frame), the palm's link index in it,
  /// and the contact latch. A pose without that link, or with no tips, Resets (no release); a
  /// tip count other than the last frame's starts the history again.
  void Update(const HandPose& pose, int palm_link, bool touched);
  /// Fingertips stopped against the object this frame.
  [[nodiscard]] int stopped() const { return stopped_; }
  [[nodiscard]] bool stopped(std::size_t tip) const { return tip < kMaxTips && tips_[tip].stopped_frames > 0; }
  /// This frame the stopped tips fell below kHeldTips after a grip (see the file comment).
  [[nodiscard]] bool released() const { return released_; }
  [[nodiscard]] float release_distance() const { return release_distance_; }

 private:
  static constexpr int kHistory = 2 * kStallFrames + 1;
  struct Tip {
    std::array<Eigen::Vector3f, kHistory> p;  // p[(head - j) mod kHistory] = p(k - j)
    int stopped_frames = 0;  // frames stopped so far, capped at kGripFrames (0: not stopped)
  };
  float release_distance_ = kDefaultReleaseDistance;
  std::array<Tip, kMaxTips> tips_{};
  std::size_t n_tips_ = 0;
  int frames_ = 0;  // frames of history, at most kHistory
  int head_ = 0;
  int stopped_ = 0;
  bool armed_ = false;
  bool released_ = false;
};

}  // namespace gw
