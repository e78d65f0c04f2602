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

// A type aligned beyond max_align_t (as Eigen's fixed-size types are on armhf) interleaved with
// byte-sized ones, in a buffer whose base is only max-aligned: the sizing pass's count plus
// kSlack still holds it, at every such base.
struct alignas(4 * alignof(std::max_align_t)) OverAligned {
  double v[2];
};
Status BuildOverAligned(Arena& arena) {
  for (int i = 0; i < 20; ++i) {
    auto a = arena.Allocate<std::uint8_t>(3);
    GW_RETURN_IF_ERROR(a.status());
    auto b = arena.Allocate<OverAligned>(2);
    GW_RETURN_IF_ERROR(b.status());
    if (!b->empty() && reinterpret_cast<std::uintptr_t>(b->data()) % alignof(OverAligned) != 0) {
      return Internal("misaligned");
    }
  }
  return Status::Ok();
}

TEST_CASE("over-aligned types fit in used() + kSlack whatever the buffer's max-aligned base") {
  Arena sizing;
  REQUIRE(BuildOverAligned(sizing).ok());
  const std::size_t need = sizing.used() + Arena::kSlack;
  std::vector<std::byte> raw(need + 2 * alignof(OverAligned));
  for (std::size_t shift = 0; shift < alignof(OverAligned); shift += alignof(std::max_align_t)) {
    // A base that is max-aligned but misaligned for OverAligned by `shift`.
    const auto p = reinterpret_cast<std::uintptr_t>(raw.data());
    const std::size_t to_aligned = (alignof(OverAligned) - p % alignof(OverAligned)) % alignof(OverAligned);
    Arena arena(std::span<std::byte>(raw.data() + to_aligned + shift, need));
    INFO("shift " << shift);
    CHECK(BuildOverAligned(arena).ok());
  }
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
