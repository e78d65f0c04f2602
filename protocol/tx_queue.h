#pragma once
/// \file
/// TxQueue: the bounded transmit queue between the run loop and a CAN bus. Frames leave in CAN
/// arbitration order (the frame the bus itself would let win: lower identifier first, a
/// standard frame before an extended one with the same 11 base bits) and first-in first-out
/// within one identifier, so a burst of telemetry never delays an event or the heartbeat.
///
/// Capacity is fixed at Init (a caller span, or FixedTxQueue<N>). Nothing is dropped silently:
///  - full, and the new frame outranks the lowest-priority queued frame: that frame is evicted
///    (the oldest of the lowest-priority identifier) and counted in its class's `evicted`;
///  - full otherwise (the new frame ranks no higher than every queued one): the new frame is
///    refused (kResourceExhausted) and counted in its class's `rejected`.
/// Classes come from the CanIdPlan (event, status, measurement; everything else is kOther,
/// e.g. service responses).
/// Complexity: Push, Front and Pop O(capacity) (a linear scan; capacities are tens of frames).
/// Memory: the caller's span of TxQueue::Entry; no allocation, no I/O.

#include <cstddef>
#include <cstdint>
#include <span>

#include "core/status.h"
#include "protocol/can_frame.h"
#include "protocol/can_id_plan.h"

namespace gw::can {

enum class TxClass : std::uint8_t { kEvent = 0, kStatus = 1, kMeasurement = 2, kOther = 3 };
inline constexpr std::size_t kTxClassCount = 4;
/// "event", "status", "measurement", "other".
const char* TxClassName(TxClass c);
/// The class of `frame` under `plan` (extended ids are always kOther).
TxClass ClassifyTx(const CanIdPlan& plan, const CanFrame& frame);

/// The arbitration rank of a frame: smaller wins the bus (standard id A -> A << 19; extended id
/// with base B = id >> 18 and low bits L -> B << 19 | 1 << 18 | L).
constexpr std::uint32_t ArbitrationKey(const CanFrame& f) {
  return f.extended ? (((f.id >> 18) & 0x7FFu) << 19) | (1u << 18) | (f.id & 0x3FFFFu) : (f.id & 0x7FFu) << 19;
}

struct TxClassCounters {
  std::uint64_t queued = 0;    ///< accepted by Push
  std::uint64_t sent = 0;      ///< removed by Pop (handed to the bus)
  std::uint64_t evicted = 0;   ///< queued, then pushed out by a higher-priority frame
  std::uint64_t rejected = 0;  ///< refused by Push (queue full of frames ranking as high or higher)
  [[nodiscard]] std::uint64_t dropped() const { return evicted + rejected; }
};

class TxQueue {
 public:
  struct Entry {
    CanFrame frame;
    std::uint64_t seq = 0;  // push order, for FIFO within an identifier
    bool used = false;
  };

  /// Binds the queue to `storage` (its size is the capacity) and clears it (counters too).
  /// kInvalidArgument: empty storage, or the plan fails ValidateIdPlan. Writes `storage`.
  [[nodiscard]] Status Init(std::span<Entry> storage, const CanIdPlan& plan);

  /// Queues a copy of `frame`. OK: queued (possibly evicting a lower-priority frame, counted).
  /// kResourceExhausted: full of frames ranking as high or higher; `frame` dropped (counted).
  /// kInvalidArgument: len > 8, or an id out of range for its format (nothing counted).
  /// kFailedPrecondition before Init.
  [[nodiscard]] Status Push(const CanFrame& frame);

  /// The next frame to send (highest priority, oldest within its id), or nullptr if empty.
  /// The pointer is valid until the next Push/Pop.
  [[nodiscard]] const CanFrame* Front() const;
  /// Removes Front() and counts it as sent. False if empty.
  bool Pop();

  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t capacity() const { return storage_.size(); }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] bool full() const { return size_ == storage_.size(); }
  /// Most frames queued at once since Init.
  [[nodiscard]] std::size_t high_water() const { return high_water_; }
  [[nodiscard]] const TxClassCounters& counters(TxClass c) const { return counters_[static_cast<std::size_t>(c)]; }
  /// Sum of dropped() over the classes.
  [[nodiscard]] std::uint64_t dropped() const;

 private:
  std::size_t FrontIndex() const;
  std::size_t LowestIndex() const;

  std::span<Entry> storage_;
  CanIdPlan plan_;
  std::size_t size_ = 0;
  std::size_t high_water_ = 0;
  std::uint64_t next_seq_ = 0;
  TxClassCounters counters_[kTxClassCount] = {};
  bool initialized_ = false;
};

/// A TxQueue with its storage inline.
template <std::size_t N>
class FixedTxQueue : public TxQueue {
 public:
  static_assert(N > 0, "FixedTxQueue capacity must be positive");
  /// As TxQueue::Init over the inline storage.
  [[nodiscard]] Status Init(const CanIdPlan& plan) { return TxQueue::Init(entries_, plan); }

 private:
  Entry entries_[N] = {};
};

}  // namespace gw::can
