#include "tracking/bin_set.h"

#include <doctest/doctest.h>

#include <array>
#include <cstddef>
#include <set>
#include <vector>

#include "tracking/rng.h"

namespace gw {

struct BinSetTestPeer {
  static void SetGeneration(BinSet& s, std::uint32_t g) { s.generation_ = g; }
};

namespace {

TEST_CASE("BinIndex floors: negative coordinates fall in negative bins") {
  CHECK(BinIndex(0.0, 0.005) == 0);
  CHECK(BinIndex(0.0049, 0.005) == 0);
  CHECK(BinIndex(0.0051, 0.005) == 1);
  CHECK(BinIndex(-0.0001, 0.005) == -1);  // truncation toward zero would say 0
  CHECK(BinIndex(-0.0049, 0.005) == -1);
  CHECK(BinIndex(-0.0051, 0.005) == -2);
  CHECK(BinIndex(-0.2, 0.1) == -2);
  CHECK(BinIndex(-1e300, 0.001) == INT32_MIN);
  CHECK(BinIndex(1e300, 0.001) == INT32_MAX);
  // A symmetric cloud of width < one bin around 0 spans bins -1 and 0, never a doubled bin 0.
  std::set<int> bins;
  for (double x = -0.0045; x < 0.0045; x += 0.0005) bins.insert(BinIndex(x, 0.005));
  CHECK(bins == std::set<int>{-1, 0});
}

using Key6 = std::array<int, 6>;

TEST_CASE("BinSet agrees with std::set on random keys, across clears") {
  std::vector<std::byte> mem;
  Arena sizing;
  BinSet s;
  REQUIRE(s.Init(300, sizing).ok());
  mem.resize(sizing.used() + Arena::kSlack);
  Arena arena(mem);
  REQUIRE(s.Init(300, arena).ok());
  CHECK(s.slots() == 1024);
  Pcg32 rng(5u);
  for (int round = 0; round < 20; ++round) {
    s.Clear();
    std::set<Key6> ref;
    for (int i = 0; i < 400; ++i) {
      BinKey k;
      Key6 r;
      for (int j = 0; j < 6; ++j) {
        k.c[j] = static_cast<int>(rng.UniformBelow(7u)) - 3;  // small range: many repeats
        r[j] = k.c[j];
      }
      const BinInsert got = s.Insert(k);
      if (ref.count(r)) {
        CHECK(got == BinInsert::kPresent);
      } else if (ref.size() == 300) {
        CHECK(got == BinInsert::kFull);
      } else {
        CHECK(got == BinInsert::kNew);
        ref.insert(r);
      }
      REQUIRE(s.size() == ref.size());
    }
  }
}

TEST_CASE("BinSet: Clear forgets every key; keys differing in one coordinate are distinct") {
  std::vector<std::byte> mem(4096);
  Arena arena(mem);
  BinSet s;
  REQUIRE(s.Init(8, arena).ok());
  BinKey a, b;
  b.c[5] = -1;
  CHECK(s.Insert(a) == BinInsert::kNew);
  CHECK(s.Insert(b) == BinInsert::kNew);
  CHECK(s.Insert(a) == BinInsert::kPresent);
  s.Clear();
  CHECK(s.size() == 0);
  CHECK(s.Insert(b) == BinInsert::kNew);
  CHECK(s.Insert(a) == BinInsert::kNew);
}

TEST_CASE("BinSet: the generation stamp wraps without resurrecting old keys") {
  std::vector<std::byte> mem(4096);
  Arena arena(mem);
  BinSet s;
  REQUIRE(s.Init(8, arena).ok());
  BinKey a, b;
  a.c[0] = 3;
  b.c[0] = -3;
  // Keys stamped with generation 1 (the first after a wrap) and 0xFFFFFFFF (the last before).
  CHECK(s.Insert(a) == BinInsert::kNew);
  BinSetTestPeer::SetGeneration(s, 0xFFFFFFFFu);
  CHECK(s.Insert(b) == BinInsert::kNew);
  s.Clear();  // wraps: every stamp is zeroed, the generation restarts at 1
  CHECK(s.size() == 0);
  CHECK(s.Insert(a) == BinInsert::kNew);  // a's stale stamp 1 would otherwise read as present
  CHECK(s.Insert(b) == BinInsert::kNew);
  CHECK(s.Insert(a) == BinInsert::kPresent);
}

TEST_CASE("BinSet::Init: capacity limits and a too-small arena") {
  Arena sizing;
  BinSet s;
  CHECK(s.Init(0, sizing).code() == StatusCode::kInvalidArgument);
  std::vector<std::byte> mem(64);
  Arena small(mem);
  CHECK(s.Init(100, small).code() == StatusCode::kResourceExhausted);
}

}  // namespace
}  // namespace gw
