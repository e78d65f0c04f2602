#include "can/error_frame.h"

#include <linux/can/error.h>

#include <cstdio>

namespace gw::can {
namespace {

struct Bit {
  std::uint32_t mask;
  const char* name;
};

constexpr Bit kClasses[] = {
    {CAN_ERR_TX_TIMEOUT, "tx-timeout"}, {CAN_ERR_LOSTARB, "lost-arbitration"}, {CAN_ERR_CRTL, "controller"},
    {CAN_ERR_PROT, "protocol-violation"}, {CAN_ERR_TRX, "transceiver"},      {CAN_ERR_ACK, "no-ack"},
    {CAN_ERR_BUSOFF, "bus-off"},        {CAN_ERR_BUSERROR, "bus-error"},      {CAN_ERR_RESTARTED, "restarted"},
};

constexpr Bit kController[] = {
    {CAN_ERR_CRTL_RX_OVERFLOW, "rx-overflow"}, {CAN_ERR_CRTL_TX_OVERFLOW, "tx-overflow"},
    {CAN_ERR_CRTL_RX_WARNING, "rx-warning"},   {CAN_ERR_CRTL_TX_WARNING, "tx-warning"},
    {CAN_ERR_CRTL_RX_PASSIVE, "rx-passive"},   {CAN_ERR_CRTL_TX_PASSIVE, "tx-passive"},
    {CAN_ERR_CRTL_ACTIVE, "active"},
};

// The controller status byte, 0 when the frame does not carry one.
std::uint8_t ControllerBits(const BusFrame& f) {
  return ((f.id & CAN_ERR_CRTL) != 0 && f.len > 1) ? f.data[1] : 0;
}

class Writer {
 public:
  explicit Writer(std::span<char> out) : out_(out) {
    if (!out_.empty()) out_[0] = '\0';
  }
  void Word(const char* w) {
    if (n_ > 0) Put(' ');
    for (; *w != '\0'; ++w) Put(*w);
  }
  void Put(char c) {
    if (n_ + 1 < out_.size()) {
      out_[n_++] = c;
      out_[n_] = '\0';
    }
  }
  std::size_t size() const { return n_; }

 private:
  std::span<char> out_;
  std::size_t n_ = 0;
};

}  // namespace

void CountErrorFrame(const BusFrame& f, BusCounters& c) {
  if (!f.error) return;
  ++c.error_frames;
  if ((f.id & CAN_ERR_BUSOFF) != 0) ++c.bus_off;
  if ((f.id & CAN_ERR_RESTARTED) != 0) ++c.restarted;
  const std::uint8_t ctrl = ControllerBits(f);
  if ((ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) ++c.error_passive;
  if ((ctrl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) ++c.error_warning;
  if ((ctrl & CAN_ERR_CRTL_RX_OVERFLOW) != 0) ++c.rx_overflow;
}

std::size_t DescribeErrorFrame(const BusFrame& f, std::span<char> out) {
  Writer w(out);
  std::uint32_t known = 0;
  for (const Bit& b : kClasses) {
    known |= b.mask;
    if ((f.id & b.mask) == 0) continue;
    w.Word(b.name);
    if (b.mask == CAN_ERR_CRTL) {
      const std::uint8_t ctrl = ControllerBits(f);
      for (const Bit& k : kController) {
        if ((ctrl & k.mask) != 0) w.Word(k.name);
      }
    }
  }
  if ((f.id & ~known) != 0) {
    char other[24];
    std::snprintf(other, sizeof(other), "class=0x%X", static_cast<unsigned>(f.id & ~known));
    w.Word(other);
  }
  if (w.size() == 0) w.Word("unspecified");
  return w.size();
}

}  // namespace gw::can
