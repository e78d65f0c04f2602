#pragma once
/// \file
/// ServiceHandler: serves decoded service requests (service/service_codec.h) against the live
/// PipelineConfig and RunSettings (protocol/run_settings.h) of the composition root.
///
///   GetConfig       every field of the table below, any module state
///   SetConfig       one or more fields, all or nothing, only in ModuleState::kMaintenance:
///                   each value is type- and range-checked, the whole candidate configuration
///                   is checked by ValidatePipelineConfig and ValidateRunSettings, then
///                   persisted through the PersistFn; only when that succeeds are the live
///                   configuration and settings replaced
///   GetDiagnostics  stage timings, signature histogram and counters from the caller's
///                   Diagnostics (any state)
///   SetMaintenance  enable: accepted in kIdle (or already kMaintenance), else kNotIdle (never
///                   while a grasp is supervised); the handler's state becomes kMaintenance
///                   and maintenance() true. disable: back to kIdle, maintenance() false (OK and
///                   no change when not in maintenance). The owner reads maintenance() (the
///                   RunLoop holds the module in maintenance while it is true) and reports its
///                   state back through set_state.
///
/// Rejections (ServiceResponse::reason, the message says why and names the field):
/// kNotInMaintenance (a write outside maintenance, e.g. while a grasp is supervised),
/// kUnknownField (a number not in the table), kMalformed (no value, the wrong value type, a
/// field twice, an empty write), kOutOfRange (outside the C++ type, ValidatePipelineConfig,
/// ValidateRunSettings or the owner's CheckFn, e.g. capacities beyond the start-up arena),
/// kPersistFailed (the PersistFn failed), kNotIdle (maintenance requested outside kIdle). A
/// rejected write changes nothing.
///
/// The fields are service/config_fields.h's table.
/// Complexity: O(fields) per request (a set is O(values × fields) plus one validation and one
/// copy of PipelineConfig). Memory: one PipelineConfig + RunSettings scratch copy inside the
/// handler; no heap.

#include <cstddef>
#include <cstdint>
#include <span>

#include "app/pipeline.h"
#include "app/pipeline_config.h"
#include "core/status.h"
#include "protocol/run_settings.h"
#include "service/config_fields.h"
#include "service/service_codec.h"
#include "protocol/status_frame.h"

namespace gw::service {

/// Saves a configuration durably (drivers/config/config_store.h provides the real one).
/// Called with the candidate (pipeline and run settings) before it becomes live; an error
/// rejects the write.
using PersistFn = Status (*)(const PipelineConfig& config, const RunSettings& settings, void* ctx);
/// The owner's extra check of a candidate that passed ValidatePipelineConfig (e.g. that its
/// capacities fit the memory reserved at start-up); an error rejects the write as kOutOfRange
/// with the error's message.
using CheckFn = Status (*)(const PipelineConfig& candidate, void* ctx);

struct DiagnosticCounter {
  const char* name;  ///< truncated to kMaxCounterName - 1 characters on the wire
  std::uint64_t value;
};

/// What GetDiagnostics reports; owned and refreshed by the caller (e.g. once per frame).
struct Diagnostics {
  std::uint64_t stage_ns[kStageCount] = {};   ///< FrameOutput::stage_ns of the latest frame
  std::span<const float> signature;           ///< the current signature histogram
  std::span<const DiagnosticCounter> counters;
};

struct HandlerCounters {
  std::uint32_t get_config = 0;
  std::uint32_t get_diagnostics = 0;
  std::uint32_t writes_accepted = 0;
  std::uint32_t writes_rejected = 0;
  std::uint32_t maintenance_entered = 0;
  std::uint32_t maintenance_refused = 0;
};

class ServiceHandler {
 public:
  /// `config` and `settings` are the live configuration and run settings (both outlive the
  /// handler). `persist` must not be null; `persist_ctx` is passed through. Errors:
  /// kInvalidArgument for a null persist hook.
  [[nodiscard]] Status Init(PipelineConfig& config, RunSettings& settings, PersistFn persist, void* persist_ctx);

  /// The module state as the owner reports it (kMaintenance while maintenance() holds).
  void set_state(can::ModuleState state) { state_ = state; }
  [[nodiscard]] can::ModuleState state() const { return state_; }
  /// True from an accepted SetMaintenance(enable) to an accepted SetMaintenance(disable).
  [[nodiscard]] bool maintenance() const { return maintenance_; }
  /// Optional extra check of write candidates (null: none). `ctx` is passed through.
  void set_check(CheckFn check, void* ctx) { check_ = check, check_ctx_ = ctx; }
  /// A note put in the message of every accepted write (e.g. "applied, not persisted"); null
  /// or empty: none. Not owned (a string literal).
  void set_write_note(const char* note) { write_note_ = note; }
  /// Where GetDiagnostics reads from (null: an empty diagnostics block). Not owned.
  void set_diagnostics(const Diagnostics* diagnostics) { diagnostics_ = diagnostics; }

  /// Serves one request; `resp` is always filled completely (sequence echoed, current state).
  /// Precondition: Init succeeded.
  void Handle(const ServiceRequest& req, ServiceResponse& resp);

  /// A response carrying only a rejection (used by the endpoint for BUSY and MALFORMED).
  void FillRejection(std::uint32_t sequence, Reason reason, const char* message, ServiceResponse& resp) const;

  [[nodiscard]] const PipelineConfig& config() const { return *config_; }
  [[nodiscard]] const RunSettings& settings() const { return *settings_; }
  /// Incremented by every accepted write: the composition root rebuilds what depends on it.
  [[nodiscard]] std::uint32_t config_generation() const { return generation_; }
  [[nodiscard]] const HandlerCounters& counters() const { return counters_; }

 private:
  void SetConfig(const ServiceRequest& req, ServiceResponse& resp);
  void SetMaintenance(const ServiceRequest& req, ServiceResponse& resp);
  void Diagnose(ServiceResponse& resp) const;

  PipelineConfig* config_ = nullptr;
  RunSettings* settings_ = nullptr;
  PipelineConfig scratch_;
  RunSettings scratch_settings_;
  PersistFn persist_ = nullptr;
  void* persist_ctx_ = nullptr;
  const Diagnostics* diagnostics_ = nullptr;
  CheckFn check_ = nullptr;
  void* check_ctx_ = nullptr;
  const char* write_note_ = nullptr;
  bool maintenance_ = false;
  can::ModuleState state_ = can::ModuleState::kStarting;
  std::uint32_t generation_ = 0;
  HandlerCounters counters_;
};

}  // namespace gw::service
