#pragma once
/// \file
/// The arm pose ^R T_E (robot base -> end effector, the paper's Eq. 15) in two frames that share
/// a pose counter, so a consumer pairs the halves of one pose:
///   GW_ARM_POSE_POSITION (default 0x04C):
///     bits 0..7 counter (uint8), bits 8..23 / 24..39 / 40..55 x / y / z (int16, 0.1 mm,
///     +-3.2767 m), bits 56..63 reserved (0)
///   GW_ARM_POSE_ORIENTATION (default 0x04D):
///     bits 0..7 counter, bits 8..21 / 22..35 / 36..49 / 50..63 qw / qx / qy / qz (int14,
///     1/8191 per count, +-1)
/// The quaternion is sent normalized; the decoder rejects |q| outside 1 +- 0.01 and returns it
/// normalized. All functions O(1), allocation-free.

#include <cstdint>

#include "core/status.h"
#include "protocol/can_frame.h"

namespace gw::can {

inline constexpr double kArmPositionUnit = 1e-4;       // m per count
inline constexpr double kQuaternionUnit = 1.0 / 8191.0;

struct ArmPose {
  std::uint8_t counter = 0;
  double position[3] = {};                 ///< m: x, y, z
  double orientation[4] = {1.0, 0, 0, 0};  ///< unit quaternion w, x, y, z
};

/// Fills `position_frame` and `orientation_frame`. kInvalidArgument: non-finite values, a
/// coordinate outside +-3.2767 m, a quaternion whose norm is not within 1 +- 0.01 (it is
/// normalized before quantization), an id > 0x7FF. Outputs untouched on error.
[[nodiscard]] Status EncodeArmPose(const ArmPose& pose, std::uint32_t position_id, std::uint32_t orientation_id,
                                   CanFrame& position_frame, CanFrame& orientation_frame);

/// kInvalidArgument: extended / wrong id, len != 8, reserved bits set. Writes counter and
/// position of `out` only.
[[nodiscard]] Status DecodeArmPosePosition(const CanFrame& frame, std::uint32_t id, ArmPose& out);
/// kInvalidArgument: extended / wrong id, len != 8, |q| outside 1 +- 0.01. Writes counter and
/// orientation (normalized) of `out` only.
[[nodiscard]] Status DecodeArmPoseOrientation(const CanFrame& frame, std::uint32_t id, ArmPose& out);

struct ArmPoseCounters {
  std::uint32_t completed = 0;
  std::uint32_t torn = 0;          ///< a half replaced by one of another counter before pairing
  std::uint32_t lost_poses = 0;    ///< counter gaps between completed poses (lower bound)
};

/// Pairs decoded halves (either order) that carry the same counter.
class ArmPoseAssembler {
 public:
  /// OK + true: pose() is complete. OK + false: waiting for the other half. kDataLoss "torn":
  /// the pending half had another counter; it is dropped (counted) and this half is kept.
  [[nodiscard]] Result<bool> PushPosition(const ArmPose& half);
  [[nodiscard]] Result<bool> PushOrientation(const ArmPose& half);
  [[nodiscard]] const ArmPose& pose() const { return pose_; }
  [[nodiscard]] const ArmPoseCounters& counters() const { return counters_; }

 private:
  Result<bool> Push(const ArmPose& half, bool is_position);

  ArmPose pending_;
  ArmPose pose_;
  ArmPoseCounters counters_;
  std::uint8_t have_ = 0;  ///< bit0 position, bit1 orientation pending
  std::uint8_t last_counter_ = 0;
  bool have_completed_ = false;
};

}  // namespace gw::can
