// Fuzz target: ISO-TP reassembly (protocol/isotp.h). Input: byte 0 = receiver BS, byte 1 =
// receiver STmin, then records of 10 bytes: time step (x 100 us), frame len, 8 data bytes. Each
// frame goes to a Receiver and, if it is a flow-control frame, to a Sender that keeps sending a
// known payload. Invariants: every error says why; a delivered message is 1..4095 bytes, an SF
// delivers exactly its bytes; the sender's frames are valid ISO-TP frames of its own payload;
// both machines stay usable (a clean transfer after the fuzzed frames succeeds).
#include <cstdint>
#include <cstring>

#include "protocol/isotp.h"

namespace {

using gw::can::CanFrame;
namespace isotp = gw::can::isotp;

std::uint8_t g_rx_buffer[isotp::kMaxPayload];
std::uint8_t g_payload[600];

void Check(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  for (std::size_t i = 0; i < sizeof(g_payload); ++i) g_payload[i] = static_cast<std::uint8_t>(i * 7u);
  isotp::Receiver rx;
  isotp::ReceiverConfig rc;
  rc.tx_id = 0x7A8;
  rc.block_size = data[0];
  rc.st_min = data[1];
  Check(rx.Init(g_rx_buffer, rc).ok());
  isotp::Sender tx;
  isotp::SenderConfig sc;
  sc.tx_id = 0x7A8;
  Check(tx.Init(sc).ok());
  std::int64_t now = 0;
  std::size_t payload_len = 100;
  for (std::size_t off = 2; off + 10 <= size; off += 10) {
    const std::uint8_t* r = data + off;
    now += std::int64_t{r[0]} * 100;
    CanFrame f;
    f.id = 0x7A0;
    f.len = r[1];
    std::memcpy(f.data, r + 2, 8);
    isotp::Receiver::Output out;
    const gw::Status s = rx.OnFrame(f, now, out);
    if (!s.ok()) Check(s.message()[0] != '\0');
    if (out.message_ready) {
      Check(s.ok());
      Check(!out.message.empty() && out.message.size() <= isotp::kMaxPayload);
      Check(out.message.data() == g_rx_buffer);
      if (isotp::PciType(f) == 0) Check(std::memcmp(out.message.data(), f.data + 1, out.message.size()) == 0);
    }
    if (out.send_flow_control) Check(out.flow_control.len == 8 && (out.flow_control.data[0] >> 4) == 3);
    // The sender: start a message whenever idle, feed it FCs, drain what is due.
    if (!tx.busy()) {
      payload_len = 1 + (payload_len * 13 + r[0]) % sizeof(g_payload);
      Check(tx.Start(std::span<const std::uint8_t>(g_payload, payload_len), now).ok());
    }
    if (f.len >= 1 && isotp::PciType(f) == 3) {
      const gw::Status fs = tx.OnFlowControl(f, now);
      if (!fs.ok()) Check(fs.message()[0] != '\0');
    }
    CanFrame o;
    for (int k = 0; k < 4 && tx.NextFrame(now, o); ++k) {
      Check(o.len == 8 && o.id == 0x7A8);
      const std::uint8_t type = static_cast<std::uint8_t>(o.data[0] >> 4);
      Check(type <= 2);
      if (type == 0) Check(std::memcmp(o.data + 1, g_payload, o.data[0] & 0x0Fu) == 0);
      if (type == 1) Check(std::memcmp(o.data + 2, g_payload, 6) == 0);
    }
    rx.Tick(now);
    tx.Tick(now);
  }
  // Still usable: a clean 300-byte transfer from a fresh sender into the fuzzed receiver.
  isotp::Sender clean;
  Check(clean.Init(isotp::SenderConfig{0x7A0}).ok());
  now += 10'000'000;
  rx.Tick(now);
  Check(clean.Start(std::span<const std::uint8_t>(g_payload, 300), now).ok());
  bool delivered = false;
  for (int guard = 0; guard < 10000 && !delivered; ++guard) {
    CanFrame f;
    if (!clean.NextFrame(now, f)) {
      now += 1000;
      continue;
    }
    isotp::Receiver::Output out;
    Check(rx.OnFrame(f, now, out).ok());
    if (out.send_flow_control) Check(clean.OnFlowControl(out.flow_control, now).ok());
    if (out.message_ready) {
      Check(out.message.size() == 300 && std::memcmp(out.message.data(), g_payload, 300) == 0);
      delivered = true;
    }
  }
  Check(delivered);
  return 0;
}
