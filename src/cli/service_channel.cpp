#include "cli/service_channel.h"

namespace gw::cli {
namespace {

// Writes need maintenance, which `graspwatch run` never enters: this hook is a guard.
Status RefusePersist(const PipelineConfig&, void*) {
  return FailedPrecondition("graspwatch run: configuration writes are not persisted outside maintenance");
}

}  // namespace

Result<std::unique_ptr<ServiceChannel>> ServiceChannel::Create(PipelineConfig& live_config,
                                                               const service::ServiceEndpointConfig& cfg) {
  auto ch = std::make_unique<ServiceChannel>();
  GW_RETURN_IF_ERROR(ch->handler_.Init(live_config, &RefusePersist, nullptr));
  Arena sizing;
  service::ServiceEndpoint probe;
  GW_RETURN_IF_ERROR(probe.Init(sizing, ch->handler_, cfg));
  const std::size_t bytes = sizing.used() + Arena::kSlack;
  ch->memory_ = std::make_unique<std::byte[]>(bytes);
  Arena arena(std::span<std::byte>(ch->memory_.get(), bytes));
  GW_RETURN_IF_ERROR(ch->endpoint_.Init(arena, ch->handler_, cfg));
  return ch;
}

}  // namespace gw::cli
