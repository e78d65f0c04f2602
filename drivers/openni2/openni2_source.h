#pragma once
/// \file
/// OpenNi2Source: depth (+ colour) frames from an OpenNI2 device or an `.oni` file, acquired on
/// a thread of its own into a fixed ring of preallocated frame buffers (core/frame_ring.h,
/// drop-oldest), and copied out into the caller's buffers.
///
///   OpenNI2 device / .oni ──(acquisition thread: readFrame, copy into a free slot)──▶ FrameRing
///   Read(): the oldest (or newest) queued slot ──copy──▶ caller's depth / rgb spans
///
/// Opening: `uri` "" = the first device OpenNI2 lists; a path ending in `.oni` = OpenNI2's file
/// device (libOniFile); anything else = a device URI (e.g. `graspwatch:///data/s1`, the session
/// plugin of graspwatch_device.h, or a Kinect's `freenect://0`). Depth + colour in the
/// configured video mode (640x480@30 by default; files keep the mode they were recorded in),
/// registration depth->colour where the device supports it, frame sync where the driver does
/// (both reported in info()). Playback speed for files: 1.0 real time, -1 = as fast as the
/// acquisition thread reads (OpenNI2's manual mode: no frame of the file is lost).
/// Intrinsics: from the depth stream's field of view (fx = w / 2 tan(hfov / 2), centre at the
/// image centre) unless the options give them.
/// Memory: slots x (w*h*2 + w*h*3) bytes, allocated in Open; Read, the ring and the
/// acquisition thread's copy allocate nothing (what OpenNI2 allocates stays on its side).
/// Errors: Open -> kUnavailable (OpenNI2 failed to initialise, no device, open or stream
/// failure; the message carries OpenNI2's extended error), kInvalidArgument (video mode not
/// offered: the message lists the modes; bad options). Read -> kInvalidArgument (span sizes).
/// Thread-safety: one consumer thread calls Read / AtEnd / counters; the rest is for the owner.

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/status.h"
#include "geometry/point.h"

namespace gw::oni2 {

enum class DepthUnit : std::uint8_t { kMillimetre, k100Micrometre };

struct OpenNi2Options {
  std::string uri;  ///< "" first device, "*.oni" file, else a device URI
  int width = 640, height = 480, fps = 30;
  DepthUnit depth_unit = DepthUnit::kMillimetre;
  bool color = true;         ///< open the colour stream if the device has one
  bool registration = true;  ///< depth registered to colour, where supported
  bool frame_sync = true;
  float playback_speed = 1.0f;  ///< files: 1 real time, 2 twice as fast, -1 as fast as read
  std::optional<Intrinsics> intrinsics;  ///< overrides the FOV-derived ones
  int ring_slots = 4;                    ///< 2..FrameRing::kMaxSlots
  /// Tools and tests (record, convert): the acquisition thread waits for a free slot instead of
  /// dropping the oldest frame, so with playback_speed -1 no frame of a file is lost. Off for
  /// the pipeline (drop-oldest: the sensor never waits for it).
  bool lossless = false;
  int wait_timeout_ms = 100;             ///< acquisition thread's wait per frame
};

struct OpenNi2DeviceInfo {
  std::string uri, vendor, name;
  std::uint16_t usb_vendor_id = 0, usb_product_id = 0;
  bool is_file = false;
  bool registered = false;  ///< depth->colour registration is on
  bool synced = false;      ///< frame sync is on
  int file_frames = 0;      ///< depth frames of the file (files only)
};

/// One frame copied out by Read.
struct OpenNi2Frame {
  std::uint64_t sequence = 0;        ///< 0, 1, 2... in acquisition order (gaps: dropped frames)
  std::uint64_t depth_ts_us = 0;     ///< the device's timestamp of the depth frame
  std::uint64_t color_ts_us = 0;     ///< of the colour frame paired with it (0: none)
  int device_index = 0;              ///< the device's frameIndex of the depth frame
  bool has_color = false;
};

struct OpenNi2Counters {
  std::uint64_t acquired = 0;      ///< frames put into the ring
  std::uint64_t dropped = 0;       ///< overwritten before Read took them (ring drop-oldest)
  std::uint64_t skipped = 0;       ///< passed over by Read(newest = true)
  std::uint64_t read_errors = 0;   ///< readFrame failures / frames of an unexpected size
  std::uint64_t wait_timeouts = 0; ///< no frame within wait_timeout_ms
  std::uint64_t stream_restarts = 0;
};

class OpenNi2Source {
 public:
  /// Initialises OpenNI2 (reference counted with other users), opens the device and creates
  /// the streams; does not start them (Start).
  [[nodiscard]] static Result<std::unique_ptr<OpenNi2Source>> Open(const OpenNi2Options& options);
  ~OpenNi2Source();
  OpenNi2Source(const OpenNi2Source&) = delete;
  OpenNi2Source& operator=(const OpenNi2Source&) = delete;

  /// Starts the streams and the acquisition thread. kUnavailable if a stream does not start.
  [[nodiscard]] Status Start();
  /// Stops the acquisition thread and the streams (frames already queued stay readable).
  void Stop();
  /// Stops and restarts the streams (the watchdog's reopen); counted in stream_restarts.
  [[nodiscard]] Status RestartStreams();

  /// Copies a queued frame (the oldest; with `newest`, the newest, older ones skipped) into
  /// `depth` (width*height, in depth_units_per_metre()) and `rgb` (width*height*3, or empty to
  /// leave colour out). got = false: nothing queued. O(pixels); no allocation, no waiting.
  [[nodiscard]] Status Read(std::span<std::uint16_t> depth, std::span<std::uint8_t> rgb, OpenNi2Frame& frame,
                            bool& got, bool newest = false);
  /// Blocks up to timeout_ms until a frame is queued (for tools and tests, not the frame loop).
  bool WaitForFrame(int timeout_ms);
  /// A file that has delivered all its frames once, and nothing is left queued.
  [[nodiscard]] bool AtEnd() const;

  /// Device property passthrough (e.g. graspwatch_device.h's kPropertyStall).
  [[nodiscard]] Status SetDeviceProperty(int id, const void* data, int size);

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] bool has_color() const { return has_color_; }
  [[nodiscard]] double depth_units_per_metre() const { return depth_units_; }
  [[nodiscard]] const Intrinsics& intrinsics() const { return intrinsics_; }
  [[nodiscard]] const OpenNi2DeviceInfo& info() const { return info_; }
  [[nodiscard]] OpenNi2Counters counters() const;

 private:
  struct Impl;
  OpenNi2Source();
  std::unique_ptr<Impl> impl_;
  int width_ = 0, height_ = 0;
  bool has_color_ = false;
  double depth_units_ = 1000.0;
  Intrinsics intrinsics_;
  OpenNi2DeviceInfo info_;
};

/// One device OpenNI2 lists, with its sensors' video modes ("depth 640x480@30 DEPTH_1_MM").
struct OpenNi2Listing {
  OpenNi2DeviceInfo device;
  std::vector<std::string> modes;
};
/// The devices OpenNI2 can open now. kUnavailable if OpenNI2 does not initialise.
[[nodiscard]] Result<std::vector<OpenNi2Listing>> ListOpenNi2Devices();

/// "DEPTH_1_MM", "RGB888"... for an OpenNI pixel format number.
const char* PixelFormatName(int format);

}  // namespace gw::oni2
