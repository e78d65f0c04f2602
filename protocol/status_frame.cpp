#include "protocol/status_frame.h"

#include <cmath>

namespace gw::can {

const char* ModuleStateName(ModuleState s) {
  switch (s) {
    case ModuleState::kStarting: return "starting";
    case ModuleState::kIdle: return "idle";
    case ModuleState::kSupervising: return "supervising";
    case ModuleState::kMaintenance: return "maintenance";
    case ModuleState::kFault: return "fault";
  }
  return "?";
}

Status EncodeStatus(const StatusMessage& msg, std::uint8_t counter, std::uint32_t id, CanFrame& out) {
  const auto state = static_cast<unsigned>(msg.state);
  if (state > 4) return InvalidArgument("GW_STATUS: state %u, must be 0..4", state);
  if (id > kMaxStandardId) return InvalidArgument("GW_STATUS: id 0x%X is not an 11-bit id", id);
  const double fps = std::round(static_cast<double>(msg.fps) / kFpsUnit);
  if (!std::isfinite(fps) || fps < 0.0 || fps > 65535.0) {
    return InvalidArgument("GW_STATUS: fps %g outside 0..655.35", static_cast<double>(msg.fps));
  }
  if ((msg.errors & ~kErrorMask) != 0) {
    return InvalidArgument("GW_STATUS: error bits 0x%02X outside 0x%02X", unsigned{msg.errors}, unsigned{kErrorMask});
  }
  std::uint64_t w = 0;
  SetBits(w, 12, 4, state);
  SetBits(w, 16, 16, static_cast<std::uint32_t>(fps));
  SetBits(w, 32, 8, msg.errors);
  SetBits(w, 40, 24, msg.uptime_s > kMaxUptime ? kMaxUptime : msg.uptime_s);
  out = CanFrame{};
  out.id = id;
  out.len = 8;
  StoreLe64(w, out);
  E2eProtect(kDataIdStatus, counter, out);
  return Status::Ok();
}

Status DecodeStatus(const CanFrame& frame, std::uint32_t id, E2eReceiver& rx, StatusMessage& out) {
  if (frame.extended || frame.id != id) {
    return InvalidArgument("GW_STATUS: id 0x%X%s, expected 0x%03X", frame.id, frame.extended ? " (extended)" : "", id);
  }
  if (frame.len != 8) return InvalidArgument("GW_STATUS: len %u, expected 8", unsigned{frame.len});
  const std::uint64_t w = LoadLe64(frame);
  const std::uint32_t state = GetBits(w, 12, 4);
  const std::uint32_t errors = GetBits(w, 32, 8);
  if (frame.data[0] == E2eCrc(kDataIdStatus, frame)) {
    if (state > 4) return InvalidArgument("GW_STATUS: state %u, must be 0..4", state);
    if ((errors & ~std::uint32_t{kErrorMask}) != 0) {
      return InvalidArgument("GW_STATUS: reserved error bits set (0x%02X)", errors);
    }
  }
  E2eInfo info;
  GW_RETURN_IF_ERROR(rx.Check(kDataIdStatus, frame, info));
  out.state = static_cast<ModuleState>(state);
  out.fps = static_cast<float>(GetBits(w, 16, 16) * kFpsUnit);
  out.errors = static_cast<std::uint8_t>(errors);
  out.uptime_s = GetBits(w, 40, 24);
  out.e2e = info;
  return Status::Ok();
}

}  // namespace gw::can
