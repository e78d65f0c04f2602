#pragma once
/// \file
/// LoopbackBus: two in-process CanBus ends joined back to back (a.Send -> b.Receive and
/// b.Send -> a.Receive), for tests and the simulated default. Each direction is a bounded FIFO
/// of `capacity` frames allocated once by the LoopbackPair constructor; Send on a full queue is
/// refused with kUnavailable and counted in the sender's tx_dropped (never a silent drop).
/// Frames keep the t_us they were sent with, unless a clock is given: then Send stamps them.
/// Send/Receive O(1), allocation-free. Single-threaded: both ends belong to one thread.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>

#include "protocol/can_bus.h"

namespace gw::can {

class LoopbackPair;

class LoopbackBus final : public CanBus {
 public:
  [[nodiscard]] Status Receive(BusFrame& out, bool& got) override;
  /// kInvalidArgument (CheckBusFrame; FD only if the pair allows it), kUnavailable when the
  /// peer's queue is full (tx_dropped).
  [[nodiscard]] Status Send(const BusFrame& frame) override;
  [[nodiscard]] const BusCounters& counters() const override { return counters_; }
  [[nodiscard]] const char* name() const override { return name_; }
  /// Frames waiting to be received by this end.
  [[nodiscard]] std::size_t pending() const;

 private:
  friend class LoopbackPair;
  LoopbackPair* pair_ = nullptr;
  int side_ = 0;  // 0 = a, 1 = b
  BusCounters counters_;
  const char* name_ = "";
};

class LoopbackPair {
 public:
  /// `capacity` >= 1 frames per direction; `fd` allows CAN FD frames; `clock` (microseconds),
  /// if set, stamps every sent frame's t_us.
  explicit LoopbackPair(std::size_t capacity = 64, bool fd = true, std::function<std::int64_t()> clock = {});
  LoopbackPair(const LoopbackPair&) = delete;
  LoopbackPair& operator=(const LoopbackPair&) = delete;

  LoopbackBus& a() { return end_[0]; }
  LoopbackBus& b() { return end_[1]; }
  [[nodiscard]] std::size_t capacity() const { return capacity_; }

 private:
  friend class LoopbackBus;
  struct Queue {
    std::unique_ptr<BusFrame[]> frames;
    std::size_t head = 0;
    std::size_t size = 0;
  };
  // queue_[i] holds frames for end i.
  Queue queue_[2];
  LoopbackBus end_[2];
  std::size_t capacity_;
  bool fd_;
  std::function<std::int64_t()> clock_;
};

}  // namespace gw::can
