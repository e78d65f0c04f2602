// Fuzz target: the CAN frame decoders (protocol/frame_receiver.h and the codecs behind it).
// Input: byte 0 = generic joint count (mod 49), then records of 11 bytes: id (2 bytes LE; bit 15
// = extended, 29-bit ids take 2 more bits from byte 1 only), len, 8 data bytes. Every frame is
// accepted or rejected with a message, every frame is counted exactly once, and every accepted
// protected or Allegro frame re-encodes to the same bytes (the encoding is canonical).
#include <cmath>
#include <cstdint>
#include <cstring>

#include "protocol/frame_receiver.h"

namespace {

bool Same(const gw::can::CanFrame& a, const gw::can::CanFrame& b) {
  return a.id == b.id && a.len == b.len && std::memcmp(a.data, b.data, 8) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gw::can;
  if (size < 1) return 0;
  static FrameReceiver rx;  // a few hundred bytes: keep it off the stack
  const int joint_count = data[0] % (kMaxJoints + 1);
  if (!rx.Configure(CanIdPlan{}, joint_count).ok()) __builtin_trap();
  std::uint32_t fed = 0;
  for (std::size_t off = 1; off + 11 <= size; off += 11) {
    const std::uint8_t* r = data + off;
    CanFrame f;
    f.extended = (r[1] & 0x80u) != 0;
    f.id = (static_cast<std::uint32_t>(r[1] & 0x7Fu) << 8 | r[0]) & (f.extended ? 0x1FFFFFFFu : 0x7FFu);
    f.len = r[2];
    std::memcpy(f.data, r + 3, 8);
    Received out;
    const gw::Status s = rx.Receive(f, out);
    ++fed;
    if (!s.ok()) {
      if (s.message()[0] == '\0') __builtin_trap();  // an error must say why
      continue;
    }
    CanFrame again;
    switch (out.kind) {
      case FrameKind::kEvent:
        if (!EncodeEvent(out.event.event, out.event.e2e.counter, f.id, again).ok() || !Same(f, again)) __builtin_trap();
        break;
      case FrameKind::kStatus:
        if (!EncodeStatus(out.status, out.status.e2e.counter, f.id, again).ok() || !Same(f, again)) __builtin_trap();
        break;
      case FrameKind::kMeasurement:
        if (!EncodeMeasurement(out.measurement, out.measurement.e2e.counter, f.id, again).ok() || !Same(f, again)) {
          __builtin_trap();
        }
        break;
      case FrameKind::kAllegroFingerPose:
        if (!EncodeAllegroFingerPose(out.finger, 0, again).ok() || !Same(f, again)) __builtin_trap();
        break;
      case FrameKind::kJoints:
        for (float v : rx.joints()) {
          if (!std::isfinite(v) || std::abs(v) > 3.2768f) __builtin_trap();
        }
        break;
      case FrameKind::kArmPosePosition:
      case FrameKind::kArmPoseOrientation: {
        const ArmPose& p = rx.arm_pose();
        double n2 = 0;
        for (double q : p.orientation) n2 += q * q;
        if (std::abs(n2 - 1.0) > 1e-9) __builtin_trap();
        break;
      }
      case FrameKind::kOther:
        break;
    }
  }
  const ReceiveCounters& c = rx.counters();
  if (c.frames != fed ||
      c.accepted + c.wrong_length + c.invalid + c.crc_errors + c.sequence_errors != c.frames) {
    __builtin_trap();
  }
  return 0;
}
