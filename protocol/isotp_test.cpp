#include "protocol/isotp.h"

#include <doctest/doctest.h>

#include <cstring>
#include <string>
#include <vector>

#include "core/alloc_counter.h"
#include "testing/says.h"

namespace gw::can::isotp {
namespace {

using ::gw::testing::Says;

constexpr std::uint32_t kTester = 0x7A0;
constexpr std::uint32_t kUs = 0x7A8;

std::vector<std::uint8_t> Pattern(std::size_t n, unsigned seed = 1) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>((i * 31u + seed * 7u + (i >> 8)) & 0xFFu);
  return v;
}

CanFrame Frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.len = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (std::uint8_t b : bytes) f.data[i++] = b;
  return f;
}

// A Sender -> Receiver pair over an ideal bus, with the time advanced 1 us per bus step and
// jumped forward whenever the sender is held back by STmin.
struct Link {
  std::vector<std::uint8_t> buffer = std::vector<std::uint8_t>(kMaxPayload);
  Sender tx;
  Receiver rx;
  std::int64_t now = 0;
  std::vector<std::uint8_t> received;
  std::vector<CanFrame> data_frames;
  std::vector<std::int64_t> data_times;
  int flow_controls = 0;

  explicit Link(std::uint8_t bs, std::uint8_t st_min) {
    ReceiverConfig rc;
    rc.tx_id = kUs;
    rc.block_size = bs;
    rc.st_min = st_min;
    REQUIRE(rx.Init(buffer, rc).ok());
    SenderConfig sc;
    sc.tx_id = kTester;
    REQUIRE(tx.Init(sc).ok());
  }

  // Runs to completion; returns false if it stalls.
  bool Transfer(const std::vector<std::uint8_t>& payload) {
    if (!tx.Start(payload, now).ok()) return false;
    for (int guard = 0; guard < 100000; ++guard) {
      CanFrame f;
      if (tx.NextFrame(now, f)) {
        data_frames.push_back(f);
        data_times.push_back(now);
        Receiver::Output out;
        if (!rx.OnFrame(f, now, out).ok()) return false;
        if (out.message_ready) {
          received.assign(out.message.begin(), out.message.end());
          return !tx.busy();
        }
        if (out.send_flow_control) {
          ++flow_controls;
          if (!tx.OnFlowControl(out.flow_control, now).ok()) return false;
        }
        now += 1;
      } else {
        if (!tx.busy()) return false;
        now += 50;  // held back by STmin (or stalled waiting for a FC: the guard ends it)
      }
    }
    return false;
  }
};

TEST_CASE("round trips through Sender -> Receiver for the edge lengths, BS 0 and BS 2") {
  for (std::uint8_t bs : {std::uint8_t{0}, std::uint8_t{2}}) {
    for (std::size_t n : {std::size_t{1}, std::size_t{7}, std::size_t{8}, std::size_t{13}, std::size_t{14},
                          std::size_t{62}, std::size_t{63}, std::size_t{111}, std::size_t{112}, std::size_t{4095}}) {
      CAPTURE(bs);
      CAPTURE(n);
      Link link(bs, 0);
      const std::vector<std::uint8_t> payload = Pattern(n, static_cast<unsigned>(n));
      REQUIRE(link.Transfer(payload));
      CHECK(link.received == payload);
      // Frame count: 1 SF, or FF + ceil((n - 6) / 7) CFs.
      const std::size_t frames = n <= 7 ? 1 : 1 + (n - 6 + 6) / 7;
      CHECK(link.data_frames.size() == frames);
      // Flow control: one after the FF, and with BS=2 one after every 2nd CF but the last.
      const std::size_t cfs = frames - 1;
      const std::size_t fcs = n <= 7 ? 0 : 1 + (bs == 0 ? 0 : (cfs - 1) / bs);
      CHECK(static_cast<std::size_t>(link.flow_controls) == fcs);
      for (const CanFrame& f : link.data_frames) {
        CHECK(f.len == 8);
        CHECK(f.id == kTester);
      }
      // Padding: the bytes after the payload in the last frame are 0xCC.
      const CanFrame& last = link.data_frames.back();
      const std::size_t used = n <= 7 ? 1 + n : 1 + (n - 6 - 7 * (cfs - 1));
      for (std::size_t i = used; i < 8; ++i) CHECK(last.data[i] == kPadding);
      CHECK(link.rx.counters().messages == 1);
      CHECK(link.tx.counters().messages == 1);
    }
  }
}

