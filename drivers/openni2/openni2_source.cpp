#include "openni2/openni2_source.h"

#include <OpenNI.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <thread>

#include "core/frame_ring.h"

namespace gw::oni2 {
namespace {

bool EndsWith(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

const char* SensorName(openni::SensorType t) {
  switch (t) {
    case openni::SENSOR_DEPTH: return "depth";
    case openni::SENSOR_COLOR: return "color";
    case openni::SENSOR_IR: return "ir";
  }
  return "?";
}

std::string ModeText(openni::SensorType t, const openni::VideoMode& m) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s %dx%d@%d %s", SensorName(t), m.getResolutionX(), m.getResolutionY(), m.getFps(),
                PixelFormatName(m.getPixelFormat()));
  return buf;
}

OpenNi2DeviceInfo ToInfo(const openni::DeviceInfo& d) {
  OpenNi2DeviceInfo out;
  out.uri = d.getUri();
  out.vendor = d.getVendor();
  out.name = d.getName();
  out.usb_vendor_id = d.getUsbVendorId();
  out.usb_product_id = d.getUsbProductId();
  return out;
}

// OpenNI2 is reference counted (initialize / shutdown pairs); this keeps one reference.
struct OpenNiRef {
  openni::Status rc;
  OpenNiRef() : rc(openni::OpenNI::initialize()) {}
  ~OpenNiRef() {
    if (rc == openni::STATUS_OK) openni::OpenNI::shutdown();
  }
};

}  // namespace

const char* PixelFormatName(int format) {
  switch (format) {
    case openni::PIXEL_FORMAT_DEPTH_1_MM: return "DEPTH_1_MM";
    case openni::PIXEL_FORMAT_DEPTH_100_UM: return "DEPTH_100_UM";
    case openni::PIXEL_FORMAT_SHIFT_9_2: return "SHIFT_9_2";
    case openni::PIXEL_FORMAT_SHIFT_9_3: return "SHIFT_9_3";
    case openni::PIXEL_FORMAT_RGB888: return "RGB888";
    case openni::PIXEL_FORMAT_YUV422: return "YUV422";
    case openni::PIXEL_FORMAT_GRAY8: return "GRAY8";
    case openni::PIXEL_FORMAT_GRAY16: return "GRAY16";
    case openni::PIXEL_FORMAT_JPEG: return "JPEG";
    case openni::PIXEL_FORMAT_YUYV: return "YUYV";
  }
  return "?";
}

struct OpenNi2Source::Impl {
  OpenNiRef ref;
  openni::Device device;
  openni::VideoStream depth, color;
  bool use_color = false;
  bool is_file = false;
  bool lossless = false;
  int file_frames = 0;
  int wait_timeout_ms = 100;
  std::size_t pixels = 0;

  std::mutex mu;  // guards ring, meta and the counters below; never held during a copy
  std::condition_variable cv;
  FrameRing ring;
  std::vector<std::uint16_t> depth_slots;
  std::vector<std::uint8_t> rgb_slots;
  std::vector<OpenNi2Frame> meta;
  std::uint64_t sequence = 0;
  std::uint64_t read_errors = 0, wait_timeouts = 0, restarts = 0;
  bool eof = false;

  std::atomic<bool> running{false};
  std::thread thread;

  void Loop();
  bool CopyFrame(const openni::VideoFrameRef& f, int bpp, std::uint8_t* dst);
};

bool OpenNi2Source::Impl::CopyFrame(const openni::VideoFrameRef& f, int bpp, std::uint8_t* dst) {
  const int w = f.getWidth(), h = f.getHeight();
  if (!f.isValid() || static_cast<std::size_t>(w) * static_cast<std::size_t>(h) != pixels) return false;
  const auto row = static_cast<std::size_t>(w * bpp);
  const auto stride = static_cast<std::size_t>(f.getStrideInBytes());
  if (stride < row || f.getDataSize() < static_cast<int>(stride * static_cast<std::size_t>(h - 1) + row)) return false;
  const auto* src = static_cast<const std::uint8_t*>(f.getData());
  for (int y = 0; y < h; ++y) std::memcpy(dst + row * static_cast<std::size_t>(y), src + stride * static_cast<std::size_t>(y), row);
  return true;
}

