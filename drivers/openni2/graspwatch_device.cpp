// The graspwatch OpenNI2 driver plugin: see graspwatch_device.h for what it serves and how
// OpenNI2 finds it. Host side (drivers/): it may allocate while opening a session; the frame
// loop reuses OpenNI2's frame buffers (acquireFrame) and the session reader's views.
#include "openni2/graspwatch_device.h"

#include <Driver/OniDriverAPI.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "recording/session.h"

namespace gw::oni2 {
namespace {

using Clock = std::chrono::steady_clock;

void CopyName(char (&dst)[ONI_MAX_STR], const std::string& s) {
  std::snprintf(dst, sizeof dst, "%s", s.c_str());
}

class SessionDevice;

class SessionStream final : public oni::driver::StreamBase {
 public:
  SessionStream(SessionDevice& device, OniSensorType type, std::vector<OniVideoMode> modes, float hfov, float vfov)
      : device_(device), type_(type), modes_(std::move(modes)), mode_(modes_.front()), hfov_(hfov), vfov_(vfov) {}

  OniStatus start() override;
  void stop() override;

  OniStatus setProperty(int id, const void* data, int size) override {
    if (id == ONI_STREAM_PROPERTY_VIDEO_MODE && size == static_cast<int>(sizeof(OniVideoMode))) {
      const auto* m = static_cast<const OniVideoMode*>(data);
      for (const OniVideoMode& s : modes_) {
        if (s.pixelFormat == m->pixelFormat && s.resolutionX == m->resolutionX && s.resolutionY == m->resolutionY &&
            s.fps == m->fps) {
          std::lock_guard<std::mutex> lock(mu_);
          mode_ = s;
          return ONI_STATUS_OK;
        }
      }
      return ONI_STATUS_NOT_SUPPORTED;
    }
    if (id == ONI_STREAM_PROPERTY_MIRRORING && size == static_cast<int>(sizeof(OniBool))) {
      return *static_cast<const OniBool*>(data) ? ONI_STATUS_NOT_SUPPORTED : ONI_STATUS_OK;
    }
    return ONI_STATUS_NOT_SUPPORTED;
  }

  OniStatus getProperty(int id, void* data, int* size) override {
    auto put = [&](const auto& v) {
      if (*size < static_cast<int>(sizeof v)) return ONI_STATUS_BAD_PARAMETER;
      std::memcpy(data, &v, sizeof v);
      *size = static_cast<int>(sizeof v);
      return ONI_STATUS_OK;
    };
    switch (id) {
      case ONI_STREAM_PROPERTY_VIDEO_MODE: return put(mode());
      case ONI_STREAM_PROPERTY_HORIZONTAL_FOV: return put(hfov_);
      case ONI_STREAM_PROPERTY_VERTICAL_FOV: return put(vfov_);
      case ONI_STREAM_PROPERTY_MIRRORING: return put(OniBool{FALSE});
      case ONI_STREAM_PROPERTY_STRIDE: return put(mode().resolutionX * BytesPerPixel(mode().pixelFormat));
      case ONI_STREAM_PROPERTY_CROPPING: {
        OniCropping c{};
        c.enabled = FALSE;
        return put(c);
      }
      case ONI_STREAM_PROPERTY_MIN_VALUE:
        if (type_ != ONI_SENSOR_DEPTH) return ONI_STATUS_NOT_SUPPORTED;
        return put(0);
      case ONI_STREAM_PROPERTY_MAX_VALUE:
        if (type_ != ONI_SENSOR_DEPTH) return ONI_STATUS_NOT_SUPPORTED;
        return put(65534);
      default: return ONI_STATUS_NOT_SUPPORTED;
    }
  }

