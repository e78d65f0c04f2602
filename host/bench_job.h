#pragma once
/// \file
/// graspwatch bench: per-stage latency, allocations per frame and peak RSS of the pipeline on a
/// synthetic Kinect-like sequence. A benchmark prints numbers; it asserts nothing.

#include <string>

#include "host/sim_source.h"

namespace gw::host {

struct BenchJobOptions {
  int frames = 300;
  int distinct = 60;
  bool json = false;
  std::string config;
  host::SimOptions sim;
};

/// Runs the command; its output on stdout, errors on stderr ("graspwatch bench: ..."). Returns the
/// process exit status (0 success).
int BenchJob(const BenchJobOptions& o);

}  // namespace gw::host
