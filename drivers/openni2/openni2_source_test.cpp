// OpenNi2Source on the graspwatch plugin: video modes, FOV intrinsics, every frame in order at
// full speed with a deep enough ring, drop-oldest with a short one, stalls, 0 allocations in
// steady-state Read.
#include "openni2/openni2_source.h"

#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "core/alloc_counter.h"
#include "openni2/graspwatch_device.h"
#include "openni2/oni_test_util.h"

namespace {

using gw::oni2::OpenNi2Options;
using gw::oni2::OpenNi2Source;
using gw::oni2::testing::SyntheticFrame;
using gw::oni2::testing::SyntheticInfo;
using gw::oni2::testing::TempDir;

constexpr std::uint16_t kW = 32, kH = 24;

OpenNi2Options Options(const std::string& path) {
  OpenNi2Options o;
  o.uri = std::string(gw::oni2::kUriScheme) + path;
  o.width = kW;
  o.height = kH;
  o.fps = 30;
  o.depth_unit = gw::oni2::DepthUnit::k100Micrometre;
  return o;
}

}  // namespace

TEST_CASE("openni2_source: plays a session through the plugin, exact depth, colour, timestamps") {
  TempDir dir("oni_src");
  const std::string path = dir.File("s.gwrec");
  constexpr int kFrames = 12;
  REQUIRE(gw::oni2::testing::WriteSyntheticSession(path, kW, kH, kFrames).ok());
  const auto info = SyntheticInfo(kW, kH, kFrames);

  OpenNi2Options o = Options(path);
  o.ring_slots = 16;  // deeper than the session: nothing can drop
  auto src = OpenNi2Source::Open(o);
  REQUIRE_MESSAGE(src.ok(), src.status().message());
  OpenNi2Source& s = **src;
  CHECK(s.width() == kW);
  CHECK(s.height() == kH);
  CHECK(s.has_color());
  CHECK(s.depth_units_per_metre() == 10000.0);
  CHECK(s.info().vendor == "graspwatch");
  CHECK(s.info().registered);
  CHECK(s.info().synced);
  CHECK_FALSE(s.info().is_file);
  // FOV round trip: fx = w / (2 tan(atan(w / 2 fx))).
  CHECK(s.intrinsics().fx == doctest::Approx(50.0).epsilon(1e-5));
  CHECK(s.intrinsics().fy == doctest::Approx(52.0).epsilon(1e-5));
  CHECK(s.intrinsics().width == kW);
  const float speed = 0.0f;
  REQUIRE(s.SetDeviceProperty(gw::oni2::kPropertySpeed, &speed, sizeof speed).ok());
  const int on = 1;
  REQUIRE(s.SetDeviceProperty(gw::oni2::kPropertyStall, &on, sizeof on).ok());
  REQUIRE(s.Start().ok());

  std::vector<std::uint16_t> depth(kW * kH);
  std::vector<std::uint8_t> rgb(kW * kH * 3);
  int got_frames = 0;
  for (int i = 0; i < kFrames; ++i) {
    // One frame at a time (kPropertyStep): every frame is seen, whatever the machine's speed.
    const int one = 1;
    REQUIRE(s.SetDeviceProperty(gw::oni2::kPropertyStep, &one, sizeof one).ok());
    REQUIRE(s.WaitForFrame(5000));
    gw::oni2::OpenNi2Frame f;
    bool got = false;
    REQUIRE(s.Read(depth, rgb, f, got).ok());
    REQUIRE(got);
    CHECK(f.sequence == static_cast<std::uint64_t>(i));
    CHECK(f.device_index == i);
    const auto ref = SyntheticFrame(info, static_cast<std::size_t>(i));
    CHECK(f.depth_ts_us == static_cast<std::uint64_t>(std::llround(ref.timestamp * 1e6)));
    CHECK(f.has_color);
    CHECK(f.color_ts_us == f.depth_ts_us);
    int bad = 0;
    for (std::size_t p = 0; p < depth.size(); ++p) bad += gw::oni2::FromDeviceDepth(depth[p], 5000.0, 10000.0) != ref.depth[p];
    CHECK(bad == 0);
    CHECK(rgb == ref.rgb);
    ++got_frames;
  }
  CHECK(got_frames == kFrames);
  CHECK(s.counters().dropped == 0);
  s.Stop();
}

TEST_CASE("openni2_source: a video mode the device does not offer is refused, naming the offers") {
  TempDir dir("oni_src");
  const std::string path = dir.File("s.gwrec");
  REQUIRE(gw::oni2::testing::WriteSyntheticSession(path, kW, kH, 2).ok());
  OpenNi2Options o = Options(path);
  o.width = 640;
  o.height = 480;
  auto src = OpenNi2Source::Open(o);
  REQUIRE_FALSE(src.ok());
  CHECK(src.status().code() == gw::StatusCode::kInvalidArgument);
  CHECK(std::string(src.status().message()).find("depth 32x24@30 DEPTH_1_MM") != std::string::npos);
  o = Options("/nonexistent.gwrec");
  auto none = OpenNi2Source::Open(o);
  CHECK(none.status().code() == gw::StatusCode::kUnavailable);
}

