#pragma once
/// \file
/// The embedded default world: a simulated sensor and hand (sim/) wired to a deployment
/// configuration, for `graspwatch demo` and `graspwatch bench`.

#include <memory>
#include <string>

#include "host/pipeline_host.h"
#include "sim/sequence.h"

namespace gw::host {

struct SimOptions {
  std::string object = "sponge";
  std::string kind = "grasp";
  int grasp = 0;
  int frames = 250;
  std::uint32_t seed = 1;
  bool noise = true;
};

/// Builds the sequence generator and a deployment config that matches it (intrinsics, depth
/// scale, camera_T_base of the simulated rig), on top of `base`.
Status MakeSimulation(const SimOptions& opt, const DeploymentConfig& base,
                      sim::SequenceGenerator& gen, DeploymentConfig& out);

}  // namespace gw::host
