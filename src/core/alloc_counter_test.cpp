#include "core/alloc_counter.h"

#include <doctest/doctest.h>

#include <cstdlib>
#include <memory>
#include <thread>
#include <vector>

namespace gw {
namespace {

TEST_CASE("the counter sees operator new, and malloc where hooked") {
  alloc::Scope scope;
  auto p = std::make_unique<int>(3);
  CHECK(scope.allocations() == 1);
  std::vector<int> v(100);
  CHECK(scope.allocations() == 2);
  if (alloc::CountsMalloc()) {
    void* volatile m = std::malloc(64);  // volatile: the compiler may elide malloc+free
    CHECK(scope.allocations() == 3);
    std::free(m);
  }
}

TEST_CASE("no allocation, no count") {
  alloc::Scope scope;
  int x = 0;
  for (int i = 0; i < 100; ++i) x += i;
  CHECK(x == 4950);
  CHECK(scope.allocations() == 0);
}

TEST_CASE("the thread count sees only the calling thread's allocations") {
  alloc::ThreadScope mine;
  alloc::Scope all;
  std::uint64_t other = 0;
  std::thread t([&other] {
    alloc::ThreadScope s;
    std::vector<int> a(10), b(20), c(30);
    other = s.allocations();
  });
  t.join();  // creating the thread may allocate on this thread (its state): not counted below
  const std::uint64_t after_spawn = mine.allocations();
  CHECK(other == 3);
  CHECK(all.allocations() >= 3);
  auto p = std::make_unique<int>(1);
  CHECK(mine.allocations() == after_spawn + 1);
}

}  // namespace
}  // namespace gw
