#include "openni2/openni2_frame_source.h"

#include <utility>

namespace gw::oni2 {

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

OpenNi2Recovery::OpenNi2Recovery(oni2::OpenNi2Source& source, ResetFn reset, std::string reset_name)
    : source_(source), reset_(std::move(reset)), reset_name_(std::move(reset_name)) {
  if (reset_name_.empty()) reset_name_ = reset_ ? "injected reset" : "no-op (no USB device)";
}

Status OpenNi2Recovery::Note(const Status& s) {
  if (!s.ok()) last_error_ = s.message();
  return s;
}

Status OpenNi2Recovery::StopStreams() {
  source_.Stop();
  return Status::Ok();
}

Status OpenNi2Recovery::ResetDevice() {
  if (!reset_) {
    ++resets_skipped_;
    return Status::Ok();
  }
  return Note(reset_());
}

Status OpenNi2Recovery::StartStreams() { return Note(source_.Start()); }

}  // namespace gw::oni2
