#include "can/loopback_bus.h"

#include "can/bus_frame_check.h"
#include "can/error_frame.h"

namespace gw::can {

LoopbackPair::LoopbackPair(std::size_t capacity, bool fd, std::function<std::int64_t()> clock)
    : capacity_(capacity == 0 ? 1 : capacity), fd_(fd), clock_(std::move(clock)) {
  for (int i = 0; i < 2; ++i) {
    queue_[i].frames = std::make_unique<BusFrame[]>(capacity_);
    end_[i].pair_ = this;
    end_[i].side_ = i;
    end_[i].name_ = i == 0 ? "loopback-a" : "loopback-b";
  }
}

std::size_t LoopbackBus::pending() const { return pair_->queue_[side_].size; }

Status LoopbackBus::Receive(BusFrame& out, bool& got) {
  LoopbackPair::Queue& q = pair_->queue_[side_];
  got = false;
  if (q.size == 0) return Status::Ok();
  out = q.frames[q.head];
  q.head = (q.head + 1) % pair_->capacity_;
  --q.size;
  got = true;
  ++counters_.rx_frames;
  CountErrorFrame(out, counters_);
  return Status::Ok();
}

Status LoopbackBus::Send(const BusFrame& frame) {
  GW_RETURN_IF_ERROR(CheckBusFrame(frame, pair_->fd_));
  LoopbackPair::Queue& q = pair_->queue_[1 - side_];
  if (q.size == pair_->capacity_) {
    ++counters_.tx_dropped;
    return Unavailable("%s: peer queue full (%zu frames), frame 0x%X dropped", name_, pair_->capacity_,
                       static_cast<unsigned>(frame.id));
  }
  BusFrame& slot = q.frames[(q.head + q.size) % pair_->capacity_];
  slot = frame;
  if (pair_->clock_) slot.t_us = pair_->clock_();
  ++q.size;
  ++counters_.tx_frames;
  return Status::Ok();
}

}  // namespace gw::can
