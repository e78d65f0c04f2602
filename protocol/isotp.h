#pragma once
/// \file
/// ISO-TP (ISO 15765-2) transport for the service channel: classic CAN, 8-byte frames, normal
/// addressing (the whole 11-bit id is the address, no address byte), payloads of 1..4095 bytes.
/// Every frame we send is padded to 8 bytes with 0xCC.
///
///   PCI byte 0   frame             payload
///   0x0L         single (SF)       L = 1..7 bytes in bytes 1..L
///   0x1H LL      first (FF)        length 0xHLL = 8..4095, first 6 bytes in bytes 2..7
///   0x10 00 L32  escape FF         (received only) 32-bit length L32 in bytes 2..5 (>= 8; above
///                                  4095 refused with an overflow FC), first 2 bytes in 6..7
///   0x2N         consecutive (CF)  sequence number N = 1, 2, .. 15, 0, 1 ..; up to 7 bytes
///   0x3S BS ST   flow control (FC) S = 0 continue, 1 wait, 2 overflow; BS frames per block
///                                  (0 = no further FC); ST = STmin (0..127 ms, 0xF1..0xF9 =
///                                  100..900 us, other values read as 127 ms)
///
/// Pure state machines, no clock and no I/O: the caller passes every received frame and the
/// current time in microseconds (any monotonic origin), calls Tick() periodically for the
/// timeouts, and sends the frames it is handed. Both are O(1) per frame (O(7) byte copies),
/// allocation-free; the Receiver reassembles into a caller-owned buffer, the Sender reads the
/// caller's payload in place (it must stay valid while busy()).
///
/// Errors: every rejected frame returns a Status saying why, is counted, and leaves the
/// machine usable: a malformed frame (bad length field, frame too short) is ignored and does
/// not disturb a reception in progress; a protocol violation (wrong sequence number, timeout,
/// overflow) aborts the message in progress and the machine is idle again.
///
/// Interleaved senders (ISO 15765-2 9.8.3, "unexpected N_PDU"): a Single or First Frame that
/// arrives while a segmented message is being received aborts that message (counted in
/// `interrupted`) and starts the new one. Normal addressing cannot tell two testers apart, so
/// the newest transfer wins and the aborted sender times out (N_Bs) on its side.

#include <cstdint>
#include <span>

#include "core/status.h"
#include "protocol/can_frame.h"

namespace gw::can::isotp {

inline constexpr std::size_t kMaxPayload = 4095;
inline constexpr std::uint8_t kPadding = 0xCC;
inline constexpr std::uint8_t kFrameLen = 8;
inline constexpr std::size_t kSingleFrameMax = 7;
inline constexpr std::int64_t kDefaultTimeoutUs = 1'000'000;

enum class FrameType : std::uint8_t { kSingle = 0, kFirst = 1, kConsecutive = 2, kFlowControl = 3 };
enum class FlowStatus : std::uint8_t { kContinue = 0, kWait = 1, kOverflow = 2 };

/// Frame type of a frame's PCI (high nibble of byte 0); values >= 4 are not ISO-TP frames.
/// Precondition: f.len >= 1.
constexpr std::uint8_t PciType(const CanFrame& f) { return static_cast<std::uint8_t>(f.data[0] >> 4); }

/// The separation time an STmin byte asks for, in microseconds (reserved values: 127 ms, as
/// ISO 15765-2 prescribes).
constexpr std::int64_t StMinToUs(std::uint8_t st_min) {
  if (st_min <= 0x7F) return std::int64_t{st_min} * 1000;
  if (st_min >= 0xF1 && st_min <= 0xF9) return std::int64_t{st_min - 0xF0} * 100;
  return 127'000;
}

/// A flow-control frame on `id`, padded to 8 bytes.
CanFrame MakeFlowControl(std::uint32_t id, FlowStatus status, std::uint8_t block_size, std::uint8_t st_min);

struct ReceiverConfig {
  std::uint32_t tx_id = 0;          ///< id of the flow-control frames we send
  std::uint8_t block_size = 0;      ///< BS we advertise (0 = the sender never waits again)
  std::uint8_t st_min = 0;          ///< STmin we advertise
  std::int64_t n_cr_us = kDefaultTimeoutUs;  ///< N_Cr: max gap before the next CF
};

struct ReceiverCounters {
  std::uint32_t messages = 0;        ///< complete messages delivered
  std::uint32_t wrong_sequence = 0;  ///< CF with an unexpected sequence number (message aborted)
  std::uint32_t timeouts = 0;        ///< N_Cr expired (message aborted)
  std::uint32_t overflow = 0;        ///< FF longer than the buffer or 4095 (FC overflow sent)
  std::uint32_t interrupted = 0;     ///< message aborted by a new SF/FF (interleaved senders)
  std::uint32_t unexpected = 0;      ///< CF while idle, FC, or a PCI type >= 4
  std::uint32_t malformed = 0;       ///< bad length field or frame too short (frame ignored)
};

/// Reassembles one message at a time.
class Receiver {
 public:
  struct Output {
    bool message_ready = false;            ///< `message` holds a complete payload
    std::span<const std::uint8_t> message; ///< into the buffer; valid until the next OnFrame
    bool send_flow_control = false;        ///< `flow_control` must be sent now
    CanFrame flow_control;
  };

