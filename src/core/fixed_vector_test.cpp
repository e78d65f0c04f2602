#include "core/fixed_vector.h"

#include <doctest/doctest.h>

#include <numeric>
#include <vector>

namespace gw {
namespace {

int Sum(const Vector<int>& v) { return std::accumulate(v.begin(), v.end(), 0); }

TEST_CASE("FixedVector behaves like std::vector until full, then counts drops") {
  FixedVector<int, 4> v;
  std::vector<int> ref;
  for (int i = 0; i < 10; ++i) {
    bool ok = v.push_back(i);
    if (ref.size() < 4) ref.push_back(i);
    CHECK(ok == (i < 4));
  }
  CHECK(v.size() == ref.size());
  CHECK(v.dropped() == 6);
  CHECK(Sum(v) == std::accumulate(ref.begin(), ref.end(), 0));
  CHECK(v.emplace_back() == nullptr);
  CHECK(v.dropped() == 7);
  v.clear();
  CHECK(v.empty());
  CHECK(v.dropped() == 0);
}

TEST_CASE("SpanVector uses caller storage through the capacity-erased base") {
  int storage[3];
  SpanVector<int> v{std::span<int>(storage)};
  CHECK(v.capacity() == 3);
  v.push_back(5);
  v.push_back(6);
  CHECK(Sum(v) == 11);
  CHECK(storage[1] == 6);
  v.truncate(1);
  CHECK(v.size() == 1);
  CHECK_FALSE(v.resize(4));
  CHECK(v.resize(3));
}

TEST_CASE("FixedVector copies element-wise") {
  FixedVector<int, 3> a;
  a.push_back(1);
  a.push_back(2);
  FixedVector<int, 3> b = a;
  a[0] = 9;
  CHECK(b[0] == 1);
  CHECK(b.size() == 2);
}

}  // namespace
}  // namespace gw