TEST_CASE("the wire format is the ISO 15765-2 one") {
  Link link(0, 0);
  const std::vector<std::uint8_t> payload = Pattern(20);
  REQUIRE(link.Transfer(payload));
  const CanFrame& ff = link.data_frames[0];
  CHECK(ff.data[0] == 0x10);
  CHECK(ff.data[1] == 20);
  CHECK(std::memcmp(ff.data + 2, payload.data(), 6) == 0);
  CHECK(link.data_frames[1].data[0] == 0x21);
  CHECK(link.data_frames[2].data[0] == 0x22);
  // 4095 bytes: FF length nibble 0xF, CF sequence numbers wrap 15 -> 0.
  Link big(0, 0);
  REQUIRE(big.Transfer(Pattern(4095)));
  CHECK(big.data_frames[0].data[0] == 0x1F);
  CHECK(big.data_frames[0].data[1] == 0xFF);
  CHECK(big.data_frames[15].data[0] == 0x2F);
  CHECK(big.data_frames[16].data[0] == 0x20);
  CHECK(big.data_frames[17].data[0] == 0x21);
  // The flow control the receiver sends.
  const CanFrame fc = MakeFlowControl(kUs, FlowStatus::kContinue, 2, 0xF3);
  CHECK(fc.data[0] == 0x30);
  CHECK(fc.data[1] == 2);
  CHECK(fc.data[2] == 0xF3);
  CHECK(fc.data[3] == kPadding);
  CHECK(fc.len == 8);
}

TEST_CASE("STmin: NextFrame returns false until the separation time has passed") {
  CHECK(StMinToUs(0) == 0);
  CHECK(StMinToUs(5) == 5000);
  CHECK(StMinToUs(0x7F) == 127000);
  CHECK(StMinToUs(0xF1) == 100);
  CHECK(StMinToUs(0xF9) == 900);
  CHECK(StMinToUs(0x80) == 127000);  // reserved
  CHECK(StMinToUs(0xFA) == 127000);  // reserved

  for (std::uint8_t st : {std::uint8_t{3}, std::uint8_t{0xF5}}) {
    CAPTURE(int{st});
    Sender tx;
    SenderConfig sc;
    sc.tx_id = kTester;
    REQUIRE(tx.Init(sc).ok());
    const std::vector<std::uint8_t> payload = Pattern(30);
    REQUIRE(tx.Start(payload, 0).ok());
    CanFrame f;
    REQUIRE(tx.NextFrame(0, f));  // FF
    CHECK_FALSE(tx.NextFrame(0, f));  // waiting for FC
    REQUIRE(tx.OnFlowControl(MakeFlowControl(kUs, FlowStatus::kContinue, 0, st), 10).ok());
    REQUIRE(tx.NextFrame(10, f));  // the first CF goes at once
    const std::int64_t gap = StMinToUs(st);
    CHECK_FALSE(tx.NextFrame(10 + gap - 1, f));
    REQUIRE(tx.NextFrame(10 + gap, f));
    CHECK(f.data[0] == 0x22);
    CHECK_FALSE(tx.NextFrame(10 + 2 * gap - 1, f));
    CHECK(tx.NextFrame(10 + 2 * gap, f));
  }

  // Through the pair: every CF gap honours STmin (2 ms).
  Link link(0, 2);
  REQUIRE(link.Transfer(Pattern(100)));
  for (std::size_t i = 2; i < link.data_times.size(); ++i) CHECK(link.data_times[i] - link.data_times[i - 1] >= 2000);
}

