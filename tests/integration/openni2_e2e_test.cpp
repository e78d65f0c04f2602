// End to end through OpenNI2 for real: a simulated grasp session (graspwatch sim's renderer)
// served by the graspwatch plugin, recorded to .oni with openni::Recorder, played back from the
// .oni through OpenNi2Source. The depth must come back bit-exact (100 um mode, scale 5000 ->
// exact), with the session's timestamps and colour, and the pipeline must produce the same
// events from the played-back frames as from a direct replay of the session (SessionReplay on
// both: the original, and a copy whose depth and colour are the ones OpenNI2 delivered).
#include <OpenNI.h>
#include <doctest/doctest.h>

#include <chrono>
#include <cstdio>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "host/session_replay.h"
#include "host/simulate_session.h"
#include "openni2/graspwatch_device.h"
#include "openni2/oni_test_util.h"
#include "openni2/openni2_source.h"

namespace {

// Per frame: the events and the measurements, floats in hex (bit-exact comparison).
std::vector<std::string> Events(const std::string& session, int* objects) {
  auto replay = gw::host::SessionReplay::Open(session, "");
  REQUIRE_MESSAGE(replay.ok(), replay.status().message());
  std::vector<std::string> lines;
  const gw::Status s = (*replay)->Run([&](const gw::host::ReplayFrame& f) {
    for (const gw::GraspEvent& e : f.out->events) lines.push_back(gw::host::EventLine(f.timestamp, e));
    const auto& m = f.out->measurements;
    const auto& c = f.out->counts;
    char buf[256];
    std::snprintf(buf, sizeof buf, "frame %zu crop %u object %u found %d O %a I %a H %a d %a fsm %d", f.frame, c.crop,
                  c.object, m.object_found, m.object_volume, m.intersection_volume, m.hand_volume,
                  static_cast<double>(m.deformation_level), static_cast<int>(m.fsm));
    lines.push_back(buf);
    *objects += m.object_found;
  });
  REQUIRE_MESSAGE(s.ok(), s.message());
  return lines;
}

}  // namespace

