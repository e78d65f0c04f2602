#pragma once
/// \file
/// Simulated sessions on disk (graspwatch sim, the demo, the tests that need a recording), and
/// the progress bar drawn while they render.

#include <cstddef>
#include <string>

#include "host/sim_source.h"

namespace gw::host {

/// A progress bar on stderr: redrawn in place on a terminal, one line per quarter otherwise.
class Progress {
 public:
  Progress(const char* what, std::size_t total, bool quiet);
  void Update(std::size_t done);

 private:
  const char* what_;
  std::size_t total_;
  bool quiet_;
  bool tty_;
  std::size_t last_quarter_ = 0;
};

struct SimSummary {
  int frames = 0, onset = -1, first_contact = -1, deformed = -1;
};

/// Plans the sequence of `opt` (placement, finger stops, truth, the view check) without
/// rendering: a few ms. Errors: those of MakeSimulation.
Status PlanSession(const SimOptions& opt, SimSummary* summary);

/// Renders the sequence of `opt` and writes it to `out` (folder or .gwrec).
Status SimulateSession(const SimOptions& opt, const std::string& out, bool rgb, bool quiet, SimSummary* summary,
                       bool overwrite = false);

}  // namespace gw::host
