#pragma once
/// \file
/// Allegro Hand v4 FINGER_POSE frames, decoded passively exactly as the hand streams them
/// (candef.h of simlabrobotics/allegro_hand_ros_v4; see /work/shared/hand-kinematics.md):
///   ID = (cmd << 2) | hand_id, cmd 0x20 + finger (0 index, 1 middle, 2 ring, 3 thumb), so
///   0x080 / 0x084 / 0x088 / 0x08C for hand 0; 8 bytes = 4 x int16 little-endian (joints 0..3 of
///   the finger); angle_deg = raw x 333.3 / 65536.
/// Joint mapping onto the Allegro URDF: finger f, joint k -> joint_{4f+k}.0, i.e. index 0-3,
/// middle 4-7, ring 8-11, thumb 12-15 (AllegroFingerPose::first_joint()).
/// All functions O(1), allocation-free.

#include <cstdint>
#include <span>

#include "core/status.h"
#include "protocol/can_frame.h"

namespace gw::can {

inline constexpr std::uint8_t kAllegroFingerPoseCmd = 0x20;
inline constexpr int kAllegroFingers = 4;
inline constexpr int kAllegroJoints = 16;
/// One raw count in degrees (333.3 / 65536).
inline constexpr double kAllegroDegPerCount = 333.3 / 65536.0;

/// The FINGER_POSE id of `finger` (0..3) of hand `hand_id` (0..3).
constexpr std::uint32_t AllegroFingerPoseId(unsigned finger, unsigned hand_id) {
  return ((kAllegroFingerPoseCmd + finger) << 2) | hand_id;
}

struct AllegroFingerPose {
  std::uint8_t finger = 0;  ///< 0 index, 1 middle, 2 ring, 3 thumb
  float joints[4] = {};     ///< rad, URDF joints first_joint() .. first_joint() + 3
  [[nodiscard]] int first_joint() const { return 4 * finger; }
};

/// Decodes a FINGER_POSE frame of hand `hand_id`. kInvalidArgument: extended id, an id that is
/// not FINGER_POSE of that hand (message names the id), len != 8, hand_id > 3. `out` is written
/// only on success.
[[nodiscard]] Status DecodeAllegroFingerPose(const CanFrame& frame, std::uint8_t hand_id,
                                             AllegroFingerPose& out);

/// Encodes as the hand would (round to the nearest count). kInvalidArgument: finger or hand_id
/// > 3, a non-finite angle, or one outside the int16 range (|angle| > 166.6 deg).
[[nodiscard]] Status EncodeAllegroFingerPose(const AllegroFingerPose& pose, std::uint8_t hand_id,
                                             CanFrame& out);

/// Collects the four fingers into the 16 URDF joints. The hand sends no sample counter, so a
/// "sample" is one frame per finger; a finger that arrives again before the other three is
/// counted in `overwritten()` (its older angles are replaced, never silently).
class AllegroJointState {
 public:
  /// Stores the finger's angles. Returns true when all four fingers have arrived since the
  /// last completed set (the set is then in joints() and the next set starts empty).
  bool Apply(const AllegroFingerPose& pose);
  /// The 16 joint angles (rad), URDF order; fingers not yet received hold their last value.
  [[nodiscard]] std::span<const float, kAllegroJoints> joints() const { return joints_; }
  [[nodiscard]] std::uint32_t completed() const { return completed_; }
  [[nodiscard]] std::uint32_t overwritten() const { return overwritten_; }

 private:
  float joints_[kAllegroJoints] = {};
  std::uint8_t pending_mask_ = 0;
  std::uint32_t completed_ = 0;
  std::uint32_t overwritten_ = 0;
};

}  // namespace gw::can
