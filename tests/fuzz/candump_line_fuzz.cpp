// Fuzz target: the candump line codec (drivers/can/candump_line.h). Every line of the input is
// parsed; a line that parses gives a frame that passes CheckBusFrame, formats to a line that
// parses back to the same frame and interface, and formats again to the same text (Format is
// canonical). A line that does not parse gives kInvalidArgument with the line number in it.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string_view>

#include "can/bus_frame_check.h"
#include "can/candump_line.h"

namespace {

bool Same(const gw::can::BusFrame& a, const gw::can::BusFrame& b) {
  return a.t_us == b.t_us && a.id == b.id && a.extended == b.extended && a.rtr == b.rtr && a.fd == b.fd &&
         a.brs == b.brs && a.esi == b.esi && a.error == b.error && a.len == b.len &&
         std::memcmp(a.data, b.data, a.len) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gw::can;
  std::string_view text(reinterpret_cast<const char*>(data), size);
  std::size_t number = 0;
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    const std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view() : text.substr(nl + 1);
    ++number;
    CandumpLine parsed;
    const gw::Status s = ParseCandumpLine(line, parsed, number, "fuzz");
    if (!s.ok()) {
      char prefix[40];
      std::snprintf(prefix, sizeof(prefix), "fuzz line %zu: ", number);
      if (s.code() != gw::StatusCode::kInvalidArgument ||
          std::strncmp(s.message(), prefix, std::strlen(prefix)) != 0) {
        __builtin_trap();
      }
      continue;
    }
    if (!CheckBusFrame(parsed.frame, true).ok() || parsed.frame.t_us < 0) __builtin_trap();
    char a[kCandumpLineMax], b[kCandumpLineMax];
    const gw::Result<std::size_t> na = FormatCandumpLine(parsed.frame, parsed.interface, a);
    if (!na.ok() || *na == 0 || a[*na - 1] != '\n') __builtin_trap();
    CandumpLine back;
    if (!ParseCandumpLine(std::string_view(a, *na - 1), back).ok()) __builtin_trap();
    if (!Same(back.frame, parsed.frame) || back.interface != parsed.interface) __builtin_trap();
    const gw::Result<std::size_t> nb = FormatCandumpLine(back.frame, back.interface, b);
    if (!nb.ok() || *nb != *na || std::memcmp(a, b, *na) != 0) __builtin_trap();
  }
  return 0;
}
