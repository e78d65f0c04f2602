// Fuzz target: the can.log (candump -l) decoder. Any input gives CAN records with valid ids and
// lengths, or an error naming the file; every record formats to a candump line that decodes to
// the same record.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "recording/session_text.h"

namespace {

bool ValidLength(const gw::rec::CanRecord& r) {
  if (!r.fd) return r.len <= 8;
  const unsigned n = r.len;
  return n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto r = gw::rec::ParseCandump(text);
  if (!r.ok()) {
    if (std::string_view(r.status().message()).substr(0, 7) != "can.log") __builtin_trap();
    return 0;
  }
  std::string again;
  for (const gw::rec::CanRecord& c : r->records) {
    if (c.id > (c.extended ? 0x1FFFFFFFu : 0x7FFu) || !ValidLength(c) || c.interface.empty()) __builtin_trap();
    if (!std::isfinite(c.timestamp) || c.timestamp < 0.0) __builtin_trap();
    again += gw::rec::FormatCandumpLine(c);
  }
  const auto back = gw::rec::ParseCandump(again);
  if (!back.ok() || back->records.size() != r->records.size() || back->remote_frames != 0 ||
      back->error_frames != 0) {
    __builtin_trap();
  }
  for (std::size_t i = 0; i < r->records.size(); ++i) {
    const gw::rec::CanRecord& a = r->records[i];
    const gw::rec::CanRecord& b = back->records[i];
    if (a.id != b.id || a.extended != b.extended || a.fd != b.fd || a.len != b.len || a.interface != b.interface ||
        std::memcmp(a.data, b.data, a.len) != 0 ||
        std::abs(a.timestamp - b.timestamp) > 1e-6 + 1e-15 * a.timestamp) {
      __builtin_trap();
    }
  }
  return 0;
}
