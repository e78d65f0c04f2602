#pragma once
/// \file
/// GW_STATUS (default id 0x041): the heartbeat, sent at >= 10 Hz, E2E-protected (data ID
/// 0x4702). 8 bytes, little-endian bit fields:
///   bits  0..7   E2E Profile 1 CRC          bits 8..11  E2E counter (0..14)
///   bits 12..15  module state (ModuleState, 0..4)
///   bits 16..31  frames per second, uint16, 0.01 fps per count (0..655.35)
///   bit  32 sensor stalled, 33 joints stale, 34 CAN errors, 35 overload, 36 calibration drift;
///        37..39 reserved (0)
///   bits 40..63  uptime, s, uint24 (saturates at 16777215 s = 194 days)
/// Encode/decode O(1), allocation-free.

#include <cstdint>

#include "core/status.h"
#include "protocol/can_frame.h"
#include "protocol/e2e.h"

namespace gw::can {

enum class ModuleState : std::uint8_t {
  kStarting = 0,
  kIdle = 1,         ///< running, no grasp supervised
  kSupervising = 2,  ///< a grasp is being supervised
  kMaintenance = 3,  ///< configuration writes allowed
  kFault = 4,
};

/// "starting", "idle", "supervising", "maintenance", "fault"; "?" outside the enum. Never null.
const char* ModuleStateName(ModuleState s);

inline constexpr std::uint8_t kErrorSensorStalled = 1u << 0;
inline constexpr std::uint8_t kErrorJointsStale = 1u << 1;
inline constexpr std::uint8_t kErrorCan = 1u << 2;
inline constexpr std::uint8_t kErrorOverload = 1u << 3;
/// The marker board's pose is off the configured rig (the drift check, issue #19).
inline constexpr std::uint8_t kErrorCalibrationDrift = 1u << 4;
inline constexpr std::uint8_t kErrorMask = 0x1F;
inline constexpr double kFpsUnit = 0.01;
inline constexpr std::uint32_t kMaxUptime = 0xFFFFFF;

struct StatusMessage {
  ModuleState state = ModuleState::kStarting;
  float fps = 0.0f;
  std::uint8_t errors = 0;      ///< kError* bits
  std::uint32_t uptime_s = 0;
  E2eInfo e2e;                  ///< filled by the decoder
};

/// kInvalidArgument: state > 4, fps non-finite or outside 0..655.35, error bits outside
/// kErrorMask, id > 0x7FF. Uptime saturates at kMaxUptime. `out` untouched on error.
[[nodiscard]] Status EncodeStatus(const StatusMessage& msg, std::uint8_t counter, std::uint32_t id, CanFrame& out);

/// As DecodeEvent: id, len (kInvalidArgument), CRC (kDataLoss), ranges (state > 4, reserved
/// bits: kInvalidArgument), counter (kInvalidArgument if 15, kDataLoss if repeated, jumps reported
/// in out.e2e).
[[nodiscard]] Status DecodeStatus(const CanFrame& frame, std::uint32_t id, E2eReceiver& rx, StatusMessage& out);

}  // namespace gw::can