void OpenNi2Source::Impl::Loop() {
  openni::VideoFrameRef d, c;
  openni::VideoStream* ds[] = {&depth};
  openni::VideoStream* cs[] = {&color};
  while (running.load()) {
    int which = -1;
    if (openni::OpenNI::waitForAnyStream(ds, 1, &which, wait_timeout_ms) != openni::STATUS_OK) {
      std::lock_guard<std::mutex> lock(mu);
      ++wait_timeouts;
      // A file that has played through delivers no more (repeat is off).
      if (is_file && static_cast<int>(sequence) >= file_frames) {
        eof = true;
        cv.notify_all();
      }
      continue;
    }
    if (depth.readFrame(&d) != openni::STATUS_OK) {
      std::lock_guard<std::mutex> lock(mu);
      ++read_errors;
      continue;
    }
    bool have_color = false;
    if (use_color && openni::OpenNI::waitForAnyStream(cs, 1, &which, wait_timeout_ms) == openni::STATUS_OK &&
        color.readFrame(&c) == openni::STATUS_OK) {
      have_color = true;
    }
    int slot;
    {
      std::unique_lock<std::mutex> lock(mu);
      if (lossless) {
        cv.wait(lock, [&] { return !running.load() || ring.queued() < ring.slots() - 1; });
      }
      slot = ring.BeginWrite();
    }
    if (slot == FrameRing::kNoSlot) continue;
    const auto s = static_cast<std::size_t>(slot);
    bool ok = CopyFrame(d, 2, reinterpret_cast<std::uint8_t*>(depth_slots.data() + s * pixels));
    if (ok && have_color) have_color = CopyFrame(c, 3, rgb_slots.data() + s * pixels * 3);
    std::lock_guard<std::mutex> lock(mu);
    if (!ok) {
      ring.AbortWrite(slot);
      ++read_errors;
      continue;
    }
    OpenNi2Frame& m = meta[s];
    m.sequence = sequence++;
    m.depth_ts_us = d.getTimestamp();
    m.color_ts_us = have_color ? c.getTimestamp() : 0;
    m.device_index = d.getFrameIndex();
    m.has_color = have_color;
    ring.CommitWrite(slot);
    if (is_file && static_cast<int>(sequence) >= file_frames) eof = true;
    cv.notify_all();
  }
}

OpenNi2Source::OpenNi2Source() : impl_(std::make_unique<Impl>()) {}

OpenNi2Source::~OpenNi2Source() {
  Stop();
  // OpenNI2's file player (libOniFile) walks its stream list on its own thread without a lock
  // while a stream's destroy unlinks and deletes it from that list: destroying a stream of an
  // open file device races the thread (SIGSEGV in libOniFile, ~1 in 40 runs of `graspwatch
  // run --sensor FILE.oni` on a loaded machine). Closing the device first stops and joins the
  // player thread; the streams' destroy then leaves the driver alone (OpenNI2's core calls the
  // driver's destroyStream only while the device is open). Device::close is idempotent.
  if (impl_->is_file) impl_->device.close();
  impl_->depth.destroy();
  impl_->color.destroy();
  impl_->device.close();
}

