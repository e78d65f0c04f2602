#include "common/file_messages.h"

#include <cstdarg>
#include <cstdio>

namespace gw::files {

Status FileLineError(std::string_view file, std::size_t line, const char* fmt, ...) {
  char what[Status::kMaxMessage];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(what, sizeof(what), fmt, ap);
  va_end(ap);
  if (file.size() > 40) file = file.substr(file.size() - 40);
  const int n = static_cast<int>(file.size());
  if (line == 0) return InvalidArgument("%.*s: %s", n, file.data(), what);
  return InvalidArgument("%.*s line %zu: %s", n, file.data(), line, what);
}

std::string QuoteField(std::string_view s, std::size_t max) {
  std::string o = "'";
  for (std::size_t i = 0; i < s.size() && i < max; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    o += (c < 0x20 || c == 0x7F) ? '?' : static_cast<char>(c);
  }
  if (s.size() > max) o += "...";
  return o + "'";
}

}  // namespace gw::files
