// Fuzz target: the TUM image-list decoder (rgb.txt / depth.txt). Any input parses or fails with
// a message naming the file; a parsed list holds only finite non-decreasing timestamps and
// relative filenames, and formats to a text that parses back to the same entries.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "recording/session_text.h"

namespace {

bool Relative(const std::string& f) {
  if (f.empty() || f[0] == '/') return false;
  std::size_t b = 0;
  while (b <= f.size()) {
    std::size_t e = f.find('/', b);
    if (e == std::string::npos) e = f.size();
    if (f.compare(b, e - b, "..") == 0) return false;
    b = e + 1;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto r = gw::rec::ParseTumList(text, "rgb.txt");
  if (!r.ok()) {
    if (std::string_view(r.status().message()).substr(0, 7) != "rgb.txt") __builtin_trap();
    return 0;
  }
  std::string again = gw::rec::FormatTumListHeader("color images");
  for (std::size_t i = 0; i < r->size(); ++i) {
    const gw::rec::TumEntry& e = (*r)[i];
    if (!std::isfinite(e.timestamp) || (i > 0 && e.timestamp < (*r)[i - 1].timestamp)) __builtin_trap();
    if (!Relative(e.file) || e.line == 0) __builtin_trap();
    again += gw::rec::FormatTumLine(e);
  }
  const auto back = gw::rec::ParseTumList(again, "rgb.txt");
  if (!back.ok() || back->size() != r->size()) __builtin_trap();
  for (std::size_t i = 0; i < r->size(); ++i) {
    const double t = (*r)[i].timestamp, u = (*back)[i].timestamp;
    if ((*back)[i].file != (*r)[i].file || std::abs(t - u) > 1e-6 + 1e-15 * std::abs(t)) __builtin_trap();
  }
  return 0;
}
