#pragma once
/// \file
/// GW_MEASUREMENT (default id 0x400, low priority telemetry): the measurements of one processed
/// depth frame (paper Sec. 4: volumes H, O, I of Eq. 12-14, the deformation level and the FSM
/// state of Fig. 10), E2E-protected (data ID 0x4703). 8 bytes, little-endian bit fields:
///   bits  0..7   E2E Profile 1 CRC          bits 8..11  E2E counter (0..14)
///   bits 12..13  FSM state (0 undeformed, 1 on hold, 2 deformed; 3 invalid)
///   bits 14..21  deformation level d(t), 0..250 counts of 0.004 (0..1)
///   bits 22..35  H, bits 36..49 O, bits 50..63 I: uint14, 0.25 cm^3 per count, 0..16382
///                (0..4095.5 cm^3; larger volumes saturate at 16382); 16383 = not available
///                (O and I when the object was not found; H is always available)
/// Encode/decode O(1), allocation-free.

#include <cstdint>

#include "core/status.h"
#include "protocol/can_frame.h"
#include "protocol/e2e.h"

namespace gw::can {

inline constexpr double kVolumeUnit = 0.25e-6;  // m^3 per count (0.25 cm^3)
inline constexpr std::uint32_t kVolumeMaxCount = 16382;
inline constexpr std::uint32_t kVolumeNotAvailable = 16383;
inline constexpr double kDeformationUnit = 0.004;
inline constexpr std::uint32_t kDeformationMaxCount = 250;

/// GW_MEASUREMENT's FSM state field (the paper's Fig. 10 states; the DBC's value table).
enum class WireFsmState : std::uint8_t { kUndeformed = 0, kOnHold = 1, kDeformed = 2 };

/// "undeformed", "on-hold", "deformed"; "invalid" for any other value. Never null.
const char* WireFsmStateName(WireFsmState state);

/// One frame's measurements as the wire carries them (runtime/bus_output.h maps the pipeline's
/// FrameMeasurements onto it).
struct MeasurementMessage {
  WireFsmState fsm = WireFsmState::kUndeformed;
  float deformation_level = 0.0f;   ///< 0..1
  bool object_found = false;        ///< false: O and I not available (sent as 16383)
  double hand_volume = 0.0;         ///< m^3
  double object_volume = 0.0;       ///< m^3 (0 when !object_found)
  double intersection_volume = 0.0; ///< m^3 (0 when !object_found)
  E2eInfo e2e;                      ///< filled by the decoder
};

/// kInvalidArgument: FSM state > 2, deformation level non-finite or outside [0, 1], a volume
/// negative or non-finite (of O and I only when object_found), id > 0x7FF. Volumes above
/// 4095.5 cm^3 saturate. `out` untouched on error.
[[nodiscard]] Status EncodeMeasurement(const MeasurementMessage& msg, std::uint8_t counter, std::uint32_t id,
                                       CanFrame& out);

/// As DecodeEvent: id, len (kInvalidArgument), CRC (kDataLoss), ranges (kInvalidArgument: FSM
/// 3, level > 250, H not available, exactly one of O and I not available), counter.
[[nodiscard]] Status DecodeMeasurement(const CanFrame& frame, std::uint32_t id, E2eReceiver& rx,
                                       MeasurementMessage& out);

}  // namespace gw::can
