#pragma once
/// \file
/// Test helper: whether an error's message, or any text, contains a word (the tests check that
/// an error names the file, field or value it is about).

#include <string_view>

#include "core/status.h"

namespace gw::testing {

/// True when `text` contains `word`.
inline bool Says(std::string_view text, std::string_view word) { return text.find(word) != std::string_view::npos; }
/// True when the message of `s` contains `word`.
inline bool Says(const Status& s, std::string_view word) { return Says(std::string_view(s.message()), word); }

}  // namespace gw::testing