  OniBool isPropertySupported(int id) override {
    switch (id) {
      case ONI_STREAM_PROPERTY_VIDEO_MODE:
      case ONI_STREAM_PROPERTY_HORIZONTAL_FOV:
      case ONI_STREAM_PROPERTY_VERTICAL_FOV:
      case ONI_STREAM_PROPERTY_MIRRORING:
      case ONI_STREAM_PROPERTY_STRIDE:
      case ONI_STREAM_PROPERTY_CROPPING: return TRUE;
      case ONI_STREAM_PROPERTY_MIN_VALUE:
      case ONI_STREAM_PROPERTY_MAX_VALUE: return type_ == ONI_SENSOR_DEPTH ? TRUE : FALSE;
      default: return FALSE;
    }
  }

  int getRequiredFrameSize() override {
    const OniVideoMode m = mode();
    return m.resolutionX * m.resolutionY * BytesPerPixel(m.pixelFormat);
  }

  static int BytesPerPixel(OniPixelFormat f) { return f == ONI_PIXEL_FORMAT_RGB888 ? 3 : 2; }

  OniVideoMode mode() {
    std::lock_guard<std::mutex> lock(mu_);
    return mode_;
  }
  OniSensorType type() const { return type_; }

  /// One session frame into one OpenNI2 frame (called on the device's thread).
  void Deliver(const rec::FrameView& v, double depth_scale, std::uint64_t ts_us) {
    const OniVideoMode m = mode();
    const std::size_t pixels = static_cast<std::size_t>(m.resolutionX) * static_cast<std::size_t>(m.resolutionY);
    if (type_ == ONI_SENSOR_DEPTH ? v.depth.size() != pixels : v.rgb.size() != pixels * 3) return;
    OniFrame* f = getServices().acquireFrame();
    if (f == nullptr) return;
    f->sensorType = type_;
    f->timestamp = ts_us;
    f->frameIndex = static_cast<int>(v.index);
    f->width = m.resolutionX;
    f->height = m.resolutionY;
    f->videoMode = m;
    f->croppingEnabled = FALSE;
    f->cropOriginX = 0;
    f->cropOriginY = 0;
    f->stride = m.resolutionX * BytesPerPixel(m.pixelFormat);
    f->dataSize = static_cast<int>(pixels) * BytesPerPixel(m.pixelFormat);
    if (type_ == ONI_SENSOR_DEPTH) {
      const double unit = m.pixelFormat == ONI_PIXEL_FORMAT_DEPTH_100_UM ? kUnitsPerMetre100Um : kUnitsPerMetre1Mm;
      auto* out = static_cast<std::uint16_t*>(f->data);
      for (std::size_t i = 0; i < pixels; ++i) out[i] = ToDeviceDepth(v.depth[i], depth_scale, unit);
    } else {
      std::memcpy(f->data, v.rgb.data(), pixels * 3);
    }
    raiseNewFrame(f);
    getServices().releaseFrame(f);
  }

 private:
  SessionDevice& device_;
  OniSensorType type_;
  std::vector<OniVideoMode> modes_;
  std::mutex mu_;
  OniVideoMode mode_;
  float hfov_, vfov_;
};

class SessionDevice final : public oni::driver::DeviceBase {
 public:
  SessionDevice(std::unique_ptr<rec::SessionReader> reader) : reader_(std::move(reader)) {
    const rec::SessionInfo& info = reader_->info();
    const Intrinsics& k = info.intrinsics;
    hfov_ = static_cast<float>(2.0 * std::atan(static_cast<double>(k.width) / (2.0 * static_cast<double>(k.fx))));
    vfov_ = static_cast<float>(2.0 * std::atan(static_cast<double>(k.height) / (2.0 * static_cast<double>(k.fy))));
    fps_ = 30;
    if (info.frames > 1) {
      rec::FrameView a, b;
      if (reader_->View(0, a).ok()) {
        const double t0 = a.timestamp;
        if (reader_->View(info.frames - 1, b).ok() && b.timestamp > t0) {
          fps_ = std::max(1, static_cast<int>(std::lround(static_cast<double>(info.frames - 1) / (b.timestamp - t0))));
        }
      }
    }
    auto mode = [&](OniPixelFormat f) {
      OniVideoMode m{};
      m.pixelFormat = f;
      m.resolutionX = k.width;
      m.resolutionY = k.height;
      m.fps = fps_;
      return m;
    };
    depth_modes_ = {mode(ONI_PIXEL_FORMAT_DEPTH_1_MM), mode(ONI_PIXEL_FORMAT_DEPTH_100_UM)};
    color_modes_ = {mode(ONI_PIXEL_FORMAT_RGB888)};
    sensors_.push_back({ONI_SENSOR_DEPTH, static_cast<int>(depth_modes_.size()), depth_modes_.data()});
    if (info.has_rgb) sensors_.push_back({ONI_SENSOR_COLOR, 1, color_modes_.data()});
    thread_ = std::thread([this] { Loop(); });
  }

