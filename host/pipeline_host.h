#pragma once
/// \file
/// The composition root's one owner of a running pipeline: the parsed hand model, the one
/// start-up allocation (the arena buffer, sized by a sizing pass) and the Pipeline on it.

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

#include "app/pipeline.h"
#include "config/yaml_config.h"
#include "kinematics/hand_model.h"

namespace gw::host {

/// Folder with hands/ and the default config: $GRASPWATCH_SHARE, else the build-time default.
std::string ShareDir();

/// The largest text file (a URDF, a hand description) ReadFile reads: 16 MiB (a Shadow hand's
/// URDF is ~60 KB).
inline constexpr std::size_t kMaxTextFileBytes = std::size_t{16} << 20;
/// Reads a whole regular file of at most kMaxTextFileBytes (files::ReadBoundedFile). Errors:
/// kUnavailable (missing, unreadable) or kInvalidArgument (not a regular file, too large), naming
/// the path.
Result<std::string> ReadFile(const std::string& path);

/// Loads the configuration: the built-in default, overridden by `config_path` if non-empty.
Result<DeploymentConfig> LoadDeployment(const std::string& config_path);

class PipelineHost {
 public:
  /// Parses the URDF (`urdf_xml`, or the file cfg.urdf_path if empty), sets the key links, sizes
  /// and builds the pipeline (the only allocation).
  static Result<std::unique_ptr<PipelineHost>> Create(const DeploymentConfig& cfg,
                                                      std::string_view urdf_xml = {});
  Pipeline& pipeline() { return pipeline_; }
  const HandModel& model() const { return model_; }
  const DeploymentConfig& config() const { return cfg_; }
  std::size_t arena_bytes() const { return arena_bytes_; }

 private:
  DeploymentConfig cfg_;
  HandModel model_;
  std::unique_ptr<std::byte[]> memory_;
  std::size_t arena_bytes_ = 0;
  Pipeline pipeline_;
};

/// Monotonic nanoseconds (the clock the core is given).
std::uint64_t NowNs();

}  // namespace gw::host
