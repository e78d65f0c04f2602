#pragma once
/// \file
/// RunSettings: the settings of the running module that are not the per-frame pipeline's
/// (PipelineConfig, src/app/pipeline_config.h) but are configured the same way: keys of the
/// configuration file (drivers/config/yaml_config.cpp, section `sensor`) and fields of the
/// service channel (service/service_handler.h; SENSOR_* in service.proto). `graspwatch run`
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

struct RunSettings {
  SensorSettings sensor;
};

/// kInvalidArgument naming the key, or OK.
[[nodiscard]] inline Status ValidateRunSettings(const RunSettings& s) {
  if (s.sensor.stall_ms < kMinStallMs || s.sensor.stall_ms > kMaxStallMs) {
    return InvalidArgument("sensor.stall_ms must be in [%d, %d] ms, got %d", static_cast<int>(kMinStallMs),
                           static_cast<int>(kMaxStallMs), static_cast<int>(s.sensor.stall_ms));
  }
  return Status::Ok();
}

}  // namespace gw
