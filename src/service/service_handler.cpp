#include "service/service_handler.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

namespace gw::service {
namespace {

template <typename T>
constexpr FieldKind KindOf() {
  if constexpr (std::is_same_v<T, float>) return FieldKind::kFloat;
  else if constexpr (std::is_same_v<T, bool>) return FieldKind::kBool;
  else if constexpr (std::is_same_v<T, int>) return FieldKind::kInt;
  else if constexpr (std::is_same_v<T, std::uint16_t>) return FieldKind::kU16;
  else if constexpr (std::is_same_v<T, std::uint32_t>) return FieldKind::kU32;
  else {
    static_assert(std::is_same_v<T, std::size_t>, "a PipelineConfig field of an unsupported type");
    return FieldKind::kSize;
  }
}

// The kind is deduced from the member, so the table cannot misdescribe a field's type.
#define GW_FIELD(id, path, member)                                                                \
  ConfigFieldInfo {                                                                               \
    id, path, KindOf<std::remove_cvref_t<decltype(std::declval<PipelineConfig&>().member)>>(),   \
        [](PipelineConfig& c) -> void* { return &c.member; }, nullptr                            \
  }
// A run setting (protocol/run_settings.h), not a pipeline field.
#define GW_SETTING(id, path, member)                                                              \
  ConfigFieldInfo {                                                                               \
    id, path, KindOf<std::remove_cvref_t<decltype(std::declval<RunSettings&>().member)>>(), nullptr, \
        [](RunSettings& r) -> void* { return &r.member; }                                        \
  }

constexpr ConfigFieldInfo kFields[] = {
    GW_FIELD(1, "camera.width", intrinsics.width),
    GW_FIELD(2, "camera.height", intrinsics.height),
    GW_FIELD(3, "camera.fx", intrinsics.fx),
    GW_FIELD(4, "camera.fy", intrinsics.fy),
    GW_FIELD(5, "camera.cx", intrinsics.cx),
    GW_FIELD(6, "camera.cy", intrinsics.cy),
    GW_FIELD(7, "camera.depth_scale", depth_scale),
    GW_FIELD(10, "workspace.radius_factor", workspace.radius_factor),
    GW_FIELD(11, "workspace.leaf_fraction", workspace.leaf_fraction),
    GW_FIELD(12, "workspace.min_leaf", workspace.min_leaf),
    GW_FIELD(20, "crop.border_px", crop.border_px),
    GW_FIELD(21, "crop.veil_abs", crop.veil_abs),
    GW_FIELD(22, "crop.veil_rel", crop.veil_rel),
    GW_FIELD(23, "crop.min_z", crop.min_z),
    GW_FIELD(24, "crop.max_z", crop.max_z),
    GW_FIELD(30, "hand_filter.margin", hand_filter.margin),
    GW_FIELD(31, "hand_filter.bone_radius", hand_filter.bone_radius),
    GW_FIELD(40, "table.iterations", table.ransac.iterations),
    GW_FIELD(41, "table.threshold", table.ransac.threshold),
    GW_FIELD(42, "table.seed", table.ransac.seed),
    GW_FIELD(43, "table.min_inliers", table.ransac.min_inliers),
    GW_FIELD(44, "table.confidence", table.ransac.confidence),
    GW_FIELD(45, "table.max_score_points", table.ransac.max_score_points),
    GW_FIELD(46, "table.min_fraction", table.min_fraction),
    GW_FIELD(47, "table.reuse_frames", table.reuse_frames),
    GW_FIELD(48, "table.keep_above", table.keep_above),
    GW_FIELD(50, "segmenter.tolerance", segmenter.tolerance),
    GW_FIELD(51, "segmenter.leaf_factor", segment_leaf_factor),
    GW_FIELD(52, "segmenter.min_points", segmenter.min_points),
    GW_FIELD(53, "segmenter.min_cluster", segmenter.min_cluster),
    GW_FIELD(54, "segmenter.touch_distance", segmenter.touch_distance),
    GW_FIELD(55, "segmenter.max_seed_distance", segmenter.max_seed_distance),
    GW_FIELD(60, "curvature.radius", curvature.radius),
    GW_FIELD(61, "curvature.query_leaf_factor", curvature.query_leaf_factor),
    GW_FIELD(62, "curvature.min_neighbors", curvature.min_neighbors),
    GW_FIELD(70, "signature.bins", signature.bins),
    GW_FIELD(71, "signature.c_min", signature.c_min),
    GW_FIELD(72, "signature.c_max", signature.c_max),
    GW_FIELD(73, "signature.polynomial", signature.polynomial),
    GW_FIELD(74, "signature.poly_degree", signature.poly_degree),
    GW_FIELD(75, "signature.cumulative", signature.cumulative),
    GW_FIELD(80, "delta.delta", delta.delta),
    GW_FIELD(81, "delta.alpha", delta.alpha),
    GW_FIELD(82, "delta.grid_offset", delta.grid_offset),
    GW_FIELD(90, "detector.reference_frames", detector.reference_frames),
    GW_FIELD(91, "detector.sigma_k", detector.sigma_k),
    GW_FIELD(92, "detector.min_threshold", detector.min_threshold),
    GW_FIELD(93, "detector.smoothing", detector.smoothing),
    GW_FIELD(94, "detector.phases", detector.phases),
    GW_FIELD(95, "detector.reference_until_contact", reference_until_contact),
    GW_FIELD(96, "detector.shape", detector.shape),
    GW_FIELD(97, "detector.shape_sigma_k", detector.shape_sigma_k),
    GW_FIELD(100, "fsm.hold_frames", fsm.hold_frames),
    GW_FIELD(101, "fsm.requires_contact", deformation_requires_contact),
    GW_FIELD(102, "fsm.ends_at_contact_loss", deformation_ends_at_contact_loss),
    GW_FIELD(103, "fsm.release_frames", fsm.release_frames),
    GW_FIELD(110, "contact.touch_gap", contact.touch_gap),
    GW_FIELD(111, "contact.fallback_radius", contact.fallback_radius),
    GW_FIELD(112, "contact.touch_frames", contact.touch_frames),
    GW_FIELD(113, "contact.indent_depth", contact.indent_depth),
    GW_FIELD(114, "plate.bend", plate.threshold),
    GW_FIELD(120, "evaluation.contact_on", evaluation.contact_on),
    GW_FIELD(121, "evaluation.contact_off", evaluation.contact_off),
    GW_FIELD(122, "evaluation.lost_frames", evaluation.lost_frames),
    GW_FIELD(123, "evaluation.fall_distance", evaluation.fall_distance),
    GW_FIELD(124, "evaluation.fall_missing_frames", evaluation.fall_missing_frames),
    GW_FIELD(125, "evaluation.tracking_lost_frames", evaluation.tracking_lost_frames),
    GW_FIELD(130, "capacity.max_crop_points", capacity.max_crop_points),
    GW_FIELD(131, "capacity.max_voxels", capacity.max_voxels),
    GW_FIELD(132, "capacity.max_object_points", capacity.max_object_points),
    GW_SETTING(140, "sensor.stall_ms", sensor.stall_ms),
};
#undef GW_FIELD
#undef GW_SETTING

constexpr bool Ascending() {
  for (std::size_t i = 1; i < std::size(kFields); ++i) {
    if (kFields[i - 1].id >= kFields[i].id) return false;
  }
  return true;
}
constexpr bool OneTarget() {
  for (const ConfigFieldInfo& f : kFields) {
    if ((f.address == nullptr) == (f.setting == nullptr)) return false;
  }
  return true;
}
static_assert(Ascending(), "kFields must be in ascending, unique id order");
static_assert(OneTarget(), "each field is either a pipeline field or a run setting");
static_assert(std::size(kFields) <= kMaxConfigValues, "GetConfig must fit one response");

// Writes `v` into the field; kOutOfRange / kMalformed reasons through `reason`.
Status WriteField(const ConfigFieldInfo& f, const FieldValue& v, PipelineConfig& c, RunSettings& r, Reason& reason) {
  void* p = FieldAddress(f, c, r);
  reason = Reason::kMalformed;
  if (f.kind == FieldKind::kFloat) {
    if (v.kind != ValueKind::kReal) return InvalidArgument("%s: expected a real value", f.path);
    reason = Reason::kOutOfRange;
    if (!std::isfinite(v.real)) return InvalidArgument("%s: value is not finite", f.path);
    *static_cast<float*>(p) = v.real;
    return Status::Ok();
  }
  if (f.kind == FieldKind::kBool) {
    if (v.kind != ValueKind::kFlag) return InvalidArgument("%s: expected a flag (true/false)", f.path);
    *static_cast<bool*>(p) = v.flag;
    return Status::Ok();
  }
  if (v.kind != ValueKind::kInteger) return InvalidArgument("%s: expected an integer value", f.path);
  reason = Reason::kOutOfRange;
  std::int64_t lo = 0;
  std::int64_t hi = 0;
  switch (f.kind) {
    case FieldKind::kInt: lo = std::numeric_limits<int>::min(); hi = std::numeric_limits<int>::max(); break;
    case FieldKind::kU16: hi = 0xFFFF; break;
    case FieldKind::kU32: hi = 0xFFFFFFFFLL; break;
    default: hi = std::int64_t{1} << 40; break;  // sizes: as the YAML loader
  }
  if (v.integer < lo || v.integer > hi) {
    return InvalidArgument("%s: %lld outside [%lld, %lld]", f.path, static_cast<long long>(v.integer),
                           static_cast<long long>(lo), static_cast<long long>(hi));
  }
  switch (f.kind) {
    case FieldKind::kInt: *static_cast<int*>(p) = static_cast<int>(v.integer); break;
    case FieldKind::kU16: *static_cast<std::uint16_t*>(p) = static_cast<std::uint16_t>(v.integer); break;
    case FieldKind::kU32: *static_cast<std::uint32_t*>(p) = static_cast<std::uint32_t>(v.integer); break;
    default: *static_cast<std::size_t*>(p) = static_cast<std::size_t>(v.integer); break;
  }
  return Status::Ok();
}

void Reject(Reason reason, std::uint32_t field, const Status& why, ServiceResponse& resp) {
  resp.reason = reason;
  resp.field = field;
  resp.value_count = 0;
  CopyName(why.message(), resp.message, sizeof(resp.message));
}

}  // namespace

std::span<const ConfigFieldInfo> ConfigFields() { return kFields; }

const ConfigFieldInfo* FindConfigField(std::uint32_t id) {
  for (const ConfigFieldInfo& f : kFields) {
    if (f.id == id) return &f;
  }
  return nullptr;
}

void* FieldAddress(const ConfigFieldInfo& f, PipelineConfig& config, RunSettings& settings) {
  return f.address != nullptr ? f.address(config) : f.setting(settings);
}

FieldValue ReadField(const ConfigFieldInfo& f, const PipelineConfig& config, const RunSettings& settings) {
  // FieldAddress only forms a pointer; reading through it modifies neither.
  const void* p = FieldAddress(f, const_cast<PipelineConfig&>(config), const_cast<RunSettings&>(settings));
  FieldValue v;
  v.field = f.id;
  switch (f.kind) {
    case FieldKind::kFloat: v.kind = ValueKind::kReal; v.real = *static_cast<const float*>(p); break;
    case FieldKind::kBool: v.kind = ValueKind::kFlag; v.flag = *static_cast<const bool*>(p); break;
    case FieldKind::kInt: v.kind = ValueKind::kInteger; v.integer = *static_cast<const int*>(p); break;
    case FieldKind::kU16: v.kind = ValueKind::kInteger; v.integer = *static_cast<const std::uint16_t*>(p); break;
    case FieldKind::kU32: v.kind = ValueKind::kInteger; v.integer = *static_cast<const std::uint32_t*>(p); break;
    case FieldKind::kSize:
      v.kind = ValueKind::kInteger;
      v.integer = static_cast<std::int64_t>(*static_cast<const std::size_t*>(p));
      break;
  }
  return v;
}

Status ServiceHandler::Init(PipelineConfig& config, RunSettings& settings, PersistFn persist, void* persist_ctx) {
  if (persist == nullptr) return InvalidArgument("service handler: a persist hook is required");
  config_ = &config;
  settings_ = &settings;
  persist_ = persist;
  persist_ctx_ = persist_ctx;
  generation_ = 0;
  counters_ = {};
  maintenance_ = false;
  return Status::Ok();
}

void ServiceHandler::FillRejection(std::uint32_t sequence, Reason reason, const char* message,
                                   ServiceResponse& resp) const {
  resp.sequence = sequence;
  resp.reason = reason;
  resp.field = 0;
  resp.state = state_;
  resp.value_count = 0;
  resp.has_diagnostics = false;
  CopyName(message, resp.message, sizeof(resp.message));
}

void ServiceHandler::Handle(const ServiceRequest& req, ServiceResponse& resp) {
  FillRejection(req.sequence, Reason::kOk, "", resp);
  switch (req.kind) {
    case RequestKind::kGetConfig:
      ++counters_.get_config;
      for (const ConfigFieldInfo& f : kFields) resp.values[resp.value_count++] = ReadField(f, *config_, *settings_);
      return;
    case RequestKind::kGetDiagnostics:
      ++counters_.get_diagnostics;
      Diagnose(resp);
      return;
    case RequestKind::kSetConfig:
      SetConfig(req, resp);
      if (resp.reason == Reason::kOk) {
        ++counters_.writes_accepted;
      } else {
        ++counters_.writes_rejected;
      }
      return;
    case RequestKind::kSetMaintenance:
      SetMaintenance(req, resp);
      return;
  }
  Reject(Reason::kMalformed, 0, InvalidArgument("unknown request kind"), resp);
}

void ServiceHandler::SetConfig(const ServiceRequest& req, ServiceResponse& resp) {
  if (state_ != can::ModuleState::kMaintenance) {
    Reject(Reason::kNotInMaintenance, 0,
           FailedPrecondition("configuration writes need the maintenance state (state %u)", unsigned(state_)), resp);
    return;
  }
  if (req.value_count == 0 || req.value_count > kMaxSetValues) {
    Reject(Reason::kMalformed, 0, InvalidArgument("a write needs 1..%zu values, got %zu", kMaxSetValues, req.value_count), resp);
    return;
  }
  scratch_ = *config_;
  scratch_settings_ = *settings_;
  for (std::size_t i = 0; i < req.value_count; ++i) {
    const FieldValue& v = req.values[i];
    const ConfigFieldInfo* f = FindConfigField(v.field);
    if (f == nullptr) {
      Reject(Reason::kUnknownField, v.field, InvalidArgument("no configuration field %u", unsigned{v.field}), resp);
      return;
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (req.values[j].field == v.field) {
        Reject(Reason::kMalformed, v.field, InvalidArgument("%s written twice in one request", f->path), resp);
        return;
      }
    }
    Reason reason = Reason::kOk;
    const Status s = WriteField(*f, v, scratch_, scratch_settings_, reason);
    if (!s.ok()) {
      Reject(reason, v.field, s, resp);
      return;
    }
  }
  Status valid = ValidatePipelineConfig(scratch_);
  if (valid.ok()) valid = ValidateRunSettings(scratch_settings_);
  if (!valid.ok()) {
    // Name the written field the validator complained about, if its message says which.
    std::uint32_t field = req.value_count == 1 ? req.values[0].field : 0;
    for (std::size_t i = 0; i < req.value_count && field == 0; ++i) {
      const ConfigFieldInfo* f = FindConfigField(req.values[i].field);
      if (std::strstr(valid.message(), f->path) != nullptr) field = f->id;
    }
    Reject(Reason::kOutOfRange, field, valid, resp);
    return;
  }
  if (check_ != nullptr) {
    const Status fits = check_(scratch_, check_ctx_);
    if (!fits.ok()) {
      std::uint32_t field = req.value_count == 1 ? req.values[0].field : 0;
      for (std::size_t i = 0; i < req.value_count && field == 0; ++i) {
        const ConfigFieldInfo* f = FindConfigField(req.values[i].field);
        if (std::strstr(fits.message(), f->path) != nullptr) field = f->id;
      }
      Reject(Reason::kOutOfRange, field, fits, resp);
      return;
    }
  }
  const Status saved = persist_(scratch_, scratch_settings_, persist_ctx_);
  if (!saved.ok()) {
    Reject(Reason::kPersistFailed, 0, saved, resp);
    return;
  }
  *config_ = scratch_;
  *settings_ = scratch_settings_;
  ++generation_;
  for (std::size_t i = 0; i < req.value_count; ++i) {
    resp.values[resp.value_count++] = ReadField(*FindConfigField(req.values[i].field), *config_, *settings_);
  }
  if (write_note_ != nullptr) CopyName(write_note_, resp.message, sizeof(resp.message));
}

void ServiceHandler::SetMaintenance(const ServiceRequest& req, ServiceResponse& resp) {
  if (!req.maintenance) {
    // Leaving: back to IDLE; the owner rebuilds what the writes changed. Not in maintenance:
    // nothing to leave, OK (idempotent).
    if (maintenance_ || state_ == can::ModuleState::kMaintenance) {
      maintenance_ = false;
      state_ = can::ModuleState::kIdle;
    }
    resp.state = state_;
    return;
  }
  if (state_ != can::ModuleState::kIdle && state_ != can::ModuleState::kMaintenance) {
    ++counters_.maintenance_refused;
    const char* why = state_ == can::ModuleState::kSupervising ? "a grasp is supervised" : "the module is not idle";
    Reject(Reason::kNotIdle, 0,
           FailedPrecondition("maintenance is entered only from IDLE: %s (state %u)", why, unsigned(state_)), resp);
    return;
  }
  if (!maintenance_) ++counters_.maintenance_entered;
  maintenance_ = true;
  state_ = can::ModuleState::kMaintenance;
  resp.state = state_;
}

void ServiceHandler::Diagnose(ServiceResponse& resp) const {
  resp.has_diagnostics = true;
  DiagnosticsData& d = resp.diagnostics;
  d.stage_count = kStageCount;
  for (std::size_t i = 0; i < kStageCount; ++i) {
    CopyName(StageName(static_cast<Stage>(i)), d.stages[i].name, sizeof(d.stages[i].name));
    d.stages[i].ns = diagnostics_ != nullptr ? diagnostics_->stage_ns[i] : 0;
  }
  d.signature_count = 0;
  d.counter_count = 0;
  if (diagnostics_ == nullptr) return;
  const std::span<const float> sig = diagnostics_->signature;
  d.signature_count = sig.size() < kMaxSignature ? sig.size() : kMaxSignature;
  for (std::size_t i = 0; i < d.signature_count; ++i) d.signature[i] = sig[i];
  const std::span<const DiagnosticCounter> cnt = diagnostics_->counters;
  d.counter_count = cnt.size() < kMaxCounters ? cnt.size() : kMaxCounters;
  for (std::size_t i = 0; i < d.counter_count; ++i) {
    CopyName(cnt[i].name, d.counters[i].name, sizeof(d.counters[i].name));
    d.counters[i].value = cnt[i].value;
  }
  if (sig.size() > d.signature_count || cnt.size() > d.counter_count) {
    // Reported, never silent: the reply is still OK, the message says what did not fit.
    std::snprintf(resp.message, sizeof(resp.message), "diagnostics truncated: %zu of %zu bins, %zu of %zu counters",
                  d.signature_count, sig.size(), d.counter_count, cnt.size());
  }
}

}  // namespace gw::service
