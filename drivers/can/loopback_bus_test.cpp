#include "can/loopback_bus.h"

#include <doctest/doctest.h>

#include <deque>

#include "core/alloc_counter.h"

namespace gw::can {

TEST_CASE("loopback: a -> b and b -> a, in order, bounded, never silent") {
  LoopbackPair pair(3);
  LoopbackBus& a = pair.a();
  LoopbackBus& b = pair.b();
  for (std::uint32_t id = 1; id <= 3; ++id) {
    BusFrame f;
    f.id = id;
    f.t_us = 100 * id;
    REQUIRE(a.Send(f).ok());
  }
  BusFrame full;
  full.id = 4;
  const Status s = a.Send(full);
  CHECK(s.code() == StatusCode::kUnavailable);
  CHECK(a.counters().tx_dropped == 1);
  CHECK(a.counters().tx_frames == 3);
  CHECK(b.pending() == 3);
  CHECK(a.pending() == 0);

  BusFrame back;
  back.id = 0x7FF;
  REQUIRE(b.Send(back).ok());
  BusFrame x;
  bool got = false;
  REQUIRE(a.Receive(x, got).ok());
  CHECK(got);
  CHECK(x.id == 0x7FF);
  REQUIRE(a.Receive(x, got).ok());
  CHECK(!got);

  for (std::uint32_t id = 1; id <= 3; ++id) {
    REQUIRE(b.Receive(x, got).ok());
    REQUIRE(got);
    CHECK(x.id == id);
    CHECK(x.t_us == 100 * id);  // no clock: the sender's time is kept
  }
  REQUIRE(b.Receive(x, got).ok());
  CHECK(!got);
  CHECK(b.counters().rx_frames == 3);
  CHECK(a.counters().rx_frames == 1);
  CHECK(a.Send(full).ok());  // room again
}

TEST_CASE("loopback: classic-only pair refuses FD; a clock stamps frames; error frames are counted") {
  std::int64_t now = 0;
  LoopbackPair pair(4, /*fd=*/false, [&now] { return now += 10; });
  BusFrame fd;
  fd.fd = true;
  CHECK(pair.a().Send(fd).code() == StatusCode::kInvalidArgument);
  BusFrame bad;
  bad.id = 0x800;
  CHECK(pair.a().Send(bad).code() == StatusCode::kInvalidArgument);
  CHECK(pair.a().counters().tx_dropped == 0);
  BusFrame e;
  e.error = true;
  e.id = 0x40;  // CAN_ERR_BUSOFF
  e.len = 8;
  e.t_us = 999;
  REQUIRE(pair.a().Send(e).ok());
  BusFrame x;
  bool got = false;
  REQUIRE(pair.b().Receive(x, got).ok());
  CHECK(got);
  CHECK(x.t_us == 10);
  CHECK(pair.b().counters().error_frames == 1);
  CHECK(pair.b().counters().bus_off == 1);
}

TEST_CASE("loopback: random traffic matches a std::deque model; steady state allocates nothing") {
  LoopbackPair pair(5);
  std::deque<std::uint32_t> model;
  std::uint32_t next = 0, seed = 1;
  int mismatches = 0, drops = 0;
  {
    for (int i = 0; i < 5000; ++i) {
      seed = seed * 1103515245u + 12345u;
      if ((seed >> 16) % 3 != 0) {
        BusFrame f;
        f.id = next & 0x7FF;
        const bool ok = pair.a().Send(f).ok();
        if (model.size() < 5) {
          if (!ok) ++mismatches;
          model.push_back(f.id);
        } else {
          if (ok) ++mismatches;
          ++drops;
        }
        ++next;
      } else {
        BusFrame x;
        bool got = false;
        if (!pair.b().Receive(x, got).ok()) ++mismatches;
        if (got != !model.empty()) ++mismatches;
        if (got) {
          if (x.id != model.front()) ++mismatches;
          model.pop_front();
        }
      }
    }
  }
  CHECK(mismatches == 0);
  CHECK(pair.a().counters().tx_dropped == static_cast<std::uint64_t>(drops));
  CHECK(drops > 0);
  // Steady state: the bus allocates nothing.
  LoopbackPair quiet(2);
  std::uint64_t bus_allocations = 0;
  {
    gw::alloc::Scope s;
    BusFrame f, x;
    bool got = false;
    for (int i = 0; i < 1000; ++i) {
      (void)quiet.a().Send(f);
      (void)quiet.a().Send(f);
      (void)quiet.a().Send(f);  // refused
      (void)quiet.b().Receive(x, got);
      (void)quiet.b().Receive(x, got);
    }
    bus_allocations = s.allocations();
  }
  CHECK(bus_allocations == 0);
  CHECK(quiet.a().counters().tx_dropped == 1000);
}

}  // namespace gw::can
