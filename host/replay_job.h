#pragma once
/// \file
/// graspwatch replay: runs the pipeline on every frame of a recorded session, printing each
/// event as it happens; optionally the per-frame CSV and the event lines to files.

#include <string>

namespace gw::host {

struct ReplayJobOptions {
  std::string session;
  std::string config;
  std::string csv;
  std::string events;
  std::string candump;
  std::string joints = "csv";
  std::string joint_frames = "generic";
  double stale_ms = 50.0;
  bool quiet = false;
};

/// Runs the command; its output on stdout, errors on stderr ("graspwatch replay: ..."). Returns the
/// process exit status (0 success).
int ReplayJob(const ReplayJobOptions& o);

}  // namespace gw::host
