// The frame watchdog (runtime/frame_watchdog.h) on a real OpenNI2 stream: the graspwatch
// plugin is told to stall; the watchdog raises stalled(), stops the streams, runs the injected
// reset action (here: the plugin's stall is cleared, as a USB reset would revive a sensor),
// reopens the streams, and frames flow again; every step counted once.
#include <doctest/doctest.h>

#include <chrono>
#include <thread>
#include <vector>

#include "openni2/graspwatch_device.h"
#include "openni2/oni_test_util.h"
#include "openni2/openni2_source.h"
#include "runtime/frame_watchdog.h"

namespace gw {
namespace {

std::int64_t NowUs() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct SourceActions final : SensorActions {
  gw::oni2::OpenNi2Source& source;
  int resets = 0;
  explicit SourceActions(gw::oni2::OpenNi2Source& s) : source(s) {}
  gw::Status StopStreams() override {
    source.Stop();
    return gw::Status::Ok();
  }
  gw::Status ResetDevice() override {  // the injected reset: the device comes back
    ++resets;
    const int off = 0;
    return source.SetDeviceProperty(gw::oni2::kPropertyStall, &off, sizeof off);
  }
  gw::Status StartStreams() override { return source.Start(); }
};

}  // namespace

TEST_CASE("openni2 + watchdog: plugin stalls on command, stalled -> stop, reset, reopen -> frames again") {
  gw::oni2::testing::TempDir dir("oni_wd");
  const std::string path = dir.File("s.gwrec");
  REQUIRE(gw::oni2::testing::WriteSyntheticSession(path, 32, 24, 30).ok());
  gw::oni2::OpenNi2Options o;
  o.uri = std::string(gw::oni2::kUriScheme) + path;
  o.width = 32;
  o.height = 24;
  auto src = gw::oni2::OpenNi2Source::Open(o);
  REQUIRE_MESSAGE(src.ok(), src.status().message());
  gw::oni2::OpenNi2Source& s = **src;
  const int repeat = 1;
  REQUIRE(s.SetDeviceProperty(gw::oni2::kPropertyRepeat, &repeat, sizeof repeat).ok());
  REQUIRE(s.Start().ok());

  SourceActions actions(s);
  FrameWatchdog wd;
  WatchdogConfig cfg;  // 200 ms stall, 250 ms first back-off
  REQUIRE(wd.Init(cfg, actions, NowUs()).ok());

  std::vector<std::uint16_t> depth(32 * 24);
  gw::oni2::OpenNi2Frame f;
  bool got = false;
  int frames = 0, frames_before_stall = -1, frames_after_recovery = 0;
  bool commanded = false, saw_stalled = false;
  for (int step = 0; step < 1000 && frames_after_recovery < 10; ++step) {
    while (s.Read(depth, {}, f, got).ok() && got) {
      ++frames;
      wd.OnFrame(NowUs());
      if (wd.counters().recoveries > 0) ++frames_after_recovery;
    }
    wd.Tick(NowUs());
    saw_stalled = saw_stalled || wd.stalled();
    if (!commanded && frames >= 10) {
      const int on = 1;
      REQUIRE(s.SetDeviceProperty(gw::oni2::kPropertyStall, &on, sizeof on).ok());
      commanded = true;
      frames_before_stall = frames;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  CHECK(commanded);
  CHECK(saw_stalled);
  CHECK(frames > frames_before_stall);
  CHECK(frames_after_recovery >= 10);
  CHECK_FALSE(wd.stalled());
  const auto& k = wd.counters();
  CHECK(k.stalls == 1);
  CHECK(k.recovery_attempts == 1);
  CHECK(k.stream_stops == 1);
  CHECK(k.resets == 1);
  CHECK(k.reset_failures == 0);
  CHECK(k.stream_starts == 1);
  CHECK(k.stream_start_failures == 0);
  CHECK(k.recoveries == 1);
  CHECK(actions.resets == 1);
  s.Stop();
}

}  // namespace gw
