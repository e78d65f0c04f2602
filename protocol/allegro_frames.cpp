#include "protocol/allegro_frames.h"

#include <cmath>
#include <numbers>

namespace gw::can {
namespace {

constexpr double kRadPerCount = kAllegroDegPerCount * std::numbers::pi / 180.0;

}  // namespace

Status DecodeAllegroFingerPose(const CanFrame& frame, std::uint8_t hand_id, AllegroFingerPose& out) {
  if (hand_id > 3) return InvalidArgument("Allegro FINGER_POSE: hand_id must be 0..3, got %u", unsigned{hand_id});
  if (frame.extended) return InvalidArgument("Allegro FINGER_POSE: extended id 0x%X", frame.id);
  const std::uint32_t base = AllegroFingerPoseId(0, hand_id);
  if (frame.id < base || frame.id > AllegroFingerPoseId(3, hand_id) || ((frame.id - base) & 3u) != 0) {
    return InvalidArgument("Allegro FINGER_POSE: id 0x%03X is not a finger pose of hand %u", frame.id,
                           unsigned{hand_id});
  }
  if (frame.len != 8) {
    return InvalidArgument("Allegro FINGER_POSE 0x%03X: len %u, expected 8", frame.id, unsigned{frame.len});
  }
  const std::uint64_t w = LoadLe64(frame);
  out.finger = static_cast<std::uint8_t>((frame.id - base) >> 2);
  for (unsigned k = 0; k < 4; ++k) {
    out.joints[k] = static_cast<float>(GetSignedBits(w, 16 * k, 16) * kRadPerCount);
  }
  return Status::Ok();
}

Status EncodeAllegroFingerPose(const AllegroFingerPose& pose, std::uint8_t hand_id, CanFrame& out) {
  if (hand_id > 3) return InvalidArgument("Allegro FINGER_POSE: hand_id must be 0..3, got %u", unsigned{hand_id});
  if (pose.finger > 3) return InvalidArgument("Allegro FINGER_POSE: finger must be 0..3, got %u", unsigned{pose.finger});
  std::uint64_t w = 0;
  for (unsigned k = 0; k < 4; ++k) {
    const double counts = std::round(static_cast<double>(pose.joints[k]) / kRadPerCount);
    if (!std::isfinite(counts) || counts < -32768.0 || counts > 32767.0) {
      return InvalidArgument("Allegro FINGER_POSE: joint %d angle %g rad outside int16 counts",
                             pose.first_joint() + static_cast<int>(k), static_cast<double>(pose.joints[k]));
    }
    SetSignedBits(w, 16 * k, 16, static_cast<std::int32_t>(counts));
  }
  out = CanFrame{};
  out.id = AllegroFingerPoseId(pose.finger, hand_id);
  out.len = 8;
  StoreLe64(w, out);
  return Status::Ok();
}

bool AllegroJointState::Apply(const AllegroFingerPose& pose) {
  const unsigned f = pose.finger & 3u;
  const std::uint8_t bit = static_cast<std::uint8_t>(1u << f);
  if (pending_mask_ & bit) ++overwritten_;
  for (int k = 0; k < 4; ++k) joints_[4 * f + static_cast<unsigned>(k)] = pose.joints[k];
  pending_mask_ = static_cast<std::uint8_t>(pending_mask_ | bit);
  if (pending_mask_ != 0x0F) return false;
  pending_mask_ = 0;
  ++completed_;
  return true;
}

}  // namespace gw::can
