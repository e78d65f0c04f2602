#include "systemd/sd_notify.h"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace gw::sysd {
namespace {

// Strict decimal parse of a positive integer (systemd writes $WATCHDOG_USEC/$WATCHDOG_PID so).
bool ParsePositive(const char* s, std::int64_t& out) {
  if (s == nullptr || *s == '\0') return false;
  std::int64_t v = 0;
  for (const char* p = s; *p != '\0'; ++p) {
    if (*p < '0' || *p > '9') return false;
    if (v > (INT64_MAX - 9) / 10) return false;
    v = v * 10 + (*p - '0');
  }
  if (v <= 0) return false;
  out = v;
  return true;
}

}  // namespace

Result<Notifier> Notifier::Open(std::string_view socket_name, std::int64_t watchdog_usec) {
  Notifier n;
  if (socket_name.empty()) return n;
  if (socket_name.front() != '/' && socket_name.front() != '@') {
    return InvalidArgument("sd_notify: socket \"%.*s\" is neither an absolute path nor @abstract",
                           static_cast<int>(socket_name.size()), socket_name.data());
  }
  // A path needs its terminating NUL inside sun_path; an abstract name does not.
  const bool abstract = socket_name.front() == '@';
  if (socket_name.size() + (abstract ? 0u : 1u) > kMaxName) {
    return InvalidArgument("sd_notify: socket name of %zu bytes exceeds sockaddr_un (%zu)",
                           socket_name.size(), kMaxName);
  }
  std::memcpy(n.name_, socket_name.data(), socket_name.size());
  if (abstract) n.name_[0] = '\0';
  n.name_len_ = socket_name.size();
  n.fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (n.fd_ < 0) return Unavailable("sd_notify: socket(AF_UNIX): %s", std::strerror(errno));
  n.watchdog_usec_ = watchdog_usec > 0 ? watchdog_usec : 0;
  return n;
}

Result<Notifier> Notifier::FromEnvironment() {
  const char* socket_name = std::getenv("NOTIFY_SOCKET");
  std::int64_t usec = 0;
  std::int64_t pid = 0;
  const char* pid_text = std::getenv("WATCHDOG_PID");
  const bool ours = pid_text == nullptr || (ParsePositive(pid_text, pid) && pid == ::getpid());
  if (ours && !ParsePositive(std::getenv("WATCHDOG_USEC"), usec)) usec = 0;
  if (!ours) usec = 0;
  return Open(socket_name != nullptr ? std::string_view(socket_name) : std::string_view(), usec);
}

Notifier::Notifier(Notifier&& other) noexcept { *this = std::move(other); }

Notifier& Notifier::operator=(Notifier&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    std::memcpy(name_, other.name_, sizeof name_);
    name_len_ = other.name_len_;
    watchdog_usec_ = other.watchdog_usec_;
    last_ping_us_ = other.last_ping_us_;
    pinged_ = other.pinged_;
  }
  return *this;
}

Notifier::~Notifier() {
  if (fd_ >= 0) ::close(fd_);
}

Status Notifier::Send(std::string_view message) {
  if (message.size() > kMaxMessage) {
    return InvalidArgument("sd_notify: message of %zu bytes exceeds %zu", message.size(), kMaxMessage);
  }
  if (message.find('\0') != std::string_view::npos) {
    return InvalidArgument("sd_notify: message contains a NUL byte");
  }
  if (!enabled()) return Status::Ok();
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, name_, name_len_);
  // Abstract: exactly the name's bytes count (no NUL terminator, which would be part of the
  // name); a path: the NUL-terminated string (sockaddr_un is zero-initialised).
  const bool abstract = name_[0] == '\0';
  const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name_len_ + (abstract ? 0u : 1u));
  ssize_t sent = -1;
  do {
    // MSG_DONTWAIT: a full receive queue (net.unix.max_dgram_qlen, 10 by default) must not
    // stall the run loop; the datagram is then refused with EAGAIN and reported.
    sent = ::sendto(fd_, message.data(), message.size(), MSG_NOSIGNAL | MSG_DONTWAIT,
                    reinterpret_cast<const sockaddr*>(&addr), len);
  } while (sent < 0 && errno == EINTR);
  if (sent < 0) {
    return Unavailable("sd_notify: send to %s%.*s: %s", abstract ? "@" : "",
                       static_cast<int>(name_len_ - (abstract ? 1u : 0u)), name_ + (abstract ? 1 : 0),
                       std::strerror(errno));
  }
  if (static_cast<std::size_t>(sent) != message.size()) {
    return Unavailable("sd_notify: short send (%zd of %zu bytes)", sent, message.size());
  }
  return Status::Ok();
}

// `prefix` + `text` as one datagram, the text truncated to fit kMaxMessage and its newlines sent
// as spaces (so it cannot start another variable).
Status Notifier::SendWithText(std::string_view prefix, std::string_view text) {
  char buf[kMaxMessage];
  const std::size_t n = std::min(text.size(), kMaxMessage - prefix.size());
  std::memcpy(buf, prefix.data(), prefix.size());
  for (std::size_t i = 0; i < n; ++i) buf[prefix.size() + i] = text[i] == '\n' ? ' ' : text[i];
  return Send(std::string_view(buf, prefix.size() + n));
}

Status Notifier::Ready(std::string_view status) {
  if (status.empty()) return Send("READY=1");
  return SendWithText("READY=1\nSTATUS=", status);
}

Status Notifier::Watchdog() { return Send("WATCHDOG=1"); }

Status Notifier::SetStatus(std::string_view text) { return SendWithText("STATUS=", text); }

Status Notifier::Stopping() { return Send("STOPPING=1"); }

Status Notifier::MaybeWatchdog(std::int64_t now_us) {
  if (!enabled() || watchdog_usec_ <= 0) return Status::Ok();
  if (pinged_ && now_us - last_ping_us_ < watchdog_usec_ / 4) return Status::Ok();
  GW_RETURN_IF_ERROR(Watchdog());
  pinged_ = true;
  last_ping_us_ = now_us;
  return Status::Ok();
}

}  // namespace gw::sysd
