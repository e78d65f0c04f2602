#pragma once
/// \file
/// SocketCAN error frames (<linux/can/error.h>) turned into BusCounters and readable text. Pure
/// functions over a BusFrame (error = true, id = the CAN_ERR_* class bits, data = the details),
/// so the same translation serves SocketCanBus, CandumpLogBus and `graspwatch monitor`, and is
/// unit-tested with synthetic frames. O(1), allocation-free.
///
/// Counting rules (one error frame can raise several counters):
///   error_frames  +1 always
///   bus_off       +1 with CAN_ERR_BUSOFF
///   restarted     +1 with CAN_ERR_RESTARTED
///   error_passive +1 with CAN_ERR_CRTL and data[1] has RX_PASSIVE or TX_PASSIVE
///   error_warning +1 with CAN_ERR_CRTL and data[1] has RX_WARNING or TX_WARNING
///   rx_overflow   +1 with CAN_ERR_CRTL and data[1] has RX_OVERFLOW

#include <cstddef>
#include <span>

#include "protocol/can_bus.h"

namespace gw::can {

/// Adds what `frame` reports to `counters`. Frames with error == false change nothing.
void CountErrorFrame(const BusFrame& frame, BusCounters& counters);

/// A short description, e.g. "bus-off", "controller rx-passive tx-warning", "restarted",
/// "protocol violation", "no ack", as NUL-terminated text in `out` (truncated to fit).
/// Returns the length written (0 if out is empty). Class bits are listed in bit order.
std::size_t DescribeErrorFrame(const BusFrame& frame, std::span<char> out);

}  // namespace gw::can
