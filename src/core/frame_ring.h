#pragma once
/// \file
/// FrameRing: the bookkeeping of a fixed ring of preallocated frame buffers between one
/// producer (an acquisition thread) and one consumer (the pipeline), drop-oldest.
///
/// The ring owns no frame memory: it hands out slot numbers 0..slots-1 and the owner keeps one
/// preallocated buffer per slot. The producer fills the slot BeginWrite() gives it and queues it
/// with CommitWrite(); the consumer takes the oldest queued slot with BeginRead() (or the newest
/// with BeginReadNewest(), passing the older ones over), copies it out and gives it back with
/// EndRead(). A slot being written or read is never handed to the other side. When the producer
/// needs a slot and all the others are queued, the oldest queued frame is dropped (counted in
/// dropped()): the producer never waits for the consumer.
///
/// Not thread-safe by itself (pure, no OS headers): the owner serialises the calls (each is
/// O(slots), a few dozen instructions, so a mutex held only around them is enough; the frame
/// copies happen outside it). Memory: inline arrays, kMaxSlots entries; no heap.
/// Errors: Init -> kInvalidArgument (slots outside [2, kMaxSlots]); the other calls assert
/// nothing and return kNoSlot where there is nothing to hand out.

#include <array>
#include <cstdint>

#include "core/status.h"

namespace gw {

class FrameRing {
 public:
  static constexpr int kMaxSlots = 16;
  static constexpr int kNoSlot = -1;

  /// Resets the ring to `slots` free slots and zero counters.
  [[nodiscard]] Status Init(int slots);

  /// A slot for the producer to fill: a free one, else the oldest queued frame's (dropped).
  /// kNoSlot only before Init or while a write is already open. O(slots).
  [[nodiscard]] int BeginWrite();
  /// Queues the slot filled since BeginWrite (newest). Ignores any other slot number.
  void CommitWrite(int slot);
  /// Gives back a write slot without queueing it (the producer's read failed).
  void AbortWrite(int slot);

  /// The oldest queued slot, or kNoSlot if none is queued (or a read is already open). O(slots).
  [[nodiscard]] int BeginRead();
  /// The newest queued slot; the older queued ones are freed and counted in skipped(). O(slots).
  [[nodiscard]] int BeginReadNewest();
  /// Frees the slot taken by BeginRead / BeginReadNewest.
  void EndRead(int slot);

  [[nodiscard]] int slots() const { return slots_; }
  [[nodiscard]] int queued() const { return count_; }
  [[nodiscard]] std::uint64_t committed() const { return committed_; }
  [[nodiscard]] std::uint64_t read() const { return read_; }
  /// Frames the producer overwrote before the consumer saw them.
  [[nodiscard]] std::uint64_t dropped() const { return dropped_; }
  /// Frames the consumer passed over (BeginReadNewest).
  [[nodiscard]] std::uint64_t skipped() const { return skipped_; }

 private:
  enum class State : std::uint8_t { kFree, kWriting, kQueued, kReading };
  [[nodiscard]] int PopOldest();

  int slots_ = 0;
  std::array<State, kMaxSlots> state_{};
  std::array<int, kMaxSlots> fifo_{};  // queued slots, oldest at head_
  int head_ = 0;
  int count_ = 0;
  int writing_ = kNoSlot;
  int reading_ = kNoSlot;
  std::uint64_t committed_ = 0, read_ = 0, dropped_ = 0, skipped_ = 0;
};

}  // namespace gw
