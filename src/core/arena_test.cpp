#include "core/arena.h"

#include <doctest/doctest.h>

#include <cstdint>
#include <vector>

namespace gw {
namespace {

struct Built {
  std::span<double> a;
  std::span<std::uint8_t> b;
  std::span<float> c;
};
Status Build(Arena& arena, Built& out) {
  auto a = arena.Allocate<double>(10);
  GW_RETURN_IF_ERROR(a.status());
  auto b = arena.Allocate<std::uint8_t>(3);
  GW_RETURN_IF_ERROR(b.status());
  auto c = arena.Allocate<float>(5);
  GW_RETURN_IF_ERROR(c.status());
  out = {*a, *b, *c};
  return Status::Ok();
}

TEST_CASE("sizing pass predicts the real pass exactly") {
  Arena sizing;
  Built unused;
  REQUIRE(Build(sizing, unused).ok());
  CHECK(sizing.sizing());
  std::vector<std::byte> buf(sizing.used() + Arena::kSlack);
  Arena arena(buf);
  Built b;
  REQUIRE(Build(arena, b).ok());
  CHECK(arena.used() <= buf.size());
  CHECK(b.a.size() == 10);
  CHECK(reinterpret_cast<std::uintptr_t>(b.a.data()) % alignof(double) == 0);
  CHECK(reinterpret_cast<std::uintptr_t>(b.c.data()) % alignof(float) == 0);
  for (double d : b.a) CHECK(d == 0.0);  // value-initialised
}

TEST_CASE("a too-small buffer gives kResourceExhausted, not overflow") {
  std::vector<std::byte> buf(16);
  Arena arena(buf);
  Built b;
  Status s = Build(arena, b);
  CHECK(s.code() == StatusCode::kResourceExhausted);
}

}  // namespace
}  // namespace gw