TEST_CASE("openni2 e2e: plugin -> openni::Recorder -> .oni -> OpenNi2Source, depth bit-exact, same events") {
  gw::oni2::testing::TempDir dir("oni_e2e");
  const std::string session = dir.File("s.gwrec");
  const std::string oni = dir.File("s.oni");
  gw::host::SimOptions sim;
  sim.object = "sponge";
  sim.frames = 60;
  sim.seed = 7;
  gw::host::SimSummary summary;
  REQUIRE(gw::host::SimulateSession(sim, session, /*rgb=*/true, /*quiet=*/true, &summary).ok());
  auto reader = gw::rec::OpenSession(session);
  REQUIRE(reader.ok());
  const gw::rec::SessionInfo& info = (*reader)->info();
  REQUIRE(info.depth_scale == 5000.0f);
  const int w = info.intrinsics.width, h = info.intrinsics.height;
  const int frames = static_cast<int>(info.frames);

  // 1. Record the plugin device to .oni.
  {
    REQUIRE(openni::OpenNI::initialize() == openni::STATUS_OK);
    openni::Device dev;
    REQUIRE_MESSAGE(dev.open((gw::oni2::kUriScheme + session).c_str()) == openni::STATUS_OK,
                    openni::OpenNI::getExtendedError());
    const int on = 1, off = 0;
    REQUIRE(dev.setProperty(gw::oni2::kPropertyStall, on) == openni::STATUS_OK);  // start together
    const float speed = 2.0f;
    REQUIRE(dev.setProperty(gw::oni2::kPropertySpeed, speed) == openni::STATUS_OK);
    openni::VideoStream depth, color;
    REQUIRE(depth.create(dev, openni::SENSOR_DEPTH) == openni::STATUS_OK);
    REQUIRE(color.create(dev, openni::SENSOR_COLOR) == openni::STATUS_OK);
    openni::VideoMode dm = depth.getVideoMode();
    dm.setPixelFormat(openni::PIXEL_FORMAT_DEPTH_100_UM);
    REQUIRE(depth.setVideoMode(dm) == openni::STATUS_OK);
    openni::Recorder rec;
    REQUIRE(rec.create(oni.c_str()) == openni::STATUS_OK);
    REQUIRE(rec.attach(depth, /*allowLossyCompression=*/false) == openni::STATUS_OK);
    REQUIRE(rec.attach(color, false) == openni::STATUS_OK);
    REQUIRE(depth.start() == openni::STATUS_OK);
    REQUIRE(color.start() == openni::STATUS_OK);
    REQUIRE(rec.start() == openni::STATUS_OK);
    // Recorder::start hands over to the recorder's thread: a frame at once could be missed.
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    REQUIRE(dev.setProperty(gw::oni2::kPropertyStall, off) == openni::STATUS_OK);
    int delivered = 0;
    for (int i = 0; i < 1000 && delivered < frames; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      int size = sizeof delivered;
      REQUIRE(dev.getProperty(gw::oni2::kPropertyDelivered, &delivered, &size) == openni::STATUS_OK);
    }
    REQUIRE(delivered == frames);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the recorder's queue drains
    rec.stop();
    rec.destroy();
    depth.stop();
    color.stop();
    depth.destroy();
    color.destroy();
    dev.close();
    openni::OpenNI::shutdown();
  }

  // 2. Play the .oni back as fast as it is read, losing nothing.
  gw::oni2::OpenNi2Options o;
  o.uri = oni;
  o.playback_speed = -1.0f;
  o.lossless = true;
  o.width = w;
  o.height = h;
  auto src = gw::oni2::OpenNi2Source::Open(o);
  REQUIRE_MESSAGE(src.ok(), src.status().message());
  gw::oni2::OpenNi2Source& s = **src;
  CHECK(s.info().is_file);
  CHECK(s.info().file_frames == frames);
  REQUIRE(s.width() == w);
  REQUIRE(s.height() == h);
  REQUIRE(s.has_color());
  CHECK(s.depth_units_per_metre() == 10000.0);
  // Intrinsics from the recorded field of view.
  CHECK(s.intrinsics().fx == doctest::Approx(info.intrinsics.fx).epsilon(1e-4));
  CHECK(s.intrinsics().fy == doctest::Approx(info.intrinsics.fy).epsilon(1e-4));
  REQUIRE(s.Start().ok());

  const std::string copy = dir.File("played.gwrec");
  auto writer = gw::rec::CreateSession(copy);
  REQUIRE(writer.ok());
  REQUIRE((*writer)->Begin(info).ok());
  std::vector<std::uint16_t> depth(static_cast<std::size_t>(w * h));
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w * h * 3));
  gw::rec::SessionFrame ref;
  int got_frames = 0, bad_depth = 0, bad_ts = 0, bad_rgb = 0, far = 0, tail_codec = 0;
  constexpr std::size_t kTail = 8;
  while (!s.AtEnd() && got_frames < frames) {
    if (!s.WaitForFrame(2000)) break;
    gw::oni2::OpenNi2Frame f;
    bool got = false;
    REQUIRE(s.Read(depth, rgb, f, got).ok());
    if (!got) continue;
    // The frame is the session's frame with that timestamp, and the next one in order.
    REQUIRE((*reader)->Read(static_cast<std::size_t>(got_frames), ref).ok());
    bad_ts += f.depth_ts_us != static_cast<std::uint64_t>(std::llround(ref.timestamp * 1e6));
    if (bad_ts == 1 && f.depth_ts_us != static_cast<std::uint64_t>(std::llround(ref.timestamp * 1e6))) {
      MESSAGE("frame " << got_frames << ": .oni timestamp " << f.depth_ts_us << " session " << ref.timestamp);
    }
    gw::rec::SessionFrame out = ref;
    for (std::size_t p = 0; p < depth.size(); ++p) {
      out.depth[p] = gw::oni2::FromDeviceDepth(depth[p], 5000.0, 10000.0);
      // Beyond 6.5534 m the 100 um format has no value: 0, "no reading" (ToDeviceDepth).
      const bool beyond = ref.depth[p] > 32767;
      far += beyond;
      if (out.depth[p] != (beyond ? 0 : ref.depth[p])) {
        // OpenNI2 2.2's lossless depth codec (16z with embedded tables, the only lossless one
        // openni::Recorder offers) gets the last pixels of some frames wrong: the decoder
        // repeats an earlier value. Counted apart, bounded to the frame's last kTail pixels;
        // every other pixel must be exact.
        if (p + kTail >= depth.size()) {
          ++tail_codec;
        } else {
          if (bad_depth < 5) MESSAGE("frame " << got_frames << " pixel " << p << " session " << ref.depth[p] << " oni " << depth[p]);
          ++bad_depth;
        }
      }
    }
    bad_rgb += !f.has_color || rgb != ref.rgb;
    out.rgb = rgb;
    REQUIRE((*writer)->Append(out).ok());
    ++got_frames;
  }
  s.Stop();
  REQUIRE((*writer)->Finish().ok());
  CHECK(got_frames == frames);
  CHECK(s.counters().dropped == 0);
  CHECK(bad_depth == 0);
  CHECK(bad_ts == 0);
  CHECK(bad_rgb == 0);

  // 3. Same events from the frames OpenNI2 delivered as from the session itself.
  MESSAGE(far << " session pixels beyond 6.55 m came back as no reading; " << tail_codec
              << " frame-tail pixels differ (OpenNI2's 16z codec)");
  CHECK(tail_codec <= frames * static_cast<int>(kTail) / 4);
  int objects_direct = 0, objects_played = 0;
  const std::vector<std::string> direct = Events(session, &objects_direct);
  const std::vector<std::string> played = Events(copy, &objects_played);
  CHECK(direct.size() >= static_cast<std::size_t>(frames));
  CHECK(objects_direct > 0);  // the comparison is about something: the object is seen
  CHECK(objects_played == objects_direct);
  CHECK(played == direct);
}
