#pragma once
/// \file
/// RunSettings: the settings of the running module that are not the per-frame pipeline's
/// (PipelineConfig, src/app/pipeline_config.h) but are configured the same way: keys of the
/// configuration file (drivers/config/yaml_config.cpp, sections `sensor` and `calibration`) and
/// fields of the service channel (service/service_handler.h; SENSOR_*, CALIBRATION_* in
/// service.proto). `graspwatch run`
/// gives them to its RunLoop (runtime/run_loop.h) at start-up and, after a service write, when
/// the module leaves maintenance.
/// Pure data. ValidateRunSettings names the first out-of-range key
/// ("sensor.stall_ms must be in [20, 10000] ms, got 5"); O(1), no memory.

#include <cstdint>

#include "core/status.h"

namespace gw {

struct SensorSettings {
  /// sensor.stall_ms: no depth frame for this long -> the heartbeat's sensor-stalled bit and,
  /// for an OpenNI2 sensor, the frame watchdog's recovery (runtime/frame_watchdog.h: stop
  /// the streams, reset the USB device, reopen the streams, bounded back-off).
  std::int32_t stall_ms = 200;
};
/// The range of sensor.stall_ms: below 20 ms a 30 Hz sensor's jitter would look like a stall;
/// beyond 10 s the heartbeat would hide a dead sensor for too long.
inline constexpr std::int32_t kMinStallMs = 20;
inline constexpr std::int32_t kMaxStallMs = 10'000;

/// The marker board's drift check in `graspwatch run` (issue #19; host/drift_check.h): at
/// calibration.check_hz the board is detected in the latest colour frame, off the frame path,
/// and its camera_T_base compared with the configured rig.
struct CalibrationSettings {
  float check_hz = 0.0f;        ///< checks per second; 0 = off; at most kMaxCheckHz
  float max_drift_mm = 5.0f;    ///< translation away from the rig that is drift, mm
  float max_drift_deg = 1.0f;   ///< rotation away from the rig that is drift, degrees
};
/// At most one check a second: a detection costs tens of ms of a shared core (host/drift_check.h).
inline constexpr float kMaxCheckHz = 1.0f;
/// Limits below the board's per-check noise (0.1-0.3 mm, 0.02-0.05° at 0.5-0.8 m) would raise
/// false alarms; beyond 1 m / 90° a knocked sensor would go unreported.
inline constexpr float kMinDriftMm = 0.5f, kMaxDriftMm = 1000.0f;
inline constexpr float kMinDriftDeg = 0.05f, kMaxDriftDeg = 90.0f;

struct RunSettings {
  SensorSettings sensor;
  CalibrationSettings calibration;
};

/// kInvalidArgument naming the key, or OK.
[[nodiscard]] inline Status ValidateRunSettings(const RunSettings& s) {
  if (s.sensor.stall_ms < kMinStallMs || s.sensor.stall_ms > kMaxStallMs) {
    return InvalidArgument("sensor.stall_ms must be in [%d, %d] ms, got %d", static_cast<int>(kMinStallMs),
                           static_cast<int>(kMaxStallMs), static_cast<int>(s.sensor.stall_ms));
  }
  const CalibrationSettings& c = s.calibration;
  // Written so that a NaN fails each test.
  if (!(c.check_hz >= 0.0f && c.check_hz <= kMaxCheckHz)) {
    return InvalidArgument("calibration.check_hz must be in [0, %g] Hz, got %g", static_cast<double>(kMaxCheckHz),
                           static_cast<double>(c.check_hz));
  }
  if (!(c.max_drift_mm >= kMinDriftMm && c.max_drift_mm <= kMaxDriftMm)) {
    return InvalidArgument("calibration.max_drift_mm must be in [%g, %g] mm, got %g", static_cast<double>(kMinDriftMm),
                           static_cast<double>(kMaxDriftMm), static_cast<double>(c.max_drift_mm));
  }
  if (!(c.max_drift_deg >= kMinDriftDeg && c.max_drift_deg <= kMaxDriftDeg)) {
    return InvalidArgument("calibration.max_drift_deg must be in [%g, %g] deg, got %g",
                           static_cast<double>(kMinDriftDeg), static_cast<double>(kMaxDriftDeg),
                           static_cast<double>(c.max_drift_deg));
  }
  return Status::Ok();
}

}  // namespace gw
