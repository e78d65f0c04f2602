#include "protocol/frame_receiver.h"

namespace gw::can {

Status FrameReceiver::Configure(const CanIdPlan& plan, int joint_count) {
  GW_RETURN_IF_ERROR(ValidateIdPlan(plan));
  if (joint_count < 0 || joint_count > kMaxJoints) {
    return InvalidArgument("frame receiver: joint_count must be 0..%d, got %d", kMaxJoints, joint_count);
  }
  *this = FrameReceiver();
  if (joint_count > 0) GW_RETURN_IF_ERROR(joints_.Configure(joint_count));
  plan_ = plan;
  joints_enabled_ = joint_count > 0;
  configured_ = true;
  return Status::Ok();
}

Status FrameReceiver::Receive(const CanFrame& frame, Received& out) {
  if (!configured_) return FailedPrecondition("frame receiver: Configure first");
  ++counters_.frames;
  const Status s = Dispatch(frame, out);
  Count(frame, s);
  return s;
}

void FrameReceiver::Count(const CanFrame& frame, const Status& s) {
  if (s.ok()) {
    ++counters_.accepted;
  } else if (s.code() == StatusCode::kDataLoss) {
    // The E2E CRC check is the only kDataLoss that leaves a protected frame's CRC wrong.
    const bool crc = (frame.id == plan_.event && frame.data[0] != E2eCrc(kDataIdEvent, frame)) ||
                     (frame.id == plan_.status && frame.data[0] != E2eCrc(kDataIdStatus, frame)) ||
                     (frame.id == plan_.measurement && frame.data[0] != E2eCrc(kDataIdMeasurement, frame));
    ++(crc ? counters_.crc_errors : counters_.sequence_errors);
  } else if (frame.len != 8) {
    ++counters_.wrong_length;
  } else {
    ++counters_.invalid;
  }
}

Status FrameReceiver::Dispatch(const CanFrame& frame, Received& out) {
  out.complete = false;
  out.kind = FrameKind::kOther;
  if (frame.extended) {
    ++counters_.other;
    return Status::Ok();
  }
  const std::uint32_t id = frame.id;
  if (id == plan_.event) {
    out.kind = FrameKind::kEvent;
    GW_RETURN_IF_ERROR(DecodeEvent(frame, id, event_rx_, out.event));
    out.complete = true;
    return Status::Ok();
  }
  if (id == plan_.status) {
    out.kind = FrameKind::kStatus;
    GW_RETURN_IF_ERROR(DecodeStatus(frame, id, status_rx_, out.status));
    out.complete = true;
    return Status::Ok();
  }
  if (id == plan_.measurement) {
    out.kind = FrameKind::kMeasurement;
    GW_RETURN_IF_ERROR(DecodeMeasurement(frame, id, measurement_rx_, out.measurement));
    out.complete = true;
    return Status::Ok();
  }
  if (id == plan_.joints) {
    out.kind = FrameKind::kJoints;
    if (!joints_enabled_) return InvalidArgument("GW_JOINTS frame received but no generic joints configured");
    JointFrame jf;
    GW_RETURN_IF_ERROR(DecodeJointFrame(frame, id, jf));
    const Result<bool> r = joints_.Push(jf);
    if (!r.ok()) return r.status();
    out.complete = *r;
    return Status::Ok();
  }
  if (id == plan_.arm_pose_position || id == plan_.arm_pose_orientation) {
    const bool position = id == plan_.arm_pose_position;
    out.kind = position ? FrameKind::kArmPosePosition : FrameKind::kArmPoseOrientation;
    ArmPose half;
    GW_RETURN_IF_ERROR(position ? DecodeArmPosePosition(frame, id, half) : DecodeArmPoseOrientation(frame, id, half));
    const Result<bool> r = position ? arm_.PushPosition(half) : arm_.PushOrientation(half);
    if (!r.ok()) return r.status();
    out.complete = *r;
    return Status::Ok();
  }
  const std::uint32_t base = AllegroFingerPoseId(0, plan_.allegro_hand_id);
  if (id >= base && id <= AllegroFingerPoseId(3, plan_.allegro_hand_id) && ((id - base) & 3u) == 0) {
    out.kind = FrameKind::kAllegroFingerPose;
    GW_RETURN_IF_ERROR(DecodeAllegroFingerPose(frame, plan_.allegro_hand_id, out.finger));
    out.complete = allegro_.Apply(out.finger);
    return Status::Ok();
  }
  ++counters_.other;
  return Status::Ok();
}

}  // namespace gw::can
