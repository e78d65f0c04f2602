#include "service/service_handler.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

namespace gw::service {
namespace {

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
    case FieldKind::kEnum: hi = f.name_count - 1; break;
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
    case FieldKind::kEnum: {
      const auto b = static_cast<std::uint8_t>(v.integer);
      std::memcpy(p, &b, 1);
      break;
    }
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
      for (const ConfigFieldInfo& f : ConfigFields()) resp.values[resp.value_count++] = ReadField(f, *config_, *settings_);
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
