#include "core/alloc_counter.h"

#include <doctest/doctest.h>

#include <cstdlib>
#include <memory>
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

}  // namespace
}  // namespace gw
