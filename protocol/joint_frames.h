#pragma once
/// \file
/// GW_JOINTS (default id 0x048): the generic joint frames for any hand (e.g. a Shadow hand
/// bridged onto CAN). A sample is the URDF's N joints in order, split 3 per frame over
/// F = ceil(N / 3) frames (N <= 48, F <= 16), all sent on one id:
///   bits  0..7   sample counter (uint8, +1 per sample, wraps), equal in all frames of a sample
///   bits  8..11  frame index i (0..F-1)            bits 12..15  last frame index F-1
///   bits 16..31, 32..47, 48..63  joints 3i, 3i+1, 3i+2: int16, 1e-4 rad (or m if prismatic)
///                per count, range +-3.2767; -32768 (0x8000) = "no joint" (only after joint N-1)
/// A consumer groups frames by counter and so detects a torn sample (frames of two samples
/// mixed, or a sample whose frames never all arrived): JointSampleAssembler.
/// All functions O(frames), allocation-free.

#include <cstddef>
#include <cstdint>
#include <span>

#include "core/status.h"
#include "protocol/can_frame.h"

namespace gw::can {

inline constexpr int kJointsPerFrame = 3;
inline constexpr int kMaxJointFrames = 16;
inline constexpr int kMaxJoints = kJointsPerFrame * kMaxJointFrames;  // 48
inline constexpr double kJointUnit = 1e-4;                // rad or m per count
inline constexpr std::int16_t kJointNotPresent = -32768;  // 0x8000

/// Frames needed for `joint_count` joints.
constexpr int JointFrameCount(int joint_count) { return (joint_count + kJointsPerFrame - 1) / kJointsPerFrame; }

/// Encodes one sample into out[0 .. F-1] and returns F. kInvalidArgument: joints.size() not in
/// 1..48, a non-finite joint or |joint| > 3.2767 (names the joint), id > 0x7FF.
/// kResourceExhausted: out.size() < F. `out` is untouched on error.
[[nodiscard]] Result<std::size_t> EncodeJointSample(std::span<const float> joints, std::uint8_t counter,
                                                    std::uint32_t id, std::span<CanFrame> out);

struct JointFrame {
  std::uint8_t counter = 0;
  std::uint8_t frame_index = 0;
  std::uint8_t last_frame = 0;
  std::uint8_t present = 0;  ///< joints carried, 1..3 (fewer only in the last frame)
  float joints[kJointsPerFrame] = {};  ///< rad / m; joints[present..] are 0
};

/// kInvalidArgument: extended or wrong id, len != 8, frame_index > last_frame, a "no joint"
/// slot in a non-last frame, a frame with no joint, or a joint after a "no joint" slot.
[[nodiscard]] Status DecodeJointFrame(const CanFrame& frame, std::uint32_t id, JointFrame& out);

struct JointAssemblyCounters {
  std::uint32_t completed = 0;        ///< samples returned
  std::uint32_t torn_samples = 0;     ///< samples abandoned incomplete (a newer counter arrived)
  std::uint32_t frames_dropped = 0;   ///< frames discarded: of torn samples, duplicates, bad layout
  std::uint32_t duplicate_frames = 0; ///< same frame index twice in one sample
  std::uint32_t layout_errors = 0;    ///< frame count / joint count not the configured ones
  std::uint32_t repeated_samples = 0; ///< a complete sample with the previous sample's counter
  std::uint32_t lost_samples = 0;     ///< counter gaps between completed samples (lower bound)
};

/// Reassembles samples of a configured joint count from decoded frames (in any order within a
/// sample). Memory: 48 floats inline. Push O(1) (O(3) copy), allocation-free.
class JointSampleAssembler {
 public:
  /// kInvalidArgument unless 1 <= joint_count <= 48; resets state (counters kept).
  [[nodiscard]] Status Configure(int joint_count);

  /// Feeds one frame. OK + true: a sample completed; joints() holds it until the next Push.
  /// OK + false: more frames needed. Errors (each also counted):
  ///  - kInvalidArgument: layout not the configured one (frame dropped); kFailedPrecondition:
  ///    not configured.
  ///  - kDataLoss "torn": a frame of a new counter arrived while the previous sample was
  ///    incomplete; the old sample's frames are dropped and THIS frame starts the new sample.
  ///  - kDataLoss "duplicate": the frame index was already received for this sample (ignored).
  ///  - kDataLoss "repeated": the completed sample has the same counter as the previous one
  ///    (not returned).
  [[nodiscard]] Result<bool> Push(const JointFrame& frame);

  [[nodiscard]] std::span<const float> joints() const { return {joints_, static_cast<std::size_t>(joint_count_)}; }
  /// Samples lost just before the last completed one (its counter gap - 1).
  [[nodiscard]] std::uint32_t lost_before() const { return lost_before_; }
  /// True while a sample is partly received.
  [[nodiscard]] bool pending() const { return mask_ != 0; }
  [[nodiscard]] const JointAssemblyCounters& counters() const { return counters_; }

 private:
  void Start(const JointFrame& frame);

  float joints_[kMaxJoints] = {};
  float partial_[kMaxJoints] = {};
  JointAssemblyCounters counters_;
  int joint_count_ = 0;
  std::uint16_t mask_ = 0;
  std::uint8_t counter_ = 0;
  std::uint8_t last_completed_ = 0;
  bool have_completed_ = false;
  std::uint32_t lost_before_ = 0;
};

}  // namespace gw::can
