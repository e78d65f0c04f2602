#pragma once
/// \file
/// Atomic persistence of the configuration (the service channel's writes, issue #4), at the OS
/// edge. A save writes a temporary file in the target's folder, fsyncs it, renames it over the
/// target and fsyncs the folder, so a reader (or a power cut) sees the old file or the new one,
/// never a mix. The YAML is DumpConfig's (drivers/config/yaml_config.h), so LoadConfigFile reads
/// back exactly what was saved.
///
/// Errors: kUnavailable with the path and the errno text (e.g. "config store: open
/// /etc/gw/.graspwatch.yaml.tmp-123: Permission denied"); on error the target is unchanged
/// and the temporary file removed. Complexity: O(file size) plus two fsyncs.

#include <string>
#include <string_view>

#include "app/pipeline_config.h"
#include "config/yaml_config.h"
#include "core/status.h"

namespace gw {

/// Replaces `path` with `contents` atomically (temp file in the same folder, fsync, rename,
/// fsync of the folder).
[[nodiscard]] Status WriteFileAtomically(const std::string& path, std::string_view contents);

/// The whole deployment configuration (hand section included).
[[nodiscard]] Status SaveConfigYaml(const DeploymentConfig& cfg, const std::string& path);

/// Only the pipeline: every PipelineConfig key plus hand.camera_T_base; the hand's URDF, palm
/// and fingertips and the run settings (section `sensor`) are left out, so loading it over a
/// base keeps the base's hand and settings.
[[nodiscard]] Status SaveConfigYaml(const PipelineConfig& cfg, const std::string& path);

/// The real persistence hook of the service channel (service::PersistFn): `ctx` is a
/// ConfigStore*; saves its deployment config with the candidate pipeline and run settings, and
/// on success keeps the candidate in `deployment`.
struct ConfigStore {
  std::string path;
  DeploymentConfig deployment;
};
[[nodiscard]] Status PersistToConfigStore(const PipelineConfig& cfg, const RunSettings& settings, void* ctx);

}  // namespace gw
