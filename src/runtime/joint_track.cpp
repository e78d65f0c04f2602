#include "runtime/joint_track.h"

#include <cstdio>

namespace gw {

const char* JointInputName(JointInput input) {
  return input == JointInput::kAllegro ? "allegro" : "generic";
}

Result<JointInput> ParseJointInput(std::string_view name) {
  if (name == "generic") return JointInput::kGeneric;
  if (name == "allegro") return JointInput::kAllegro;
  return InvalidArgument("joint input '%.*s': expected generic or allegro", static_cast<int>(name.size()),
                         name.data());
}

Status JointTrack::Configure(const can::CanIdPlan& plan, JointInput input, const HandModel& model) {
  configured_ = false;
  const std::size_t n = model.num_actuated();
  if (input == JointInput::kGeneric) {
    if (n == 0 || n > static_cast<std::size_t>(can::kMaxJoints)) {
      return InvalidArgument("generic joint frames carry 1..%d joints, the hand has %zu", can::kMaxJoints, n);
    }
    GW_RETURN_IF_ERROR(rx_.Configure(plan, static_cast<int>(n)));
  } else {
    for (int k = 0; k < can::kAllegroJoints; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "joint_%d.0", k);
      const int a = model.FindActuated(name);
      if (a < 0) return InvalidArgument("Allegro joint input: the hand model has no actuated joint '%s'", name);
      allegro_to_actuated_[k] = a;
    }
    GW_RETURN_IF_ERROR(rx_.Configure(plan, 0));
  }
  input_ = input;
  count_ = n;
  for (float& q : joints_) q = 0.0f;
  sample_us_ = kNever;
  counters_ = JointTrackCounters{};
  configured_ = true;
  return Status::Ok();
}

Status JointTrack::Receive(const can::CanFrame& frame, std::int64_t t_us, can::Received& out) {
  if (!configured_) return FailedPrecondition("joint track: Configure first");
  const Status s = rx_.Receive(frame, out);
  if (!s.ok()) {
    // A GW_JOINTS frame while the Allegro input is configured is rejected by the receiver
    // (configured with no generic joints): that is the other input, not a decode error.
    if (out.kind == can::FrameKind::kJoints && input_ == JointInput::kAllegro) {
      ++counters_.other_input;
    } else {
      ++counters_.decode_errors;
    }
    return s;
  }
  if (!out.complete) return Status::Ok();
  if (out.kind == can::FrameKind::kJoints) {
    if (input_ != JointInput::kGeneric) {
      ++counters_.other_input;
      return Status::Ok();
    }
    const std::span<const float> q = rx_.joints();
    for (std::size_t i = 0; i < count_; ++i) joints_[i] = q[i];
  } else if (out.kind == can::FrameKind::kAllegroFingerPose) {
    if (input_ != JointInput::kAllegro) {
      ++counters_.other_input;
      return Status::Ok();
    }
    const std::span<const float, can::kAllegroJoints> q = rx_.allegro_joints();
    for (int k = 0; k < can::kAllegroJoints; ++k) {
      joints_[static_cast<std::size_t>(allegro_to_actuated_[k])] = q[static_cast<std::size_t>(k)];
    }
  } else {
    return Status::Ok();
  }
  ++counters_.samples;
  sample_us_ = t_us;
  return Status::Ok();
}

}  // namespace gw
