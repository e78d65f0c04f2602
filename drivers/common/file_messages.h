#pragma once
/// \file
/// The messages of the text decoders (session files, board.yaml): where, then what. Every
/// decoder error names the file and line, and shows the offending field clipped and with
/// control characters masked, so a hostile file cannot flood or garble a terminal.
/// Allocation: QuoteField returns a short string (at most max + 5 characters).

#include <cstddef>
#include <string>
#include <string_view>

#include "core/status.h"

namespace gw::files {

/// kInvalidArgument "FILE line N: what" ("FILE: what" for line 0), `what` printf-formatted. A
/// path longer than 40 characters keeps its last 40 (the file's name is what tells).
[[nodiscard]] Status FileLineError(std::string_view file, std::size_t line, const char* fmt, ...)
    __attribute__((format(printf, 3, 4)));

/// `s` in single quotes for a message: at most `max` characters, "..." when clipped, control
/// characters shown as '?'.
[[nodiscard]] std::string QuoteField(std::string_view s, std::size_t max = 24);

}  // namespace gw::files
