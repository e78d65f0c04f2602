#pragma once
/// \file
/// graspwatch monitor: decodes the CAN traffic of a graspwatch deployment, live from SocketCAN
/// or from a candump log, one readable line per frame; checks E2E CRCs and counters, sample /
/// pose counters and bus error frames, and ends with a summary.
/// Exit code: 0 clean, 1 errors found (malformed log lines, CRC / decode errors, losses, bus
/// errors, dropped frames), 2 usage or I/O error.

#include <string>

namespace gw::host {

struct MonitorJobOptions {
  std::string log;
  std::string iface;
  bool quiet = false;
  bool fd = false;
  int hand_id = 0;
  int joints = 0;
};

/// Runs the monitor until the log ends (or SIGINT / SIGTERM on a live bus); prints a line per
/// frame (unless quiet) and the summary on stdout. Returns the exit status: 0 clean, 1 errors
/// found, 2 usage or I/O error (the message on stderr).
int MonitorJob(const MonitorJobOptions& o);

}  // namespace gw::host
