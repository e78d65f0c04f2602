#pragma once
/// \file
/// The systemd service notification protocol (sd_notify(3)) without libsystemd, for
/// `graspwatch run` as a Type=notify service with WatchdogSec= (board/systemd/graspwatch.service).
/// A message is one AF_UNIX datagram of newline-separated VAR=value lines ("READY=1",
/// "WATCHDOG=1", "STATUS=...", "STOPPING=1") sent to the socket named by $NOTIFY_SOCKET: a file
/// system path, or an abstract socket written with a leading '@' (the '@' becomes a NUL byte).
/// Not started by systemd ($NOTIFY_SOCKET unset or empty) the notifier is disabled and every call
/// is an OK no-op, so the same binary runs by hand, in the emulated board and under systemd.
///
/// Errors: kInvalidArgument for a socket name that is not absolute or '@', or longer than
/// sockaddr_un allows, and for a message with a NUL byte or over kMaxMessage bytes;
/// kUnavailable (with the errno text) when the datagram cannot be sent, e.g. nobody listens or
/// the listener's queue is full (sends never block).
/// Complexity: one sendto(2) per message. Memory: the socket name and one fd, no allocation per
/// message (the datagram is assembled in a stack buffer).

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/status.h"

namespace gw::sysd {

class Notifier {
 public:
  /// Longest datagram sent (systemd accepts far more; STATUS lines are short).
  static constexpr std::size_t kMaxMessage = 1024;

  /// A disabled notifier (every call a no-op).
  Notifier() = default;
  /// Sends to `socket_name` (an absolute path or "@abstract"; "" = disabled). `watchdog_usec`:
  /// the service's watchdog interval (0 = no watchdog: MaybeWatchdog never pings).
  [[nodiscard]] static Result<Notifier> Open(std::string_view socket_name,
                                              std::int64_t watchdog_usec = 0);
  /// From the environment systemd sets: $NOTIFY_SOCKET, and $WATCHDOG_USEC when $WATCHDOG_PID
  /// is unset or this process's pid (sd_watchdog_enabled(3)'s rule). Unset: disabled, OK.
  [[nodiscard]] static Result<Notifier> FromEnvironment();

  Notifier(Notifier&& other) noexcept;
  Notifier& operator=(Notifier&& other) noexcept;
  Notifier(const Notifier&) = delete;
  Notifier& operator=(const Notifier&) = delete;
  ~Notifier();

  bool enabled() const { return fd_ >= 0; }
  /// 0 when there is no watchdog.
  std::int64_t watchdog_usec() const { return watchdog_usec_; }

  /// Start-up finished ("READY=1"), optionally with a status line in the same datagram.
  [[nodiscard]] Status Ready(std::string_view status = {});
  /// A watchdog keep-alive ("WATCHDOG=1").
  [[nodiscard]] Status Watchdog();
  /// A free-form status line shown by `systemctl status` ("STATUS=<text>"; newlines in `text`
  /// are sent as spaces so they cannot start another variable).
  [[nodiscard]] Status SetStatus(std::string_view text);
  /// Shutting down ("STOPPING=1").
  [[nodiscard]] Status Stopping();
  /// Keep-alive at most every watchdog_usec/4 (systemd recommends pinging at half the interval
  /// or faster): pings when `now_us` (any monotonic clock) is that far past the last ping, or on
  /// the first call. A no-op without a watchdog. Call it from every heartbeat.
  [[nodiscard]] Status MaybeWatchdog(std::int64_t now_us);

  /// One raw datagram (newline-separated assignments), for anything not covered above.
  [[nodiscard]] Status Send(std::string_view message);

 private:
  Status SendWithText(std::string_view prefix, std::string_view text);

  static constexpr std::size_t kMaxName = 108;  // sizeof(sockaddr_un::sun_path) on Linux

  int fd_ = -1;
  char name_[kMaxName] = {};   // the sun_path bytes (leading NUL for an abstract socket)
  std::size_t name_len_ = 0;   // bytes of name_ used (no terminating NUL counted)
  std::int64_t watchdog_usec_ = 0;
  std::int64_t last_ping_us_ = 0;
  bool pinged_ = false;
};

}  // namespace gw::sysd
