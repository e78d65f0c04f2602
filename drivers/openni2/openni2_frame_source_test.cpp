// openni2/openni2_frame_source.h: the run loop's FrameSource over OpenNi2Source (the plugin):
// newest frame per Next stamped with the loop time, skipped frames counted, 0 allocations.
#include "openni2/openni2_frame_source.h"

#include <doctest/doctest.h>

#include <chrono>
#include <thread>

#include "core/alloc_counter.h"
#include "openni2/graspwatch_device.h"
#include "openni2/oni_test_util.h"

TEST_CASE("OpenNi2FrameSource: newest frame, loop-clock stamp, skipped counted, 0 allocations per Next") {
  gw::oni2::testing::TempDir dir("oni_fs");
  const std::string path = dir.File("s.gwrec");
  REQUIRE(gw::oni2::testing::WriteSyntheticSession(path, 32, 24, 20).ok());
  const auto info = gw::oni2::testing::SyntheticInfo(32, 24, 20);
  gw::oni2::OpenNi2Options o;
  o.uri = std::string(gw::oni2::kUriScheme) + path;
  o.width = 32;
  o.height = 24;
  o.depth_unit = gw::oni2::DepthUnit::k100Micrometre;
  o.ring_slots = 8;
  auto src = gw::oni2::OpenNi2Source::Open(o);
  REQUIRE_MESSAGE(src.ok(), src.status().message());
  // Deterministic delivery: the device stalls and is stepped one frame at a time, each step
  // waited for (a free-running device under emulation on a loaded machine raced the reader and
  // the stall below). Waits are bounded (30 s a frame) and fail, never hang.
  const float speed = 0.0f;
  REQUIRE((*src)->SetDeviceProperty(gw::oni2::kPropertySpeed, &speed, sizeof speed).ok());
  const int stall = 1;
  REQUIRE((*src)->SetDeviceProperty(gw::oni2::kPropertyStall, &stall, sizeof stall).ok());
  REQUIRE((*src)->Start().ok());
  gw::oni2::OpenNi2FrameSource fs(**src);
  const auto wait_acquired = [&](std::uint64_t n) {
    for (int i = 0; i < 6000 && (*src)->counters().acquired < n; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return (*src)->counters().acquired >= n;
  };
  // Four frames queue up (ring of 8): one Next takes the newest, the three others are skipped.
  const int one = 1;
  for (std::uint64_t k = 1; k <= 4; ++k) {
    REQUIRE((*src)->SetDeviceProperty(gw::oni2::kPropertyStep, &one, sizeof one).ok());
    REQUIRE_MESSAGE(wait_acquired(k), "frame ", k, " not acquired within 30 s");
  }
  REQUIRE((*src)->counters().acquired == 4);
  gw::SensorFrame f;
  bool got = false;
  REQUIRE(fs.Next(12345, f, got).ok());
  REQUIRE(got);
  CHECK(f.t_us == 12345);
  CHECK(f.index == 0);
  CHECK(f.depth.size() == 32u * 24u);
  CHECK(f.rgb.size() == 32u * 24u * 3u);
  CHECK(fs.skipped() == 3);
  CHECK(fs.last().device_index == 3);  // session frames 0..3 delivered, the newest taken
  const auto ref = gw::oni2::testing::SyntheticFrame(info, static_cast<std::size_t>(fs.last().device_index));
  int bad = 0;
  for (std::size_t p = 0; p < f.depth.size(); ++p) bad += f.depth[p] != 2 * ref.depth[p];
  CHECK(bad == 0);
  // Nothing queued: Next reports no frame, and the index does not move.
  REQUIRE(fs.Next(12346, f, got).ok());
  CHECK_FALSE(got);

  // The allocation counter is process-wide: the device is stalled, so only our side is
  // measured: three frames stepped in, each read by one Next inside the scope.
  std::uint64_t allocs = 0;
  int frames = 0;
  for (std::uint64_t k = 5; k <= 7; ++k) {
    REQUIRE((*src)->SetDeviceProperty(gw::oni2::kPropertyStep, &one, sizeof one).ok());
    REQUIRE(wait_acquired(k));
    gw::alloc::Scope scope;
    REQUIRE(fs.Next(20000 + static_cast<std::int64_t>(k), f, got).ok());
    allocs += scope.allocations();
    frames += got;
  }
  CHECK(allocs == 0);
  CHECK(frames == 3);
  CHECK(f.index == 3);
  (*src)->Stop();
}
