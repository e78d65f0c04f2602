#pragma once
/// \file
/// graspwatch convert: a session from one form to the other (TUM-style folder <-> .gwrec).

#include <string>

#include "core/status.h"

namespace gw::host {

/// Reads the session `in` and writes it as `out` (the other form), with a progress bar unless
/// quiet. Errors: the reader's and the writer's.
Status ConvertSession(const std::string& in, const std::string& out, bool quiet, bool overwrite = false);

}  // namespace gw::host