Result<std::unique_ptr<OpenNi2Source>> OpenNi2Source::Open(const OpenNi2Options& o) {
  if (o.width <= 0 || o.height <= 0 || o.fps <= 0) {
    return InvalidArgument("openni2: video mode %dx%d@%d", o.width, o.height, o.fps);
  }
  if (!(o.playback_speed > 0.0f || o.playback_speed == -1.0f)) {
    return InvalidArgument("openni2: playback speed %g (> 0, or -1 as fast as read)", static_cast<double>(o.playback_speed));
  }
  std::unique_ptr<OpenNi2Source> src(new OpenNi2Source());
  Impl& im = *src->impl_;
  if (im.ref.rc != openni::STATUS_OK) {
    return Unavailable("openni2: initialize failed: %s", openni::OpenNI::getExtendedError());
  }
  const char* uri = o.uri.empty() ? openni::ANY_DEVICE : o.uri.c_str();
  if (im.device.open(uri) != openni::STATUS_OK) {
    return Unavailable("openni2: cannot open %s: %s", o.uri.empty() ? "the first device" : o.uri.c_str(),
                       openni::OpenNI::getExtendedError());
  }
  src->info_ = ToInfo(im.device.getDeviceInfo());
  im.is_file = im.device.isFile() || EndsWith(o.uri, ".oni");
  src->info_.is_file = im.is_file;
  im.wait_timeout_ms = o.wait_timeout_ms;
  im.lossless = o.lossless;

  if (im.depth.create(im.device, openni::SENSOR_DEPTH) != openni::STATUS_OK) {
    return Unavailable("openni2: %s has no depth stream: %s", src->info_.uri.c_str(), openni::OpenNI::getExtendedError());
  }
  const openni::PixelFormat want_depth =
      o.depth_unit == DepthUnit::k100Micrometre ? openni::PIXEL_FORMAT_DEPTH_100_UM : openni::PIXEL_FORMAT_DEPTH_1_MM;
  auto pick = [&](openni::VideoStream& s, openni::SensorType t, openni::PixelFormat f) -> Status {
    const auto& modes = s.getSensorInfo().getSupportedVideoModes();
    std::string offered;
    for (int i = 0; i < modes.getSize(); ++i) {
      const openni::VideoMode& m = modes[i];
      if (m.getResolutionX() == o.width && m.getResolutionY() == o.height && m.getFps() == o.fps && m.getPixelFormat() == f) {
        if (s.setVideoMode(m) != openni::STATUS_OK) {
          return Unavailable("openni2: setVideoMode %s: %s", ModeText(t, m).c_str(), openni::OpenNI::getExtendedError());
        }
        return Status::Ok();
      }
      offered += (offered.empty() ? "" : ", ") + ModeText(t, m);
    }
    openni::VideoMode w;
    w.setResolution(o.width, o.height);
    w.setFps(o.fps);
    w.setPixelFormat(f);
    return InvalidArgument("openni2: no %s; offers %s", ModeText(t, w).c_str(), offered.c_str());
  };
  // A file keeps the mode it was recorded in.
  if (!im.is_file) GW_RETURN_IF_ERROR(pick(im.depth, openni::SENSOR_DEPTH, want_depth));
  const openni::VideoMode dm = im.depth.getVideoMode();
  if (dm.getPixelFormat() == openni::PIXEL_FORMAT_DEPTH_1_MM) {
    src->depth_units_ = 1000.0;
  } else if (dm.getPixelFormat() == openni::PIXEL_FORMAT_DEPTH_100_UM) {
    src->depth_units_ = 10000.0;
  } else {
    return InvalidArgument("openni2: depth pixel format %s (DEPTH_1_MM or DEPTH_100_UM)", PixelFormatName(dm.getPixelFormat()));
  }
  src->width_ = dm.getResolutionX();
  src->height_ = dm.getResolutionY();
  im.pixels = static_cast<std::size_t>(src->width_) * static_cast<std::size_t>(src->height_);

  if (o.color && im.device.hasSensor(openni::SENSOR_COLOR)) {
    if (im.color.create(im.device, openni::SENSOR_COLOR) != openni::STATUS_OK) {
      return Unavailable("openni2: colour stream of %s: %s", src->info_.uri.c_str(), openni::OpenNI::getExtendedError());
    }
    if (!im.is_file) GW_RETURN_IF_ERROR(pick(im.color, openni::SENSOR_COLOR, openni::PIXEL_FORMAT_RGB888));
    const openni::VideoMode cm = im.color.getVideoMode();
    if (cm.getPixelFormat() != openni::PIXEL_FORMAT_RGB888 || cm.getResolutionX() != src->width_ ||
        cm.getResolutionY() != src->height_) {
      return InvalidArgument("openni2: colour %s, depth %dx%d (RGB888 at the depth resolution)",
                             ModeText(openni::SENSOR_COLOR, cm).c_str(), src->width_, src->height_);
    }
    im.use_color = true;
    src->has_color_ = true;
  }
  if (o.registration && im.use_color &&
      im.device.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR)) {
    src->info_.registered =
        im.device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR) == openni::STATUS_OK;
  }
  if (o.frame_sync && im.use_color) src->info_.synced = im.device.setDepthColorSyncEnabled(true) == openni::STATUS_OK;

  if (im.is_file) {
    openni::PlaybackControl* pc = im.device.getPlaybackControl();
    if (pc == nullptr) return Unavailable("openni2: %s: no playback control", o.uri.c_str());
    if (pc->setSpeed(o.playback_speed) != openni::STATUS_OK || pc->setRepeatEnabled(false) != openni::STATUS_OK) {
      return Unavailable("openni2: %s: playback control: %s", o.uri.c_str(), openni::OpenNI::getExtendedError());
    }
    im.file_frames = pc->getNumberOfFrames(im.depth);
    src->info_.file_frames = im.file_frames;
  }

  if (o.intrinsics) {
    src->intrinsics_ = *o.intrinsics;
  } else {
    const double hfov = static_cast<double>(im.depth.getHorizontalFieldOfView());
    const double vfov = static_cast<double>(im.depth.getVerticalFieldOfView());
    if (!(hfov > 0.0 && hfov < M_PI && vfov > 0.0 && vfov < M_PI)) {
      return Unavailable("openni2: %s reports no field of view (%g x %g rad): give the intrinsics",
                         src->info_.uri.c_str(), hfov, vfov);
    }
    Intrinsics& k = src->intrinsics_;
    k.width = static_cast<std::uint16_t>(src->width_);
    k.height = static_cast<std::uint16_t>(src->height_);
    k.fx = static_cast<float>(src->width_ / (2.0 * std::tan(hfov / 2.0)));
    k.fy = static_cast<float>(src->height_ / (2.0 * std::tan(vfov / 2.0)));
    k.cx = static_cast<float>((src->width_ - 1) / 2.0);
    k.cy = static_cast<float>((src->height_ - 1) / 2.0);
  }

  GW_RETURN_IF_ERROR(im.ring.Init(o.ring_slots));
  const auto slots = static_cast<std::size_t>(o.ring_slots);
  im.depth_slots.assign(slots * im.pixels, 0);
  if (im.use_color) im.rgb_slots.assign(slots * im.pixels * 3, 0);
  im.meta.assign(slots, OpenNi2Frame{});
  return src;
}

