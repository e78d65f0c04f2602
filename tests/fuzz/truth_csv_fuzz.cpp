// Fuzz target: the truth.csv decoder. Any input gives rows with non-decreasing finite timestamps,
// or an error naming the file; the rows format to a CSV that decodes to the same flags.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "recording/session_text.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto r = gw::rec::ParseTruthCsv(text);
  if (!r.ok()) {
    if (std::string_view(r.status().message()).substr(0, 9) != "truth.csv") __builtin_trap();
    return 0;
  }
  std::string again = gw::rec::FormatTruthHeader();
  for (std::size_t i = 0; i < r->rows.size(); ++i) {
    const double t = r->rows[i].timestamp;
    if (!std::isfinite(t) || (i > 0 && t < r->rows[i - 1].timestamp)) __builtin_trap();
    again += gw::rec::FormatTruthRow(t, r->rows[i].truth);
  }
  const auto back = gw::rec::ParseTruthCsv(again);
  if (!back.ok() || back->rows.size() != r->rows.size() || !back->ignored_columns.empty()) __builtin_trap();
  for (std::size_t i = 0; i < r->rows.size(); ++i) {
    const gw::rec::FrameTruth& a = r->rows[i].truth;
    const gw::rec::FrameTruth& b = back->rows[i].truth;
    if (a.deformed != b.deformed || a.contact != b.contact || a.in_hand != b.in_hand) __builtin_trap();
    const double t = r->rows[i].timestamp, u = back->rows[i].timestamp;
    if (std::abs(t - u) > 1e-6 + 1e-15 * std::abs(t)) __builtin_trap();
  }
  return 0;
}
