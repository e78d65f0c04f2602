#pragma once
/// \file
/// graspwatch demo: the main job on the embedded default — a simulated Kinect and Allegro hand
/// closing on a sponge — with events printed as they happen and a per-frame score at the end.

#include <string>

#include "host/sim_source.h"

namespace gw::host {

struct DemoJobOptions {
  std::string config;
  host::SimOptions sim;
  bool quiet = false;
  bool verbose = false;
};

/// Runs the command; its output on stdout, errors on stderr ("graspwatch demo: ..."). Returns the
/// process exit status (0 success).
int DemoJob(const DemoJobOptions& o);

}  // namespace gw::host
