#pragma once
/// \file
/// The simulator's options on the command line, shared by graspwatch sim and demo.

#include <CLI/CLI.hpp>

#include "host/sim_source.h"

namespace gw::cli {

/// --object --kind --grasp --frames --seed.
void AddSimOptions(CLI::App* cmd, host::SimOptions& sim);

}  // namespace gw::cli
