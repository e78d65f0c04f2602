#pragma once
/// \file
/// GW_EVENT (default id 0x040, the highest priority of ours): one grasp event, E2E-protected
/// (protocol/e2e.h, data ID 0x4701). 8 bytes, little-endian bit fields:
///   bits  0..7   E2E Profile 1 CRC          bits 8..11  E2E counter (0..14)
///   bits 12..15  kind: 1 deformed, 2 contact lost, 3 object fell, 4 tracking lost, 5 calibration
///                drift (WireEventKind; 5: the levels are 0, the frame is the checked frame's)
///   bits 16..27  deformation level d(t), 0..4000 counts of 0.00025 (0..1)
///   bits 28..39  intersection level I/O,  0..4000 counts of 0.00025 (0..1)
///   bits 40..63  frame index, the low 24 bits of the event's frame (wraps after 155 h at 30 fps)
/// Encode/decode O(1), allocation-free. The wire's own vocabulary: the pipeline's GraspEvent is
/// mapped onto it by runtime/bus_output.h.

#include <cstdint>

#include "core/status.h"
#include "protocol/can_frame.h"
#include "protocol/e2e.h"

namespace gw::can {

inline constexpr double kLevelUnit = 0.00025;  // per count, event levels
inline constexpr std::uint32_t kLevelMaxCount = 4000;
inline constexpr std::uint32_t kEventFrameMask = 0xFFFFFF;

/// GW_EVENT's kind field (the DBC's value table).
enum class WireEventKind : std::uint8_t {
  kDeformed = 1,
  kContactLost = 2,
  kObjectFell = 3,
  kTrackingLost = 4,
  /// The marker board's camera_T_base left the configured rig by more than
  /// calibration.max_drift_mm / max_drift_deg (the sensor knocked out of place; issue #19).
  kCalibrationDrift = 5,
};
inline constexpr unsigned kMaxWireEventKind = 5;

/// "deformed", "contact-lost", "object-fell", "tracking-lost", "calibration-drift"; "invalid" for
/// any other value.
/// Never null.
const char* WireEventKindName(WireEventKind kind);

/// One event as the wire carries it.
struct WireEvent {
  WireEventKind kind = WireEventKind::kDeformed;
  std::uint32_t frame = 0;          ///< the 24-bit wire index when decoded
  float deformation_level = 0.0f;   ///< d(t), 0..1
  float intersection_level = 0.0f;  ///< I/O, 0..1
};

struct EventMessage {
  WireEvent event;
  E2eInfo e2e;
};

/// kInvalidArgument: kind not 1..5, a level non-finite or outside [0, 1], id > 0x7FF. The
/// frame index is sent modulo 2^24. `out` untouched on error.
[[nodiscard]] Status EncodeEvent(const WireEvent& event, std::uint8_t counter, std::uint32_t id, CanFrame& out);

/// Checks in order: id (kInvalidArgument), len == 8 (kInvalidArgument), CRC (kDataLoss, counted
/// by `rx`), field ranges (kInvalidArgument: kind, levels > 4000), counter (kInvalidArgument if
/// 15, kDataLoss if repeated, both counted by `rx`; a jump is accepted and reported in
/// out.e2e.lost_before and rx's counters).
/// `out` and `rx`'s sequence state change only on success.
[[nodiscard]] Status DecodeEvent(const CanFrame& frame, std::uint32_t id, E2eReceiver& rx, EventMessage& out);

}  // namespace gw::can
