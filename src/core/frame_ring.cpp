#include "core/frame_ring.h"

namespace gw {

Status FrameRing::Init(int slots) {
  if (slots < 2 || slots > kMaxSlots) {
    return InvalidArgument("frame ring: %d slots (2..%d)", slots, kMaxSlots);
  }
  *this = FrameRing();
  slots_ = slots;
  return Status::Ok();
}

int FrameRing::PopOldest() {
  const int s = fifo_[static_cast<std::size_t>(head_)];
  head_ = (head_ + 1) % slots_;
  --count_;
  return s;
}

int FrameRing::BeginWrite() {
  if (slots_ == 0 || writing_ != kNoSlot) return kNoSlot;
  int slot = kNoSlot;
  for (int i = 0; i < slots_; ++i) {
    if (state_[static_cast<std::size_t>(i)] == State::kFree) {
      slot = i;
      break;
    }
  }
  if (slot == kNoSlot) {
    // Every slot but the one being read is queued (slots >= 2, so at least one is): the oldest
    // frame makes room, the consumer never blocks the producer.
    if (count_ == 0) return kNoSlot;
    slot = PopOldest();
    ++dropped_;
  }
  state_[static_cast<std::size_t>(slot)] = State::kWriting;
  writing_ = slot;
  return slot;
}

void FrameRing::CommitWrite(int slot) {
  if (slot == kNoSlot || slot != writing_) return;
  fifo_[static_cast<std::size_t>((head_ + count_) % slots_)] = slot;
  ++count_;
  state_[static_cast<std::size_t>(slot)] = State::kQueued;
  writing_ = kNoSlot;
  ++committed_;
}

void FrameRing::AbortWrite(int slot) {
  if (slot == kNoSlot || slot != writing_) return;
  state_[static_cast<std::size_t>(slot)] = State::kFree;
  writing_ = kNoSlot;
}

int FrameRing::BeginRead() {
  if (count_ == 0 || reading_ != kNoSlot) return kNoSlot;
  const int slot = PopOldest();
  state_[static_cast<std::size_t>(slot)] = State::kReading;
  reading_ = slot;
  return slot;
}

int FrameRing::BeginReadNewest() {
  if (count_ == 0 || reading_ != kNoSlot) return kNoSlot;
  while (count_ > 1) {
    state_[static_cast<std::size_t>(PopOldest())] = State::kFree;
    ++skipped_;
  }
  return BeginRead();
}

void FrameRing::EndRead(int slot) {
  if (slot == kNoSlot || slot != reading_) return;
  state_[static_cast<std::size_t>(slot)] = State::kFree;
  reading_ = kNoSlot;
  ++read_;
}

}  // namespace gw
