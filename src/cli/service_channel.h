#pragma once
/// \file
/// ServiceChannel: the service endpoint (protocol/service_endpoint.h: ISO-TP on the request /
/// response ids, nanopb messages, ServiceHandler) behind the run loop's ServicePort seam. The
/// loop feeds it the request frames, ticks it, reports the module state to its handler, and
/// sends its response frames through the TX queue.
/// In `graspwatch run` the module never enters maintenance, so configuration writes are refused
/// (kNotInMaintenance) and the persist hook is never reached; reads (GetConfig,
/// GetDiagnostics) are served. Memory: the endpoint's buffers in one start-up allocation
/// (~14 KB); allocation-free per frame.

#include <cstddef>
#include <memory>

#include "cli/run_loop.h"
#include "protocol/service_endpoint.h"
#include "protocol/service_handler.h"

namespace gw::cli {

class ServiceChannel final : public ServicePort {
 public:
  /// `live_config` (the running pipeline's configuration) must outlive the channel. Errors:
  /// the handler's and the endpoint's Init (ids, timeouts, arena).
  static Result<std::unique_ptr<ServiceChannel>> Create(PipelineConfig& live_config,
                                                        const service::ServiceEndpointConfig& cfg = {});

  [[nodiscard]] Status OnFrame(const can::CanFrame& f, std::int64_t now_us) override {
    return endpoint_.OnFrame(f, now_us);
  }
  void Tick(std::int64_t now_us) override { endpoint_.Tick(now_us); }
  bool PopTx(can::CanFrame& out, std::int64_t now_us) override { return endpoint_.PopTx(out, now_us); }
  void SetState(can::ModuleState s) override { handler_.set_state(s); }

  [[nodiscard]] const service::ServiceEndpoint& endpoint() const { return endpoint_; }
  [[nodiscard]] const service::ServiceHandler& handler() const { return handler_; }

 private:
  service::ServiceHandler handler_;
  service::ServiceEndpoint endpoint_;
  std::unique_ptr<std::byte[]> memory_;
};

}  // namespace gw::cli
