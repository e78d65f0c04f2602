#include "protocol/event_frame.h"

#include <cmath>

namespace gw::can {
namespace {

bool LevelCounts(float level, std::uint32_t& counts) {
  if (!std::isfinite(level) || level < 0.0f || level > 1.0f) return false;
  counts = static_cast<std::uint32_t>(std::lround(static_cast<double>(level) / kLevelUnit));
  return true;
}

}  // namespace

const char* WireEventKindName(WireEventKind kind) {
  switch (kind) {
    case WireEventKind::kDeformed: return "deformed";
    case WireEventKind::kContactLost: return "contact-lost";
    case WireEventKind::kObjectFell: return "object-fell";
    case WireEventKind::kTrackingLost: return "tracking-lost";
    case WireEventKind::kCalibrationDrift: return "calibration-drift";
  }
  return "invalid";
}

Status EncodeEvent(const WireEvent& event, std::uint8_t counter, std::uint32_t id, CanFrame& out) {
  const auto kind = static_cast<unsigned>(event.kind);
  if (kind < 1 || kind > kMaxWireEventKind) return InvalidArgument("GW_EVENT: kind %u, must be 1..5", kind);
  if (id > kMaxStandardId) return InvalidArgument("GW_EVENT: id 0x%X is not an 11-bit id", id);
  std::uint32_t d = 0;
  std::uint32_t io = 0;
  if (!LevelCounts(event.deformation_level, d)) {
    return InvalidArgument("GW_EVENT: deformation level %g outside [0, 1]", static_cast<double>(event.deformation_level));
  }
  if (!LevelCounts(event.intersection_level, io)) {
    return InvalidArgument("GW_EVENT: intersection level %g outside [0, 1]",
                           static_cast<double>(event.intersection_level));
  }
  std::uint64_t w = 0;
  SetBits(w, 12, 4, kind);
  SetBits(w, 16, 12, d);
  SetBits(w, 28, 12, io);
  SetBits(w, 40, 24, event.frame & kEventFrameMask);
  out = CanFrame{};
  out.id = id;
  out.len = 8;
  StoreLe64(w, out);
  E2eProtect(kDataIdEvent, counter, out);
  return Status::Ok();
}

Status DecodeEvent(const CanFrame& frame, std::uint32_t id, E2eReceiver& rx, EventMessage& out) {
  if (frame.extended || frame.id != id) {
    return InvalidArgument("GW_EVENT: id 0x%X%s, expected 0x%03X", frame.id, frame.extended ? " (extended)" : "", id);
  }
  if (frame.len != 8) return InvalidArgument("GW_EVENT: len %u, expected 8", unsigned{frame.len});
  const std::uint64_t w = LoadLe64(frame);
  const std::uint32_t kind = GetBits(w, 12, 4);
  const std::uint32_t d = GetBits(w, 16, 12);
  const std::uint32_t io = GetBits(w, 28, 12);
  // Ranges are judged only on frames whose CRC holds; a corrupted frame reports its CRC.
  if (frame.data[0] == E2eCrc(kDataIdEvent, frame)) {
    if (kind < 1 || kind > kMaxWireEventKind) return InvalidArgument("GW_EVENT: kind %u, must be 1..5", kind);
    if (d > kLevelMaxCount) return InvalidArgument("GW_EVENT: deformation level %u counts > %u", d, kLevelMaxCount);
    if (io > kLevelMaxCount) return InvalidArgument("GW_EVENT: intersection level %u counts > %u", io, kLevelMaxCount);
  }
  E2eInfo info;
  GW_RETURN_IF_ERROR(rx.Check(kDataIdEvent, frame, info));
  out.event.kind = static_cast<WireEventKind>(kind);
  out.event.deformation_level = static_cast<float>(d * kLevelUnit);
  out.event.intersection_level = static_cast<float>(io * kLevelUnit);
  out.event.frame = GetBits(w, 40, 24);
  out.e2e = info;
  return Status::Ok();
}

}  // namespace gw::can
