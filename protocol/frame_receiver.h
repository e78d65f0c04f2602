#pragma once
/// \file
/// FrameReceiver: the decoder side of the whole wire contract. It dispatches each received
/// frame by id (CanIdPlan) to its codec, keeps the E2E sequence state per protected frame, the
/// joint-sample / arm-pose / Allegro reassembly, and counts every frame it rejects or ignores
/// (ReceiveCounters) so that nothing is dropped silently.
/// Receive is O(1); memory: a few hundred bytes inline; allocation-free.

#include <cstdint>

#include "core/status.h"
#include "protocol/allegro_frames.h"
#include "protocol/arm_pose_frames.h"
#include "protocol/can_frame.h"
#include "protocol/can_id_plan.h"
#include "protocol/e2e.h"
#include "protocol/event_frame.h"
#include "protocol/joint_frames.h"
#include "protocol/measurement_frame.h"
#include "protocol/status_frame.h"

namespace gw::can {

enum class FrameKind : std::uint8_t {
  kOther,  ///< not ours, not the configured Allegro hand's FINGER_POSE (counted, not an error)
  kAllegroFingerPose,
  kJoints,
  kArmPosePosition,
  kArmPoseOrientation,
  kEvent,
  kStatus,
  kMeasurement,
};

struct ReceiveCounters {
  std::uint32_t frames = 0;        ///< every frame passed to Receive
  std::uint32_t accepted = 0;      ///< decoded without error
  std::uint32_t other = 0;         ///< ids not in the plan
  std::uint32_t wrong_length = 0;  ///< len not the frame's (always 8 here)
  std::uint32_t invalid = 0;       ///< field out of range / bad layout (CRC held)
  std::uint32_t crc_errors = 0;    ///< E2E CRC mismatch, all protected frames
  std::uint32_t sequence_errors = 0;  ///< repeated E2E counters, torn / duplicate / repeated samples
};

/// What one Receive produced. Only the member named by `kind` is meaningful.
struct Received {
  FrameKind kind = FrameKind::kOther;
  /// kJoints / kArmPose* / kAllegroFingerPose: a whole sample completed with this frame
  /// (FrameReceiver::joints(), arm_pose(), allegro_joints()). Always true for out frames.
  bool complete = false;
  AllegroFingerPose finger;
  EventMessage event;
  StatusMessage status;
  MeasurementMessage measurement;
};

class FrameReceiver {
 public:
  /// kInvalidArgument from ValidateIdPlan, or joint_count outside 0..48 (0 = no generic joint
  /// frames expected; GW_JOINTS frames are then rejected as invalid). Resets all state.
  [[nodiscard]] Status Configure(const CanIdPlan& plan, int joint_count);

  /// Decodes one frame. OK: `out` describes it (kOther for foreign ids). Errors are the
  /// codec's / assembler's (kInvalidArgument, kDataLoss), each counted. kFailedPrecondition
  /// before Configure.
  [[nodiscard]] Status Receive(const CanFrame& frame, Received& out);

  [[nodiscard]] std::span<const float> joints() const { return joints_.joints(); }
  [[nodiscard]] std::span<const float, kAllegroJoints> allegro_joints() const { return allegro_.joints(); }
  [[nodiscard]] const ArmPose& arm_pose() const { return arm_.pose(); }

  [[nodiscard]] const ReceiveCounters& counters() const { return counters_; }
  [[nodiscard]] const E2eCounters& event_e2e() const { return event_rx_.counters(); }
  [[nodiscard]] const E2eCounters& status_e2e() const { return status_rx_.counters(); }
  [[nodiscard]] const E2eCounters& measurement_e2e() const { return measurement_rx_.counters(); }
  [[nodiscard]] const JointAssemblyCounters& joint_counters() const { return joints_.counters(); }
  [[nodiscard]] const ArmPoseCounters& arm_pose_counters() const { return arm_.counters(); }
  [[nodiscard]] const AllegroJointState& allegro() const { return allegro_; }

 private:
  Status Dispatch(const CanFrame& frame, Received& out);
  void Count(const CanFrame& frame, const Status& s);

  CanIdPlan plan_;
  bool configured_ = false;
  bool joints_enabled_ = false;
  ReceiveCounters counters_;
  E2eReceiver event_rx_;
  E2eReceiver status_rx_;
  E2eReceiver measurement_rx_;
  JointSampleAssembler joints_;
  ArmPoseAssembler arm_;
  AllegroJointState allegro_;
};

}  // namespace gw::can
