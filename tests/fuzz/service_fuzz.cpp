// Fuzz target: the nanopb request decoder and the handler behind it (service/service_codec.h,
// service/service_handler.h). Input: byte 0 selects the module state (mod 5), the rest is one
// request as it would arrive over ISO-TP. Invariants: a decode error says why; a decoded request
// is served, and the response always encodes within one ISO-TP message and decodes back to the
// same reason; the live configuration stays valid; a rejected write changes nothing.
#include <cstdint>
#include <cstring>

#include "service/service_handler.h"

namespace {

using namespace gw::service;

void Check(bool ok) {
  if (!ok) __builtin_trap();
}

gw::Status PersistOk(const gw::PipelineConfig&, const gw::RunSettings&, void*) { return gw::Status::Ok(); }

gw::PipelineConfig g_config;
gw::RunSettings g_settings;
ServiceHandler g_handler;
ServiceRequest g_request;
ServiceResponse g_response;
ServiceResponse g_decoded;
std::uint8_t g_bytes[kMaxResponseBytes];

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  g_config = gw::PipelineConfig{};
  g_settings = gw::RunSettings{};
  Check(g_handler.Init(g_config, g_settings, &PersistOk, nullptr).ok());
  g_handler.set_state(static_cast<gw::can::ModuleState>(data[0] % 5));
  const gw::Status s = DecodeRequest(std::span<const std::uint8_t>(data + 1, size - 1), g_request);
  if (!s.ok()) {
    Check(s.message()[0] != '\0');
    return 0;
  }
  const std::uint32_t generation = g_handler.config_generation();
  g_handler.Handle(g_request, g_response);
  Check(g_response.sequence == g_request.sequence);
  if (g_response.reason != Reason::kOk) {
    Check(g_response.message[0] != '\0');
    Check(g_handler.config_generation() == generation);
  }
  if (g_request.kind == RequestKind::kSetConfig && g_response.reason == Reason::kOk) {
    Check(g_handler.state() == gw::can::ModuleState::kMaintenance);
  }
  Check(gw::ValidatePipelineConfig(g_config).ok());
  Check(gw::ValidateRunSettings(g_settings).ok());
  const gw::Result<std::size_t> n = EncodeResponse(g_response, g_bytes);
  Check(n.ok() && *n <= kMaxResponseBytes);
  Check(DecodeResponse(std::span<const std::uint8_t>(g_bytes, *n), g_decoded).ok());
  Check(g_decoded.reason == g_response.reason && g_decoded.value_count == g_response.value_count);
  return 0;
}
