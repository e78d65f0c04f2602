#include "service/service_codec.h"

#include <pb_decode.h>
#include <pb_encode.h>

#include <cstring>

#include "service.pb.h"  // generated at build time from protocol/service.proto

namespace gw::service {
namespace {

// The .options bounds and the constants of the header must agree, and the worst case must fit
// one ISO-TP message.
static_assert(sizeof(gw_service_SetConfig::values) / sizeof(gw_service_FieldValue) == kMaxSetValues);
static_assert(sizeof(gw_service_Response::config) / sizeof(gw_service_FieldValue) == kMaxConfigValues);
static_assert(sizeof(gw_service_Response::message) == kMaxMessage);
static_assert(sizeof(gw_service_Diagnostics::stages) / sizeof(gw_service_StageTiming) == kMaxStages);
static_assert(sizeof(gw_service_StageTiming::name) == kMaxStageName);
static_assert(sizeof(gw_service_Diagnostics::signature) / sizeof(float) == kMaxSignature);
static_assert(sizeof(gw_service_Diagnostics::counters) / sizeof(gw_service_Counter) == kMaxCounters);
static_assert(sizeof(gw_service_Counter::name) == kMaxCounterName);
static_assert(gw_service_Response_size <= kMaxResponseBytes);
static_assert(gw_service_Request_size <= kMaxRequestBytes);
static_assert(static_cast<int>(gw_service_Reason_BUSY) == static_cast<int>(Reason::kBusy));
static_assert(static_cast<int>(gw_service_Reason_NOT_IDLE) == static_cast<int>(Reason::kNotIdle));
static_assert(static_cast<int>(_gw_service_Reason_MAX) == static_cast<int>(Reason::kNotIdle));
static_assert(static_cast<int>(gw_service_ModuleState_FAULT) == static_cast<int>(can::ModuleState::kFault));

void ToValue(const gw_service_FieldValue& in, FieldValue& out) {
  out.field = in.field;
  out.kind = ValueKind::kNone;
  switch (in.which_value) {
    case gw_service_FieldValue_real_tag: out.kind = ValueKind::kReal; out.real = in.value.real; break;
    case gw_service_FieldValue_integer_tag: out.kind = ValueKind::kInteger; out.integer = in.value.integer; break;
    case gw_service_FieldValue_flag_tag: out.kind = ValueKind::kFlag; out.flag = in.value.flag; break;
    default: break;  // no value: the handler rejects it as malformed
  }
}

void FromValue(const FieldValue& in, gw_service_FieldValue& out) {
  out = gw_service_FieldValue_init_zero;
  out.field = in.field;
  switch (in.kind) {
    case ValueKind::kReal: out.which_value = gw_service_FieldValue_real_tag; out.value.real = in.real; break;
    case ValueKind::kInteger: out.which_value = gw_service_FieldValue_integer_tag; out.value.integer = in.integer; break;
    case ValueKind::kFlag: out.which_value = gw_service_FieldValue_flag_tag; out.value.flag = in.flag; break;
    case ValueKind::kNone: break;
  }
}

Status Decode(std::span<const std::uint8_t> bytes, const pb_msgdesc_t* fields, void* msg, const char* what) {
  pb_istream_t in = pb_istream_from_buffer(bytes.data(), bytes.size());
  if (!pb_decode(&in, fields, msg)) {
    return DataLoss("service: undecodable %s (%zu bytes): %s", what, bytes.size(), PB_GET_ERROR(&in));
  }
  return Status::Ok();
}

Result<std::size_t> Encode(std::span<std::uint8_t> out, const pb_msgdesc_t* fields, const void* msg, const char* what) {
  pb_ostream_t os = pb_ostream_from_buffer(out.data(), out.size());
  if (!pb_encode(&os, fields, msg)) {
    return ResourceExhausted("service: cannot encode the %s into %zu bytes: %s", what, out.size(), PB_GET_ERROR(&os));
  }
  return static_cast<std::size_t>(os.bytes_written);
}

// Bounded copy of a fixed char array that may lack its NUL (decoded input is untrusted).
void CopyFixed(const char* src, std::size_t src_size, char* dst, std::size_t dst_size) {
  std::size_t n = 0;
  while (n < src_size && n + 1 < dst_size && src[n] != '\0') ++n;
  std::memcpy(dst, src, n);
  dst[n] = '\0';
}

}  // namespace

const char* ReasonName(Reason r) {
  switch (r) {
    case Reason::kOk: return "OK";
    case Reason::kNotInMaintenance: return "NOT_IN_MAINTENANCE";
    case Reason::kOutOfRange: return "OUT_OF_RANGE";
    case Reason::kUnknownField: return "UNKNOWN_FIELD";
    case Reason::kMalformed: return "MALFORMED";
    case Reason::kPersistFailed: return "PERSIST_FAILED";
    case Reason::kBusy: return "BUSY";
    case Reason::kNotIdle: return "NOT_IDLE";
  }
  return "UNKNOWN";
}

void CopyName(const char* src, char* dst, std::size_t dst_size) {
  if (dst_size == 0) return;
  if (src == nullptr) src = "";
  std::size_t n = 0;
  while (n + 1 < dst_size && src[n] != '\0') ++n;
  std::memcpy(dst, src, n);
  dst[n] = '\0';
}

Status DecodeRequest(std::span<const std::uint8_t> bytes, ServiceRequest& out) {
  gw_service_Request msg = gw_service_Request_init_zero;
  GW_RETURN_IF_ERROR(Decode(bytes, gw_service_Request_fields, &msg, "request"));
  out.sequence = msg.sequence;
  out.value_count = 0;
  switch (msg.which_kind) {
    case gw_service_Request_get_config_tag: out.kind = RequestKind::kGetConfig; break;
    case gw_service_Request_get_diagnostics_tag: out.kind = RequestKind::kGetDiagnostics; break;
    case gw_service_Request_set_maintenance_tag:
      out.kind = RequestKind::kSetMaintenance;
      out.maintenance = msg.kind.set_maintenance.enable;
      break;
    case gw_service_Request_set_config_tag: {
      out.kind = RequestKind::kSetConfig;
      const gw_service_SetConfig& set = msg.kind.set_config;
      for (pb_size_t i = 0; i < set.values_count; ++i) ToValue(set.values[i], out.values[i]);
      out.value_count = set.values_count;
      break;
    }
    default:
      return InvalidArgument("service: request %u names no operation", unsigned{msg.sequence});
  }
  return Status::Ok();
}

Result<std::size_t> EncodeRequest(const ServiceRequest& req, std::span<std::uint8_t> out) {
  gw_service_Request msg = gw_service_Request_init_zero;
  msg.has_sequence = true;
  msg.sequence = req.sequence;
  switch (req.kind) {
    case RequestKind::kGetConfig: msg.which_kind = gw_service_Request_get_config_tag; break;
    case RequestKind::kGetDiagnostics: msg.which_kind = gw_service_Request_get_diagnostics_tag; break;
    case RequestKind::kSetMaintenance:
      msg.which_kind = gw_service_Request_set_maintenance_tag;
      msg.kind.set_maintenance.enable = req.maintenance;
      break;
    case RequestKind::kSetConfig: {
      if (req.value_count > kMaxSetValues) {
        return InvalidArgument("service: %zu values in one set request, at most %zu", req.value_count, kMaxSetValues);
      }
      msg.which_kind = gw_service_Request_set_config_tag;
      msg.kind.set_config.values_count = static_cast<pb_size_t>(req.value_count);
      for (std::size_t i = 0; i < req.value_count; ++i) FromValue(req.values[i], msg.kind.set_config.values[i]);
      break;
    }
  }
  return Encode(out, gw_service_Request_fields, &msg, "request");
}

Status DecodeResponse(std::span<const std::uint8_t> bytes, ServiceResponse& out) {
  // The decoder writes enum fields as plain integers; a C++ read of an out-of-range enum is
  // undefined, so the raw bytes are range-checked through an integer view.
  static_assert(sizeof(gw_service_Reason) == sizeof(int) && sizeof(gw_service_ModuleState) == sizeof(int));
  gw_service_Response msg = gw_service_Response_init_zero;
  GW_RETURN_IF_ERROR(Decode(bytes, gw_service_Response_fields, &msg, "response"));
  int reason = 0;
  int state = 0;
  std::memcpy(&reason, &msg.reason, sizeof(int));
  std::memcpy(&state, &msg.state, sizeof(int));
  if (reason < 0 || reason > static_cast<int>(Reason::kNotIdle)) return DataLoss("service: response reason %d unknown", reason);
  if (state < 0 || state > static_cast<int>(can::ModuleState::kFault)) return DataLoss("service: response state %d unknown", state);
  out.sequence = msg.sequence;
  out.reason = static_cast<Reason>(reason);
  out.state = static_cast<can::ModuleState>(state);
  CopyFixed(msg.message, sizeof(msg.message), out.message, sizeof(out.message));
  out.field = msg.field;
  out.value_count = msg.config_count;
  for (pb_size_t i = 0; i < msg.config_count; ++i) ToValue(msg.config[i], out.values[i]);
  out.has_diagnostics = msg.has_diagnostics;
  DiagnosticsData& d = out.diagnostics;
  d = DiagnosticsData{};
  if (msg.has_diagnostics) {
    const gw_service_Diagnostics& in = msg.diagnostics;
    d.stage_count = in.stages_count;
    for (pb_size_t i = 0; i < in.stages_count; ++i) {
      CopyFixed(in.stages[i].name, sizeof(in.stages[i].name), d.stages[i].name, sizeof(d.stages[i].name));
      d.stages[i].ns = in.stages[i].ns;
    }
    d.signature_count = in.signature_count;
    std::memcpy(d.signature, in.signature, sizeof(float) * in.signature_count);
    d.counter_count = in.counters_count;
    for (pb_size_t i = 0; i < in.counters_count; ++i) {
      CopyFixed(in.counters[i].name, sizeof(in.counters[i].name), d.counters[i].name, sizeof(d.counters[i].name));
      d.counters[i].value = in.counters[i].value;
    }
  }
  return Status::Ok();
}

Result<std::size_t> EncodeResponse(const ServiceResponse& resp, std::span<std::uint8_t> out) {
  if (resp.value_count > kMaxConfigValues) {
    return InvalidArgument("service: %zu config values in a response, at most %zu", resp.value_count, kMaxConfigValues);
  }
  const DiagnosticsData& d = resp.diagnostics;
  if (resp.has_diagnostics &&
      (d.stage_count > kMaxStages || d.signature_count > kMaxSignature || d.counter_count > kMaxCounters)) {
    return InvalidArgument("service: diagnostics over their bounds (%zu stages, %zu bins, %zu counters)", d.stage_count,
                           d.signature_count, d.counter_count);
  }
  gw_service_Response msg = gw_service_Response_init_zero;
  msg.has_sequence = true;
  msg.sequence = resp.sequence;
  msg.reason = static_cast<gw_service_Reason>(resp.reason);
  msg.state = static_cast<gw_service_ModuleState>(resp.state);
  if (resp.message[0] != '\0') {
    msg.has_message = true;
    CopyFixed(resp.message, sizeof(resp.message), msg.message, sizeof(msg.message));
  }
  if (resp.field != 0) {
    msg.has_field = true;
    msg.field = resp.field;
  }
  msg.config_count = static_cast<pb_size_t>(resp.value_count);
  for (std::size_t i = 0; i < resp.value_count; ++i) FromValue(resp.values[i], msg.config[i]);
  if (resp.has_diagnostics) {
    msg.has_diagnostics = true;
    gw_service_Diagnostics& o = msg.diagnostics;
    o.stages_count = static_cast<pb_size_t>(d.stage_count);
    for (std::size_t i = 0; i < d.stage_count; ++i) {
      CopyFixed(d.stages[i].name, sizeof(d.stages[i].name), o.stages[i].name, sizeof(o.stages[i].name));
      o.stages[i].ns = d.stages[i].ns;
    }
    o.signature_count = static_cast<pb_size_t>(d.signature_count);
    std::memcpy(o.signature, d.signature, sizeof(float) * d.signature_count);
    o.counters_count = static_cast<pb_size_t>(d.counter_count);
    for (std::size_t i = 0; i < d.counter_count; ++i) {
      CopyFixed(d.counters[i].name, sizeof(d.counters[i].name), o.counters[i].name, sizeof(o.counters[i].name));
      o.counters[i].value = d.counters[i].value;
    }
  }
  return Encode(out, gw_service_Response_fields, &msg, "response");
}

}  // namespace gw::service
