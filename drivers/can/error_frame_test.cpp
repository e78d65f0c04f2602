#include "can/error_frame.h"

#include <doctest/doctest.h>
#include <linux/can/error.h>

#include <string>

namespace gw::can {
namespace {

BusFrame Err(std::uint32_t cls, std::uint8_t ctrl = 0) {
  BusFrame f;
  f.error = true;
  f.id = cls;
  f.len = 8;
  f.data[1] = ctrl;
  return f;
}

std::string Describe(const BusFrame& f) {
  char buf[96];
  const std::size_t n = DescribeErrorFrame(f, buf);
  CHECK(n == std::string(buf).size());
  return buf;
}

}  // namespace

TEST_CASE("error frames: each class raises exactly its counters") {
  BusCounters c;
  CountErrorFrame(Err(CAN_ERR_BUSOFF), c);
  CHECK(c.error_frames == 1);
  CHECK(c.bus_off == 1);
  CHECK(c.restarted + c.error_passive + c.error_warning + c.rx_overflow == 0);

  CountErrorFrame(Err(CAN_ERR_RESTARTED), c);
  CHECK(c.restarted == 1);
  CountErrorFrame(Err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE), c);
  CountErrorFrame(Err(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE), c);
  CHECK(c.error_passive == 2);
  CountErrorFrame(Err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING), c);
  CHECK(c.error_warning == 1);  // one frame, one warning
  CountErrorFrame(Err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW), c);
  CHECK(c.rx_overflow == 1);
  CHECK(c.error_frames == 6);
  CHECK(c.bus_off == 1);

  // Controller bits without the CRTL class are not controller status.
  CountErrorFrame(Err(CAN_ERR_PROT, CAN_ERR_CRTL_RX_PASSIVE), c);
  CHECK(c.error_passive == 2);
  CHECK(c.error_frames == 7);
  // A short frame has no status byte.
  BusFrame shortf = Err(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE);
  shortf.len = 1;
  CountErrorFrame(shortf, c);
  CHECK(c.error_passive == 2);
  // Data frames change nothing.
  BusFrame data;
  data.id = CAN_ERR_BUSOFF;
  CountErrorFrame(data, c);
  CHECK(c.error_frames == 8);
  CHECK(c.bus_off == 1);

  // Several classes in one frame.
  BusCounters d;
  CountErrorFrame(Err(CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED, CAN_ERR_CRTL_TX_PASSIVE | CAN_ERR_CRTL_RX_OVERFLOW), d);
  CHECK(d.error_frames == 1);
  CHECK(d.bus_off == 1);
  CHECK(d.restarted == 1);
  CHECK(d.error_passive == 1);
  CHECK(d.rx_overflow == 1);
  CHECK(d.error_warning == 0);
}

TEST_CASE("error frames: descriptions") {
  CHECK(Describe(Err(CAN_ERR_BUSOFF)) == "bus-off");
  CHECK(Describe(Err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_WARNING)) ==
        "controller tx-warning rx-passive");
  CHECK(Describe(Err(CAN_ERR_ACK | CAN_ERR_BUSERROR)) == "no-ack bus-error");
  CHECK(Describe(Err(0)) == "unspecified");
  CHECK(Describe(Err(0x10000000 | CAN_ERR_RESTARTED)) == "restarted class=0x10000000");
  char tiny[4];
  CHECK(DescribeErrorFrame(Err(CAN_ERR_BUSOFF), tiny) == 3);
  CHECK(std::string(tiny) == "bus");
}

}  // namespace gw::can