TEST_CASE("block size: the sender stops after BS frames until the next flow control") {
  Sender tx;
  SenderConfig sc;
  sc.tx_id = kTester;
  REQUIRE(tx.Init(sc).ok());
  const std::vector<std::uint8_t> payload = Pattern(50);  // FF + 7 CFs
  REQUIRE(tx.Start(payload, 0).ok());
  CanFrame f;
  REQUIRE(tx.NextFrame(0, f));
  REQUIRE(tx.OnFlowControl(MakeFlowControl(kUs, FlowStatus::kContinue, 3, 0), 0).ok());
  for (int i = 0; i < 3; ++i) REQUIRE(tx.NextFrame(0, f));
  CHECK(tx.waiting_for_flow_control());
  CHECK_FALSE(tx.NextFrame(0, f));
  // FC(wait) keeps it waiting and restarts N_Bs.
  REQUIRE(tx.OnFlowControl(MakeFlowControl(kUs, FlowStatus::kWait, 0, 0), 900000).ok());
  tx.Tick(1500000);
  CHECK(tx.busy());
  REQUIRE(tx.OnFlowControl(MakeFlowControl(kUs, FlowStatus::kContinue, 0, 0), 1500000).ok());
  int n = 0;
  while (tx.NextFrame(1500000, f)) ++n;
  CHECK(n == 4);
  CHECK_FALSE(tx.busy());
  CHECK(tx.counters().wait_frames == 1);
}

