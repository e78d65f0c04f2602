#include "app/session_score.h"

#include <cmath>
#include <limits>

namespace gw {
namespace {

double Ratio(std::int64_t num, std::int64_t den) {
  return den > 0 ? static_cast<double>(num) / static_cast<double>(den)
                 : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

const char* ScoreRuleName(ScoreRule rule) { return rule == ScoreRule::kPaper ? "paper" : "truth"; }

double Confusion::sensitivity() const { return Ratio(tp, tp + fn); }
double Confusion::specificity() const { return Ratio(tn, tn + fp); }
double Confusion::accuracy() const { return Ratio(tp + tn, tp + tn + fp + fn); }

Result<SessionScore> ScoreSession(std::span<const ScoredFrame> frames, ScoreRule rule, int motion_onset) {
  if (frames.empty()) return InvalidArgument("score: the session has no frames");
  if (rule == ScoreRule::kPaper && motion_onset < 0)
    return InvalidArgument("score: rule 'paper' needs the onset of hand motion (the joints never move)");
  const int n = static_cast<int>(frames.size());
  SessionScore s;
  s.frames = n;

  int truth_onset = kNoFrame;
  int first_in_hand = kNoFrame;
  for (int i = 0; i < n; ++i) {
    const ScoredFrame& f = frames[static_cast<std::size_t>(i)];
    if (!f.has_truth) continue;
    if (truth_onset == kNoFrame && f.truth_deformed) truth_onset = i;
    if (first_in_hand == kNoFrame && f.truth_in_hand) first_in_hand = i;
    if (s.first_contact_frame == kNoFrame && f.truth_contact) s.first_contact_frame = i;
    if (first_in_hand != kNoFrame && s.release_frame == kNoFrame && !f.truth_in_hand) s.release_frame = i;
  }
  // The reference step (Eq. 16-18 score against a single rising edge).
  s.reference_onset = truth_onset;
  s.truth_deformed_frame = truth_onset;
  if (rule == ScoreRule::kPaper && truth_onset != kNoFrame) s.reference_onset = motion_onset;

  bool i_seen = false;
  for (int i = 0; i < n; ++i) {
    const ScoredFrame& f = frames[static_cast<std::size_t>(i)];
    const bool reference = s.reference_onset != kNoFrame && i >= s.reference_onset;
    if (f.has_truth) {
      ++s.scored;
      s.confusion.tp += f.predicted_deformed && reference;
      s.confusion.tn += !f.predicted_deformed && !reference;
      s.confusion.fp += f.predicted_deformed && !reference;
      s.confusion.fn += !f.predicted_deformed && reference;
    }
    if (s.detected_onset == kNoFrame && f.predicted_deformed) s.detected_onset = i;
    if (f.event_deformed) {
      if (s.first_deformation_event_frame == kNoFrame) s.first_deformation_event_frame = i;
      ++s.deformation_events;
      if (s.first_contact_frame == kNoFrame || i < s.first_contact_frame) ++s.false_deformation_events;
      else if (!reference) ++s.early_deformation_events;
    }
    if (f.event_contact_lost) {
      ++s.contact_loss_events;
      if (s.contact_lost_frame == kNoFrame) s.contact_lost_frame = i;
      // Said while the object was still held, more than the tolerance before its release.
      if (s.release_frame != kNoFrame && i < s.release_frame - kReleaseToleranceFrames) ++s.false_contact_loss_events;
    }
    if (first_in_hand != kNoFrame && i >= first_in_hand) {
      if (f.intersection > 0.0) i_seen = true;
      else if (i_seen && s.i_zero_frame == kNoFrame) s.i_zero_frame = i;
    }
  }
  if (s.release_frame == kNoFrame) {
    s.false_contact_loss_events = s.contact_loss_events;
  } else {
    s.missed_contact_loss = s.contact_lost_frame == kNoFrame;
  }
  if (s.reference_onset != kNoFrame && s.detected_onset != kNoFrame) {
    s.has_onset_latency = true;
    s.onset_latency_frames = s.detected_onset - s.reference_onset;
  }
  if (s.truth_deformed_frame != kNoFrame && s.first_deformation_event_frame != kNoFrame) {
    s.has_deformation_event_latency = true;
    s.deformation_event_latency_frames = s.first_deformation_event_frame - s.truth_deformed_frame;
  }
  if (s.release_frame != kNoFrame && s.contact_lost_frame != kNoFrame) {
    s.has_contact_loss_latency = true;
    s.contact_loss_latency_frames = s.contact_lost_frame - s.release_frame;
  }
  if (s.i_zero_frame != kNoFrame && s.contact_lost_frame != kNoFrame) {
    s.has_contact_loss_after_i_zero = true;
    s.contact_loss_after_i_zero_frames = s.contact_lost_frame - s.i_zero_frame;
  }
  return s;
}

Result<int> MotionOnset(std::span<const float> joints, std::size_t stride, float tolerance) {
  if (stride == 0 || joints.size() % stride != 0)
    return InvalidArgument("motion onset: %zu joint values are not rows of %zu", joints.size(), stride);
  const std::size_t rows = joints.size() / stride;
  for (std::size_t r = 1; r < rows; ++r) {
    for (std::size_t j = 0; j < stride; ++j) {
      if (std::fabs(joints[r * stride + j] - joints[j]) > tolerance) return static_cast<int>(r);
    }
  }
  return kNoFrame;
}

}  // namespace gw