  ~SessionDevice() override {
    {
      std::lock_guard<std::mutex> lock(mu_);
      quit_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

  OniStatus getSensorInfoList(OniSensorInfo** infos, int* n) override {
    *infos = sensors_.data();
    *n = static_cast<int>(sensors_.size());
    return ONI_STATUS_OK;
  }

  oni::driver::StreamBase* createStream(OniSensorType type) override {
    std::lock_guard<std::mutex> lock(mu_);
    if (type == ONI_SENSOR_DEPTH) {
      streams_.push_back(std::make_unique<SessionStream>(*this, type, depth_modes_, hfov_, vfov_));
    } else if (type == ONI_SENSOR_COLOR && reader_->info().has_rgb) {
      streams_.push_back(std::make_unique<SessionStream>(*this, type, color_modes_, hfov_, vfov_));
    } else {
      return nullptr;
    }
    return streams_.back().get();
  }

  void destroyStream(oni::driver::StreamBase* s) override {
    std::lock_guard<std::mutex> lock(mu_);
    std::lock_guard<std::mutex> delivering(deliver_mu_);
    started_.erase(std::remove(started_.begin(), started_.end(), s), started_.end());
    streams_.erase(std::remove_if(streams_.begin(), streams_.end(), [&](const auto& p) { return p.get() == s; }),
                   streams_.end());
  }

  void StreamStarted(SessionStream* s, bool on) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      std::lock_guard<std::mutex> delivering(deliver_mu_);
      started_.erase(std::remove(started_.begin(), started_.end(), s), started_.end());
      if (on) started_.push_back(s);
      reanchor_ = true;
    }
    cv_.notify_all();
  }

  OniStatus setProperty(int id, const void* data, int size) override {
    std::unique_lock<std::mutex> lock(mu_);
    if (id == kPropertyStep && size == static_cast<int>(sizeof(int))) {
      const int n = *static_cast<const int*>(data);
      if (n <= 0) return ONI_STATUS_BAD_PARAMETER;
      step_ = n;
      stall_ = false;
      reanchor_ = true;
    } else if ((id == kPropertyStall || id == kPropertyRepeat) && size == static_cast<int>(sizeof(int))) {
      (id == kPropertyStall ? stall_ : repeat_) = *static_cast<const int*>(data) != 0;
      if (id == kPropertyStall) step_ = 0;
      reanchor_ = true;
    } else if (id == kPropertySpeed && size == static_cast<int>(sizeof(float))) {
      const float s = *static_cast<const float*>(data);
      if (!(s >= 0.0f)) return ONI_STATUS_BAD_PARAMETER;
      speed_ = s;
      reanchor_ = true;
    } else if (id == ONI_DEVICE_PROPERTY_IMAGE_REGISTRATION && size == static_cast<int>(sizeof(int))) {
      registration_ = *static_cast<const int*>(data);
    } else {
      return ONI_STATUS_NOT_SUPPORTED;
    }
    lock.unlock();
    cv_.notify_all();
    return ONI_STATUS_OK;
  }

