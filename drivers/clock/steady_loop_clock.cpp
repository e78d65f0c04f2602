#include "clock/steady_loop_clock.h"

#include <chrono>

namespace gw {

std::int64_t SteadyLoopClock::NowUs() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace gw