Status OpenNi2Source::Start() {
  Impl& im = *impl_;
  if (im.running.load()) return Status::Ok();
  if (im.depth.start() != openni::STATUS_OK) {
    return Unavailable("openni2: depth stream of %s does not start: %s", info_.uri.c_str(), openni::OpenNI::getExtendedError());
  }
  if (im.use_color && im.color.start() != openni::STATUS_OK) {
    im.depth.stop();
    return Unavailable("openni2: colour stream of %s does not start: %s", info_.uri.c_str(), openni::OpenNI::getExtendedError());
  }
  im.running.store(true);
  im.thread = std::thread([&im] { im.Loop(); });
  return Status::Ok();
}

void OpenNi2Source::Stop() {
  Impl& im = *impl_;
  if (!im.running.exchange(false)) return;
  {
    std::lock_guard<std::mutex> lock(im.mu);  // wakes a lossless wait for a free slot
  }
  im.cv.notify_all();
  im.thread.join();
  im.depth.stop();
  if (im.use_color) im.color.stop();
}

Status OpenNi2Source::RestartStreams() {
  Stop();
  {
    std::lock_guard<std::mutex> lock(impl_->mu);
    ++impl_->restarts;
  }
  return Start();
}

Status OpenNi2Source::Read(std::span<std::uint16_t> depth, std::span<std::uint8_t> rgb, OpenNi2Frame& frame, bool& got,
                           bool newest) {
  Impl& im = *impl_;
  got = false;
  if (depth.size() != im.pixels || (!rgb.empty() && rgb.size() != im.pixels * 3)) {
    return InvalidArgument("openni2: read into %zu depth / %zu rgb values, frames are %dx%d", depth.size(), rgb.size(),
                           width_, height_);
  }
  int slot;
  {
    std::lock_guard<std::mutex> lock(im.mu);
    slot = newest ? im.ring.BeginReadNewest() : im.ring.BeginRead();
    if (slot == FrameRing::kNoSlot) return Status::Ok();
    frame = im.meta[static_cast<std::size_t>(slot)];
  }
  const auto s = static_cast<std::size_t>(slot);
  std::memcpy(depth.data(), im.depth_slots.data() + s * im.pixels, im.pixels * sizeof(std::uint16_t));
  if (!rgb.empty()) {
    if (frame.has_color) {
      std::memcpy(rgb.data(), im.rgb_slots.data() + s * im.pixels * 3, im.pixels * 3);
    } else {
      std::memset(rgb.data(), 0, rgb.size());
    }
  }
  {
    std::lock_guard<std::mutex> lock(im.mu);
    im.ring.EndRead(slot);
  }
  if (im.lossless) im.cv.notify_all();
  got = true;
  return Status::Ok();
}

