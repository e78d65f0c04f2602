#pragma once
/// \file
/// The simulator's options on the command line, shared by graspwatch sim, run, demo and bench.

#include <CLI/CLI.hpp>

#include "host/sim_source.h"

namespace gw::cli {

/// --object --kind --grasp --frames --seed --hand, the camera (--camera-distance,
/// --camera-elevation, --camera-azimuth, --focal, --principal-offset) and the object
/// (--size-scale, --stiffness).
void AddSimOptions(CLI::App* cmd, host::SimOptions& sim);

/// Validators that accept exactly what the simulator parses (sim::ParseObjectKind,
/// sim::ParseSequenceKind, sim::ParseHandKind), so a kind added there is accepted here.
CLI::Validator ObjectKindCheck();
CLI::Validator SequenceKindCheck();
CLI::Validator HandKindCheck();

}  // namespace gw::cli