TEST_CASE("single, first, consecutive and flow-control frames decoded by hand") {
  std::vector<std::uint8_t> buf(64);
  Receiver rx;
  ReceiverConfig rc;
  rc.tx_id = kUs;
  rc.block_size = 0;
  rc.st_min = 0x0A;
  REQUIRE(rx.Init(buf, rc).ok());
  Receiver::Output out;
  // SF of 3 bytes, unpadded (len 4) is fine.
  REQUIRE(rx.OnFrame(Frame(kTester, {0x03, 'a', 'b', 'c'}), 0, out).ok());
  REQUIRE(out.message_ready);
  CHECK(std::string(out.message.begin(), out.message.end()) == "abc");
  CHECK_FALSE(out.send_flow_control);
  // FF of 10 bytes, then one CF with 4.
  REQUIRE(rx.OnFrame(Frame(kTester, {0x10, 10, 1, 2, 3, 4, 5, 6}), 0, out).ok());
  CHECK_FALSE(out.message_ready);
  REQUIRE(out.send_flow_control);
  CHECK(out.flow_control.id == kUs);
  CHECK(out.flow_control.data[0] == 0x30);
  CHECK(out.flow_control.data[1] == 0);
  CHECK(out.flow_control.data[2] == 0x0A);
  REQUIRE(rx.OnFrame(Frame(kTester, {0x21, 7, 8, 9, 10, 0xCC, 0xCC, 0xCC}), 10, out).ok());
  REQUIRE(out.message_ready);
  CHECK(std::vector<std::uint8_t>(out.message.begin(), out.message.end()) ==
        std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
  CHECK(rx.counters().messages == 2);
}

TEST_CASE("wrong sequence number: clear error, message dropped, the next message is fine") {
  std::vector<std::uint8_t> buf(64);
  Receiver rx;
  REQUIRE(rx.Init(buf).ok());
  Receiver::Output out;
  REQUIRE(rx.OnFrame(Frame(kTester, {0x10, 20, 1, 2, 3, 4, 5, 6}), 0, out).ok());
  REQUIRE(rx.OnFrame(Frame(kTester, {0x21, 1, 2, 3, 4, 5, 6, 7}), 0, out).ok());
  const Status s = rx.OnFrame(Frame(kTester, {0x23, 1, 2, 3, 4, 5, 6, 7}), 0, out);
  CHECK(s.code() == StatusCode::kDataLoss);
  CHECK(Says(s, "sequence number 3, expected 2"));
  CHECK_FALSE(out.message_ready);
  CHECK_FALSE(rx.receiving());
  CHECK(rx.counters().wrong_sequence == 1);
  // The rest of the aborted message is "unexpected", then a fresh message works.
  CHECK(rx.OnFrame(Frame(kTester, {0x22, 1, 2, 3, 4, 5, 6, 7}), 0, out).code() == StatusCode::kFailedPrecondition);
  CHECK(rx.counters().unexpected == 1);
  REQUIRE(rx.OnFrame(Frame(kTester, {0x02, 9, 8}), 0, out).ok());
  CHECK(out.message_ready);
  CHECK(out.message.size() == 2);
}

TEST_CASE("N_Cr timeout: Tick aborts and counts; a late CF is reported as such") {
  std::vector<std::uint8_t> buf(64);
  Receiver rx;
  ReceiverConfig rc;
  rc.n_cr_us = 1000000;
  REQUIRE(rx.Init(buf, rc).ok());
  Receiver::Output out;
  REQUIRE(rx.OnFrame(Frame(kTester, {0x10, 20, 1, 2, 3, 4, 5, 6}), 0, out).ok());
  REQUIRE(rx.OnFrame(Frame(kTester, {0x21, 1, 2, 3, 4, 5, 6, 7}), 500000, out).ok());
  rx.Tick(1499999);  // the deadline restarts at each CF
  CHECK(rx.receiving());
  rx.Tick(1500000);
  CHECK_FALSE(rx.receiving());
  CHECK(rx.counters().timeouts == 1);
  // Without a Tick, the late CF itself finds the deadline passed.
  REQUIRE(rx.OnFrame(Frame(kTester, {0x10, 20, 1, 2, 3, 4, 5, 6}), 2000000, out).ok());
  const Status late = rx.OnFrame(Frame(kTester, {0x21, 1, 2, 3, 4, 5, 6, 7}), 3000000, out);
  CHECK(late.code() == StatusCode::kDeadlineExceeded);
  CHECK(rx.counters().timeouts == 2);
  CHECK_FALSE(out.message_ready);

  // N_Bs on the sender: no FC within 1 s.
  Sender tx;
  SenderConfig sc;
  sc.tx_id = kTester;
  REQUIRE(tx.Init(sc).ok());
  const std::vector<std::uint8_t> payload = Pattern(20);
  REQUIRE(tx.Start(payload, 0).ok());
  CanFrame f;
  REQUIRE(tx.NextFrame(0, f));
  tx.Tick(999999);
  CHECK(tx.busy());
  tx.Tick(1000000);
  CHECK_FALSE(tx.busy());
  CHECK(tx.counters().timeouts == 1);
  // A late FC after the deadline (no Tick in between) is rejected as late.
  REQUIRE(tx.Start(payload, 2000000).ok());
  REQUIRE(tx.NextFrame(2000000, f));
  CHECK(tx.OnFlowControl(MakeFlowControl(kUs, FlowStatus::kContinue, 0, 0), 3000001).code() == StatusCode::kDeadlineExceeded);
  CHECK_FALSE(tx.busy());
  // And the sender is usable again.
  REQUIRE(tx.Start(payload, 4000000).ok());
  CHECK(tx.busy());
}

TEST_CASE("an escape first frame (FF_DL = 0, 32-bit length) with a length that fits: its data from byte 6") {
  // ISO 15765-2:2016 lets a sender use the escape for any FF_DL >= 8; the Linux can-isotp
  // receiver accepts it. 20 bytes: 2 in the FF (bytes 6..7), then 7 + 7 + 4 in three CFs.
  const std::vector<std::uint8_t> msg = Pattern(20, 3);
  std::vector<std::uint8_t> buf(100);
  Receiver rx;
  ReceiverConfig rc;
  rc.tx_id = kUs;
  REQUIRE(rx.Init(buf, rc).ok());
  Receiver::Output out;
  REQUIRE(rx.OnFrame(Frame(kTester, {0x10, 0x00, 0x00, 0x00, 0x00, 20, msg[0], msg[1]}), 0, out).ok());
  REQUIRE(out.send_flow_control);
  CHECK(out.flow_control.data[0] == 0x30);  // continue to send
  std::size_t at = 2;
  for (std::uint8_t sn = 1; at < msg.size(); ++sn) {
    CanFrame cf;
    cf.id = kTester;
    cf.len = 8;
    cf.data[0] = static_cast<std::uint8_t>(0x20 | sn);
    for (std::size_t i = 1; i < 8; ++i) cf.data[i] = at < msg.size() ? msg[at++] : 0xCC;
    REQUIRE(rx.OnFrame(cf, 10 * sn, out).ok());
  }
  REQUIRE(out.message_ready);
  CHECK(std::vector<std::uint8_t>(out.message.begin(), out.message.end()) == msg);
  CHECK(rx.counters().malformed == 0);
  // An escape length below FF_DLmin (8) is malformed, as the classic one is.
  CHECK(rx.OnFrame(Frame(kTester, {0x10, 0x00, 0x00, 0x00, 0x00, 7, 1, 2}), 0, out).code() ==
        StatusCode::kInvalidArgument);
  CHECK(rx.counters().malformed == 1);
}

TEST_CASE("overlong lengths: FF beyond the buffer or 4095 -> overflow FC, no state change") {
  std::vector<std::uint8_t> buf(100);
  Receiver rx;
  ReceiverConfig rc;
  rc.tx_id = kUs;
  REQUIRE(rx.Init(buf, rc).ok());
  Receiver::Output out;
  Status s = rx.OnFrame(Frame(kTester, {0x10, 101, 1, 2, 3, 4, 5, 6}), 0, out);
  CHECK(s.code() == StatusCode::kResourceExhausted);
  CHECK(Says(s, "101"));
  REQUIRE(out.send_flow_control);
  CHECK(out.flow_control.data[0] == 0x32);  // FC overflow
  CHECK_FALSE(rx.receiving());
  CHECK(rx.counters().overflow == 1);
  // The 32-bit escape length (FF_DL = 0) is always longer than ISO-TP classic's 4095.
  s = rx.OnFrame(Frame(kTester, {0x10, 0x00, 0x00, 0x01, 0x00, 0x00, 1, 2}), 0, out);
  CHECK(s.code() == StatusCode::kResourceExhausted);
  CHECK(out.flow_control.data[0] == 0x32);
  // A 4096-byte escape does not fit the 4095-byte limit.
  std::vector<std::uint8_t> big(kMaxPayload + 100);
  Receiver rx2;
  REQUIRE(rx2.Init(big).ok());
  s = rx2.OnFrame(Frame(kTester, {0x10, 0x00, 0x00, 0x00, 0x10, 0x00, 1, 2}), 0, out);  // 4096
  CHECK(s.code() == StatusCode::kResourceExhausted);  // the buffer is capped at 4095
  // Malformed: FF with a length that fits an SF, short FF, SF_DL 0 or > 7 or beyond len.
  CHECK(rx.OnFrame(Frame(kTester, {0x10, 7, 1, 2, 3, 4, 5, 6}), 0, out).code() == StatusCode::kInvalidArgument);
  CHECK(rx.OnFrame(Frame(kTester, {0x10, 20, 1, 2, 3}), 0, out).code() == StatusCode::kInvalidArgument);
  CHECK(rx.OnFrame(Frame(kTester, {0x00, 1, 2}), 0, out).code() == StatusCode::kInvalidArgument);
  CHECK(rx.OnFrame(Frame(kTester, {0x08, 1, 2, 3, 4, 5, 6, 7}), 0, out).code() == StatusCode::kInvalidArgument);
  CHECK(rx.OnFrame(Frame(kTester, {0x05, 1, 2}), 0, out).code() == StatusCode::kInvalidArgument);
  CanFrame empty;
  empty.id = kTester;
  CHECK(rx.OnFrame(empty, 0, out).code() == StatusCode::kInvalidArgument);
  CHECK(rx.counters().malformed == 6);
  // The sender refuses overlong and empty payloads.
  Sender tx;
  SenderConfig sc;
  REQUIRE(tx.Init(sc).ok());
  std::vector<std::uint8_t> too_long(4096);
  CHECK(tx.Start(too_long, 0).code() == StatusCode::kInvalidArgument);
  CHECK(tx.Start({}, 0).code() == StatusCode::kInvalidArgument);
  CHECK_FALSE(tx.busy());
}

TEST_CASE("a malformed frame during a reception does not disturb it") {
  std::vector<std::uint8_t> buf(64);
  Receiver rx;
  REQUIRE(rx.Init(buf).ok());
  Receiver::Output out;
  const std::vector<std::uint8_t> payload = Pattern(20);
  CanFrame ff = Frame(kTester, {0x10, 20, 0, 0, 0, 0, 0, 0});
  std::memcpy(ff.data + 2, payload.data(), 6);
  REQUIRE(rx.OnFrame(ff, 0, out).ok());
  CHECK(rx.OnFrame(Frame(kTester, {0x21, 1}), 0, out).code() == StatusCode::kInvalidArgument);  // CF too short
  CHECK(rx.OnFrame(Frame(kTester, {0x00}), 0, out).code() == StatusCode::kInvalidArgument);     // SF_DL 0
  CHECK(rx.OnFrame(Frame(kTester, {0x30, 0, 0}), 0, out).code() == StatusCode::kInvalidArgument);  // FC
  CHECK(rx.OnFrame(Frame(kTester, {0x45, 0, 0}), 0, out).code() == StatusCode::kInvalidArgument);  // type 4
  CHECK(rx.receiving());
  for (int k = 0; k < 2; ++k) {
    CanFrame cf = Frame(kTester, {static_cast<std::uint8_t>(0x21 + k), 0, 0, 0, 0, 0, 0, 0});
    std::memcpy(cf.data + 1, payload.data() + 6 + 7 * k, 7);
    REQUIRE(rx.OnFrame(cf, 0, out).ok());
  }
  REQUIRE(out.message_ready);
  CHECK(std::vector<std::uint8_t>(out.message.begin(), out.message.end()) == payload);
  CHECK(rx.counters().unexpected == 2);
  CHECK(rx.counters().malformed == 2);
}

TEST_CASE("interleaved senders: a new FF or SF aborts the message in progress and is accepted") {
  std::vector<std::uint8_t> buf(64);
  Receiver rx;
  REQUIRE(rx.Init(buf).ok());
  Receiver::Output out;
  // Sender A starts 20 bytes, sender B interrupts with its own 15 bytes.
  REQUIRE(rx.OnFrame(Frame(kTester, {0x10, 20, 'a', 'a', 'a', 'a', 'a', 'a'}), 0, out).ok());
  REQUIRE(rx.OnFrame(Frame(kTester, {0x21, 'a', 'a', 'a', 'a', 'a', 'a', 'a'}), 0, out).ok());
  REQUIRE(rx.OnFrame(Frame(kTester, {0x10, 15, 'b', 'b', 'b', 'b', 'b', 'b'}), 0, out).ok());
  CHECK(out.send_flow_control);
  CHECK(rx.counters().interrupted == 1);
  // A's next CF (SN 2) is out of sequence for B's message (expects 1): B is dropped too.
  CHECK(rx.OnFrame(Frame(kTester, {0x22, 'a', 'a', 'a', 'a', 'a', 'a', 'a'}), 0, out).code() == StatusCode::kDataLoss);
  // B again, completes; an SF in the middle of a new transfer also interrupts it.
  REQUIRE(rx.OnFrame(Frame(kTester, {0x10, 15, 'b', 'b', 'b', 'b', 'b', 'b'}), 0, out).ok());
  REQUIRE(rx.OnFrame(Frame(kTester, {0x21, 'b', 'b', 'b', 'b', 'b', 'b', 'b'}), 0, out).ok());
  REQUIRE(rx.OnFrame(Frame(kTester, {0x22, 'b', 'b', 0xCC, 0xCC, 0xCC, 0xCC, 0xCC}), 0, out).ok());
  REQUIRE(out.message_ready);
  CHECK(std::string(out.message.begin(), out.message.end()) == std::string(15, 'b'));
  REQUIRE(rx.OnFrame(Frame(kTester, {0x10, 15, 'b', 'b', 'b', 'b', 'b', 'b'}), 0, out).ok());
  REQUIRE(rx.OnFrame(Frame(kTester, {0x01, 'c'}), 0, out).ok());
  REQUIRE(out.message_ready);
  CHECK(std::string(out.message.begin(), out.message.end()) == "c");
  CHECK(rx.counters().interrupted == 2);
  CHECK(rx.counters().wrong_sequence == 1);
  CHECK(rx.counters().messages == 2);
}

TEST_CASE("sender: flow-control errors are clear and leave it usable") {
  Sender tx;
  SenderConfig sc;
  sc.tx_id = kTester;
  sc.max_wait_frames = 2;
  REQUIRE(tx.Init(sc).ok());
  const std::vector<std::uint8_t> payload = Pattern(40);
  CanFrame f;
  // FC while idle: ignored.
  CHECK(tx.OnFlowControl(MakeFlowControl(kUs, FlowStatus::kContinue, 0, 0), 0).code() == StatusCode::kFailedPrecondition);
  // Busy: a second Start is refused and the first message continues.
  REQUIRE(tx.Start(payload, 0).ok());
  CHECK(tx.Start(payload, 0).code() == StatusCode::kFailedPrecondition);
  REQUIRE(tx.NextFrame(0, f));
  // Too short, not an FC: ignored, still waiting.
  CHECK(tx.OnFlowControl(Frame(kUs, {0x30, 0}), 0).code() == StatusCode::kInvalidArgument);
  CHECK(tx.OnFlowControl(Frame(kUs, {0x21, 0, 0}), 0).code() == StatusCode::kInvalidArgument);
  CHECK(tx.waiting_for_flow_control());
  // Overflow from the receiver.
  Status s = tx.OnFlowControl(MakeFlowControl(kUs, FlowStatus::kOverflow, 0, 0), 0);
  CHECK(s.code() == StatusCode::kResourceExhausted);
  CHECK(Says(s, "overflow"));
  CHECK_FALSE(tx.busy());
  // Invalid flow status 5.
  REQUIRE(tx.Start(payload, 0).ok());
  REQUIRE(tx.NextFrame(0, f));
  CHECK(tx.OnFlowControl(Frame(kUs, {0x35, 0, 0}), 0).code() == StatusCode::kInvalidArgument);
  CHECK_FALSE(tx.busy());
  // Too many waits.
  REQUIRE(tx.Start(payload, 0).ok());
  REQUIRE(tx.NextFrame(0, f));
  REQUIRE(tx.OnFlowControl(MakeFlowControl(kUs, FlowStatus::kWait, 0, 0), 0).ok());
  REQUIRE(tx.OnFlowControl(MakeFlowControl(kUs, FlowStatus::kWait, 0, 0), 0).ok());
  CHECK(tx.OnFlowControl(MakeFlowControl(kUs, FlowStatus::kWait, 0, 0), 0).code() == StatusCode::kUnavailable);
  CHECK_FALSE(tx.busy());
  // FC in the middle of a block (BS = 0: no FC expected): unexpected, ignored.
  REQUIRE(tx.Start(payload, 0).ok());
  REQUIRE(tx.NextFrame(0, f));
  REQUIRE(tx.OnFlowControl(MakeFlowControl(kUs, FlowStatus::kContinue, 0, 0), 0).ok());
  REQUIRE(tx.NextFrame(0, f));
  CHECK(tx.OnFlowControl(MakeFlowControl(kUs, FlowStatus::kContinue, 0, 0), 0).code() == StatusCode::kFailedPrecondition);
  int n = 0;
  while (tx.NextFrame(0, f)) ++n;
  CHECK(n == 4);  // 40 = 6 + 5 x 7 -> 5 CFs, one already sent
  CHECK(tx.counters().messages == 1);
  CHECK(tx.counters().overflow == 1);
  CHECK(tx.counters().aborted == 2);
  CHECK(tx.counters().unexpected == 2);
  CHECK(tx.counters().malformed == 2);
}

TEST_CASE("init rejects bad configs") {
  Receiver rx;
  std::vector<std::uint8_t> buf(8);
  CHECK(rx.Init({}).code() == StatusCode::kInvalidArgument);
  ReceiverConfig rc;
  rc.n_cr_us = 0;
  CHECK(rx.Init(buf, rc).code() == StatusCode::kInvalidArgument);
  rc = {};
  rc.tx_id = 0x800;
  CHECK(rx.Init(buf, rc).code() == StatusCode::kInvalidArgument);
  Sender tx;
  SenderConfig sc;
  sc.n_bs_us = -1;
  CHECK(tx.Init(sc).code() == StatusCode::kInvalidArgument);
}

TEST_CASE("steady state is allocation-free") {
  std::vector<std::uint8_t> buf(kMaxPayload);
  const std::vector<std::uint8_t> payload = Pattern(300);
  Receiver rx;
  ReceiverConfig rc;
  rc.block_size = 4;
  REQUIRE(rx.Init(buf, rc).ok());
  Sender tx;
  REQUIRE(tx.Init(SenderConfig{}).ok());
  std::size_t delivered = 0;
  gw::alloc::Scope scope;
  for (int round = 0; round < 3; ++round) {
    REQUIRE(tx.Start(payload, 0).ok());
    CanFrame f;
    while (tx.busy()) {
      if (!tx.NextFrame(0, f)) break;
      Receiver::Output out;
      if (!rx.OnFrame(f, 0, out).ok()) break;
      if (out.send_flow_control && !tx.OnFlowControl(out.flow_control, 0).ok()) break;
      if (out.message_ready) delivered += out.message.size();
    }
    tx.Tick(0);
    rx.Tick(0);
  }
  CHECK(scope.allocations() == 0);
  CHECK(delivered == 3 * payload.size());
}

}  // namespace
}  // namespace gw::can::isotp