bool OpenNi2Source::WaitForFrame(int timeout_ms) {
  Impl& im = *impl_;
  std::unique_lock<std::mutex> lock(im.mu);
  return im.cv.wait_for(lock, std::chrono::milliseconds(timeout_ms), [&] { return im.ring.queued() > 0 || im.eof; }) &&
         im.ring.queued() > 0;
}

bool OpenNi2Source::AtEnd() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  return impl_->eof && impl_->ring.queued() == 0;
}

Status OpenNi2Source::SetDeviceProperty(int id, const void* data, int size) {
  if (impl_->device.setProperty(id, data, size) != openni::STATUS_OK) {
    return Unavailable("openni2: %s: property 0x%x: %s", info_.uri.c_str(), static_cast<unsigned>(id),
                       openni::OpenNI::getExtendedError());
  }
  return Status::Ok();
}

OpenNi2Counters OpenNi2Source::counters() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  OpenNi2Counters c;
  c.acquired = impl_->ring.committed();
  c.dropped = impl_->ring.dropped();
  c.skipped = impl_->ring.skipped();
  c.read_errors = impl_->read_errors;
  c.wait_timeouts = impl_->wait_timeouts;
  c.stream_restarts = impl_->restarts;
  return c;
}

Result<std::vector<OpenNi2Listing>> ListOpenNi2Devices() {
  OpenNiRef ref;
  if (ref.rc != openni::STATUS_OK) return Unavailable("openni2: initialize failed: %s", openni::OpenNI::getExtendedError());
  openni::Array<openni::DeviceInfo> list;
  openni::OpenNI::enumerateDevices(&list);
  std::vector<OpenNi2Listing> out;
  for (int i = 0; i < list.getSize(); ++i) {
    OpenNi2Listing l;
    l.device = ToInfo(list[i]);
    openni::Device d;
    if (d.open(list[i].getUri()) == openni::STATUS_OK) {
      for (openni::SensorType t : {openni::SENSOR_DEPTH, openni::SENSOR_COLOR, openni::SENSOR_IR}) {
        const openni::SensorInfo* si = d.getSensorInfo(t);
        if (si == nullptr) continue;
        const auto& modes = si->getSupportedVideoModes();
        for (int m = 0; m < modes.getSize(); ++m) l.modes.push_back(ModeText(t, modes[m]));
      }
      d.close();
    } else {
      l.modes.push_back(std::string("(cannot open: ") + openni::OpenNI::getExtendedError() + ")");
    }
    out.push_back(std::move(l));
  }
  return out;
}

}  // namespace gw::oni2
