#pragma once
/// \file
/// The times written in candump logs (`replay --candump`, `run --tx-log`, `run --print-frames`):
/// seconds since the Unix epoch, as `candump -l` writes them and as can-utils' `log2asc` (whose
/// ASC header carries the wall-clock date of the first frame) and other tools expect. Sessions
/// may run on their own time line (a simulated session starts at 0 s, `run` on a simulated or
/// steady clock): their times are shifted, keeping every interval, so that the log starts at the
/// wall-clock time of the run, unless they already are epoch times (a TUM dataset's are).

#include <cstdint>

namespace gw::host {

/// Times at or after this (2001-09-09, 1e9 s) are taken to be epoch times already.
inline constexpr double kEpochFloorS = 1e9;

/// The wall clock (CLOCK_REALTIME), microseconds since the epoch.
[[nodiscard]] std::int64_t WallClockUs();

/// What to add to a session time (µs) to get the epoch time of the log: 0 when the session's
/// first timestamp is an epoch time already (>= kEpochFloorS), else `wall_now_us` minus that
/// first timestamp (the log starts now). O(1).
[[nodiscard]] std::int64_t SessionEpochOffsetUs(double first_timestamp_s, std::int64_t wall_now_us);

/// What to add to a loop clock time (µs) to get the epoch time: the clock read `loop_now_us`
/// when the wall clock read `wall_now_us`. O(1).
[[nodiscard]] inline std::int64_t LoopEpochOffsetUs(std::int64_t loop_now_us, std::int64_t wall_now_us) {
  return wall_now_us - loop_now_us;
}

}  // namespace gw::host