  OniStatus getProperty(int id, void* data, int* size) override {
    std::lock_guard<std::mutex> lock(mu_);
    auto put = [&](const auto& v) {
      if (*size < static_cast<int>(sizeof v)) return ONI_STATUS_BAD_PARAMETER;
      std::memcpy(data, &v, sizeof v);
      *size = static_cast<int>(sizeof v);
      return ONI_STATUS_OK;
    };
    switch (id) {
      case kPropertyStall: return put(static_cast<int>(stall_));
      case kPropertyRepeat: return put(static_cast<int>(repeat_));
      case kPropertySpeed: return put(speed_);
      case kPropertyFrames: return put(static_cast<int>(reader_->info().frames));
      case kPropertyDelivered: return put(delivered_);
      case ONI_DEVICE_PROPERTY_IMAGE_REGISTRATION: return put(registration_);
      default: return ONI_STATUS_NOT_SUPPORTED;
    }
  }

  OniBool isPropertySupported(int id) override {
    return id == kPropertyStall || id == kPropertyStep || id == kPropertyRepeat || id == kPropertySpeed || id == kPropertyFrames || id == kPropertyDelivered ||
                   id == ONI_DEVICE_PROPERTY_IMAGE_REGISTRATION
               ? TRUE
               : FALSE;
  }

  OniBool isImageRegistrationModeSupported(OniImageRegistrationMode) override { return TRUE; }

 private:
  // Frame i of the session is due at anchor_wall + (ts_i - anchor_ts) / speed; the anchor moves
  // whenever pacing changes (start, stall released, speed), so a stall pauses the session.
  void Loop() {
    std::unique_lock<std::mutex> lock(mu_);
    const rec::SessionInfo& info = reader_->info();
    rec::FrameView view;
    Clock::time_point anchor_wall = Clock::now();
    double anchor_ts = 0.0;
    while (!quit_) {
      if (started_.empty() || stall_ || info.frames == 0 || (next_ >= info.frames && !repeat_)) {
        cv_.wait(lock);
        continue;
      }
      if (next_ >= info.frames) next_ = 0, reanchor_ = true;
      if (!reader_->View(next_, view).ok()) {
        ++next_;  // an unreadable frame is not served (the reader's error is the session's)
        continue;
      }
      if (reanchor_) {
        anchor_wall = Clock::now();
        anchor_ts = view.timestamp;
        reanchor_ = false;
      }
      if (speed_ > 0.0f) {
        const auto due = anchor_wall + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                           (view.timestamp - anchor_ts) / static_cast<double>(speed_)));
        if (cv_.wait_until(lock, due, [&] { return quit_ || reanchor_ || stall_; })) continue;
      }
      const auto ts_us = static_cast<std::uint64_t>(std::llround(view.timestamp * 1e6));
      ++next_;
      // Counted down here, under mu_: a step set while this frame is being delivered is for
      // the next frame.
      if (step_ > 0 && --step_ == 0) stall_ = true;
      // Delivered without mu_ (property calls, e.g. a stall, never wait for a frame), under
      // deliver_mu_, which destroyStream / stop take after mu_, so no stream goes away meanwhile.
      std::unique_lock<std::mutex> delivering(deliver_mu_);
      std::array<SessionStream*, 2> targets{};
      std::size_t n = 0;
      for (SessionStream* s : started_) {
        if (n < targets.size()) targets[n++] = s;
      }
      lock.unlock();
      for (std::size_t i = 0; i < n; ++i) targets[i]->Deliver(view, static_cast<double>(info.depth_scale), ts_us);
      delivering.unlock();
      lock.lock();
      ++delivered_;
    }
  }

