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

/// The persistence hook of `graspwatch run --config FILE` (service::PersistFn; `ctx` is a
/// ChangedFieldsStore*): the running configuration is the file's plus what the source
/// overrides (a simulated camera, a session's intrinsics and hand), and none of that may leak
/// into the file. So the file's own deployment is rewritten with only the fields (the service
/// field table, service/config_fields.h) in which the candidate differs from `live` and
/// `live_settings` (the running values before the write). Errors: kInvalidArgument (no store,
/// or the merged file would not validate: nothing written), the save's kUnavailable.
/// Complexity: O(fields) plus the save.
struct ChangedFieldsStore {
  ConfigStore store;                          ///< path + the deployment as the file has it
  const PipelineConfig* live = nullptr;       ///< the running configuration before the write
  const RunSettings* live_settings = nullptr; ///< the running settings before the write
};
[[nodiscard]] Status PersistChangedFields(const PipelineConfig& candidate, const RunSettings& candidate_settings,
                                          void* ctx);

}  // namespace gw
