#include "core/frame_ring.h"

#include <doctest/doctest.h>

#include <atomic>
#include <cstdint>
#include <deque>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include "core/alloc_counter.h"

namespace {

// Reference model: a std::deque of queued frame ids, the same drop-oldest rule.
struct Model {
  std::deque<int> queued;
  std::uint64_t dropped = 0;
};

}  // namespace

TEST_CASE("frame_ring: Init bounds") {
  gw::FrameRing r;
  CHECK(r.Init(1).code() == gw::StatusCode::kInvalidArgument);
  CHECK(r.Init(gw::FrameRing::kMaxSlots + 1).code() == gw::StatusCode::kInvalidArgument);
  CHECK(r.BeginWrite() == gw::FrameRing::kNoSlot);  // not initialised
  REQUIRE(r.Init(2).ok());
  CHECK(r.BeginRead() == gw::FrameRing::kNoSlot);
}

TEST_CASE("frame_ring: drop-oldest against a deque model, random operations") {
  std::mt19937 rng(3);
  for (int slots = 2; slots <= 6; ++slots) {
    gw::FrameRing r;
    REQUIRE(r.Init(slots).ok());
    std::vector<int> content(static_cast<std::size_t>(slots), -1);  // frame id held by each slot
    Model m;
    int next_id = 0;
    int reading = gw::FrameRing::kNoSlot;
    for (int step = 0; step < 5000; ++step) {
      const int op = static_cast<int>(rng() % 3);
      if (op == 0) {  // produce one frame
        const int s = r.BeginWrite();
        REQUIRE(s != gw::FrameRing::kNoSlot);
        CHECK(s != reading);
        // Model: queue full (all slots but the reader's) -> oldest dropped.
        const int capacity = slots - (reading != gw::FrameRing::kNoSlot ? 1 : 0) - 1;
        if (static_cast<int>(m.queued.size()) > capacity) {
          m.queued.pop_front();
          ++m.dropped;
        }
        content[static_cast<std::size_t>(s)] = next_id;
        m.queued.push_back(next_id++);
        r.CommitWrite(s);
      } else if (op == 1 && reading == gw::FrameRing::kNoSlot) {  // start reading the oldest
        reading = r.BeginRead();
        if (m.queued.empty()) {
          CHECK(reading == gw::FrameRing::kNoSlot);
        } else {
          REQUIRE(reading != gw::FrameRing::kNoSlot);
          CHECK(content[static_cast<std::size_t>(reading)] == m.queued.front());
          m.queued.pop_front();
        }
      } else if (op == 2 && reading != gw::FrameRing::kNoSlot) {
        r.EndRead(reading);
        reading = gw::FrameRing::kNoSlot;
      }
      CHECK(r.queued() == static_cast<int>(m.queued.size()));
      CHECK(r.dropped() == m.dropped);
    }
    CHECK(r.committed() == static_cast<std::uint64_t>(next_id));
  }
}

TEST_CASE("frame_ring: BeginReadNewest skips the older frames, AbortWrite frees") {
  gw::FrameRing r;
  REQUIRE(r.Init(4).ok());
  std::vector<int> ids(4);
  for (int i = 0; i < 3; ++i) {
    const int s = r.BeginWrite();
    ids[static_cast<std::size_t>(s)] = i;
    r.CommitWrite(s);
  }
  const int s = r.BeginReadNewest();
  REQUIRE(s != gw::FrameRing::kNoSlot);
  CHECK(ids[static_cast<std::size_t>(s)] == 2);
  CHECK(r.skipped() == 2);
  CHECK(r.queued() == 0);
  r.EndRead(s);
  const int w = r.BeginWrite();
  CHECK(r.BeginWrite() == gw::FrameRing::kNoSlot);  // one write at a time
  r.AbortWrite(w);
  CHECK(r.queued() == 0);
  CHECK(r.committed() == 3);
  CHECK(r.read() == 1);
}

TEST_CASE("frame_ring: producer and consumer threads, no torn or reordered frames, 0 allocations") {
  constexpr int kSlots = 3;
  constexpr int kPixels = 4096;
  constexpr int kFrames = 20000;
  gw::FrameRing r;
  REQUIRE(r.Init(kSlots).ok());
  std::vector<std::vector<std::uint32_t>> buf(kSlots, std::vector<std::uint32_t>(kPixels));
  std::mutex mu;
  std::atomic<bool> done{false};
  std::uint64_t got = 0, torn = 0, reordered = 0;
  std::uint64_t consumer_allocs = 0;
  std::uint64_t no_slot = 0;

  std::thread consumer([&] {
    std::vector<std::uint32_t> out(kPixels);
    std::int64_t last = -1;
    gw::alloc::Scope scope;
    for (;;) {
      int s;
      {
        std::lock_guard<std::mutex> lock(mu);
        s = r.BeginRead();
      }
      if (s == gw::FrameRing::kNoSlot) {
        if (done.load()) {
          std::lock_guard<std::mutex> lock(mu);
          if (r.queued() == 0) break;
          continue;
        }
        std::this_thread::yield();
        continue;
      }
      const auto& b = buf[static_cast<std::size_t>(s)];
      for (int i = 0; i < kPixels; ++i) out[static_cast<std::size_t>(i)] = b[static_cast<std::size_t>(i)];
      {
        std::lock_guard<std::mutex> lock(mu);
        r.EndRead(s);
      }
      const std::uint32_t id = out[0];
      for (int i = 1; i < kPixels; ++i) {
        if (out[static_cast<std::size_t>(i)] != id * 7u + static_cast<std::uint32_t>(i)) {
          ++torn;
          break;
        }
      }
      if (static_cast<std::int64_t>(id) <= last) ++reordered;
      last = id;
      ++got;
    }
    consumer_allocs = scope.allocations();
  });

  for (int f = 0; f < kFrames; ++f) {
    int s;
    {
      std::lock_guard<std::mutex> lock(mu);
      s = r.BeginWrite();
    }
    if (s == gw::FrameRing::kNoSlot) {
      ++no_slot;
      continue;
    }
    auto& b = buf[static_cast<std::size_t>(s)];
    b[0] = static_cast<std::uint32_t>(f);
    for (int i = 1; i < kPixels; ++i) b[static_cast<std::size_t>(i)] = static_cast<std::uint32_t>(f) * 7u + static_cast<std::uint32_t>(i);
    std::lock_guard<std::mutex> lock(mu);
    r.CommitWrite(s);
  }
  done.store(true);
  consumer.join();
  CHECK(no_slot == 0);
  CHECK(torn == 0);
  CHECK(reordered == 0);
  CHECK(got + r.dropped() == static_cast<std::uint64_t>(kFrames));
  CHECK(got == r.read());
  CHECK(consumer_allocs == 0);
}
