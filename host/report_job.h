#pragma once
/// \file
/// graspwatch report: a figure like the paper's Fig. 15 for one session — H, O, I and O-I over
/// time; the mean curvature; the deformation signal, its threshold and the FSM state; events and
/// the truth — drawn by gnuplot (Debian gnuplot-nox) from the replay CSV, kept next to it.

#include <string>

namespace gw::host {

struct ReportJobOptions {
  std::string session;
  std::string out;
  std::string config;
  bool force = false;  ///< replace an existing FILE.csv (the report's data), else refused
};

/// Runs the command; its output on stdout, errors on stderr ("graspwatch report: ..."). Returns the
/// process exit status (0 success).
int ReportJob(const ReportJobOptions& o);

}  // namespace gw::host
