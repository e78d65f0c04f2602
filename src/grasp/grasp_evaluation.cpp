#include "grasp/grasp_evaluation.h"

#include <algorithm>

#include <cmath>

namespace gw {

const char* EventKindName(EventKind kind) {
  switch (kind) {
    case EventKind::kDeformed: return "deformed";
    case EventKind::kContactLost: return "contact-lost";
    case EventKind::kObjectFell: return "object-fell";
    case EventKind::kTrackingLost: return "tracking-lost";
  }
  return "unknown";
}

Status ValidateGraspEvaluationConfig(const GraspEvaluationConfig& c) {
  if (!std::isfinite(c.contact_on) || !std::isfinite(c.contact_off) || c.contact_off < 0.0f ||
      !(c.contact_off < c.contact_on) || c.contact_on > 1.0f) {
    return InvalidArgument("evaluation needs 0 <= contact_off < contact_on <= 1, got %g, %g",
                           static_cast<double>(c.contact_off), static_cast<double>(c.contact_on));
  }
  if (c.lost_frames < 1) {
    return InvalidArgument("evaluation.lost_frames must be >= 1, got %d", c.lost_frames);
  }
  if (!std::isfinite(c.fall_distance) || !(c.fall_distance > 0.0f)) {
    return InvalidArgument("evaluation.fall_distance must be finite and > 0, got %g",
                           static_cast<double>(c.fall_distance));
  }
  if (c.fall_missing_frames < 1) {
    return InvalidArgument("evaluation.fall_missing_frames must be >= 1, got %d",
                           c.fall_missing_frames);
  }
  if (c.tracking_lost_frames < 1) {
    return InvalidArgument("evaluation.tracking_lost_frames must be >= 1, got %d",
                           c.tracking_lost_frames);
  }
  GW_RETURN_IF_ERROR(ValidateRearmFrames(c.rearm_frames));
  return ValidateReleaseDistance(c.release_distance);
}

Status GraspEvaluation::Configure(const GraspEvaluationConfig& config) {
  GW_RETURN_IF_ERROR(ValidateGraspEvaluationConfig(config));
  config_ = config;
  return Reset();
}

Status GraspEvaluation::Reset() {
  prev_fsm_ = FsmState::kUndeformed;
  in_contact_ = false;
  contact_lost_ = false;
  fired_ = 0;
  below_ = 0;
  above_ = 0;
  missing_ = 0;
  ratio_ = 0.0f;
  held_volume_ = 0.0;
  return Status::Ok();
}

void GraspEvaluation::Fire(EventKind kind, const FrameMeasurements& m,
                           FixedVector<GraspEvent, 4>& events) {
  const unsigned bit = 1u << static_cast<unsigned>(kind);
  if ((fired_ & bit) != 0) return;
  fired_ |= bit;
  GraspEvent e;
  e.kind = kind;
  e.frame = m.frame;
  e.deformation_level = std::isfinite(m.deformation_level) ? m.deformation_level : 0.0f;
  e.intersection_level = ratio_;
  events.push_back(e);  // at most one event per kind: never full
}

void GraspEvaluation::Update(const FrameMeasurements& m, FixedVector<GraspEvent, 4>& events) {
  events.clear();
  const bool measured = m.object_found && std::isfinite(m.intersection_volume) &&
                        std::isfinite(m.object_volume) && m.object_volume > 0.0;
  if (measured) {
    double r = m.intersection_volume / m.object_volume;
    r = r < 0.0 ? 0.0 : (r > 1.0 ? 1.0 : r);
    ratio_ = static_cast<float>(r);
  }

  if (m.fsm == FsmState::kDeformed && prev_fsm_ != FsmState::kDeformed) {
    Fire(EventKind::kDeformed, m, events);
  }
  prev_fsm_ = m.fsm;

  // The fingers tell first: whether or not the object is seen this frame.
  if (in_contact_ && m.grip_released) {
    in_contact_ = false;
    contact_lost_ = true;
    below_ = 0;
    Fire(EventKind::kContactLost, m, events);
  }

  if (m.object_found) {
    missing_ = 0;
    if (measured) {
      // While in contact, a frame that sees far less of the object than the grasp has seen
      // (fingers covering it) is no evidence that it left the hand: its I/O is not counted.
      const bool seen = m.object_volume >= static_cast<double>(kMinSeenFraction) * held_volume_;
      // Nor is a frame in which fingertips still hold it.
      const bool held = m.tips_on_object >= kHeldTips;
      if (!in_contact_) {
        above_ = ratio_ > config_.contact_on ? above_ + 1 : 0;
        if (above_ >= kContactEntryFrames) {
          in_contact_ = true;
          above_ = 0;
          below_ = 0;
          held_volume_ = m.object_volume;
        }
      } else if (!seen || held) {
        // neither counts towards nor resets the contact-loss run
      } else if (ratio_ < config_.contact_off) {
        if (++below_ >= config_.lost_frames) {
          in_contact_ = false;
          contact_lost_ = true;
          below_ = 0;
          Fire(EventKind::kContactLost, m, events);
        }
      } else {
        below_ = 0;
      }
      if (in_contact_) held_volume_ = std::max(held_volume_, m.object_volume);
    }
    if (contact_lost_ && !in_contact_ && m.object_centroid.allFinite() &&
        m.hand_centroid.allFinite() &&
        (m.object_centroid - m.hand_centroid).norm() > config_.fall_distance) {
      Fire(EventKind::kObjectFell, m, events);
    }
  } else {
    above_ = 0;  // an object not seen is no frame of a grasp
    if (missing_ < (1 << 30)) ++missing_;
    if (in_contact_ && missing_ >= config_.tracking_lost_frames) {
      Fire(EventKind::kTrackingLost, m, events);
    }
    if (contact_lost_ && !in_contact_ && missing_ >= config_.fall_missing_frames) {
      Fire(EventKind::kObjectFell, m, events);
    }
  }
}

void GraspEvaluation::TrackingCollapsed(const FrameMeasurements& m, FixedVector<GraspEvent, 4>& events) {
  if (in_contact_) Fire(EventKind::kTrackingLost, m, events);
}

}  // namespace gw
