#include "runtime/frame_watchdog.h"

#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "core/alloc_counter.h"

namespace gw {
namespace {

// Records the actions in order; the reset can be made to fail.
struct FakeActions final : SensorActions {
  std::vector<std::string> log;
  bool reset_fails = false;
  gw::Status StopStreams() override {
    log.push_back("stop");
    return gw::Status::Ok();
  }
  gw::Status ResetDevice() override {
    log.push_back("reset");
    return reset_fails ? gw::Unavailable("reset failed") : gw::Status::Ok();
  }
  gw::Status StartStreams() override {
    log.push_back("start");
    return gw::Status::Ok();
  }
};

}  // namespace

TEST_CASE("frame_watchdog: Init rejects bad times") {
  FakeActions a;
  FrameWatchdog w;
  WatchdogConfig c;
  c.stall_us = 0;
  CHECK(w.Init(c, a, 0).code() == gw::StatusCode::kInvalidArgument);
  c = {};
  c.backoff_max_us = c.backoff_initial_us - 1;
  CHECK(w.Init(c, a, 0).code() == gw::StatusCode::kInvalidArgument);
}

TEST_CASE("frame_watchdog: stall within stall_us, stop-reset-start, recovery on the next frame") {
  FakeActions a;
  FrameWatchdog w;
  WatchdogConfig c;  // 200 ms
  REQUIRE(w.Init(c, a, 1'000'000).ok());
  // Frames every 33 ms, ticks every 10 ms: never stalled.
  std::int64_t t = 1'000'000;
  for (int i = 0; i < 100; ++i, t += 10'000) {
    if (i % 3 == 0) w.OnFrame(t);
    w.Tick(t);
  }
  CHECK_FALSE(w.stalled());
  CHECK(a.log.empty());
  const std::int64_t last = t - 10'000;  // i = 99 was a frame
  w.OnFrame(last);
  // No frame: stalled exactly once the gap reaches 200 ms (ticked every 10 ms -> at 200 ms).
  std::int64_t raised = -1;
  for (t = last; t <= last + 300'000; t += 10'000) {
    w.Tick(t);
    if (w.stalled() && raised < 0) raised = t;
  }
  CHECK(raised == last + 200'000);
  CHECK(a.log == std::vector<std::string>{"stop", "reset", "start"});
  CHECK(w.counters().stalls == 1);
  w.OnFrame(t);
  CHECK_FALSE(w.stalled());
  CHECK(w.counters().recoveries == 1);
  CHECK(w.counters().resets == 1);
}

TEST_CASE("frame_watchdog: bounded exponential back-off while no frame comes; counts; 0 allocations") {
  FakeActions a;
  a.reset_fails = true;
  a.log.reserve(1000);
  FrameWatchdog w;
  WatchdogConfig c;
  c.stall_us = 200'000;
  c.backoff_initial_us = 100'000;
  c.backoff_max_us = 1'000'000;
  REQUIRE(w.Init(c, a, 0).ok());
  std::vector<std::int64_t> attempts;
  attempts.reserve(100);
  std::uint64_t allocs = 0;
  {
    gw::alloc::Scope scope;
    std::uint64_t seen = 0;
    for (std::int64_t t = 0; t <= 6'000'000; t += 1'000) {
      w.Tick(t);
      if (w.counters().recovery_attempts != seen) {
        seen = w.counters().recovery_attempts;
        if (attempts.size() < attempts.capacity()) attempts.push_back(t);
      }
    }
    allocs = scope.allocations();
  }
  CHECK(allocs == 0);
  // Reference: first at 200 ms, then gaps 100, 200, 400, 800, 1000, 1000 ... ms.
  std::vector<std::int64_t> want;
  std::int64_t t = 200'000, gap = 100'000;
  while (t <= 6'000'000) {
    want.push_back(t);
    t += gap;
    gap = std::min<std::int64_t>(gap * 2, 1'000'000);
  }
  CHECK(attempts == want);
  const auto& k = w.counters();
  CHECK(k.stalls == 1);
  CHECK(k.recovery_attempts == want.size());
  CHECK(k.resets == want.size());
  CHECK(k.reset_failures == want.size());
  CHECK(k.stream_stops == want.size());
  CHECK(k.stream_starts == want.size());
  CHECK(k.last_backoff_us == 1'000'000);
  CHECK(a.log.size() == 3 * want.size());
  // A frame: recovered, back-off back to the start.
  w.OnFrame(6'000'001);
  CHECK_FALSE(w.stalled());
  w.Tick(6'000'001 + 200'000);
  CHECK(w.stalled());
  CHECK(w.counters().last_backoff_us == 100'000);
}

TEST_CASE("frame_watchdog: Reconfigure (a written sensor.stall_ms) keeps counts and a stall in progress") {
  FakeActions a;
  FrameWatchdog w;
  WatchdogConfig c;  // 200 ms, back-off 250 ms
  REQUIRE(w.Init(c, a, 0).ok());
  w.OnFrame(10'000);
  w.Tick(10'000 + 200'000);  // stalled, first attempt, next due 250 ms later
  REQUIRE(w.stalled());
  REQUIRE(w.counters().recovery_attempts == 1);
  const std::int64_t due = w.next_attempt_us();
  CHECK(due == 10'000 + 200'000 + 250'000);
  WatchdogConfig bad = c;
  bad.backoff_max_us = 1;
  CHECK(w.Reconfigure(bad).code() == gw::StatusCode::kInvalidArgument);
  WatchdogConfig longer = c;
  longer.stall_us = 1'000'000;
  longer.backoff_initial_us = 50'000;
  REQUIRE(w.Reconfigure(longer).ok());
  CHECK(w.stalled());
  CHECK(w.counters().stalls == 1);
  CHECK(w.counters().recovery_attempts == 1);
  CHECK(w.next_attempt_us() == due);
  w.Tick(due);  // the attempt that was due, then the new back-off (50 ms)
  CHECK(w.counters().recovery_attempts == 2);
  CHECK(w.next_attempt_us() == due + 50'000);
  // Recovered: the new threshold applies to the next stall.
  w.OnFrame(due + 10'000);
  CHECK_FALSE(w.stalled());
  w.Tick(due + 10'000 + 999'999);
  CHECK_FALSE(w.stalled());
  w.Tick(due + 10'000 + 1'000'000);
  CHECK(w.stalled());
  CHECK(w.counters().stalls == 2);
}

}  // namespace gw
