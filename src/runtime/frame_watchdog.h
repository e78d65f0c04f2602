#pragma once
/// \file
/// FrameWatchdog: notices that the sensor stopped delivering frames and drives the recovery
/// (issue #6): no frame for `stall_us` -> stalled() -> stop the streams, reset the USB device,
/// reopen the streams; if frames still do not come, the same again after a back-off that
/// doubles each time up to `backoff_max_us`; the first frame after a recovery clears stalled()
/// and the back-off. Every step is counted (WatchdogCounters) for the diagnostics.
///
/// Pure logic: the time comes from the caller (OnFrame / Tick take now_us on one monotonic
/// clock) and the three actions are an injected SensorActions (production: OpenNi2Source's
/// stream stop/start and libusb_reset_device, usb_sensors.h; tests: fakes). Call Tick at least
/// every stall_us / 4 so that stalled() is raised within stall_us + stall_us / 4 of the last
/// frame, with no frame coming. Memory: none; O(1) per call (plus the actions').
/// Errors: Init -> kInvalidArgument (non-positive times, max below initial). An action's
/// failure is counted, not returned: the next attempt comes after the back-off.

#include <cstdint>

#include "core/status.h"

namespace gw {

struct WatchdogConfig {
  std::int64_t stall_us = 200'000;          ///< sensor.stall_ms (default 200 ms)
  std::int64_t backoff_initial_us = 250'000; ///< wait for a frame after the first recovery
  std::int64_t backoff_max_us = 8'000'000;   ///< the back-off doubles up to this
};

/// What the watchdog does to the sensor.
class SensorActions {
 public:
  virtual ~SensorActions() = default;
  [[nodiscard]] virtual Status StopStreams() = 0;
  [[nodiscard]] virtual Status ResetDevice() = 0;
  [[nodiscard]] virtual Status StartStreams() = 0;
};

struct WatchdogCounters {
  std::uint64_t frames = 0;           ///< OnFrame calls
  std::uint64_t stalls = 0;           ///< times stalled() was raised
  std::uint64_t recovery_attempts = 0;
  std::uint64_t stream_stops = 0, stream_stop_failures = 0;
  std::uint64_t resets = 0, reset_failures = 0;
  std::uint64_t stream_starts = 0, stream_start_failures = 0;
  std::uint64_t recoveries = 0;       ///< a frame came after an attempt: stalled() cleared
  std::int64_t last_backoff_us = 0;   ///< the wait after the latest attempt
};

class FrameWatchdog {
 public:
  [[nodiscard]] Status Init(const WatchdogConfig& config, SensorActions& actions, std::int64_t now_us);
  /// New times (a written sensor.stall_ms), keeping the counters, the last frame's time and a
  /// stall in progress (its next attempt stays when it was due); the next back-off restarts at
  /// backoff_initial_us. Errors as Init (nothing changes).
  [[nodiscard]] Status Reconfigure(const WatchdogConfig& config);
  /// A frame arrived at now_us.
  void OnFrame(std::int64_t now_us);
  /// Checks the time since the last frame; runs a recovery attempt when one is due.
  void Tick(std::int64_t now_us);
  [[nodiscard]] bool stalled() const { return stalled_; }
  [[nodiscard]] const WatchdogCounters& counters() const { return counters_; }
  /// When the next attempt is due (only meaningful while stalled()).
  [[nodiscard]] std::int64_t next_attempt_us() const { return next_attempt_us_; }

 private:
  void Attempt(std::int64_t now_us);

  WatchdogConfig config_;
  SensorActions* actions_ = nullptr;
  std::int64_t last_frame_us_ = 0;
  std::int64_t next_attempt_us_ = 0;
  std::int64_t backoff_us_ = 0;
  bool stalled_ = false;
  WatchdogCounters counters_;
};

}  // namespace gw
