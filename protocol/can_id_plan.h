#pragma once
/// \file
/// The CAN identifier plan of graspwatch (classic CAN, 1 Mbit/s, 11-bit IDs), configurable per
/// deployment. The defaults, mirrored in protocol/graspwatch.dbc:
///
///   ID     frame                    dir  rate            protection
///   0x040  GW_EVENT                 out  on event        E2E (CRC-8 + 4-bit counter)
///   0x041  GW_STATUS (heartbeat)    out  >= 10 Hz        E2E
///   0x048  GW_JOINTS                in   per sample      8-bit sample counter + frame index
///   0x04C  GW_ARM_POSE_POSITION     in   per pose        8-bit pose counter
///   0x04D  GW_ARM_POSE_ORIENTATION  in   per pose        8-bit pose counter
///   0x400  GW_MEASUREMENT           out  per depth frame E2E
///   0x7A0  service request (ISO-TP) in   on demand       ISO-TP (protocol/isotp.h)
///   0x7A8  service response(ISO-TP) out  on demand       ISO-TP
///
/// Why: lower ID = higher arbitration priority. Our safety-relevant frames (event, heartbeat,
/// the kinematics we consume) sit in 0x040..0x04F, below every Allegro Hand v4 frame, so an
/// event is never delayed by the hand's 3 ms position stream; the event frame is the lowest ID
/// of ours. The per-frame measurement telemetry is low priority, above the Allegro's command
/// range. Allegro IDs are (cmd << 2) | hand_id, hand_id 0..3, so the hand family occupies
/// 0x080..0x08F (FINGER_POSE), 0x0C0..0x0C3 (IMU), 0x0E0..0x0EF (TEMPERATURE) and
/// 0x100..0x38F (commands, HAND_INFO, SERIAL); ValidateIdPlan keeps ours out of those.

#include <cstdint>

#include "core/status.h"
#include "protocol/can_frame.h"

namespace gw::can {

struct CanIdPlan {
  std::uint32_t event = 0x040;
  std::uint32_t status = 0x041;
  std::uint32_t joints = 0x048;
  std::uint32_t arm_pose_position = 0x04C;
  std::uint32_t arm_pose_orientation = 0x04D;
  std::uint32_t measurement = 0x400;
  std::uint32_t service_request = 0x7A0;   ///< tester -> graspwatch, ISO-TP (service channel)
  std::uint32_t service_response = 0x7A8;  ///< graspwatch -> tester, ISO-TP
  std::uint8_t allegro_hand_id = 0;  ///< 0..3: which Allegro hand's FINGER_POSE frames to read
};

/// True if `id` is one an Allegro Hand v4 (any hand_id 0..3) may send or receive.
[[nodiscard]] bool IsAllegroId(std::uint32_t id);

/// kInvalidArgument naming the field: every ID <= 0x7FF, all eight distinct, none an Allegro ID,
/// the event ID the lowest of them, the service ids above every cyclic frame of ours (the
/// service channel must never delay the safety frames or the telemetry), allegro_hand_id <= 3.
/// O(1).
[[nodiscard]] Status ValidateIdPlan(const CanIdPlan& plan);

}  // namespace gw::can