TEST_CASE("openni2_source: ring drop-oldest, newest-first reads, stall, 0 allocations per Read") {
  TempDir dir("oni_src");
  const std::string path = dir.File("s.gwrec");
  constexpr int kFrames = 40;
  REQUIRE(gw::oni2::testing::WriteSyntheticSession(path, kW, kH, kFrames).ok());
  OpenNi2Options o = Options(path);
  o.ring_slots = 3;
  auto src = OpenNi2Source::Open(o);
  REQUIRE_MESSAGE(src.ok(), src.status().message());
  OpenNi2Source& s = **src;
  const float speed = 0.0f;  // as fast as possible: the ring overflows while nobody reads
  REQUIRE(s.SetDeviceProperty(gw::oni2::kPropertySpeed, &speed, sizeof speed).ok());
  const int repeat = 1;
  REQUIRE(s.SetDeviceProperty(gw::oni2::kPropertyRepeat, &repeat, sizeof repeat).ok());
  REQUIRE(s.Start().ok());
  std::vector<std::uint16_t> depth(kW * kH);
  std::vector<std::uint8_t> rgb(kW * kH * 3);
  gw::oni2::OpenNi2Frame f;
  bool got = false;
  // Wait until the producer has overflowed the ring.
  for (int i = 0; i < 300 && s.counters().dropped < 5; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  CHECK(s.counters().dropped >= 5);

  // Steady state: reads allocate nothing. The counter is process-wide and OpenNI2's threads
  // allocate now and then on their side of the copy, so the device is stalled first and the
  // frames already in the ring are read.
  REQUIRE(s.Read(depth, rgb, f, got).ok());  // warm-up
  {
    const int stall = 1;
    REQUIRE(s.SetDeviceProperty(gw::oni2::kPropertyStall, &stall, sizeof stall).ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  std::uint64_t allocs = 0;
  int reads = 0;
  std::uint64_t last_seq = f.sequence;
  bool increasing = true;
  {
    gw::alloc::Scope scope;
    for (int i = 0; i < 200; ++i) {
      if (!s.Read(depth, rgb, f, got, /*newest=*/i % 2 == 0).ok()) break;
      if (got) {
        ++reads;
        increasing = increasing && f.sequence > last_seq;
        last_seq = f.sequence;
      }
    }
    allocs = scope.allocations();
  }
  CHECK(reads > 0);
  CHECK(increasing);
  CHECK(allocs == 0);
  const auto c = s.counters();
  CHECK(c.acquired >= c.dropped + c.skipped);
  CHECK(c.read_errors == 0);

  // Stall: no frame arrives; released: frames again.
  const int on = 1, off = 0;
  REQUIRE(s.SetDeviceProperty(gw::oni2::kPropertyStall, &off, sizeof off).ok());
  REQUIRE(s.WaitForFrame(3000));
  REQUIRE(s.SetDeviceProperty(gw::oni2::kPropertyStall, &on, sizeof on).ok());
  // Longer than the acquisition thread's colour wait (100 ms) for the frame in flight.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  while (s.Read(depth, rgb, f, got).ok() && got) {
  }
  const std::uint64_t before = s.counters().acquired;
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  CHECK(s.counters().acquired == before);
  REQUIRE(s.SetDeviceProperty(gw::oni2::kPropertyStall, &off, sizeof off).ok());
  CHECK(s.WaitForFrame(3000));
  s.Stop();
}

TEST_CASE("openni2_source: devices listed with their video modes") {
  TempDir dir("oni_src");
  const std::string path = dir.File("s.gwrec");
  REQUIRE(gw::oni2::testing::WriteSyntheticSession(path, kW, kH, 2).ok());
  auto src = OpenNi2Source::Open(Options(path));  // announces the session device
  REQUIRE(src.ok());
  auto list = gw::oni2::ListOpenNi2Devices();
  REQUIRE(list.ok());
  bool found = false;
  for (const auto& l : *list) {
    if (l.device.uri != std::string(gw::oni2::kUriScheme) + path) continue;
    found = true;
    CHECK(l.device.vendor == "graspwatch");
    REQUIRE(l.modes.size() == 3);
    CHECK(l.modes[0] == "depth 32x24@30 DEPTH_1_MM");
    CHECK(l.modes[1] == "depth 32x24@30 DEPTH_100_UM");
    CHECK(l.modes[2] == "color 32x24@30 RGB888");
  }
  CHECK(found);
}
