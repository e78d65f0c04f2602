#include "protocol/tx_queue.h"

namespace gw::can {

const char* TxClassName(TxClass c) {
  switch (c) {
    case TxClass::kEvent: return "event";
    case TxClass::kStatus: return "status";
    case TxClass::kMeasurement: return "measurement";
    case TxClass::kOther: return "other";
  }
  return "?";
}

TxClass ClassifyTx(const CanIdPlan& plan, const CanFrame& frame) {
  if (frame.extended) return TxClass::kOther;
  if (frame.id == plan.event) return TxClass::kEvent;
  if (frame.id == plan.status) return TxClass::kStatus;
  if (frame.id == plan.measurement) return TxClass::kMeasurement;
  return TxClass::kOther;
}

Status TxQueue::Init(std::span<Entry> storage, const CanIdPlan& plan) {
  if (storage.empty()) return InvalidArgument("tx queue: capacity must be at least 1");
  GW_RETURN_IF_ERROR(ValidateIdPlan(plan));
  storage_ = storage;
  for (Entry& e : storage_) e = Entry{};
  plan_ = plan;
  size_ = 0;
  high_water_ = 0;
  next_seq_ = 0;
  for (TxClassCounters& c : counters_) c = TxClassCounters{};
  initialized_ = true;
  return Status::Ok();
}

// Entry a is sent before entry b.
static bool Before(const TxQueue::Entry& a, const TxQueue::Entry& b) {
  const std::uint32_t ka = ArbitrationKey(a.frame);
  const std::uint32_t kb = ArbitrationKey(b.frame);
  return ka != kb ? ka < kb : a.seq < b.seq;
}

std::size_t TxQueue::FrontIndex() const {
  std::size_t best = storage_.size();
  for (std::size_t i = 0; i < storage_.size(); ++i) {
    if (!storage_[i].used) continue;
    if (best == storage_.size() || Before(storage_[i], storage_[best])) best = i;
  }
  return best;
}

// The eviction victim: the lowest-priority identifier, and within it the oldest frame (the
// stalest telemetry; its successors carry newer values).
std::size_t TxQueue::LowestIndex() const {
  std::size_t worst = storage_.size();
  for (std::size_t i = 0; i < storage_.size(); ++i) {
    if (!storage_[i].used) continue;
    if (worst == storage_.size()) {
      worst = i;
      continue;
    }
    const std::uint32_t ki = ArbitrationKey(storage_[i].frame);
    const std::uint32_t kw = ArbitrationKey(storage_[worst].frame);
    if (ki > kw || (ki == kw && storage_[i].seq < storage_[worst].seq)) worst = i;
  }
  return worst;
}

Status TxQueue::Push(const CanFrame& frame) {
  if (!initialized_) return FailedPrecondition("tx queue: Init first");
  if (frame.len > 8) return InvalidArgument("tx queue: len %u > 8", static_cast<unsigned>(frame.len));
  if (frame.id > (frame.extended ? 0x1FFFFFFFu : kMaxStandardId)) {
    return InvalidArgument("tx queue: id 0x%X out of range", frame.id);
  }
  const std::size_t cls = static_cast<std::size_t>(ClassifyTx(plan_, frame));
  std::size_t slot = storage_.size();
  if (full()) {
    const std::size_t worst = LowestIndex();
    const CanFrame& victim = storage_[worst].frame;
    if (ArbitrationKey(frame) >= ArbitrationKey(victim)) {
      ++counters_[cls].rejected;
      return ResourceExhausted("tx queue: full (%zu frames), frame 0x%X dropped (%llu %s frames dropped)",
                               storage_.size(), frame.id,
                               static_cast<unsigned long long>(counters_[cls].dropped()),
                               TxClassName(static_cast<TxClass>(cls)));
    }
    ++counters_[static_cast<std::size_t>(ClassifyTx(plan_, victim))].evicted;
    storage_[worst].used = false;
    --size_;
    slot = worst;
  } else {
    for (std::size_t i = 0; i < storage_.size(); ++i) {
      if (!storage_[i].used) {
        slot = i;
        break;
      }
    }
  }
  storage_[slot].frame = frame;
  storage_[slot].seq = next_seq_++;
  storage_[slot].used = true;
  ++size_;
  if (size_ > high_water_) high_water_ = size_;
  ++counters_[cls].queued;
  return Status::Ok();
}

const CanFrame* TxQueue::Front() const {
  if (size_ == 0) return nullptr;
  return &storage_[FrontIndex()].frame;
}

bool TxQueue::Pop() {
  if (size_ == 0) return false;
  const std::size_t i = FrontIndex();
  storage_[i].used = false;
  --size_;
  ++counters_[static_cast<std::size_t>(ClassifyTx(plan_, storage_[i].frame))].sent;
  return true;
}

std::uint64_t TxQueue::dropped() const {
  std::uint64_t n = 0;
  for (const TxClassCounters& c : counters_) n += c.dropped();
  return n;
}

}  // namespace gw::can
