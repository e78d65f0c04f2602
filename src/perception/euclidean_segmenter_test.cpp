#include "perception/euclidean_segmenter.h"

#include <doctest/doctest.h>

#include <random>
#include <vector>

#include "core/alloc_counter.h"
#include "testing/arena_init.h"

namespace gw {
namespace {

SegmentationHints Seed(const Eigen::Vector3f& c) {
  SegmentationHints h;
  h.seed = c;
  return h;
}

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
  EuclideanSegmenter seg;
  testing::InitInArena(mem, [&](Arena& a) { return seg.Init(a, scene.size()); });
  SegmenterConfig cfg;
  cfg.tolerance = 0.012f;  // well above the blobs' point spacing (~4 mm), far below the 4 cm gaps
  seg.set_config(cfg);
  FixedVector<Point, 3000> obj;
  REQUIRE(seg.Segment(scene, Seed({0.005f, 0, 1}), obj).ok());
  CHECK(obj.size() == 800);
  for (const Point& p : obj) CHECK((p.p - Eigen::Vector3f(0, 0, 1)).norm() <= 0.0301f);

  // Steady state allocates nothing.
  alloc::Scope scope;
  for (int i = 0; i < 5; ++i) REQUIRE(seg.Segment(scene, Seed({0.1f, 0, 1}), obj).ok());
  CHECK(scope.allocations() == 0);
  CHECK(obj.size() == 800);

  // Errors: far seed, tiny cluster, capacity.
  CHECK(seg.Segment(scene, Seed({0, 0, 3}), obj).code() == StatusCode::kUnavailable);
  cfg.min_points = 1000;
  seg.set_config(cfg);
  CHECK(seg.Segment(scene, Seed({0, 0, 1}), obj).code() == StatusCode::kUnavailable);
  cfg.min_points = 10;
  seg.set_config(cfg);
  FixedVector<Point, 100> small;
  CHECK(seg.Segment(scene, Seed({0, 0, 1}), small).code() == StatusCode::kResourceExhausted);
  CHECK(small.dropped() == 700);
}

TEST_CASE("clusters touching the same finger merge; hand points never join the object") {
  std::mt19937 rng(4);
  std::vector<Point> scene;
  Blob(scene, {-0.04f, 0, 1}, 0.02f, 400, rng);  // left strip of the object
  Blob(scene, {0.04f, 0, 1}, 0.02f, 400, rng);   // right strip, 4 cm gap: a finger lies across
  Blob(scene, {0.0f, 0.12f, 1}, 0.02f, 300, rng); // another object, touching no finger
  std::vector<Point> finger;
  Blob(finger, {0, 0, 0.99f}, 0.008f, 150, rng);
  for (Point& p : finger) p.valid = kPointHand;
  std::vector<Point> all = scene;
  all.insert(all.end(), finger.begin(), finger.end());
  std::vector<std::byte> mem(8 << 20);
  Arena arena(mem);
  EuclideanSegmenter seg;
  REQUIRE(seg.Init(arena, all.size()).ok());
  SegmenterConfig cfg;
  cfg.tolerance = 0.012f;
  cfg.touch_distance = 0.03f;
  seg.set_config(cfg);
  FixedVector<Point, 2000> obj;
  // No hand links known: the strips stay apart, the seed strip alone is the object.
  REQUIRE(seg.Segment(all, Seed({-0.03f, 0, 1}), obj).ok());
  CHECK(obj.size() == 400);
  // A finger bone across both strips (along y at x = 0, 1 cm in front): they merge.
  const LinkSegment bone{Eigen::Vector3f(0, -0.03f, 0.99f), Eigen::Vector3f(0, 0.03f, 0.99f)};
  SegmentationHints h = Seed({0, 0, 1});  // the seed point is inside the finger
  h.hand_segments = std::span(&bone, 1);
  REQUIRE(seg.Segment(all, h, obj).ok());
  CHECK(obj.size() == 800);
  CHECK(seg.merged_clusters() == 1);
  for (const Point& p : obj) {
    CHECK(p.valid == kPointValid);
    CHECK(p.p.y() < 0.05f);  // not the third object
  }
  // Only hand points: no object.
  CHECK(seg.Segment(finger, Seed({0, 0, 1}), obj).code() == StatusCode::kUnavailable);
}

}  // namespace
}  // namespace gw
