// Fuzz target: the joints.csv decoder. Any input gives rows of the header's width with finite
// values and non-decreasing timestamps, or an error naming the file; a decoded table formats to
// CSV that decodes to the same names and bit-identical values.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "recording/session_text.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto r = gw::rec::ParseJointsCsv(text);
  if (!r.ok()) {
    if (std::string_view(r.status().message()).substr(0, 10) != "joints.csv") __builtin_trap();
    return 0;
  }
  std::string again = gw::rec::FormatJointsHeader(r->names);
  for (std::size_t i = 0; i < r->rows.size(); ++i) {
    const gw::rec::JointRow& row = r->rows[i];
    if (row.values.size() != r->names.size() || !std::isfinite(row.timestamp)) __builtin_trap();
    if (i > 0 && row.timestamp < r->rows[i - 1].timestamp) __builtin_trap();
    for (const float v : row.values) {
      if (!std::isfinite(v)) __builtin_trap();
    }
    again += gw::rec::FormatJointsRow(row.timestamp, row.values);
  }
  const auto back = gw::rec::ParseJointsCsv(again);
  if (!back.ok() || back->names != r->names || back->rows.size() != r->rows.size()) __builtin_trap();
  for (std::size_t i = 0; i < r->rows.size(); ++i) {
    const double t = r->rows[i].timestamp, u = back->rows[i].timestamp;
    if (back->rows[i].values != r->rows[i].values || std::abs(t - u) > 1e-6 + 1e-15 * std::abs(t)) {
      __builtin_trap();
    }
  }
  return 0;
}
