// Log times: epoch sessions kept, session and loop time lines moved to the wall clock.
#include "host/log_epoch.h"

#include <doctest/doctest.h>

#include <ctime>

TEST_CASE("log epoch: a session already on epoch time is kept, others start at the wall clock") {
  const std::int64_t wall = 1766543210123456;  // 2025-12-24
  // A TUM dataset's first timestamp (fr1/desk): already epoch seconds.
  CHECK(gw::host::SessionEpochOffsetUs(1305031452.791720, wall) == 0);
  // A simulated session starts at 0: its frame at 2.5 s is logged 2.5 s after the wall time.
  CHECK(gw::host::SessionEpochOffsetUs(0.0, wall) == wall);
  CHECK(gw::host::SessionEpochOffsetUs(0.0, wall) + 2500000 == wall + 2500000);
  // A session starting at 5 s: its first frame is logged at the wall time.
  CHECK(gw::host::SessionEpochOffsetUs(5.0, wall) + 5000000 == wall);
  CHECK(gw::host::SessionEpochOffsetUs(999999999.0, wall) == wall - 999999999000000);
  CHECK(gw::host::LoopEpochOffsetUs(7000, wall) + 7000 == wall);
}

TEST_CASE("log epoch: the wall clock is the system's (time(2), to the second)") {
  const std::int64_t before = static_cast<std::int64_t>(std::time(nullptr));
  const std::int64_t us = gw::host::WallClockUs();
  const std::int64_t after = static_cast<std::int64_t>(std::time(nullptr));
  CHECK(us / 1000000 >= before);
  CHECK(us / 1000000 <= after);
}
