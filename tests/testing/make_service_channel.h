#pragma once
// Tests' way to get a ServiceChannel on the heap (it is large and does not move after Init).

#include <memory>

#include "service/service_channel.h"

namespace gw::testing {

inline Result<std::unique_ptr<ServiceChannel>> MakeServiceChannel(PipelineConfig& live,
                                                                 const ServiceChannelOptions& options = {}) {
  auto ch = std::make_unique<ServiceChannel>();
  GW_RETURN_IF_ERROR(ch->Init(live, options));
  return ch;
}

}  // namespace gw::testing
