#include "perception/euclidean_segmenter.h"

#include <doctest/doctest.h>

#include <random>
#include <vector>

#include "core/alloc_counter.h"

namespace gw {
namespace {

void Blob(std::vector<Point>& out, const Eigen::Vector3f& c, float r, int n, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < n;) {
    Eigen::Vector3f d(u(rng), u(rng), u(rng));
    if (d.norm() > 1.0f) continue;
    Point p;
    p.p = c + r * d;
    p.valid = 1;
    out.push_back(p);
    ++i;
  }
}

TEST_CASE("the component at the seed, not its neighbours") {
  std::mt19937 rng(2);
  std::vector<Point> scene;
  Blob(scene, {0, 0, 1}, 0.03f, 800, rng);      // the object
  Blob(scene, {0.1f, 0, 1}, 0.03f, 800, rng);   // 4 cm gap: another object
  Blob(scene, {0, 0.2f, 1}, 0.02f, 300, rng);
  std::vector<std::byte> mem;
  Arena sizing;
  EuclideanSegmenter seg;
  REQUIRE(seg.Init(sizing, scene.size()).ok());
  mem.resize(sizing.used() + Arena::kSlack);
  Arena arena(mem);
  REQUIRE(seg.Init(arena, scene.size()).ok());
  SegmenterConfig cfg;
  cfg.tolerance = 0.012f;  // well above the blobs' point spacing (~4 mm), far below the 4 cm gaps
  seg.set_config(cfg);
  FixedVector<Point, 3000> obj;
  REQUIRE(seg.Segment(scene, Eigen::Vector3f(0.005f, 0, 1), obj).ok());
  CHECK(obj.size() == 800);
  for (const Point& p : obj) CHECK((p.p - Eigen::Vector3f(0, 0, 1)).norm() <= 0.0301f);

  // Steady state allocates nothing.
  alloc::Scope scope;
  for (int i = 0; i < 5; ++i) REQUIRE(seg.Segment(scene, Eigen::Vector3f(0.1f, 0, 1), obj).ok());
  CHECK(scope.allocations() == 0);
  CHECK(obj.size() == 800);

  // Errors: far seed, tiny cluster, capacity.
  CHECK(seg.Segment(scene, Eigen::Vector3f(0, 0, 3), obj).code() == StatusCode::kUnavailable);
  cfg.min_points = 1000;
  seg.set_config(cfg);
  CHECK(seg.Segment(scene, Eigen::Vector3f(0, 0, 1), obj).code() == StatusCode::kUnavailable);
  cfg.min_points = 10;
  seg.set_config(cfg);
  FixedVector<Point, 100> small;
  CHECK(seg.Segment(scene, Eigen::Vector3f(0, 0, 1), small).code() == StatusCode::kResourceExhausted);
  CHECK(small.dropped() == 700);
}

}  // namespace
}  // namespace gw
