#include "can/socketcan_bus.h"

#include <fcntl.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "can/bus_frame_check.h"
#include "can/error_frame.h"

namespace gw::can {

Status FromKernelFrame(const canfd_frame& in, std::size_t nbytes, std::int64_t t_us, BusFrame& out) {
  if (nbytes != CAN_MTU && nbytes != CANFD_MTU) {
    return DataLoss("socketcan: read %zu bytes, expected %zu (CAN) or %zu (CAN FD)", nbytes,
                    static_cast<std::size_t>(CAN_MTU), static_cast<std::size_t>(CANFD_MTU));
  }
  const bool fd = nbytes == CANFD_MTU;
  if (in.len > (fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN)) {
    return DataLoss("socketcan: frame length %u > %d", in.len, fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN);
  }
  BusFrame b;
  b.t_us = t_us;
  const canid_t id = in.can_id;
  b.error = (id & CAN_ERR_FLAG) != 0;
  b.extended = !b.error && (id & CAN_EFF_FLAG) != 0;
  b.rtr = !b.error && !fd && (id & CAN_RTR_FLAG) != 0;
  b.id = b.error ? (id & CAN_ERR_MASK) : b.extended ? (id & CAN_EFF_MASK) : (id & CAN_SFF_MASK);
  b.fd = fd;
  b.brs = fd && (in.flags & CANFD_BRS) != 0;
  b.esi = fd && (in.flags & CANFD_ESI) != 0;
  b.len = in.len;
  if (!b.rtr) std::memcpy(b.data, in.data, in.len);
  out = b;
  return Status::Ok();
}

Status ToKernelFrame(const BusFrame& in, bool fd_allowed, canfd_frame& out, std::size_t& nbytes) {
  GW_RETURN_IF_ERROR(CheckBusFrame(in, fd_allowed));
  canfd_frame k{};
  if (in.error) {
    k.can_id = in.id | CAN_ERR_FLAG;
  } else {
    k.can_id = in.extended ? (in.id | CAN_EFF_FLAG) : in.id;
    if (in.rtr) k.can_id |= CAN_RTR_FLAG;
  }
  k.len = in.len;
  if (in.fd) k.flags = static_cast<__u8>((in.brs ? CANFD_BRS : 0) | (in.esi ? CANFD_ESI : 0));
  if (!in.rtr) std::memcpy(k.data, in.data, in.len);
  out = k;
  nbytes = in.fd ? CANFD_MTU : CAN_MTU;
  return Status::Ok();
}

namespace {
std::int64_t MonotonicUs() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}
}  // namespace

SocketCanBus::~SocketCanBus() { Close(); }

void SocketCanBus::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  lost_ = false;
}

Status SocketCanBus::Open(const SocketCanOptions& o) {
  if (fd_ >= 0 || lost_) return FailedPrecondition("%s is already open", name_);
  if (o.interface.empty() || o.interface.size() >= IFNAMSIZ) {
    return InvalidArgument("socketcan: interface name '%.40s' must be 1..%d characters", o.interface.c_str(),
                           IFNAMSIZ - 1);
  }
  if (o.filter_id > static_cast<int>(CAN_SFF_MASK)) {
    return InvalidArgument("socketcan %s: filter id 0x%X is not an 11-bit id", o.interface.c_str(),
                           static_cast<unsigned>(o.filter_id));
  }
  if (o.reopen_ms < 0) return InvalidArgument("socketcan %s: reopen_ms %d < 0", o.interface.c_str(), o.reopen_ms);
  std::snprintf(name_, sizeof(name_), "%s", o.interface.c_str());
  options_ = o;
  GW_RETURN_IF_ERROR(OpenSocket());
  counters_ = BusCounters();
  reopened_ = 0;
  return Status::Ok();
}

Status SocketCanBus::Lost(const char* step, int err) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  lost_ = options_.reopen_ms > 0;
  retry_at_us_ = MonotonicUs() + static_cast<std::int64_t>(options_.reopen_ms) * 1000;
  if (!lost_) return Unavailable("socketcan %s: %s: %s (errno %d)", name_, step, std::strerror(err), err);
  return Unavailable("socketcan %s: %s: %s (errno %d); reopening every %d ms", name_, step, std::strerror(err), err,
                     options_.reopen_ms);
}

Status SocketCanBus::TryReopen() {
  const std::int64_t now = MonotonicUs();
  if (now < retry_at_us_) return Unavailable("socketcan %s: interface gone, reopening", name_);
  retry_at_us_ = now + static_cast<std::int64_t>(options_.reopen_ms) * 1000;
  const Status s = OpenSocket();
  if (!s.ok()) {
    lost_ = true;  // OpenSocket's Close cleared it
    return Status(s.code(), "%s; reopening every %d ms", s.message(), options_.reopen_ms);
  }
  lost_ = false;
  ++reopened_;
  return Status::Ok();
}

