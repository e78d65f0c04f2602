#include "protocol/arm_pose_frames.h"

#include <cmath>

namespace gw::can {
namespace {

constexpr double kNormTolerance = 0.01;

Status CheckId(const CanFrame& frame, std::uint32_t id, const char* name) {
  if (frame.extended || frame.id != id) {
    return InvalidArgument("%s: id 0x%X%s, expected 0x%03X", name, frame.id, frame.extended ? " (extended)" : "", id);
  }
  if (frame.len != 8) return InvalidArgument("%s: len %u, expected 8", name, unsigned{frame.len});
  return Status::Ok();
}

}  // namespace

Status EncodeArmPose(const ArmPose& pose, std::uint32_t position_id, std::uint32_t orientation_id,
                     CanFrame& position_frame, CanFrame& orientation_frame) {
  if (position_id > kMaxStandardId || orientation_id > kMaxStandardId) {
    return InvalidArgument("GW_ARM_POSE: ids 0x%X / 0x%X must be 11-bit", position_id, orientation_id);
  }
  std::int32_t p[3];
  for (int i = 0; i < 3; ++i) {
    const double c = std::round(pose.position[i] / kArmPositionUnit);
    if (!std::isfinite(c) || c < -32768.0 || c > 32767.0) {
      return InvalidArgument("GW_ARM_POSE: position[%d] = %g m outside +-3.2767", i, pose.position[i]);
    }
    p[i] = static_cast<std::int32_t>(c);
  }
  const double* q = pose.orientation;
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!std::isfinite(norm) || std::abs(norm - 1.0) > kNormTolerance) {
    return InvalidArgument("GW_ARM_POSE: quaternion norm %g, expected 1 +- %g", norm, kNormTolerance);
  }
  std::uint64_t wp = 0;
  SetBits(wp, 0, 8, pose.counter);
  for (unsigned i = 0; i < 3; ++i) SetSignedBits(wp, 8 + 16 * i, 16, p[i]);
  std::uint64_t wq = 0;
  SetBits(wq, 0, 8, pose.counter);
  for (unsigned i = 0; i < 4; ++i) {
    SetSignedBits(wq, 8 + 14 * i, 14, static_cast<std::int32_t>(std::lround(q[i] / norm / kQuaternionUnit)));
  }
  position_frame = CanFrame{};
  position_frame.id = position_id;
  position_frame.len = 8;
  StoreLe64(wp, position_frame);
  orientation_frame = CanFrame{};
  orientation_frame.id = orientation_id;
  orientation_frame.len = 8;
  StoreLe64(wq, orientation_frame);
  return Status::Ok();
}

Status DecodeArmPosePosition(const CanFrame& frame, std::uint32_t id, ArmPose& out) {
  GW_RETURN_IF_ERROR(CheckId(frame, id, "GW_ARM_POSE_POSITION"));
  const std::uint64_t w = LoadLe64(frame);
  if (GetBits(w, 56, 8) != 0) {
    return InvalidArgument("GW_ARM_POSE_POSITION: reserved byte 7 is 0x%02X, expected 0", GetBits(w, 56, 8));
  }
  out.counter = static_cast<std::uint8_t>(GetBits(w, 0, 8));
  for (unsigned i = 0; i < 3; ++i) out.position[i] = GetSignedBits(w, 8 + 16 * i, 16) * kArmPositionUnit;
  return Status::Ok();
}

Status DecodeArmPoseOrientation(const CanFrame& frame, std::uint32_t id, ArmPose& out) {
  GW_RETURN_IF_ERROR(CheckId(frame, id, "GW_ARM_POSE_ORIENTATION"));
  const std::uint64_t w = LoadLe64(frame);
  double q[4];
  double n2 = 0.0;
  for (unsigned i = 0; i < 4; ++i) {
    q[i] = GetSignedBits(w, 8 + 14 * i, 14) * kQuaternionUnit;
    n2 += q[i] * q[i];
  }
  const double norm = std::sqrt(n2);
  if (std::abs(norm - 1.0) > kNormTolerance) {
    return InvalidArgument("GW_ARM_POSE_ORIENTATION: quaternion norm %.4f, expected 1 +- %g", norm, kNormTolerance);
  }
  out.counter = static_cast<std::uint8_t>(GetBits(w, 0, 8));
  for (int i = 0; i < 4; ++i) out.orientation[i] = q[i] / norm;
  return Status::Ok();
}

Result<bool> ArmPoseAssembler::PushPosition(const ArmPose& half) { return Push(half, true); }
Result<bool> ArmPoseAssembler::PushOrientation(const ArmPose& half) { return Push(half, false); }

Result<bool> ArmPoseAssembler::Push(const ArmPose& half, bool is_position) {
  const std::uint8_t bit = is_position ? 1u : 2u;
  Status torn;
  if (have_ != 0 && (half.counter != pending_.counter || (have_ & bit) != 0)) {
    ++counters_.torn;
    torn = DataLoss("torn arm pose %u: only the %s half arrived before %s half of pose %u",
                    unsigned{pending_.counter}, (have_ & 1u) ? "position" : "orientation",
                    is_position ? "the position" : "the orientation", unsigned{half.counter});
    have_ = 0;
  }
  pending_.counter = half.counter;
  if (is_position) {
    for (int i = 0; i < 3; ++i) pending_.position[i] = half.position[i];
  } else {
    for (int i = 0; i < 4; ++i) pending_.orientation[i] = half.orientation[i];
  }
  have_ = static_cast<std::uint8_t>(have_ | bit);
  if (!torn.ok()) return torn;
  if (have_ != 3u) return false;
  have_ = 0;
  // A repeated counter (gap 0, e.g. the robot re-sent its pose) is a pose, not a loss.
  const std::uint8_t gap = static_cast<std::uint8_t>(pending_.counter - last_counter_);
  if (have_completed_ && gap > 1) counters_.lost_poses += gap - 1u;
  last_counter_ = pending_.counter;
  have_completed_ = true;
  pose_ = pending_;
  ++counters_.completed;
  return true;
}

}  // namespace gw::can
