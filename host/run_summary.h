#pragma once
/// \file
/// The summary `graspwatch run` prints at its end: the loop's counters, the TX queue, the joint
/// track, the decoded output, the bus, the CPU time and the sensor watchdog.

#include <cstdint>
#include <string>

#include "host/output_sink.h"
#include "openni2/openni2_frame_source.h"
#include "protocol/can_bus.h"
#include "runtime/run_loop.h"

namespace gw::host {

/// "sensor-stalled,joints-stale,can,overload,calibration-drift" for the status frame's error bits; "none" for 0
/// (the run summary's and graspwatch monitor's).
std::string StatusErrorNames(std::uint8_t bits);

struct RunSummaryInputs {
  const RunLoop* loop = nullptr;
  const OutputSink* sink = nullptr;
  const can::CanBus* bus = nullptr;
  std::uint64_t bus_reopened = 0;                      ///< SocketCAN reopens (0 for other buses)
  double wall_s = 0.0;                                 ///< wall time of the loop
  const oni2::OpenNi2Recovery* recovery = nullptr;     ///< the sensor's, if any
};

/// Prints the summary on stdout (the process's CPU time from getrusage).
void PrintRunSummary(const RunSummaryInputs& in);

}  // namespace gw::host
