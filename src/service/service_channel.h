#pragma once
/// \file
/// ServiceChannel: the service endpoint (service/service_endpoint.h: ISO-TP on the request /
/// response ids, nanopb messages, ServiceHandler) behind the run loop's ServicePort seam. The
/// loop feeds it the request frames, ticks it, reports the module state to its handler, shows
/// it the diagnostics (Observe), and sends its response frames through the TX queue.
///
/// Maintenance: a tester's SetMaintenance(enable) in IDLE puts the handler (and so the loop:
/// maintenance()) in maintenance; SetConfig is then accepted: range-checked by the handler,
/// then by this channel's check (the camera size is the sensor's and stays; the capacities must
/// fit the pipeline memory reserved at start-up: a sizing pass of the candidate on a probe
/// pipeline, else OUT_OF_RANGE "... restart to grow"), persisted through the options' hook,
/// and only then made live. The running pipeline takes it when the loop leaves maintenance.
/// Without a persist hook, accepted writes are applied in memory only and every such response
/// says so in its message ("applied, not persisted: ...").
/// Run settings (protocol/run_settings.h, e.g. sensor.stall_ms) are read and written the same
/// way; the channel holds the live copy (from the options at Create) and the loop takes it with
/// the configuration (written_settings()).
/// Diagnostics: GetDiagnostics reports the 9 stage timings of the latest processed frame, the
/// current signature histogram and 24 counters: the loop's, then the sensor's (stalls and the
/// frame watchdog's steps: stream stops, resets, stream starts, their failures, recoveries, the
/// latest back-off in ms; zeros when no watchdog is attached). Names in service_channel.cpp.
/// Memory: the endpoint's buffers inside the object (kMemoryBytes, ~14 KB) plus the probe
/// pipeline object (its sizing passes carve nothing): the caller places the channel (it does
/// not move after Init); allocation-free, per frame and at Init (a write's sizing pass too).

#include <cstddef>

#include "core/arena.h"
#include "kinematics/hand_model.h"
#include "runtime/run_loop.h"
#include "service/service_codec.h"
#include "service/service_endpoint.h"
#include "service/service_handler.h"

namespace gw {

struct ServiceChannelOptions {
  service::ServiceEndpointConfig endpoint;
  /// Saves accepted writes (e.g. PersistToConfigStore); null: in memory only (said in the reply).
  service::PersistFn persist = nullptr;
  void* persist_ctx = nullptr;
  /// With arena_bytes: capacity writes are checked against the pipeline memory. Null: no check.
  const HandModel* model = nullptr;
  std::size_t arena_bytes = 0;  ///< the running pipeline's memory (Pipeline::arena_region().size())
  RunSettings settings;         ///< the run settings in force at start-up
};

class ServiceChannel final : public ServicePort {
 public:
  /// The note of accepted writes without a persist hook.
  static constexpr const char* kNotPersisted = "applied, not persisted: graspwatch run has no --config file";

  /// The endpoint's buffers (ISO-TP reassembly, response encoding, one request and one
  /// response), with the arena's alignment slack.
  static constexpr std::size_t kMemoryBytes = can::isotp::kMaxPayload + service::kMaxResponseBytes +
                                              sizeof(service::ServiceRequest) + sizeof(service::ServiceResponse) +
                                              4 * alignof(std::max_align_t) + Arena::kSlack;

  ServiceChannel() = default;
  ServiceChannel(const ServiceChannel&) = delete;  // the handler holds `this` (Check)
  ServiceChannel& operator=(const ServiceChannel&) = delete;

  /// `live_config` (the running pipeline's configuration) must outlive the channel, as the
  /// options' model and persist context. Once only. Errors: the handler's and the endpoint's
  /// Init (ids, timeouts; kResourceExhausted should the endpoint outgrow kMemoryBytes).
  [[nodiscard]] Status Init(PipelineConfig& live_config, const ServiceChannelOptions& options = {});

  [[nodiscard]] Status OnFrame(const can::CanFrame& f, std::int64_t now_us) override {
    return endpoint_.OnFrame(f, now_us);
  }
  void Tick(std::int64_t now_us) override { endpoint_.Tick(now_us); }
  bool PopTx(can::CanFrame& out, std::int64_t now_us) override { return endpoint_.PopTx(out, now_us); }
  void SetState(can::ModuleState s) override { handler_.set_state(s); }
  [[nodiscard]] bool maintenance() const override { return handler_.maintenance(); }
  [[nodiscard]] std::uint32_t config_generation() const override { return handler_.config_generation(); }
  [[nodiscard]] const PipelineConfig* written_config() const override { return &handler_.config(); }
  [[nodiscard]] const RunSettings* written_settings() const override { return &handler_.settings(); }
  void Observe(const LoopDiagnostics& d) override;

  [[nodiscard]] const service::ServiceEndpoint& endpoint() const { return endpoint_; }
  [[nodiscard]] const service::ServiceHandler& handler() const { return handler_; }
  [[nodiscard]] const service::Diagnostics& diagnostics() const { return diagnostics_; }

 private:
  static Status Check(const PipelineConfig& candidate, void* ctx);

  static constexpr std::size_t kCounters = 24;  // service::kMaxCounters: all of them fit

  RunSettings settings_;  // live; the handler writes it
  service::ServiceHandler handler_;
  service::ServiceEndpoint endpoint_;
  alignas(std::max_align_t) std::byte memory_[kMemoryBytes];
  service::Diagnostics diagnostics_;
  service::DiagnosticCounter counters_[kCounters] = {};
  const HandModel* model_ = nullptr;
  std::size_t arena_bytes_ = 0;
  std::uint16_t width_ = 0, height_ = 0;
  Pipeline probe_;  // sizing passes only (Check)
};

}  // namespace gw
