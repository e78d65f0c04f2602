#include "cli/openni2_frame_source.h"

namespace gw::cli {

OpenNi2FrameSource::OpenNi2FrameSource(oni2::OpenNi2Source& source)
    : source_(source),
      depth_(static_cast<std::size_t>(source.width()) * static_cast<std::size_t>(source.height())),
      rgb_(source.has_color() ? depth_.size() * 3 : 0) {}

Status OpenNi2FrameSource::Next(std::int64_t now_us, SensorFrame& out, bool& got) {
  GW_RETURN_IF_ERROR(source_.Read(depth_, rgb_, last_, got, /*newest=*/true));
  if (!got) return Status::Ok();
  out.index = delivered_++;
  out.t_us = now_us;
  out.depth = depth_;
  out.rgb = last_.has_color ? std::span<const std::uint8_t>(rgb_) : std::span<const std::uint8_t>();
  return Status::Ok();
}

std::uint64_t OpenNi2FrameSource::skipped() const {
  const oni2::OpenNi2Counters c = source_.counters();
  return c.dropped + c.skipped;
}

}  // namespace gw::cli