  std::unique_ptr<rec::SessionReader> reader_;
  float hfov_ = 0.0f, vfov_ = 0.0f;
  int fps_ = 30;
  std::vector<OniVideoMode> depth_modes_, color_modes_;
  std::vector<OniSensorInfo> sensors_;
  std::mutex mu_;  // pacing state, streams; then deliver_mu_ (never the other way)
  std::mutex deliver_mu_;
  std::condition_variable cv_;
  std::vector<std::unique_ptr<SessionStream>> streams_;
  std::vector<SessionStream*> started_;
  std::size_t next_ = 0;
  int delivered_ = 0;
  int step_ = 0;  // frames left before stalling again (kPropertyStep); 0 = free running
  bool quit_ = false, stall_ = false, repeat_ = false, reanchor_ = true;
  float speed_ = 1.0f;
  int registration_ = ONI_IMAGE_REGISTRATION_OFF;
  std::thread thread_;
};

OniStatus SessionStream::start() {
  device_.StreamStarted(this, true);
  return ONI_STATUS_OK;
}
void SessionStream::stop() { device_.StreamStarted(this, false); }

class SessionDriver final : public oni::driver::DriverBase {
 public:
  explicit SessionDriver(OniDriverServices* services) : DriverBase(services) {}

  OniStatus initialize(oni::driver::DeviceConnectedCallback connected, oni::driver::DeviceDisconnectedCallback disconnected,
                       oni::driver::DeviceStateChangedCallback changed, void* cookie) override {
    const OniStatus rc = DriverBase::initialize(connected, disconnected, changed, cookie);
    if (rc != ONI_STATUS_OK) return rc;
    if (const char* env = std::getenv(kSessionsEnv)) {
      std::string list = env;
      std::size_t start = 0;
      while (start <= list.size()) {
        const std::size_t end = std::min(list.find(':', start), list.size());
        if (end > start) Announce(std::string(kUriScheme) + list.substr(start, end - start));
        start = end + 1;
      }
    }
    return ONI_STATUS_OK;
  }

  OniStatus tryDevice(const char* uri) override {
    const std::string u = uri;
    if (u.rfind(kUriScheme, 0) != 0) return ONI_STATUS_ERROR;
    if (announced_.count(u)) return ONI_STATUS_OK;
    return Announce(u) ? ONI_STATUS_OK : ONI_STATUS_ERROR;
  }

  oni::driver::DeviceBase* deviceOpen(const char* uri, const char* /*mode*/) override {
    const std::string u = uri;
    if (u.rfind(kUriScheme, 0) != 0) return nullptr;
    auto reader = rec::OpenSession(u.substr(std::strlen(kUriScheme)));
    if (!reader.ok()) {
      getServices().errorLoggerAppend("graspwatch: %s", reader.status().message());
      return nullptr;
    }
    return new SessionDevice(std::move(reader).value());
  }

  void deviceClose(oni::driver::DeviceBase* d) override { delete static_cast<SessionDevice*>(d); }

  void shutdown() override {}

  void* enableFrameSync(oni::driver::StreamBase** /*streams*/, int /*count*/) override {
    // Depth and colour of one session frame are always delivered together, with one timestamp.
    return this;
  }
  void disableFrameSync(void* /*group*/) override {}

 private:
  bool Announce(const std::string& uri) {
    auto reader = rec::OpenSession(uri.substr(std::strlen(kUriScheme)));
    if (!reader.ok()) return false;
    OniDeviceInfo info{};
    CopyName(info.uri, uri);
    CopyName(info.vendor, kVendor);
    CopyName(info.name, "session replay");
    info.usbVendorId = 0;
    info.usbProductId = 0;
    announced_[uri] = info;
    deviceConnected(&announced_[uri]);
    return true;
  }

  std::map<std::string, OniDeviceInfo> announced_;
};

}  // namespace
}  // namespace gw::oni2

// OniDriverAPI.h's export macro allocates with XN_NEW / XN_DELETE, which come from the
// OpenNI2 source tree's XnOS.h (not installed).
#define XN_NEW(type, ...) new type(__VA_ARGS__)
#define XN_DELETE(p) delete (p)
ONI_EXPORT_DRIVER(gw::oni2::SessionDriver)
