#include "protocol/tx_queue.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "core/alloc_counter.h"

namespace gw::can {
namespace {

CanFrame Frame(std::uint32_t id, std::uint8_t tag, bool extended = false) {
  CanFrame f;
  f.id = id;
  f.extended = extended;
  f.len = 8;
  f.data[0] = tag;
  return f;
}

// The reference: a plain list, sorted on every read by (arbitration key, push order).
struct RefQueue {
  struct Item {
    CanFrame f;
    std::uint64_t seq;
  };
  std::size_t cap = 0;
  std::vector<Item> items;
  std::uint64_t seq = 0;
  std::uint64_t evicted[kTxClassCount] = {}, rejected[kTxClassCount] = {};
  CanIdPlan plan;

  static std::uint64_t Key(const CanFrame& f) {
    // Independent rank: compare base ids, then standard before extended, then the low 18 bits.
    const std::uint64_t base = f.extended ? (f.id >> 18) : f.id;
    const std::uint64_t low = f.extended ? (f.id & 0x3FFFF) : 0;
    return (base << 20) | (static_cast<std::uint64_t>(f.extended) << 19) | low;
  }
  bool Push(const CanFrame& f) {
    if (items.size() == cap) {
      auto worst = std::max_element(items.begin(), items.end(), [](const Item& a, const Item& b) {
        return Key(a.f) != Key(b.f) ? Key(a.f) < Key(b.f) : a.seq > b.seq;
      });
      if (Key(f) >= Key(worst->f)) {
        ++rejected[static_cast<int>(ClassifyTx(plan, f))];
        return false;
      }
      ++evicted[static_cast<int>(ClassifyTx(plan, worst->f))];
      items.erase(worst);
    }
    items.push_back({f, seq++});
    return true;
  }
  bool Pop(CanFrame& out) {
    if (items.empty()) return false;
    auto best = std::min_element(items.begin(), items.end(), [](const Item& a, const Item& b) {
      return Key(a.f) != Key(b.f) ? Key(a.f) < Key(b.f) : a.seq < b.seq;
    });
    out = best->f;
    items.erase(best);
    return true;
  }
};

}  // namespace

TEST_CASE("tx_queue: priority order, FIFO within an id") {
  FixedTxQueue<8> q;
  REQUIRE(q.Init(CanIdPlan{}).ok());
  CHECK(q.Front() == nullptr);
  CHECK_FALSE(q.Pop());
  REQUIRE(q.Push(Frame(0x400, 1)).ok());
  REQUIRE(q.Push(Frame(0x041, 2)).ok());
  REQUIRE(q.Push(Frame(0x400, 3)).ok());
  REQUIRE(q.Push(Frame(0x040, 4)).ok());
  REQUIRE(q.Push(Frame(0x041, 5)).ok());
  std::vector<int> tags;
  while (const CanFrame* f = q.Front()) {
    tags.push_back(f->data[0]);
    REQUIRE(q.Pop());
  }
  CHECK(tags == std::vector<int>{4, 2, 5, 1, 3});
  CHECK(q.counters(TxClass::kEvent).sent == 1);
  CHECK(q.counters(TxClass::kStatus).sent == 2);
  CHECK(q.counters(TxClass::kMeasurement).sent == 2);
  CHECK(q.high_water() == 5);
  CHECK(q.dropped() == 0);
}

TEST_CASE("tx_queue: standard before extended with the same base id (CAN arbitration)") {
  FixedTxQueue<4> q;
  REQUIRE(q.Init(CanIdPlan{}).ok());
  REQUIRE(q.Push(Frame((0x100u << 18) | 5, 1, true)).ok());  // extended, base 0x100
  REQUIRE(q.Push(Frame(0x100, 2)).ok());
  REQUIRE(q.Push(Frame((0x0FFu << 18) | 0x3FFFF, 3, true)).ok());  // extended, base 0x0FF
  REQUIRE(q.Front() != nullptr);
  CHECK(q.Front()->data[0] == 3);
  REQUIRE(q.Pop());
  CHECK(q.Front()->data[0] == 2);
  REQUIRE(q.Pop());
  CHECK(q.Front()->data[0] == 1);
}

TEST_CASE("tx_queue: full -> a higher-priority frame evicts the oldest lowest-priority one, counted") {
  FixedTxQueue<3> q;
  REQUIRE(q.Init(CanIdPlan{}).ok());
  REQUIRE(q.Push(Frame(0x400, 1)).ok());
  REQUIRE(q.Push(Frame(0x400, 2)).ok());
  REQUIRE(q.Push(Frame(0x041, 3)).ok());
  CHECK(q.full());
  // Same rank as the lowest (a measurement): refused, counted, nothing else changes.
  const Status s = q.Push(Frame(0x400, 9));
  CHECK(s.code() == StatusCode::kResourceExhausted);
  CHECK(q.counters(TxClass::kMeasurement).rejected == 1);
  // An event evicts the oldest measurement (tag 1).
  REQUIRE(q.Push(Frame(0x040, 4)).ok());
  CHECK(q.counters(TxClass::kMeasurement).evicted == 1);
  // Another event evicts the other measurement, then a third evicts the status.
  REQUIRE(q.Push(Frame(0x040, 5)).ok());
  REQUIRE(q.Push(Frame(0x040, 6)).ok());
  CHECK(q.counters(TxClass::kMeasurement).evicted == 2);
  CHECK(q.counters(TxClass::kStatus).evicted == 1);
  // Full of events: a fourth is refused.
  CHECK(q.Push(Frame(0x040, 7)).code() == StatusCode::kResourceExhausted);
  CHECK(q.counters(TxClass::kEvent).rejected == 1);
  CHECK(q.dropped() == 5);
  std::vector<int> tags;
  while (const CanFrame* f = q.Front()) {
    tags.push_back(f->data[0]);
    q.Pop();
  }
  CHECK(tags == std::vector<int>{4, 5, 6});
  // Every push is accounted for: queued = sent + evicted + still queued; attempts = queued + rejected.
  std::uint64_t queued = 0, out = 0, rejected = 0;
  for (int c = 0; c < 4; ++c) {
    const TxClassCounters& k = q.counters(static_cast<TxClass>(c));
    queued += k.queued;
    out += k.sent + k.evicted;
    rejected += k.rejected;
  }
  CHECK(queued == out);
  CHECK(queued + rejected == 8);
}

TEST_CASE("tx_queue: errors") {
  TxQueue q;
  CHECK(q.Push(Frame(0x40, 0)).code() == StatusCode::kFailedPrecondition);
  CHECK(q.Init({}, CanIdPlan{}).code() == StatusCode::kInvalidArgument);
  CanIdPlan bad;
  bad.status = bad.event;
  std::vector<TxQueue::Entry> storage(4);
  CHECK(q.Init(storage, bad).code() == StatusCode::kInvalidArgument);
  REQUIRE(q.Init(storage, CanIdPlan{}).ok());
  CanFrame f = Frame(0x800, 0);
  CHECK(q.Push(f).code() == StatusCode::kInvalidArgument);
  f = Frame(0x20000000, 0, true);
  CHECK(q.Push(f).code() == StatusCode::kInvalidArgument);
  f = Frame(0x40, 0);
  f.len = 9;
  CHECK(q.Push(f).code() == StatusCode::kInvalidArgument);
  CHECK(q.empty());
  CHECK(q.dropped() == 0);
  CHECK(ClassifyTx(CanIdPlan{}, Frame(0x7A8, 0)) == TxClass::kOther);
  CHECK(ClassifyTx(CanIdPlan{}, Frame(0x040, 0, true)) == TxClass::kOther);
}

TEST_CASE("tx_queue: random operations agree with a sorted-list reference") {
  std::mt19937 rng(42);
  const std::uint32_t ids[] = {0x040, 0x041, 0x400, 0x7A8, 0x123, 0x040};
  for (std::size_t cap : {1u, 2u, 5u, 16u}) {
    std::vector<TxQueue::Entry> storage(cap);
    TxQueue q;
    REQUIRE(q.Init(storage, CanIdPlan{}).ok());
    RefQueue ref;
    ref.cap = cap;
    std::uint8_t tag = 0;
    for (int step = 0; step < 4000; ++step) {
      if (rng() % 3 != 0) {
        const bool ext = rng() % 8 == 0;
        const std::uint32_t id = ext ? (rng() & 0x1FFFFFFF) : ids[rng() % 6];
        const CanFrame f = Frame(id, ++tag, ext);
        const bool ok = q.Push(f).ok();
        REQUIRE(ok == ref.Push(f));
      } else {
        CanFrame expect;
        const bool has = ref.Pop(expect);
        const CanFrame* got = q.Front();
        REQUIRE((got != nullptr) == has);
        if (has) {
          CHECK(got->id == expect.id);
          CHECK(got->data[0] == expect.data[0]);
          q.Pop();
        }
      }
      REQUIRE(q.size() == ref.items.size());
    }
    for (int c = 0; c < 4; ++c) {
      CHECK(q.counters(static_cast<TxClass>(c)).evicted == ref.evicted[c]);
      CHECK(q.counters(static_cast<TxClass>(c)).rejected == ref.rejected[c]);
    }
  }
}

TEST_CASE("tx_queue: steady state allocates nothing") {
  FixedTxQueue<16> q;
  REQUIRE(q.Init(CanIdPlan{}).ok());
  gw::alloc::Scope scope;
  for (int i = 0; i < 1000; ++i) {
    (void)q.Push(Frame(0x400, static_cast<std::uint8_t>(i)));
    (void)q.Push(Frame(0x040, static_cast<std::uint8_t>(i)));
    if (i % 3 == 0) q.Pop();
  }
  CHECK(scope.allocations() == 0);
  CHECK(q.size() == 15);  // full after the pushes of i = 999, then one Pop
  CHECK(q.dropped() > 0);
}

}  // namespace gw::can
