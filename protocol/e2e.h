#pragma once
/// \file
/// End-to-end protection of graspwatch's output frames: AUTOSAR E2E Profile 1 (E2E_P01), with
/// DataIDMode E2E_P01_DATAID_BOTH, CRCOffset 0, CounterOffset 8, DataLength 64.
///
/// Layout (8-byte classic frame): data[0] = CRC, bits 8..11 (low nibble of data[1]) = counter.
///   CRC     = AUTOSAR Crc_CalculateCRC8 (CRC-8/SAE-J1850) chained as Profile 1 does: start
///             0xFF over the data ID's low byte, then its high byte, then data[1..7] (every
///             byte but the CRC's), the result XORed with 0xFF. That is a plain CRC-8, poly
///             0x1D, init 0x00, no final xor, not reflected, over
///             [data_id & 0xFF, data_id >> 8, data[1], ..., data[7]] (protocol/crc8.h,
///             kCrc8E2eP01). The data ID is never sent, so a frame received on the wrong ID or
///             parsed as the wrong kind fails the CRC.
///   counter = 0..14, +1 per sent frame of that data ID, wrapping 14 -> 0; 15 is not a
///             Profile 1 counter value and is never sent.
/// Data IDs (independent of the deployment's CAN IDs, so remapping IDs keeps CRCs valid):
///   GW_EVENT 0x4701, GW_STATUS 0x4702, GW_MEASUREMENT 0x4703 (also in graspwatch.dbc as the
///   message attribute GwE2eDataId).
/// Receiver rule (E2eReceiver::Check), in E2E_P01CheckStatusType terms, with
/// delta = (counter - last accepted counter) mod 15:
///   CRC mismatch        -> E2E_P01STATUS_WRONGCRC: kDataLoss, rejected, state unchanged;
///   counter 15 (CRC ok) -> kInvalidArgument, rejected, state unchanged (a sender fault);
///   first frame         -> E2E_P01STATUS_INITIAL: accepted;
///   delta 1             -> E2E_P01STATUS_OK: accepted;
///   delta 2..14         -> E2E_P01STATUS_OKSOMELOST: accepted, delta-1 frames counted lost and
///                          reported on the frame (`lost_before`); MaxDeltaCounter is 14, so
///                          E2E_P01STATUS_WRONGSEQUENCE never occurs;
///   delta 0             -> E2E_P01STATUS_REPEATED: kDataLoss (repeated frame / stuck
///                          sender), rejected.
///   (E2E_P01STATUS_NONEWDATA is the caller's: no frame, no call.) Every outcome is counted in
///   E2eCounters.
/// Complexity O(9) table lookups per frame; no memory beyond the few bytes of state;
/// allocation-free, no I/O.

#include <cstdint>

#include "core/status.h"
#include "protocol/can_frame.h"

namespace gw::can {

inline constexpr std::uint16_t kDataIdEvent = 0x4701;
inline constexpr std::uint16_t kDataIdStatus = 0x4702;
inline constexpr std::uint16_t kDataIdMeasurement = 0x4703;
/// Profile 1's counter runs 0..14: deltas are taken modulo 15.
inline constexpr std::uint8_t kE2eCounterModulo = 15;
/// The largest counter value Profile 1 sends.
inline constexpr std::uint8_t kE2eCounterMax = 14;

/// The CRC byte the frame should carry: over the data ID and data[1..7] (all 8 bytes are used,
/// regardless of `len`; protected frames are always 8 bytes). Never fails.
[[nodiscard]] std::uint8_t E2eCrc(std::uint16_t data_id, const CanFrame& frame);

/// Writes `counter` (taken mod 15, so always 0..14) into bits 8..11 and the CRC into data[0].
/// Call last, after all other fields are set. Never fails.
void E2eProtect(std::uint16_t data_id, std::uint8_t counter, CanFrame& frame);

/// The sender side: the next counter for one data ID.
class E2eSender {
 public:
  /// The counter to use for the next frame (0, 1, ..., 14, 0, ...).
  std::uint8_t Next() {
    const std::uint8_t c = next_;
    next_ = static_cast<std::uint8_t>((next_ + 1u) % kE2eCounterModulo);
    return c;
  }

 private:
  std::uint8_t next_ = 0;
};

struct E2eCounters {
  std::uint32_t accepted = 0;        ///< frames that passed (incl. those after a gap)
  std::uint32_t crc_errors = 0;      ///< CRC mismatch (frame rejected)
  std::uint32_t repeated = 0;        ///< same counter twice in a row (frame rejected)
  std::uint32_t invalid_counter = 0; ///< counter 15 with a good CRC (frame rejected)
  std::uint32_t counter_jumps = 0;   ///< accepted frames whose counter skipped (delta >= 2)
  std::uint32_t lost_frames = 0;     ///< sum of (delta - 1) over counter jumps (a lower bound)
};

/// What the check learned about an accepted frame.
struct E2eInfo {
  std::uint8_t counter = 0;
  std::uint8_t lost_before = 0;  ///< frames of this data ID lost just before this one (0..13)
};

/// The receiver side for one data ID.
class E2eReceiver {
 public:
  /// Checks CRC and counter of an 8-byte frame (the caller has checked id and len), in the
  /// order of the file comment. OK -> `info` is filled and the state advanced; kDataLoss (CRC
  /// mismatch, repeated counter) or kInvalidArgument (counter 15) -> nothing changes but the
  /// counters.
  [[nodiscard]] Status Check(std::uint16_t data_id, const CanFrame& frame, E2eInfo& info);
  /// Forget the last counter (next frame is "initial"); counters are kept.
  void Resync() { synced_ = false; }
  [[nodiscard]] const E2eCounters& counters() const { return counters_; }

 private:
  E2eCounters counters_;
  std::uint8_t last_ = 0;
  bool synced_ = false;
};

}  // namespace gw::can
