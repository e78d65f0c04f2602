#pragma once
/// \file
/// Scoring a replayed session as the paper's Table 1 does: per-frame sensitivity, specificity
/// and accuracy (Eq. 16-18) of the pipeline's "deformed" output against a reference step, plus
/// the latencies and false alarms of the grasp events.
///
/// Two references (ScoreRule):
///  - kTruth: the session's per-frame ground truth `deformed` (truth.csv; the simulator latches
///    it at the first frame whose largest surface displacement reaches 3 mm);
///  - kPaper: a step at the onset of hand motion, as the paper scored its recordings (only for
///    sessions whose truth says the object was deformed at all; otherwise all frames are
///    negatives, as for kTruth).
/// Eq. 16-18 per frame: a 1 before the rising edge of the reference is a false positive, a 0
/// after it a false negative. Frames without truth are not scored.
///
/// Events: a deformed event before the hand first touches the object (truth contact), or in a
/// session where it never does, is a false deformation alarm; one after contact but before the
/// reference's rising edge is early (the object is already being pressed; its frames count as
/// false positives in Eq. 17 all the same). A contact-lost (or object-fell) event in a session
/// where the object never leaves the hand (truth in_hand never falls from 1 to 0) is a false
/// contact-loss alarm.
/// Complexity O(frames); no memory beyond the result.

#include <cstdint>
#include <span>

#include "core/status.h"

namespace gw {

enum class ScoreRule : std::uint8_t { kTruth = 0, kPaper = 1 };
/// "truth", "paper".
const char* ScoreRuleName(ScoreRule rule);

/// One replayed frame: what the pipeline said and what was true.
struct ScoredFrame {
  bool predicted_deformed = false;  ///< the FSM is in "deformed"
  bool event_deformed = false;      ///< a deformed event was sent on this frame
  bool event_contact_lost = false;  ///< a contact-lost or object-fell event on this frame
  double intersection = 0.0;        ///< I (m³)
  bool has_truth = false;
  bool truth_deformed = false;
  bool truth_contact = false;
  bool truth_in_hand = false;
};

/// Confusion counts; metrics are NaN where their denominator is 0.
struct Confusion {
  std::int64_t tp = 0, tn = 0, fp = 0, fn = 0;
  void Add(const Confusion& o) { tp += o.tp; tn += o.tn; fp += o.fp; fn += o.fn; }
  [[nodiscard]] double sensitivity() const;  ///< TP / (TP + FN), Eq. 16
  [[nodiscard]] double specificity() const;  ///< TN / (TN + FP), Eq. 17
  [[nodiscard]] double accuracy() const;     ///< (TP + TN) / all, Eq. 18
};

inline constexpr int kNoFrame = -1;
/// Frames: a contact-loss event at most this long before the truth's release is the release's
/// (the truth's in_hand ends when the thumb or the last other tip stops touching, a fraction of
/// a millimetre, so the object may have left H a frame or two before); earlier, the object was
/// still held and the event is false. The same 2 frames the release must be reported within.
inline constexpr int kReleaseToleranceFrames = 2;

struct SessionScore {
  Confusion confusion;
  int frames = 0;                 ///< frames replayed
  int scored = 0;                 ///< frames with truth
  int reference_onset = kNoFrame; ///< rising edge of the reference step
  int detected_onset = kNoFrame;  ///< first frame the pipeline says deformed
  /// detected - reference onset (frames; negative = early); valid if both exist.
  int onset_latency_frames = 0;
  bool has_onset_latency = false;
  int release_frame = kNoFrame;   ///< truth in_hand falls 1 -> 0 (first time)
  int i_zero_frame = kNoFrame;    ///< first frame >= first in_hand frame with I == 0 after I > 0
  int contact_lost_frame = kNoFrame;  ///< first contact-lost event
  /// contact-lost event - release_frame, and - i_zero_frame (frames; valid when both exist).
  int contact_loss_latency_frames = 0;
  bool has_contact_loss_latency = false;
  int contact_loss_after_i_zero_frames = 0;
  bool has_contact_loss_after_i_zero = false;
  int deformation_events = 0;
  int contact_loss_events = 0;
  int first_contact_frame = kNoFrame;  ///< truth contact, first frame
  int truth_deformed_frame = kNoFrame; ///< truth deformed, first frame (whatever the rule)
  int first_deformation_event_frame = kNoFrame;
  /// first deformed event - truth_deformed_frame (frames; negative = before the truth), under
  /// either rule; valid when both exist.
  int deformation_event_latency_frames = 0;
  bool has_deformation_event_latency = false;
  int false_deformation_events = 0;    ///< before any contact
  int early_deformation_events = 0;    ///< in contact, before the reference's rising edge
  /// Contact-loss events while the object was held: in a session without a release, all of
  /// them; with one, those more than kReleaseToleranceFrames before it.
  int false_contact_loss_events = 0;
  bool missed_contact_loss = false;   ///< the object left the hand and no event said so
};

/// Scores one session. `motion_onset` is the first frame of hand motion (for kPaper; kNoFrame
/// if unknown, which makes kPaper an error). Errors: kInvalidArgument for an empty session or
/// kPaper without a motion onset.
[[nodiscard]] Result<SessionScore> ScoreSession(std::span<const ScoredFrame> frames, ScoreRule rule,
                                                int motion_onset);

/// First frame whose joint vector differs from frame 0's by more than `tolerance` in any joint
/// (rad), i.e. the onset of hand motion; kNoFrame if the hand never moves. `joints` holds
/// `frames` rows of `stride` values. Errors: kInvalidArgument if the sizes disagree.
[[nodiscard]] Result<int> MotionOnset(std::span<const float> joints, std::size_t stride,
                                      float tolerance = 1e-3f);

}  // namespace gw
