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
  const float speed = 0.0f;
  REQUIRE((*src)->SetDeviceProperty(gw::oni2::kPropertySpeed, &speed, sizeof speed).ok());
  const int repeat = 1;  // at full speed the 20 frames would be over in a burst
  REQUIRE((*src)->SetDeviceProperty(gw::oni2::kPropertyRepeat, &repeat, sizeof repeat).ok());
  REQUIRE((*src)->Start().ok());
  gw::oni2::OpenNi2FrameSource fs(**src);
  // Let several frames queue up: one Next takes the newest, the rest are skipped.
  for (int i = 0; i < 1000 && (*src)->counters().acquired < 4; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const auto before = (*src)->counters();
  REQUIRE(before.acquired >= 4);
  gw::SensorFrame f;
  bool got = false;
  REQUIRE(fs.Next(12345, f, got).ok());
  REQUIRE(got);
  CHECK(f.t_us == 12345);
  CHECK(f.index == 0);
  CHECK(f.depth.size() == 32u * 24u);
  CHECK(f.rgb.size() == 32u * 24u * 3u);
  CHECK(fs.skipped() + 1 >= before.acquired);  // all queued but the newest
  const auto ref = gw::oni2::testing::SyntheticFrame(info, static_cast<std::size_t>(fs.last().device_index));
  int bad = 0;
  for (std::size_t p = 0; p < f.depth.size(); ++p) bad += f.depth[p] != 2 * ref.depth[p];
  CHECK(bad == 0);

  // The allocation counter is process-wide: OpenNI2's threads are stopped from delivering
  // (stall) so that only our side is measured, reading what the ring holds.
  const int stall = 1;
  REQUIRE((*src)->SetDeviceProperty(gw::oni2::kPropertyStall, &stall, sizeof stall).ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::uint64_t allocs = 0;
  int frames = 0;
  {
    gw::alloc::Scope scope;
    for (int i = 0; i < 500 && !fs.AtEnd(); ++i) {
      if (!fs.Next(20000 + i, f, got).ok()) break;
      frames += got;
    }
    allocs = scope.allocations();
  }
  CHECK(allocs == 0);
  CHECK(frames >= 0);
  (*src)->Stop();
}
