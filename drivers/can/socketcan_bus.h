#pragma once
/// \file
/// SocketCanBus: a Linux raw CAN socket (PF_CAN, SOCK_RAW, CAN_RAW) as a CanBus.
///  - Non-blocking: Receive returns got = false when nothing is pending; poll PollFd() to wait.
///  - Error frames on (CAN_RAW_ERR_FILTER = CAN_ERR_MASK): delivered with error = true and
///    translated into BusCounters (bus-off, error-passive / warning from the controller status,
///    restarted, rx overflow; can/error_frame.h). The kernel's socket drop count (SO_RXQ_OVFL)
///    is added to rx_dropped.
///  - Optional CAN FD (CAN_RAW_FD_FRAMES): FD frames are received and may be sent.
///  - t_us: the kernel's receive time (SO_TIMESTAMP, CLOCK_REALTIME, microseconds), as candump.
///  - Send: EAGAIN / ENOBUFS (transmit queue full) -> kUnavailable, counted in tx_dropped.
///  - Interface down (`ip link set can0 down`): the kernel keeps the socket bound; Receive
///    reports ENETDOWN once and Send fails with ENETDOWN (kUnavailable) until it is up again,
///    then frames flow on the same socket. Interface gone (ENODEV: the driver was reloaded, the
///    adapter re-plugged): the socket is dead; with reopen_ms > 0 it is closed and opened again
///    by name every reopen_ms (Receive/Send return kUnavailable "... reopening" meanwhile), and
///    reopened() counts the successes. Counters carry on across a reopen.
/// Memory: none beyond the object; Receive/Send are one recvmsg/write each, allocation-free.

#include <linux/can.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "protocol/can_bus.h"

namespace gw::can {

struct SocketCanOptions {
  std::string interface;      ///< e.g. "can0" (at most 15 characters, IFNAMSIZ - 1)
  bool fd = false;            ///< enable CAN FD frames
  bool error_frames = true;   ///< receive error frames (CAN_RAW_ERR_FILTER)
  bool receive_own = false;   ///< also receive the frames this socket sent (CAN_RAW_RECV_OWN_MSGS)
  bool receive = true;        ///< false: send only (an empty CAN_RAW_FILTER: no data frame is queued)
  int filter_id = -1;         ///< 0..0x7FF: receive only this standard id (CAN_RAW_FILTER); -1: all
  int reopen_ms = 0;          ///< > 0: reopen the socket this often after its interface went away
  /// > 0: the socket's receive buffer (SO_RCVBUFFORCE when permitted, else SO_RCVBUF, which the
  /// kernel caps at net.core.rmem_max): room for the frames that arrive while the owner is busy.
  int rcvbuf_bytes = 0;
};

/// The kernel frame -> BusFrame, given the bytes read (CAN_MTU or CANFD_MTU). kDataLoss for
/// any other size or a length the frame type cannot have. Pure.
[[nodiscard]] Status FromKernelFrame(const canfd_frame& in, std::size_t nbytes, std::int64_t t_us, BusFrame& out);

/// BusFrame -> kernel frame; `nbytes` = CAN_MTU (classic, incl. error/RTR) or CANFD_MTU.
/// kInvalidArgument as CheckBusFrame(frame, fd_allowed). Pure.
[[nodiscard]] Status ToKernelFrame(const BusFrame& in, bool fd_allowed, canfd_frame& out, std::size_t& nbytes);

class SocketCanBus final : public CanBus {
 public:
  SocketCanBus() = default;
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  /// Creates, configures and binds the socket. kInvalidArgument: empty or too long interface
  /// name, filter_id above 0x7FF, negative reopen_ms. kUnavailable naming the interface, the failing step and errno, e.g. "socketcan can0:
  /// socket(PF_CAN): Address family not supported by protocol (errno 97)" (no SocketCAN in the
  /// kernel) or "socketcan can7: no such interface (errno 19)". kFailedPrecondition if open.
  [[nodiscard]] Status Open(const SocketCanOptions& options);
  void Close();

  /// kUnavailable when the interface went down or the socket failed (message with errno), or
  /// while it is being reopened.
  [[nodiscard]] Status Receive(BusFrame& out, bool& got) override;
  [[nodiscard]] Status Send(const BusFrame& frame) override;
  [[nodiscard]] int PollFd() const override { return fd_; }
  [[nodiscard]] const BusCounters& counters() const override { return counters_; }
  [[nodiscard]] const char* name() const override { return name_; }
  /// Times the socket was opened again after its interface went away (reopen_ms).
  [[nodiscard]] std::uint64_t reopened() const { return reopened_; }
  /// True while the interface is gone and the socket is to be reopened.
  [[nodiscard]] bool reopening() const { return lost_; }

 private:
  Status OpenSocket();
  // The interface went away: close, and reopen from the next call on (reopen_ms > 0).
  Status Lost(const char* step, int err);
  Status TryReopen();

  SocketCanOptions options_;
  bool lost_ = false;
  std::int64_t retry_at_us_ = 0;
  std::uint64_t reopened_ = 0;
  int fd_ = -1;
  bool fd_frames_ = false;
  std::uint32_t kernel_drops_ = 0;
  BusCounters counters_;
  char name_[32] = "socketcan";
};

}  // namespace gw::can
