#pragma once
/// \file
/// The deployment configuration file (YAML, read with yaml-cpp at start-up, never per frame).
/// Every key is optional (the defaults are PipelineConfig's and RunSettings'); an unknown key, a
/// wrong type or an out-of-range value is an error naming the key path and line, e.g.
/// "config line 12: curvature.radius: expected a number".
/// The schema with every default is what `graspwatch config --defaults` prints.

#include <string>
#include <string_view>
#include <vector>

#include "app/pipeline_config.h"
#include "core/status.h"
#include "protocol/run_settings.h"

namespace gw {

struct DeploymentConfig {
  PipelineConfig pipeline;
  RunSettings run;        ///< section `sensor` (graspwatch run's settings, not the pipeline's)
  std::string urdf_path;  ///< resolved against the config file's folder
  std::vector<std::string> fingertip_links;
  std::string palm_link;
};

/// The built-in default: the Allegro Hand v4 (right) on the static rig of the simulator.
DeploymentConfig DefaultDeploymentConfig(std::string_view share_dir);

/// Parses YAML text over `base` (keys absent from the text keep base's values). Relative paths
/// resolve against `base_dir`. Errors: kInvalidArgument with key path and line.
[[nodiscard]] Result<DeploymentConfig> ParseConfig(std::string_view yaml, std::string_view base_dir,
                                                   const DeploymentConfig& base);
/// The largest configuration file LoadConfigFile reads: 1 MiB (every key with a comment is
/// ~10 KB).
inline constexpr std::size_t kMaxConfigFileBytes = std::size_t{1} << 20;
/// Reads (files::ReadBoundedFile: a regular file of at most kMaxConfigFileBytes) and parses a
/// file; the messages name it ("FILE line 12: …"). Errors: kUnavailable if it is missing or
/// cannot be read; kInvalidArgument if it is not a regular file or too large; as ParseConfig.
[[nodiscard]] Result<DeploymentConfig> LoadConfigFile(const std::string& path,
                                                      const DeploymentConfig& base);
/// The configuration as YAML (round-trips through ParseConfig).
std::string DumpConfig(const DeploymentConfig& cfg);

}  // namespace gw