Status SocketCanBus::OpenSocket() {
  const SocketCanOptions& o = options_;
  const char* ifc = name_;
  auto fail = [&](const char* step) {
    const int e = errno;
    Close();
    return Unavailable("socketcan %s: %s: %s (errno %d)", ifc, step, std::strerror(e), e);
  };
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) return fail("socket(PF_CAN)");
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, o.interface.c_str(), o.interface.size());
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) {
    if (errno == ENODEV) {
      Close();
      return Unavailable("socketcan %s: no such interface (errno %d)", ifc, ENODEV);
    }
    return fail("SIOCGIFINDEX");
  }
  if (o.error_frames) {
    const can_err_mask_t mask = CAN_ERR_MASK;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof(mask)) < 0) return fail("CAN_RAW_ERR_FILTER");
  }
  if (!o.receive) {
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0) < 0) return fail("CAN_RAW_FILTER");
  } else if (o.filter_id >= 0) {
    can_filter f{};
    f.can_id = static_cast<canid_t>(o.filter_id);
    f.can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, &f, sizeof(f)) < 0) return fail("CAN_RAW_FILTER");
  }
  if (o.fd) {
    const int on = 1;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on)) < 0) return fail("CAN_RAW_FD_FRAMES");
  }
  if (o.receive_own) {
    const int on = 1;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &on, sizeof(on)) < 0) return fail("CAN_RAW_RECV_OWN_MSGS");
  }
  if (o.rcvbuf_bytes > 0 &&
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &o.rcvbuf_bytes, sizeof(o.rcvbuf_bytes)) < 0 &&
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &o.rcvbuf_bytes, sizeof(o.rcvbuf_bytes)) < 0) {
    return fail("SO_RCVBUF");
  }
  const int on = 1;
  if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof(on)) < 0) return fail("SO_TIMESTAMP");
  // Optional: kernels without SO_RXQ_OVFL simply report no drops.
  (void)::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on));
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) return fail("bind");
  fd_frames_ = o.fd;
  kernel_drops_ = 0;
  return Status::Ok();
}

Status SocketCanBus::Receive(BusFrame& out, bool& got) {
  got = false;
  if (fd_ < 0 && lost_) GW_RETURN_IF_ERROR(TryReopen());
  if (fd_ < 0) return FailedPrecondition("%s: not open", name_);
  canfd_frame frame{};
  iovec iov{&frame, sizeof(frame)};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(std::uint32_t))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof(control);
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return Status::Ok();
    const int e = errno;
    if (e == ENODEV || e == ENXIO) return Lost("recvmsg", e);
    return Unavailable("socketcan %s: recvmsg: %s (errno %d)", name_, std::strerror(e), e);
  }
  std::int64_t t_us = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMP) {
      timeval tv{};
      std::memcpy(&tv, CMSG_DATA(c), sizeof(tv));
      t_us = static_cast<std::int64_t>(tv.tv_sec) * 1000000 + tv.tv_usec;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t drops = 0;
      std::memcpy(&drops, CMSG_DATA(c), sizeof(drops));
      counters_.rx_dropped += static_cast<std::uint32_t>(drops - kernel_drops_);  // wraps like the kernel's
      kernel_drops_ = drops;
    }
  }
  const Status s = FromKernelFrame(frame, static_cast<std::size_t>(n), t_us, out);
  if (!s.ok()) {
    ++counters_.rx_dropped;
    return s;
  }
  ++counters_.rx_frames;
  CountErrorFrame(out, counters_);
  got = true;
  return Status::Ok();
}

Status SocketCanBus::Send(const BusFrame& frame) {
  if (fd_ < 0 && lost_) {
    const Status r = TryReopen();
    if (!r.ok()) {
      ++counters_.tx_dropped;
      return r;
    }
  }
  if (fd_ < 0) return FailedPrecondition("%s: not open", name_);
  canfd_frame k{};
  std::size_t nbytes = 0;
  GW_RETURN_IF_ERROR(ToKernelFrame(frame, fd_frames_, k, nbytes));
  const ssize_t n = ::write(fd_, &k, nbytes);
  if (n < 0) {
    const int e = errno;
    ++counters_.tx_dropped;
    if (e == EAGAIN || e == EWOULDBLOCK || e == ENOBUFS) {
      return Unavailable("socketcan %s: transmit queue full, frame 0x%X dropped (errno %d)", name_,
                         static_cast<unsigned>(frame.id), e);
    }
    if (e == ENODEV || e == ENXIO) return Lost("write", e);
    return Unavailable("socketcan %s: write: %s (errno %d)", name_, std::strerror(e), e);
  }
  if (static_cast<std::size_t>(n) != nbytes) {
    ++counters_.tx_dropped;
    return Internal("socketcan %s: short write %zd of %zu bytes", name_, n, nbytes);
  }
  ++counters_.tx_frames;
  return Status::Ok();
}

}  // namespace gw::can
