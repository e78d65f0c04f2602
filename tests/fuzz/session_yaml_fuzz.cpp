// Fuzz target: the session.yaml decoder. Any input gives labels or an error naming the file;
// decoded labels format to YAML that decodes to the same labels.
#include <cstdint>
#include <string_view>

#include "recording/session_text.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto r = gw::rec::ParseSessionYaml(text);
  if (!r.ok()) {
    if (std::string_view(r.status().message()).substr(0, 12) != "session.yaml") __builtin_trap();
    return 0;
  }
  const auto back = gw::rec::ParseSessionYaml(gw::rec::FormatSessionYaml(*r));
  if (!back.ok() || back->object != r->object || back->scenario != r->scenario || !back->warnings.empty())
    __builtin_trap();
  return 0;
}
