#include "can/socketcan_bus.h"

#include <doctest/doctest.h>
#include <linux/can/error.h>

#include <cstring>
#include <string>

namespace gw::can {

TEST_CASE("socketcan: Open on a missing interface is kUnavailable naming it and the errno") {
  SocketCanBus bus;
  SocketCanOptions o;
  o.interface = "gwcan9";
  const Status s = bus.Open(o);
  REQUIRE(!s.ok());
  CHECK(s.code() == StatusCode::kUnavailable);
  const std::string m = s.message();
  CHECK(m.rfind("socketcan gwcan9: ", 0) == 0);
  CHECK(m.find("(errno ") != std::string::npos);
  // This kernel has no PF_CAN (socket fails, EAFNOSUPPORT); with SocketCAN the interface is missing.
  const bool no_pf_can = m.find("socket(PF_CAN): ") != std::string::npos && m.find("(errno 97)") != std::string::npos;
  const bool no_iface = m == "socketcan gwcan9: no such interface (errno 19)";
  CHECK_MESSAGE((no_pf_can || no_iface), m);
  CHECK(bus.PollFd() == -1);
  BusFrame f;
  bool got = true;
  CHECK(bus.Receive(f, got).code() == StatusCode::kFailedPrecondition);
  CHECK(!got);
  CHECK(bus.Send(f).code() == StatusCode::kFailedPrecondition);

  o.interface = "";
  CHECK(bus.Open(o).code() == StatusCode::kInvalidArgument);
  o.interface = "a_name_too_long_";
  CHECK(bus.Open(o).code() == StatusCode::kInvalidArgument);
  // Options are checked before any socket is made (so also on a kernel without SocketCAN).
  o.interface = "gwcan9";
  o.filter_id = 0x800;
  const Status bad_filter = bus.Open(o);
  CHECK(bad_filter.code() == StatusCode::kInvalidArgument);
  CHECK(std::string(bad_filter.message()).find("0x800") != std::string::npos);
  o.filter_id = -1;
  o.reopen_ms = -1;
  CHECK(bus.Open(o).code() == StatusCode::kInvalidArgument);
  CHECK(bus.reopened() == 0);
  CHECK(!bus.reopening());
}

TEST_CASE("socketcan: kernel frames <-> BusFrame") {
  canfd_frame k{};
  k.can_id = 0x123;
  k.len = 2;
  k.data[0] = 0xAB;
  k.data[1] = 0xCD;
  BusFrame b;
  REQUIRE(FromKernelFrame(k, CAN_MTU, 77, b).ok());
  CHECK(b.t_us == 77);
  CHECK(b.id == 0x123);
  CHECK(b.IsClassicData());
  CHECK(b.data[1] == 0xCD);

  k.can_id = 0x1ABCDEF0 | CAN_EFF_FLAG | CAN_RTR_FLAG;
  REQUIRE(FromKernelFrame(k, CAN_MTU, 0, b).ok());
  CHECK(b.extended);
  CHECK(b.rtr);
  CHECK(b.id == 0x1ABCDEF0);

  k.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
  k.len = 8;
  k.data[1] = CAN_ERR_CRTL_RX_PASSIVE;
  REQUIRE(FromKernelFrame(k, CAN_MTU, 0, b).ok());
  CHECK(b.error);
  CHECK(!b.extended);
  CHECK(b.id == CAN_ERR_CRTL);
  CHECK(b.data[1] == CAN_ERR_CRTL_RX_PASSIVE);

  canfd_frame fd{};
  fd.can_id = 0x7FF;
  fd.len = 64;
  fd.flags = CANFD_BRS | CANFD_ESI;
  fd.data[63] = 0x5A;
  REQUIRE(FromKernelFrame(fd, CANFD_MTU, 0, b).ok());
  CHECK(b.fd);
  CHECK(b.brs);
  CHECK(b.esi);
  CHECK(b.len == 64);
  CHECK(b.data[63] == 0x5A);

  CHECK(FromKernelFrame(fd, 10, 0, b).code() == StatusCode::kDataLoss);
  fd.len = 65;
  CHECK(FromKernelFrame(fd, CANFD_MTU, 0, b).code() == StatusCode::kDataLoss);
  k.len = 9;
  CHECK(FromKernelFrame(k, CAN_MTU, 0, b).code() == StatusCode::kDataLoss);

  // Back to the kernel: flags and sizes.
  canfd_frame out{};
  std::size_t n = 0;
  BusFrame e;
  e.error = true;
  e.id = CAN_ERR_BUSOFF;
  e.len = 8;
  REQUIRE(ToKernelFrame(e, false, out, n).ok());
  CHECK(n == CAN_MTU);
  CHECK(out.can_id == (CAN_ERR_FLAG | CAN_ERR_BUSOFF));
  BusFrame x;
  x.id = 0x42;
  x.extended = true;
  x.rtr = true;
  x.len = 4;
  REQUIRE(ToKernelFrame(x, false, out, n).ok());
  CHECK(out.can_id == (0x42u | CAN_EFF_FLAG | CAN_RTR_FLAG));
  CHECK(out.len == 4);
  BusFrame f;
  f.fd = true;
  f.brs = true;
  f.len = 12;
  f.data[11] = 3;
  CHECK(ToKernelFrame(f, false, out, n).code() == StatusCode::kInvalidArgument);
  REQUIRE(ToKernelFrame(f, true, out, n).ok());
  CHECK(n == CANFD_MTU);
  CHECK(out.flags == CANFD_BRS);
  CHECK(out.data[11] == 3);
  BusFrame round;
  REQUIRE(FromKernelFrame(out, n, 5, round).ok());
  CHECK(round.fd);
  CHECK(round.brs);
  CHECK(!round.esi);
  CHECK(std::memcmp(round.data, f.data, 12) == 0);
}

}  // namespace gw::can
