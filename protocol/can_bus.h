#pragma once
/// \file
/// CanBus: the one small interface every CAN transport implements (SocketCanBus on the board,
/// CandumpLogBus for recordings shared with can-utils' candump/canplayer, LoopbackBus in
/// process). The run loop and `graspwatch monitor` talk only to this interface.
///
/// All calls are non-blocking. Frames carry the time they were received (or logged), so a log
/// replays with its own clock. Error frames (SocketCAN CAN_ERR_FLAG) are delivered as frames
/// with `error = true` and are also counted in BusCounters; nothing received is dropped
/// silently: a frame that cannot be represented is counted in `rx_dropped`.

#include <cstdint>

#include "core/status.h"
#include "protocol/can_frame.h"

namespace gw::can {

/// One frame as seen on the bus: classic or FD, data or error frame, with its timestamp.
struct BusFrame {
  std::int64_t t_us = 0;      ///< receive / log time, microseconds (monotonic or log clock)
  std::uint32_t id = 0;       ///< 11/29-bit identifier; for error frames the CAN_ERR_* class bits
  bool extended = false;      ///< 29-bit identifier
  bool rtr = false;           ///< remote transmission request (classic only)
  bool fd = false;            ///< CAN FD frame (len up to 64)
  bool brs = false;           ///< FD bit-rate switch
  bool esi = false;           ///< FD error state indicator
  bool error = false;         ///< error frame: id = error class, data = SocketCAN error details
  std::uint8_t len = 0;       ///< 0..8 classic, 0..64 FD (one of the FD lengths)
  std::uint8_t data[64] = {};

  /// The classic frame the protocol codecs take. Only meaningful when IsClassicData().
  [[nodiscard]] CanFrame ToClassic() const {
    CanFrame f;
    f.id = id;
    f.extended = extended;
    f.len = len > 8 ? 8 : len;
    for (int i = 0; i < f.len; ++i) f.data[i] = data[i];
    return f;
  }
  [[nodiscard]] bool IsClassicData() const { return !fd && !error && !rtr && len <= 8; }

  [[nodiscard]] static BusFrame FromClassic(const CanFrame& f, std::int64_t t_us = 0) {
    BusFrame b;
    b.t_us = t_us;
    b.id = f.id;
    b.extended = f.extended;
    b.len = f.len > 8 ? 8 : f.len;
    for (int i = 0; i < b.len; ++i) b.data[i] = f.data[i];
    return b;
  }
};

/// What a bus has seen since it was opened. Error-state counters come from error frames.
struct BusCounters {
  std::uint64_t rx_frames = 0;
  std::uint64_t tx_frames = 0;
  std::uint64_t rx_dropped = 0;      ///< received but unusable (malformed log line, kernel drop count)
  std::uint64_t tx_dropped = 0;      ///< Send refused (TX buffer full, bus-off)
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off = 0;
  std::uint64_t error_passive = 0;
  std::uint64_t error_warning = 0;
  std::uint64_t restarted = 0;
  std::uint64_t rx_overflow = 0;     ///< controller / socket receive overflow reported
};

class CanBus {
 public:
  virtual ~CanBus() = default;

  /// Takes the next pending frame, if any. OK with `got = false` when none is pending (or, for
  /// a log, at its end: see AtEnd). Errors: kUnavailable (interface down), kDataLoss (a
  /// malformed log line: message names the line; the line is counted in rx_dropped and the
  /// next call continues after it).
  [[nodiscard]] virtual Status Receive(BusFrame& out, bool& got) = 0;

  /// Queues one frame for transmission. kUnavailable when the transmit buffer is full or the
  /// bus is off (counted in tx_dropped); kInvalidArgument for a frame the bus cannot carry
  /// (FD on a classic bus, len > 8 classic / > 64 FD, id out of range).
  [[nodiscard]] virtual Status Send(const BusFrame& frame) = 0;

  /// True when no frame can ever arrive again (end of a log file). Live buses: always false.
  [[nodiscard]] virtual bool AtEnd() const { return false; }

  /// A file descriptor to poll() for readability, or -1 (logs, loopback).
  [[nodiscard]] virtual int PollFd() const { return -1; }

  [[nodiscard]] virtual const BusCounters& counters() const = 0;

  /// Interface or file name, for messages.
  [[nodiscard]] virtual const char* name() const = 0;
};

}  // namespace gw::can
