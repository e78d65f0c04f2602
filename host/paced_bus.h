#pragma once
/// \file
/// A recorded log as the run loop's bus input, paced by the loop clock.

#include <cstdint>
#include <functional>

#include "protocol/can_bus.h"
#include "runtime/run_loop.h"

namespace gw::host {

/// Wraps a bus that replays a log (can::CandumpLogBus): each frame is delivered once the loop
/// clock has reached its time, mapped onto the loop's time line by `to_loop`, so the log
/// replays in step with the sensor. Send accepts and drops (a log is input only; what the
/// module sent is seen by a RunObserver). Errors: the inner bus's. Memory: one frame.
class PacedBus final : public can::CanBus {
 public:
  PacedBus(can::CanBus& inner, LoopClock& clock, std::function<std::int64_t(std::int64_t)> to_loop)
      : inner_(inner), clock_(clock), to_loop_(std::move(to_loop)) {}
  [[nodiscard]] Status Receive(can::BusFrame& out, bool& got) override;
  [[nodiscard]] Status Send(const can::BusFrame&) override { return Status::Ok(); }
  bool AtEnd() const override { return !have_ && inner_.AtEnd(); }
  const can::BusCounters& counters() const override { return inner_.counters(); }
  const char* name() const override { return inner_.name(); }
  /// The loop time of the next frame (reads it ahead); kNeverUs at the end or on a read error
  /// (which the next Receive reports).
  std::int64_t NextDueUs();

 private:
  can::CanBus& inner_;
  LoopClock& clock_;
  std::function<std::int64_t(std::int64_t)> to_loop_;
  can::BusFrame next_;
  bool have_ = false;
};

}  // namespace gw::host
