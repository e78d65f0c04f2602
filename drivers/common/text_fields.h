#pragma once
/// \file
/// Blank-separated fields of one text line, as the line formats the drivers read use them
/// (candump logs, TUM-style lists). Header-only; O(line length); allocation-free.

#include <cstddef>
#include <string_view>

namespace gw::text {

/// A space or a tab.
inline bool IsBlank(char c) { return c == ' ' || c == '\t'; }

/// Splits `s` on runs of blanks. Stores at most `max` fields in `out` (views into `s`) and
/// returns how many there are, which may exceed `max` (callers report "too many fields").
inline std::size_t SplitBlanks(std::string_view s, std::string_view* out, std::size_t max) {
  std::size_t n = 0, i = 0;
  while (i < s.size()) {
    while (i < s.size() && IsBlank(s[i])) ++i;
    if (i == s.size()) break;
    const std::size_t b = i;
    while (i < s.size() && !IsBlank(s[i])) ++i;
    if (n < max) out[n] = s.substr(b, i - b);
    ++n;
  }
  return n;
}

}  // namespace gw::text
