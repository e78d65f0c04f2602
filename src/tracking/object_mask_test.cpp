#include "tracking/object_mask.h"

#include <doctest/doctest.h>

#include <vector>

namespace gw {
namespace {

Intrinsics Small() {
  Intrinsics k;
  k.fx = k.fy = 100.0f;
  k.cx = 19.5f;
  k.cy = 14.5f;
  k.width = 40;
  k.height = 30;
  return k;
}

Point At(float x, float y, float z) {
  Point p;
  p.p = Eigen::Vector3f(x, y, z);
  p.valid = kPointValid;
  return p;
}

int Count(const std::vector<std::uint8_t>& m) {
  int n = 0;
  for (std::uint8_t b : m) n += b != 0 ? 1 : 0;
  return n;
}

}  // namespace

TEST_CASE("object mask: one point marks its pixel and the square of its footprint") {
  const Intrinsics k = Small();
  std::vector<std::uint8_t> mask(40 * 30, 7);  // stale content: cleared
  // (0.1, 0.05, 1): u = 100·0.1 + 19.5 = 29.5 -> pixel 30 (half up), v = 5 + 14.5 = 19.5 -> 20.
  // footprint 0.02 m at 1 m, 100 px/m: r = ceil(2) = 2 -> a 5×5 square.
  const std::vector<Point> pts{At(0.1f, 0.05f, 1.0f)};
  REQUIRE(BuildObjectMask(pts, k, 0.02f, mask).ok());
  CHECK(Count(mask) == 25);
  for (int v = 18; v <= 22; ++v)
    for (int u = 28; u <= 32; ++u) CHECK(mask[static_cast<std::size_t>(v * 40 + u)] == 1);
  CHECK(mask[static_cast<std::size_t>(17 * 40 + 30)] == 0);
  CHECK(mask[static_cast<std::size_t>(20 * 40 + 33)] == 0);
  // Footprint 0: the pixel alone. At 2 m the same footprint is half as many pixels.
  REQUIRE(BuildObjectMask(pts, k, 0.0f, mask).ok());
  CHECK(Count(mask) == 1);
  CHECK(mask[static_cast<std::size_t>(20 * 40 + 30)] == 1);
  const std::vector<Point> far{At(0.2f, 0.1f, 2.0f)};
  REQUIRE(BuildObjectMask(far, k, 0.02f, mask).ok());
  CHECK(Count(mask) == 9);  // r = ceil(1) = 1
}

TEST_CASE("object mask: a surface sampled at the footprint is covered without holes; the border clips") {
  const Intrinsics k = Small();
  std::vector<std::uint8_t> mask(40 * 30, 0);
  // A plane at z = 1 sampled every 1 cm over x, y in [-0.05, 0.05]: pixels 14.5..24.5 (u), 9.5..19.5 (v).
  std::vector<Point> pts;
  for (int i = -5; i <= 5; ++i)
    for (int j = -5; j <= 5; ++j) pts.push_back(At(0.01f * i, 0.01f * j, 1.0f));
  REQUIRE(BuildObjectMask(pts, k, 0.01f, mask).ok());
  // Every pixel whose centre lies inside the sampled rectangle is marked.
  for (int v = 10; v <= 19; ++v)
    for (int u = 15; u <= 24; ++u) CHECK(mask[static_cast<std::size_t>(v * 40 + u)] == 1);
  // A point at the image corner marks the clipped part of its square; off the image, behind the
  // camera or invalid: nothing.
  Point invalid = At(0.0f, 0.0f, 1.0f);
  invalid.valid = kPointInvalid;
  const std::vector<Point> edge{At(-0.195f, -0.145f, 1.0f), At(5.0f, 0.0f, 1.0f), At(0.0f, 0.0f, -1.0f), invalid};
  REQUIRE(BuildObjectMask(edge, k, 0.02f, mask).ok());
  CHECK(Count(mask) == 9);  // pixel (0, 0): its 5×5 square clipped to 3×3
  CHECK(mask[0] == 1);
}

TEST_CASE("object mask: bad arguments are refused and leave the mask alone") {
  const Intrinsics k = Small();
  std::vector<std::uint8_t> mask(40 * 30, 3), small(10, 3);
  const std::vector<Point> pts{At(0.0f, 0.0f, 1.0f)};
  CHECK(BuildObjectMask(pts, k, 0.01f, small).code() == StatusCode::kInvalidArgument);
  CHECK(BuildObjectMask(pts, k, 0.06f, mask).code() == StatusCode::kInvalidArgument);
  CHECK(BuildObjectMask(pts, k, -0.01f, mask).code() == StatusCode::kInvalidArgument);
  Intrinsics bad = k;
  bad.fx = 0.0f;
  CHECK(BuildObjectMask(pts, bad, 0.01f, mask).code() == StatusCode::kInvalidArgument);
  CHECK(Count(mask) == 40 * 30);
}

}  // namespace gw
