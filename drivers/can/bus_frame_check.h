#pragma once
/// \file
/// What a CAN bus can carry: the checks every CanBus::Send (and the candump formatter) applies
/// to a BusFrame before it goes anywhere. O(1), allocation-free.

#include <cstdint>

#include "protocol/can_bus.h"
#include "core/status.h"

namespace gw::can {

inline constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;
inline constexpr std::uint8_t kMaxClassicLen = 8;
inline constexpr std::uint8_t kMaxFdLen = 64;

/// True for the data lengths a CAN FD frame can have: 0..8, 12, 16, 20, 24, 32, 48, 64.
[[nodiscard]] constexpr bool IsFdLength(unsigned n) {
  return n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}

/// kInvalidArgument naming the problem: id above 0x7FF (standard) / 0x1FFFFFFF (extended or
/// error class), len > 8 for classic / not an FD length, FD when `fd_allowed` is false, RTR or
/// BRS/ESI combined with the wrong frame type (RTR and error frames are classic only; BRS/ESI
/// need FD).
[[nodiscard]] Status CheckBusFrame(const BusFrame& frame, bool fd_allowed);

}  // namespace gw::can
