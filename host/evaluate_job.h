#pragma once
/// \file
/// graspwatch evaluate: replays sessions and scores them as the paper's Table 1.

#include <string>
#include <vector>

namespace gw::host {

struct EvaluateJobOptions {
  std::vector<std::string> sessions;
  std::string config;
  std::string rule = "truth";
  bool json = false;
  std::string json_file;
};

/// Runs the command; its output on stdout, errors on stderr ("graspwatch evaluate: ..."). Returns the
/// process exit status (0 success).
int EvaluateJob(const EvaluateJobOptions& o);

}  // namespace gw::host
