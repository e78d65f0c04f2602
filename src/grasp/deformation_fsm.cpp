#include "grasp/deformation_fsm.h"

namespace gw {

const char* FsmStateName(FsmState s) {
  switch (s) {
    case FsmState::kUndeformed: return "undeformed";
    case FsmState::kOnHold: return "on-hold";
    case FsmState::kDeformed: return "deformed";
  }
  return "unknown";
}

Status ValidateFsmConfig(const FsmConfig& config) {
  if (config.hold_frames < 1) {
    return InvalidArgument("fsm.hold_frames must be >= 1, got %d", config.hold_frames);
  }
  if (config.release_frames < 0) {
    return InvalidArgument("fsm.release_frames must be >= 0, got %d", config.release_frames);
  }
  return Status::Ok();
}

Status DeformationFsm::Configure(const FsmConfig& config) {
  GW_RETURN_IF_ERROR(ValidateFsmConfig(config));
  config_ = config;
  Reset();
  return Status::Ok();
}

void DeformationFsm::Reset() {
  state_ = FsmState::kUndeformed;
  pulses_ = 0;
  quiet_ = 0;
  entered_deformed_ = false;
}

FsmState DeformationFsm::Update(bool pulse) {
  entered_deformed_ = false;
  if (pulse) {
    if (pulses_ < config_.hold_frames) ++pulses_;
    quiet_ = 0;
  } else {
    pulses_ = 0;
    if (quiet_ < config_.release_frames) ++quiet_;
  }
  switch (state_) {
    case FsmState::kUndeformed:
    case FsmState::kOnHold:
      if (!pulse) {
        state_ = FsmState::kUndeformed;
      } else if (pulses_ >= config_.hold_frames) {
        state_ = FsmState::kDeformed;
        entered_deformed_ = true;
      } else {
        state_ = FsmState::kOnHold;
      }
      break;
    case FsmState::kDeformed:
      if (config_.release_frames > 0 && !pulse && quiet_ >= config_.release_frames) {
        state_ = FsmState::kUndeformed;
      }
      break;
  }
  return state_;
}

}  // namespace gw
