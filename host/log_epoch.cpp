#include "host/log_epoch.h"

#include <chrono>
#include <cmath>

namespace gw::host {

std::int64_t WallClockUs() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::int64_t SessionEpochOffsetUs(double first_timestamp_s, std::int64_t wall_now_us) {
  if (!std::isfinite(first_timestamp_s)) return wall_now_us;
  if (first_timestamp_s >= kEpochFloorS) return 0;
  return wall_now_us - std::llround(first_timestamp_s * 1e6);
}

}  // namespace gw::host
