// The graspwatch OpenNI2 plugin through OpenNI2 itself (libOpenNI2 loads it from the build
// tree's runtime folder): device info, sensors and video modes, frame contents against the
// session (depth rounded to 1 mm by an integer reference, exact at 100 um), timestamps, FOV.
#include "openni2/graspwatch_device.h"

#include <OpenNI.h>
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

#include "openni2/oni_test_util.h"

namespace {

using gw::oni2::testing::SyntheticFrame;
using gw::oni2::testing::SyntheticInfo;
using gw::oni2::testing::TempDir;

struct OpenNi {
  OpenNi() { REQUIRE_MESSAGE(openni::OpenNI::initialize() == openni::STATUS_OK, openni::OpenNI::getExtendedError()); }
  ~OpenNi() { openni::OpenNI::shutdown(); }
};

// Integer reference of the 1 mm conversion for scale 5000: round(raw / 5), halves up.
std::uint16_t Mm(std::uint16_t raw) { return static_cast<std::uint16_t>((raw + 2) / 5); }

}  // namespace

TEST_CASE("graspwatch_device: conversions") {
  CHECK(gw::oni2::ToDeviceDepth(0, 5000.0, 1000.0) == 0);
  for (int raw = 0; raw <= 65535; raw += 1) {
    const auto r = static_cast<std::uint16_t>(raw);
    REQUIRE(gw::oni2::ToDeviceDepth(r, 5000.0, 1000.0) == Mm(r));
    if (raw <= 32767) {
      REQUIRE(gw::oni2::ToDeviceDepth(r, 5000.0, 10000.0) == 2 * raw);
      REQUIRE(gw::oni2::FromDeviceDepth(static_cast<std::uint16_t>(2 * raw), 5000.0, 10000.0) == r);
    }
  }
  CHECK(gw::oni2::ToDeviceDepth(32767, 5000.0, 10000.0) == 65534);
  CHECK(gw::oni2::ToDeviceDepth(32768, 5000.0, 10000.0) == 0);  // beyond 6.5534 m: no reading
  CHECK(gw::oni2::ToDeviceDepth(65535, 5000.0, 1000.0) == 13107);
}

