#pragma once
/// \file
/// JointTrack: the latest joint sample received over CAN, in the hand model's actuated order,
/// with the time it completed, so a consumer can tell its age (the run loop, and replay with
/// `--joints can`). Either input of the wire contract, chosen by configuration:
///  - kGeneric: GW_JOINTS samples (protocol/joint_frames.h) carrying the model's actuated joints
///    in order (N = model.num_actuated(), at most 48);
///  - kAllegro: the Allegro Hand v4's FINGER_POSE stream (protocol/allegro_frames.h), joint k of
///    the hand -> the model's actuated joint named "joint_k.0" (board/hands/README.md); a
///    sample completes when all four fingers have arrived.
/// Every frame goes through one FrameReceiver, so foreign frames, decode errors and samples of
/// the input not configured are counted there and in JointTrackCounters, never dropped silently.
/// Receive O(1); memory: a FrameReceiver and 48 floats inline; allocation-free.

#include <cstdint>
#include <limits>
#include <span>
#include <string_view>

#include "core/status.h"
#include "kinematics/hand_model.h"
#include "protocol/frame_receiver.h"

namespace gw {

enum class JointInput : std::uint8_t { kGeneric = 0, kAllegro = 1 };
/// "generic" / "allegro".
const char* JointInputName(JointInput input);
/// kInvalidArgument for anything but "generic" and "allegro".
Result<JointInput> ParseJointInput(std::string_view name);

struct JointTrackCounters {
  std::uint64_t samples = 0;        ///< complete samples of the configured input
  std::uint64_t decode_errors = 0;  ///< frames the FrameReceiver rejected (see receiver().counters())
  std::uint64_t other_input = 0;    ///< complete samples of the input not configured (ignored)
};

class JointTrack {
 public:
  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

  /// kInvalidArgument: the plan (ValidateIdPlan); generic: more than 48 actuated joints or none;
  /// Allegro: a model without the 16 joints joint_0.0 .. joint_15.0 (the missing one named).
  /// `model` is read only here. Resets the sample and counters.
  [[nodiscard]] Status Configure(const can::CanIdPlan& plan, JointInput input, const HandModel& model);

  /// Feeds one frame received at `t_us`. `out` is the FrameReceiver's view of it (callers may
  /// use the out frames it decodes). Errors are the receiver's (kInvalidArgument, kDataLoss),
  /// counted; the stored sample is unchanged by a rejected frame. kFailedPrecondition before
  /// Configure.
  [[nodiscard]] Status Receive(const can::CanFrame& frame, std::int64_t t_us, can::Received& out);

  [[nodiscard]] bool has_sample() const { return sample_us_ != kNever; }
  /// When the latest sample completed (kNever before the first).
  [[nodiscard]] std::int64_t sample_us() const { return sample_us_; }
  /// now_us - sample_us(), or kNever before the first sample.
  [[nodiscard]] std::int64_t Age(std::int64_t now_us) const {
    return has_sample() ? now_us - sample_us_ : kNever;
  }
  /// The stale-joint rule, written once (the run loop and replay --joints can): no sample yet,
  /// or the latest one older than `stale_us` at `now_us`. No frame is processed with stale joints.
  [[nodiscard]] bool Stale(std::int64_t now_us, std::int64_t stale_us) const { return Age(now_us) > stale_us; }
  /// The latest sample, the model's actuated order (rad / m).
  [[nodiscard]] std::span<const float> joints() const { return {joints_, count_}; }
  [[nodiscard]] JointInput input() const { return input_; }
  [[nodiscard]] const JointTrackCounters& counters() const { return counters_; }
  [[nodiscard]] const can::FrameReceiver& receiver() const { return rx_; }

 private:
  can::FrameReceiver rx_;
  JointInput input_ = JointInput::kGeneric;
  std::size_t count_ = 0;
  int allegro_to_actuated_[can::kAllegroJoints] = {};
  float joints_[can::kMaxJoints] = {};
  std::int64_t sample_us_ = kNever;
  JointTrackCounters counters_;
  bool configured_ = false;
};

}  // namespace gw
