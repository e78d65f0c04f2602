// Fuzz target: the deployment configuration decoder (drivers/config, yaml-cpp). Any input gives
// a configuration or an error with a message; a configuration that parses must dump and parse
// back to the same text.
#include <cstdint>
#include <string>
#include <string_view>

#include "config/yaml_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  static const gw::DeploymentConfig base = gw::DefaultDeploymentConfig("/usr/share/graspwatch");
  gw::Result<gw::DeploymentConfig> r = gw::ParseConfig(text, "", base);
  if (!r.ok()) {
    if (r.status().message()[0] == '\0') __builtin_trap();
    return 0;
  }
  const std::string dumped = gw::DumpConfig(*r);
  gw::Result<gw::DeploymentConfig> back = gw::ParseConfig(dumped, "", base);
  if (!back.ok() || gw::DumpConfig(*back) != dumped) __builtin_trap();
  return 0;
}
