#pragma once
/// \file
/// SteadyLoopClock: the run loop's clock (runtime/run_loop.h) on the OS's monotonic clock,
/// std::chrono::steady_clock, in microseconds. O(1), no memory, never fails.

#include <cstdint>

#include "runtime/run_loop.h"

namespace gw {

class SteadyLoopClock final : public LoopClock {
 public:
  [[nodiscard]] std::int64_t NowUs() override;
};

}  // namespace gw
