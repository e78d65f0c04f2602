#pragma once
/// \file
/// The service channel's messages (protocol/service.proto) as plain C++ structs, and their
/// protobuf encoding (nanopb, generated at build time from service.proto + service.options).
/// The nanopb types stay inside service_codec.cpp; callers see only these structs.
///
/// Every bound of the .options file is a constant here (kMaxSetValues, kMaxConfigValues, ...),
/// so the largest encoded Response (nanopb's gw_service_Response_size) fits one ISO-TP message;
/// service_codec.cpp checks both at compile time.
///
/// Errors: decoders return kDataLoss with nanopb's reason for undecodable bytes (truncated,
/// wrong wire type, a repeated field beyond its bound, a missing required field) and
/// kInvalidArgument for a request without a kind; encoders return kInvalidArgument when a
/// struct breaks a bound (count too large) and kResourceExhausted when `out` is too small.
/// On error the output struct is unspecified but safe to reuse.
/// Complexity O(encoded size); memory: the caller's structs and buffers only (nanopb's stack
/// use is a few hundred bytes, plus the nanopb struct: ~3.5 KB for a response). The structs are
/// large (ServiceResponse ~ 5 KB): keep them in static or arena storage.

#include <cstddef>
#include <cstdint>
#include <span>

#include "app/pipeline.h"
#include "core/status.h"
#include "grasp/signature.h"
#include "protocol/status_frame.h"

namespace gw::service {

inline constexpr std::size_t kMaxSetValues = 16;      ///< SetConfig.values
inline constexpr std::size_t kMaxConfigValues = 104;  ///< Response.config
inline constexpr std::size_t kMaxMessage = 120;       ///< Response.message, with the NUL
inline constexpr std::size_t kMaxStages = 12;         ///< Diagnostics.stages (>= kStageCount)
inline constexpr std::size_t kMaxStageName = 16;      ///< StageTiming.name, with the NUL
inline constexpr std::size_t kMaxSignature = kMaxBins;  ///< Diagnostics.signature
inline constexpr std::size_t kMaxCounters = 24;       ///< Diagnostics.counters
inline constexpr std::size_t kMaxCounterName = 24;    ///< Counter.name, with the NUL
static_assert(kMaxStages >= kStageCount);

/// Why a request was not (fully) served; the values of service.proto's Reason.
enum class Reason : std::uint8_t {
  kOk = 0,
  kNotInMaintenance = 1,
  kOutOfRange = 2,
  kUnknownField = 3,
  kMalformed = 4,
  kPersistFailed = 5,
  kBusy = 6,
  kNotIdle = 7,  ///< SetMaintenance(enable) outside IDLE (e.g. while a grasp is supervised)
};
/// "OK", "NOT_IN_MAINTENANCE", ... Never null.
const char* ReasonName(Reason r);

enum class ValueKind : std::uint8_t { kNone, kReal, kInteger, kFlag };

/// One configuration field (a ConfigField number of service.proto) and its value.
struct FieldValue {
  std::uint32_t field = 0;
  ValueKind kind = ValueKind::kNone;
  float real = 0.0f;
  std::int64_t integer = 0;
  bool flag = false;
};

enum class RequestKind : std::uint8_t { kGetConfig, kSetConfig, kGetDiagnostics, kSetMaintenance };

struct ServiceRequest {
  std::uint32_t sequence = 0;
  RequestKind kind = RequestKind::kGetConfig;
  std::size_t value_count = 0;  ///< kSetConfig: values[0 .. value_count)
  bool maintenance = false;     ///< kSetMaintenance: enter (true) or leave (false)
  FieldValue values[kMaxSetValues];
};

struct StageTiming {
  char name[kMaxStageName] = {};
  std::uint64_t ns = 0;
};

struct NamedCounter {
  char name[kMaxCounterName] = {};
  std::uint64_t value = 0;
};

struct DiagnosticsData {
  std::size_t stage_count = 0;
  StageTiming stages[kMaxStages];
  std::size_t signature_count = 0;
  float signature[kMaxSignature] = {};
  std::size_t counter_count = 0;
  NamedCounter counters[kMaxCounters];
};

struct ServiceResponse {
  std::uint32_t sequence = 0;
  Reason reason = Reason::kOk;
  char message[kMaxMessage] = {};  ///< NUL-terminated; empty for kOk
  std::uint32_t field = 0;         ///< the offending field; 0 = none
  can::ModuleState state = can::ModuleState::kStarting;
  std::size_t value_count = 0;
  FieldValue values[kMaxConfigValues];
  bool has_diagnostics = false;
  DiagnosticsData diagnostics;
};

/// Decodes a request (the bytes of one ISO-TP message).
[[nodiscard]] Status DecodeRequest(std::span<const std::uint8_t> bytes, ServiceRequest& out);
/// Encodes a request into `out`; returns the number of bytes written.
[[nodiscard]] Result<std::size_t> EncodeRequest(const ServiceRequest& req, std::span<std::uint8_t> out);
/// Decodes a response. Also kDataLoss for a reason or state value outside the enums.
[[nodiscard]] Status DecodeResponse(std::span<const std::uint8_t> bytes, ServiceResponse& out);
/// Encodes a response into `out` (kMaxResponseBytes always suffice); returns the byte count.
[[nodiscard]] Result<std::size_t> EncodeResponse(const ServiceResponse& resp, std::span<std::uint8_t> out);

/// Buffer sizes that always suffice: one ISO-TP message (service_codec.cpp asserts that
/// nanopb's computed worst cases are within them).
inline constexpr std::size_t kMaxRequestBytes = 4095;
inline constexpr std::size_t kMaxResponseBytes = 4095;

/// Copies a C string into a fixed char array, truncating; always NUL-terminates.
void CopyName(const char* src, char* dst, std::size_t dst_size);

}  // namespace gw::service
