#include "openni2/oni_recorder.h"

#include <OpenNI.h>

#include <chrono>
#include <thread>

#include "openni2/graspwatch_device.h"

namespace gw::oni2 {

Status RecordOni(const RecordOniOptions& o, int* recorded) {
  if (recorded != nullptr) *recorded = 0;
  if (openni::OpenNI::initialize() != openni::STATUS_OK) {
    return Unavailable("openni2: initialize failed: %s", openni::OpenNI::getExtendedError());
  }
  struct Shutdown {
    ~Shutdown() { openni::OpenNI::shutdown(); }
  } shutdown;
  openni::Device dev;
  if (dev.open(o.uri.empty() ? openni::ANY_DEVICE : o.uri.c_str()) != openni::STATUS_OK) {
    return Unavailable("openni2: cannot open %s: %s", o.uri.empty() ? "the first device" : o.uri.c_str(),
                       openni::OpenNI::getExtendedError());
  }
  const bool session = o.uri.rfind(kUriScheme, 0) == 0;
  int frames = o.frames;
  if (session) {
    int n = 0, size = sizeof n;
    if (dev.getProperty(kPropertyFrames, &n, &size) == openni::STATUS_OK && (frames <= 0 || frames > n)) frames = n;
    // Twice real time: the recorder's queue keeps up at this rate on the board. Held (stalled)
    // until the recorder runs, so that the recording starts with the session's first frame.
    (void)dev.setProperty(kPropertySpeed, 2.0f);
    (void)dev.setProperty(kPropertyStall, 1);
  } else if (dev.isFile()) {
    dev.getPlaybackControl()->setRepeatEnabled(false);
  }
  if (frames <= 0 && !dev.isFile()) return InvalidArgument("record: --frames N is required for a live device");
  openni::VideoStream depth, color;
  if (depth.create(dev, openni::SENSOR_DEPTH) != openni::STATUS_OK) {
    return Unavailable("openni2: no depth stream: %s", openni::OpenNI::getExtendedError());
  }
  const openni::PixelFormat fmt =
      o.depth_unit == DepthUnit::k100Micrometre ? openni::PIXEL_FORMAT_DEPTH_100_UM : openni::PIXEL_FORMAT_DEPTH_1_MM;
  openni::VideoMode dm = depth.getVideoMode();
  if (!session && !dev.isFile()) {
    dm.setResolution(o.width, o.height);
    dm.setFps(o.fps);
  }
  dm.setPixelFormat(fmt);
  if (!dev.isFile() && depth.setVideoMode(dm) != openni::STATUS_OK) {
    return InvalidArgument("openni2: depth mode %dx%d@%d %s not offered (graspwatch sensors lists the modes)",
                           dm.getResolutionX(), dm.getResolutionY(), dm.getFps(), PixelFormatName(fmt));
  }
  const bool use_color = o.color && dev.hasSensor(openni::SENSOR_COLOR);
  if (use_color) {
    if (color.create(dev, openni::SENSOR_COLOR) != openni::STATUS_OK) {
      return Unavailable("openni2: colour stream: %s", openni::OpenNI::getExtendedError());
    }
    if (!session && !dev.isFile()) {
      openni::VideoMode cm = color.getVideoMode();
      cm.setResolution(o.width, o.height);
      cm.setFps(o.fps);
      cm.setPixelFormat(openni::PIXEL_FORMAT_RGB888);
      (void)color.setVideoMode(cm);
    }
    if (dev.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR)) {
      (void)dev.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR);
    }
  }
  if (dev.isFile() && frames <= 0) frames = dev.getPlaybackControl()->getNumberOfFrames(depth);
  openni::Recorder rec;
  if (rec.create(o.out.c_str()) != openni::STATUS_OK || rec.attach(depth, false) != openni::STATUS_OK ||
      (use_color && rec.attach(color, false) != openni::STATUS_OK)) {
    return Unavailable("openni2: recorder on %s: %s", o.out.c_str(), openni::OpenNI::getExtendedError());
  }
  if (depth.start() != openni::STATUS_OK || (use_color && color.start() != openni::STATUS_OK)) {
    return Unavailable("openni2: streams do not start: %s", openni::OpenNI::getExtendedError());
  }
  if (rec.start() != openni::STATUS_OK) return Unavailable("openni2: recorder: %s", openni::OpenNI::getExtendedError());
  if (session) {
    // Recorder::start hands over to the recorder's thread: a frame at once could be missed.
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    (void)dev.setProperty(kPropertyStall, 0);
  }
  // Count the depth frames as they come (the recorder takes them on its own thread).
  openni::VideoStream* ds[] = {&depth};
  openni::VideoFrameRef f;
  int n = 0;
  Status st;
  while (n < frames) {
    int which = -1;
    if (openni::OpenNI::waitForAnyStream(ds, 1, &which, o.timeout_ms) != openni::STATUS_OK) {
      if (session) {
        int delivered = 0, size = sizeof delivered;
        if (dev.getProperty(kPropertyDelivered, &delivered, &size) == openni::STATUS_OK && delivered >= frames) break;
      }
      if (dev.isFile()) break;
      st = Unavailable("record: no frame for %d ms after %d frames", o.timeout_ms, n);
      break;
    }
    if (depth.readFrame(&f) == openni::STATUS_OK) ++n;
  }
  if (session) {
    int delivered = 0, size = sizeof delivered;
    if (dev.getProperty(kPropertyDelivered, &delivered, &size) == openni::STATUS_OK) n = delivered;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the recorder's queue drains
  rec.stop();
  rec.destroy();
  depth.stop();
  if (use_color) color.stop();
  if (dev.isFile()) dev.close();  // before the streams' destroy: see ~OpenNi2Source (libOniFile's player thread)
  depth.destroy();
  color.destroy();
  dev.close();
  if (recorded != nullptr) *recorded = n;
  return st;
}

}  // namespace gw::oni2
