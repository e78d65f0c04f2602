#pragma once
/// \file
/// OpenNi2FrameSource: the run loop's FrameSource (cli/run_loop.h) over an OpenNi2Source
/// (drivers/openni2): each Next takes the newest frame the acquisition thread has queued (older
/// ones are skipped and counted), copied into buffers allocated here at construction, stamped
/// with the loop-clock time it was taken (the device clock is another time line). Depth is in
/// the source's unit: the pipeline's depth_scale must be source.depth_units_per_metre().
/// Memory: one depth + one colour frame, at construction; Next allocates nothing and never
/// waits for the sensor. Errors: the source's Read errors (kInvalidArgument: size mismatch).

#include <cstdint>
#include <vector>

#include "cli/run_loop.h"
#include "openni2/openni2_source.h"

namespace gw::cli {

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

}  // namespace gw::cli
