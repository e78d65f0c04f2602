#include "protocol/measurement_frame.h"

#include <cmath>

namespace gw::can {
namespace {

bool VolumeCounts(double v, std::uint32_t& counts) {
  if (!std::isfinite(v) || v < 0.0) return false;
  const double c = std::round(v / kVolumeUnit);
  counts = c > kVolumeMaxCount ? kVolumeMaxCount : static_cast<std::uint32_t>(c);
  return true;
}

}  // namespace

const char* WireFsmStateName(WireFsmState state) {
  switch (state) {
    case WireFsmState::kUndeformed: return "undeformed";
    case WireFsmState::kOnHold: return "on-hold";
    case WireFsmState::kDeformed: return "deformed";
  }
  return "invalid";
}

Status EncodeMeasurement(const MeasurementMessage& msg, std::uint8_t counter, std::uint32_t id, CanFrame& out) {
  const auto fsm = static_cast<unsigned>(msg.fsm);
  if (fsm > 2) return InvalidArgument("GW_MEASUREMENT: FSM state %u, must be 0..2", fsm);
  if (id > kMaxStandardId) return InvalidArgument("GW_MEASUREMENT: id 0x%X is not an 11-bit id", id);
  const float d = msg.deformation_level;
  if (!std::isfinite(d) || d < 0.0f || d > 1.0f) {
    return InvalidArgument("GW_MEASUREMENT: deformation level %g outside [0, 1]", static_cast<double>(d));
  }
  std::uint32_t h = 0;
  std::uint32_t o = kVolumeNotAvailable;
  std::uint32_t i = kVolumeNotAvailable;
  if (!VolumeCounts(msg.hand_volume, h)) return InvalidArgument("GW_MEASUREMENT: H = %g m^3 invalid", msg.hand_volume);
  if (msg.object_found) {
    if (!VolumeCounts(msg.object_volume, o)) {
      return InvalidArgument("GW_MEASUREMENT: O = %g m^3 invalid", msg.object_volume);
    }
    if (!VolumeCounts(msg.intersection_volume, i)) {
      return InvalidArgument("GW_MEASUREMENT: I = %g m^3 invalid", msg.intersection_volume);
    }
  }
  std::uint64_t w = 0;
  SetBits(w, 12, 2, fsm);
  SetBits(w, 14, 8, static_cast<std::uint32_t>(std::lround(static_cast<double>(d) / kDeformationUnit)));
  SetBits(w, 22, 14, h);
  SetBits(w, 36, 14, o);
  SetBits(w, 50, 14, i);
  out = CanFrame{};
  out.id = id;
  out.len = 8;
  StoreLe64(w, out);
  E2eProtect(kDataIdMeasurement, counter, out);
  return Status::Ok();
}

Status DecodeMeasurement(const CanFrame& frame, std::uint32_t id, E2eReceiver& rx, MeasurementMessage& out) {
  if (frame.extended || frame.id != id) {
    return InvalidArgument("GW_MEASUREMENT: id 0x%X%s, expected 0x%03X", frame.id,
                           frame.extended ? " (extended)" : "", id);
  }
  if (frame.len != 8) return InvalidArgument("GW_MEASUREMENT: len %u, expected 8", unsigned{frame.len});
  const std::uint64_t w = LoadLe64(frame);
  const std::uint32_t fsm = GetBits(w, 12, 2);
  const std::uint32_t d = GetBits(w, 14, 8);
  const std::uint32_t h = GetBits(w, 22, 14);
  const std::uint32_t o = GetBits(w, 36, 14);
  const std::uint32_t i = GetBits(w, 50, 14);
  if (frame.data[0] == E2eCrc(kDataIdMeasurement, frame)) {
    if (fsm > 2) return InvalidArgument("GW_MEASUREMENT: FSM state %u, must be 0..2", fsm);
    if (d > kDeformationMaxCount) {
      return InvalidArgument("GW_MEASUREMENT: deformation level %u counts > %u", d, kDeformationMaxCount);
    }
    if (h == kVolumeNotAvailable) return InvalidArgument("GW_MEASUREMENT: H marked not available");
    if ((o == kVolumeNotAvailable) != (i == kVolumeNotAvailable)) {
      return InvalidArgument("GW_MEASUREMENT: only one of O and I marked not available");
    }
  }
  E2eInfo info;
  GW_RETURN_IF_ERROR(rx.Check(kDataIdMeasurement, frame, info));
  out.fsm = static_cast<WireFsmState>(fsm);
  out.deformation_level = static_cast<float>(d * kDeformationUnit);
  out.hand_volume = h * kVolumeUnit;
  out.object_found = o != kVolumeNotAvailable;
  out.object_volume = out.object_found ? o * kVolumeUnit : 0.0;
  out.intersection_volume = out.object_found ? i * kVolumeUnit : 0.0;
  out.e2e = info;
  return Status::Ok();
}

}  // namespace gw::can
