#pragma once
/// \file
/// The embedded default world: a simulated sensor and hand (sim/) wired to a deployment
/// configuration, for `graspwatch demo` and `graspwatch bench`.

#include <memory>
#include <string>

#include "host/pipeline_host.h"
#include "sim/sequence.h"

namespace gw::host {

/// The simulator's knobs as names and numbers (the command line's view of sim::SequenceSpec).
/// Every default is the simulator's own, so a default SimOptions renders what it always did.
struct SimOptions {
  std::string object = "sponge";  ///< sim::ParseObjectKind
  std::string kind = "grasp";     ///< sim::ParseSequenceKind
  std::string hand = "allegro";   ///< sim::ParseHandKind
  int grasp = 0;
  int frames = 250;
  std::uint32_t seed = 1;
  bool noise = true;
  float camera_distance = sim::SceneConfig{}.camera_distance;          ///< m
  float camera_elevation_deg = sim::SceneConfig{}.camera_elevation_deg;
  float camera_azimuth_deg = sim::SceneConfig{}.camera_azimuth_deg;
  float focal = sim::SceneConfig{}.focal;                              ///< px at 640x480
  float principal_offset_u = sim::SceneConfig{}.principal_offset_u;    ///< px
  float principal_offset_v = sim::SceneConfig{}.principal_offset_v;    ///< px
  float size_scale = sim::SequenceSpec{}.size_scale;
  float stiffness = sim::SequenceSpec{}.stiffness;
};

/// Builds the sequence generator and a deployment config that matches it (intrinsics, depth
/// scale, camera_T_base of the simulated rig, all as rendered), on top of `base`. Errors:
/// kInvalidArgument for an unknown object / kind / hand name; those of SequenceGenerator::Init.
Status MakeSimulation(const SimOptions& opt, const DeploymentConfig& base,
                      sim::SequenceGenerator& gen, DeploymentConfig& out);

}  // namespace gw::host
