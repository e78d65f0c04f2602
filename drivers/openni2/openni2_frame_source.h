#pragma once
/// \file
/// OpenNi2FrameSource: the run loop's FrameSource (runtime/run_loop.h) over an OpenNi2Source
/// (drivers/openni2): each Next takes the newest frame the acquisition thread has queued (older
/// ones are skipped and counted), copied into buffers allocated here at construction, stamped
/// with the loop-clock time it was taken (the device clock is another time line). Depth is in
/// the source's unit: the pipeline's depth_scale must be source.depth_units_per_metre().
/// Memory: one depth + one colour frame, at construction; Next allocates nothing and never
/// waits for the sensor. Errors: the source's Read errors (kInvalidArgument: size mismatch).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "runtime/run_loop.h"
#include "openni2/openni2_source.h"
#include "runtime/frame_watchdog.h"

namespace gw::oni2 {

class OpenNi2FrameSource final : public FrameSource {
 public:
  /// `source` must outlive this and be started (Start) by the caller.
  explicit OpenNi2FrameSource(oni2::OpenNi2Source& source);
  [[nodiscard]] Status Next(std::int64_t now_us, SensorFrame& out, bool& got) override;
  /// A file played through; a device never ends.
  [[nodiscard]] bool AtEnd() const override { return source_.AtEnd(); }
  /// Frames the ring dropped (overwritten) or Next passed over.
  [[nodiscard]] std::uint64_t skipped() const override;
  [[nodiscard]] const oni2::OpenNi2Frame& last() const { return last_; }

 private:
  oni2::OpenNi2Source& source_;
  std::vector<std::uint16_t> depth_;
  std::vector<std::uint8_t> rgb_;
  oni2::OpenNi2Frame last_;
  std::uint32_t delivered_ = 0;
};

/// OpenNi2Recovery: the frame watchdog's actions (runtime/frame_watchdog.h, driven by
/// RunLoop::AttachRecovery) on an OpenNi2Source: StopStreams = source.Stop() (joins the
/// acquisition thread, stops the streams), StartStreams = source.Start(), ResetDevice = the
/// injected reset:
///  - a USB sensor: graspwatch run passes a libusb reset of the USB device that matches the
///    opened device's VID:PID (and bus/address or port path when known; usb/usb_sensors.h
///    MatchSensor, looked up again at every reset since a reset re-enumerates the device);
///  - no USB device (the graspwatch plugin's sessions, .oni files: VID:PID 0000:0000), or no
///    reset given: a counted no-op (resets_skipped()), and the attempt is stop + start;
///  - tests inject their own (openni2 tests: one that ends the plugin's commanded stall).
/// The actions run on the run loop's thread, between frames (the owner thread of the source);
/// they block it for as long as OpenNI2 / libusb take. Counts every call and keeps the last
/// failure's message (last_error()). Memory: the message string; nothing per call otherwise.
class OpenNi2Recovery final : public SensorActions {
 public:
  using ResetFn = std::function<Status()>;
  /// `source` outlives this; `reset` empty: the counted no-op; `reset_name` says what the
  /// reset does (for the run summary), e.g. "libusb reset of Xtion 1d27:0601 on bus 1 port 1-2".
  OpenNi2Recovery(oni2::OpenNi2Source& source, ResetFn reset, std::string reset_name);
  [[nodiscard]] Status StopStreams() override;
  [[nodiscard]] Status ResetDevice() override;
  [[nodiscard]] Status StartStreams() override;

  [[nodiscard]] std::uint64_t resets_skipped() const { return resets_skipped_; }
  [[nodiscard]] const std::string& reset_name() const { return reset_name_; }
  [[nodiscard]] const std::string& last_error() const { return last_error_; }

 private:
  Status Note(const Status& s);

  oni2::OpenNi2Source& source_;
  ResetFn reset_;
  std::string reset_name_;
  std::string last_error_;
  std::uint64_t resets_skipped_ = 0;
};

}  // namespace gw::oni2
