#pragma once
/// \file
/// The configuration's one field table: every key of the YAML file (drivers/config reads,
/// defaults and dumps the file from it; `graspwatch config` prints its docs) is a field of the
/// service channel (service_handler.h reads and writes through it), numbered as service.proto's
/// ConfigField of the same name (the table is built from the generated enum, so a field the
/// .proto lacks does not compile; service_handler_test checks the other direction). The value
/// kind is deduced from each member's C++ type. A field is either a PipelineConfig member (ids
/// 1..133 and 141..) or a RunSettings member (SENSOR_STALL_MS = 140,
/// CALIBRATION_* = 170..172). All lookups O(fields), no
/// memory.

#include <cstdint>
#include <span>

#include "app/pipeline_config.h"
#include "protocol/run_settings.h"
#include "service/service_codec.h"

namespace gw::service {

/// kEnum: a one-byte enum stored as its index into `names` (YAML: the name; service: the index).
enum class FieldKind : std::uint8_t { kFloat, kInt, kBool, kU16, kU32, kSize, kEnum };

struct ConfigFieldInfo {
  std::uint32_t id;    ///< service.proto ConfigField number
  const char* path;    ///< YAML key path, e.g. "curvature.radius"
  FieldKind kind;
  void* (*address)(PipelineConfig& config);  ///< a pipeline field; null for a run setting
  void* (*setting)(RunSettings& settings);   ///< a run setting; null for a pipeline field
  const char* doc;     ///< the key's meaning and unit, as the YAML file documents it
  const char* const* names = nullptr;  ///< kEnum: the value names, index = value
  std::uint8_t name_count = 0;         ///< kEnum: how many
};

/// The configuration's one field table (service fields, YAML keys, their docs), in ascending id
/// order; every id is service.proto's ConfigField of the same name (checked at compile time).
/// O(1).
std::span<const ConfigFieldInfo> ConfigFields();
/// The entry for `id`, or nullptr. O(fields).
const ConfigFieldInfo* FindConfigField(std::uint32_t id);
/// Where the field lives: in `config` (a pipeline field) or in `settings` (a run setting).
void* FieldAddress(const ConfigFieldInfo& info, PipelineConfig& config, RunSettings& settings);
/// The value of one field (kind kReal / kInteger / kFlag by the field's type).
FieldValue ReadField(const ConfigFieldInfo& info, const PipelineConfig& config, const RunSettings& settings);
/// Copies one field's value from `from` / `from_settings` into `to` / `to_settings` (its own
/// type, unchecked: both sides hold valid values of it). O(1).
void CopyField(const ConfigFieldInfo& info, const PipelineConfig& from, const RunSettings& from_settings,
               PipelineConfig& to, RunSettings& to_settings);

}  // namespace gw::service