  /// `buffer` (caller-owned, outlives the receiver) bounds the longest message accepted; at
  /// most kMaxPayload bytes of it are used. Errors: kInvalidArgument if empty or the timeout is
  /// not positive. Resets state and counters.
  [[nodiscard]] Status Init(std::span<std::uint8_t> buffer, const ReceiverConfig& config = {});

  /// Processes one frame of the peer's id (the caller filters ids). `out` is reset first.
  /// Checks the N_Cr timeout against `now_us` before anything else. Errors:
  /// kInvalidArgument (malformed frame, ignored; unknown PCI or FC: unexpected),
  /// kFailedPrecondition (CF while idle), kDataLoss (wrong sequence number: message aborted;
  /// the ready flag stays false), kResourceExhausted (FF too long: out carries an overflow FC),
  /// kDeadlineExceeded (a CF came after N_Cr: message aborted). A new SF/FF while receiving
  /// returns Ok (the new frame is accepted) and counts `interrupted`.
  [[nodiscard]] Status OnFrame(const CanFrame& f, std::int64_t now_us, Output& out);

  /// Aborts a reception whose N_Cr expired (counted in timeouts).
  void Tick(std::int64_t now_us);

  [[nodiscard]] bool receiving() const { return receiving_; }
  [[nodiscard]] const ReceiverCounters& counters() const { return counters_; }

 private:
  void Abort() { receiving_ = false; }

  std::span<std::uint8_t> buffer_;
  ReceiverConfig config_;
  ReceiverCounters counters_;
  bool receiving_ = false;
  std::size_t expected_ = 0;
  std::size_t received_ = 0;
  std::uint8_t next_sn_ = 0;
  std::uint8_t block_count_ = 0;
  std::int64_t deadline_us_ = 0;
};

struct SenderConfig {
  std::uint32_t tx_id = 0;                   ///< id of our SF/FF/CF frames
  std::int64_t n_bs_us = kDefaultTimeoutUs;  ///< N_Bs: max wait for a flow-control frame
  std::uint8_t max_wait_frames = 10;         ///< N_WFTmax: FC(wait) frames tolerated in a row
};

struct SenderCounters {
  std::uint32_t messages = 0;       ///< messages whose last frame was handed out
  std::uint32_t timeouts = 0;       ///< N_Bs expired (message aborted)
  std::uint32_t overflow = 0;       ///< the peer answered FC overflow (message aborted)
  std::uint32_t wait_frames = 0;    ///< FC(wait) received
  std::uint32_t aborted = 0;        ///< too many FC(wait), invalid flow status, or Abort()
  std::uint32_t unexpected = 0;     ///< FC while not waiting for one (ignored)
  std::uint32_t malformed = 0;      ///< FC shorter than 3 bytes (ignored)
};

/// Segments one message at a time.
class Sender {
 public:
  /// Errors: kInvalidArgument if the timeout is not positive or the id is not 11-bit.
  [[nodiscard]] Status Init(const SenderConfig& config);

  /// Starts sending `payload` (1..4095 bytes; must stay valid while busy()). Errors:
  /// kFailedPrecondition if busy (nothing changes), kInvalidArgument for an empty or overlong
  /// payload.
  [[nodiscard]] Status Start(std::span<const std::uint8_t> payload, std::int64_t now_us);

  /// Processes a flow-control frame of the peer. Errors: kInvalidArgument (shorter than 3
  /// bytes, or not an FC: ignored; invalid flow status: aborted), kFailedPrecondition (not
  /// waiting for an FC: ignored), kResourceExhausted (peer overflow: aborted), kUnavailable
  /// (too many waits: aborted), kDeadlineExceeded (came after N_Bs: aborted).
  [[nodiscard]] Status OnFlowControl(const CanFrame& f, std::int64_t now_us);

  /// The next frame to send, if one is due: false while idle, while waiting for a flow-control
  /// frame, or before STmin has passed since the previous consecutive frame.
  bool NextFrame(std::int64_t now_us, CanFrame& out);

  /// Aborts a transfer whose N_Bs expired (counted in timeouts).
  void Tick(std::int64_t now_us);

  /// Drops the message in progress (counted in aborted if there was one).
  void Abort();

  [[nodiscard]] bool busy() const { return state_ != State::kIdle; }
  /// True while the sender waits for the peer's flow-control frame.
  [[nodiscard]] bool waiting_for_flow_control() const { return state_ == State::kWaitFc; }
  [[nodiscard]] const SenderCounters& counters() const { return counters_; }

 private:
  enum class State : std::uint8_t { kIdle, kSingle, kFirst, kWaitFc, kConsecutive };

  SenderConfig config_;
  SenderCounters counters_;
  State state_ = State::kIdle;
  std::span<const std::uint8_t> payload_;
  std::size_t sent_ = 0;
  std::uint8_t sn_ = 0;
  std::uint8_t block_size_ = 0;
  std::uint8_t block_left_ = 0;
  std::uint8_t waits_ = 0;
  std::int64_t st_min_us_ = 0;
  std::int64_t next_cf_us_ = 0;
  std::int64_t deadline_us_ = 0;
};

}  // namespace gw::can::isotp
