#pragma once
/// \file
/// Test helper: build an object in an arena exactly as the composition root does — a sizing
/// pass, then the real pass on a buffer of the size that pass asked for.

#include <doctest/doctest.h>

#include <cstddef>
#include <vector>

#include "core/arena.h"

namespace gw::testing {

/// Calls `init(arena)` (returning Status) on a sizing arena, resizes `buffer` to what it used
/// (plus alignment slack), and calls it again on `buffer`. Both calls must succeed.
template <typename InitFn>
void InitInArena(std::vector<std::byte>& buffer, InitFn init) {
  Arena sizing;
  REQUIRE(init(sizing).ok());
  buffer.resize(sizing.used() + Arena::kSlack);
  Arena arena(buffer);
  REQUIRE(init(arena).ok());
}

}  // namespace gw::testing