TEST_CASE("graspwatch_device: a session as an OpenNI2 device, frame by frame") {
  TempDir dir("oni_dev");
  const std::string path = dir.File("s.gwrec");
  constexpr std::uint16_t kW = 32, kH = 24;
  constexpr int kFrames = 5;
  REQUIRE(gw::oni2::testing::WriteSyntheticSession(path, kW, kH, kFrames).ok());
  const gw::rec::SessionInfo info = SyntheticInfo(kW, kH, kFrames);

  OpenNi oni;
  openni::Device dev;
  const std::string uri = std::string(gw::oni2::kUriScheme) + path;
  REQUIRE_MESSAGE(dev.open(uri.c_str()) == openni::STATUS_OK, openni::OpenNI::getExtendedError());
  CHECK(std::string(dev.getDeviceInfo().getVendor()) == "graspwatch");
  CHECK(std::string(dev.getDeviceInfo().getUri()) == uri);
  REQUIRE(dev.hasSensor(openni::SENSOR_DEPTH));
  REQUIRE(dev.hasSensor(openni::SENSOR_COLOR));
  CHECK_FALSE(dev.hasSensor(openni::SENSOR_IR));
  const auto& modes = dev.getSensorInfo(openni::SENSOR_DEPTH)->getSupportedVideoModes();
  REQUIRE(modes.getSize() == 2);
  CHECK(modes[0].getPixelFormat() == openni::PIXEL_FORMAT_DEPTH_1_MM);
  CHECK(modes[1].getPixelFormat() == openni::PIXEL_FORMAT_DEPTH_100_UM);
  CHECK(modes[0].getResolutionX() == kW);
  CHECK(modes[0].getResolutionY() == kH);
  CHECK(modes[0].getFps() == 30);
  int frames = 0, size = sizeof frames;
  REQUIRE(dev.getProperty(gw::oni2::kPropertyFrames, &frames, &size) == openni::STATUS_OK);
  CHECK(frames == kFrames);
  CHECK(dev.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR));
  CHECK(dev.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR) == openni::STATUS_OK);
  for (const bool fine : {false, true}) {
    CAPTURE(fine);
    openni::VideoStream depth;
    REQUIRE(depth.create(dev, openni::SENSOR_DEPTH) == openni::STATUS_OK);
    REQUIRE(depth.setVideoMode(modes[fine ? 1 : 0]) == openni::STATUS_OK);
    CHECK(depth.getHorizontalFieldOfView() == doctest::Approx(2.0 * std::atan(kW / (2.0 * 50.0))).epsilon(1e-6));
    CHECK(depth.getVerticalFieldOfView() == doctest::Approx(2.0 * std::atan(kH / (2.0 * 52.0))).epsilon(1e-6));
    const int on = 1, one = 1;
    REQUIRE(dev.setProperty(gw::oni2::kPropertyStall, on) == openni::STATUS_OK);
    REQUIRE(depth.start() == openni::STATUS_OK);
    int last = -1;
    for (int i = 0; i < kFrames; ++i) {
      // One frame at a time: OpenNI2 keeps only the newest, and the reader may be slow (ASan).
      REQUIRE(dev.setProperty(gw::oni2::kPropertyStep, one) == openni::STATUS_OK);
      openni::VideoStream* s[] = {&depth};
      int which = -1;
      REQUIRE(openni::OpenNI::waitForAnyStream(s, 1, &which, 2000) == openni::STATUS_OK);
      openni::VideoFrameRef f;
      REQUIRE(depth.readFrame(&f) == openni::STATUS_OK);
      const int index = f.getFrameIndex();
      REQUIRE(index >= 0);
      REQUIRE(index < kFrames);
      CHECK(index > last);
      last = index;
      const gw::rec::SessionFrame ref = SyntheticFrame(info, static_cast<std::size_t>(index));
      CHECK(f.getTimestamp() == static_cast<std::uint64_t>(std::llround(ref.timestamp * 1e6)));
      REQUIRE(f.getWidth() == kW);
      REQUIRE(f.getHeight() == kH);
      CHECK(f.getVideoMode().getPixelFormat() == modes[fine ? 1 : 0].getPixelFormat());
      const auto* px = static_cast<const std::uint16_t*>(f.getData());
      int bad = 0;
      for (std::size_t p = 0; p < ref.depth.size(); ++p) {
        const std::uint32_t want = fine ? 2u * ref.depth[p] : Mm(ref.depth[p]);
        bad += px[p] != want;
      }
      CHECK(bad == 0);
      if (last == kFrames - 1) break;
    }
    CHECK(last == kFrames - 1);
    depth.stop();
    depth.destroy();
    // The session plays once: the second pass needs repeat on.
    const int repeat = 1;
    REQUIRE(dev.setProperty(gw::oni2::kPropertyRepeat, repeat) == openni::STATUS_OK);
  }
  dev.close();
}

TEST_CASE("graspwatch_device: colour frames carry the session's RGB") {
  TempDir dir("oni_dev");
  const std::string path = dir.File("s.gwrec");
  REQUIRE(gw::oni2::testing::WriteSyntheticSession(path, 16, 12, 3).ok());
  const gw::rec::SessionInfo info = SyntheticInfo(16, 12, 3);
  OpenNi oni;
  openni::Device dev;
  REQUIRE(dev.open((std::string(gw::oni2::kUriScheme) + path).c_str()) == openni::STATUS_OK);
  const int on = 1, off = 0;
  REQUIRE(dev.setProperty(gw::oni2::kPropertyStall, on) == openni::STATUS_OK);
  openni::VideoStream color;
  REQUIRE(color.create(dev, openni::SENSOR_COLOR) == openni::STATUS_OK);
  CHECK(color.getVideoMode().getPixelFormat() == openni::PIXEL_FORMAT_RGB888);
  REQUIRE(color.start() == openni::STATUS_OK);
  REQUIRE(dev.setProperty(gw::oni2::kPropertyStall, off) == openni::STATUS_OK);
  openni::VideoStream* s[] = {&color};
  int which = -1;
  REQUIRE(openni::OpenNI::waitForAnyStream(s, 1, &which, 2000) == openni::STATUS_OK);
  openni::VideoFrameRef f;
  REQUIRE(color.readFrame(&f) == openni::STATUS_OK);
  const gw::rec::SessionFrame ref = SyntheticFrame(info, static_cast<std::size_t>(f.getFrameIndex()));
  REQUIRE(f.getDataSize() == static_cast<int>(ref.rgb.size()));
  CHECK(std::memcmp(f.getData(), ref.rgb.data(), ref.rgb.size()) == 0);
  color.stop();
  color.destroy();
  dev.close();
}

TEST_CASE("graspwatch_device: an unreadable session is not a device") {
  OpenNi oni;
  openni::Device dev;
  CHECK(dev.open("graspwatch:///nonexistent/session.gwrec") != openni::STATUS_OK);
}
