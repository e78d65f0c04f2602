#include "perception/euclidean_segmenter.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>
#include <vector>

#include "perception/hand_link_filter.h"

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

// Brute-force reference of the whole segmentation: union-find over all point pairs, touch sets by
// the exact test at every point and link (no culling), the same merge rule.
struct Reference {
  std::vector<Point> object;
  std::size_t clusters = 0, merged = 0;
};

Reference ReferenceSegment(const std::vector<Point>& scene, const SegmentationHints& h, const SegmenterConfig& cfg) {
  const std::size_t n = scene.size();
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto find = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const float r2 = cfg.tolerance * cfg.tolerance;
  for (std::size_t i = 0; i < n; ++i) {
    if (scene[i].valid != kPointValid) continue;
    for (std::size_t j = i + 1; j < n; ++j) {
      if (scene[j].valid != kPointValid) continue;
      if ((scene[j].p - scene[i].p).squaredNorm() <= r2) parent[find(i)] = find(j);
    }
  }
  std::vector<int> id_of_root(n, -1), label(n, -1);
  Reference out;
  for (std::size_t i = 0; i < n; ++i) {
    if (scene[i].valid != kPointValid) continue;
    int& id = id_of_root[find(i)];
    if (id < 0) id = static_cast<int>(out.clusters++);
    label[i] = id;
  }
  std::size_t start = 0;
  float best = INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    if (scene[i].valid != kPointValid) continue;
    const float d = (scene[i].p - h.seed).squaredNorm();
    if (d < best) {
      best = d;
      start = i;
    }
  }
  if (!(std::sqrt(best) <= cfg.max_seed_distance)) return out;
  std::vector<std::uint64_t> touch_b(out.clusters, 0), touch_t(out.clusters, 0);
  std::vector<std::size_t> size(out.clusters, 0);
  const float t2 = cfg.touch_distance * cfg.touch_distance;
  for (std::size_t i = 0; i < n; ++i) {
    if (label[i] < 0) continue;
    const auto c = static_cast<std::size_t>(label[i]);
    ++size[c];
    const Eigen::Vector3f& p = scene[i].p;
    const float pz = p.z();
    for (std::size_t b = 0; b < h.hand_segments.size(); ++b) {
      const LinkSegment& sg = h.hand_segments[b];
      if (!(sg.a.z() > 0.0f) || !(sg.b.z() > 0.0f) || std::min(sg.a.z(), sg.b.z()) > pz + cfg.touch_distance) continue;
      if (SegmentDistanceSquared(p, sg.a * (pz / sg.a.z()), sg.b * (pz / sg.b.z())) <= t2) touch_b[c] |= std::uint64_t{1} << b;
    }
    for (std::size_t t = 0; t < h.fingertips.size(); ++t) {
      const Eigen::Vector3f& tip = h.fingertips[t];
      if (!(tip.z() > 0.0f) || tip.z() > pz + cfg.touch_distance) continue;
      if ((tip * (pz / tip.z()) - p).squaredNorm() <= t2) touch_t[c] |= std::uint64_t{1} << t;
    }
  }
  std::vector<bool> in(out.clusters, false);
  const auto seed = static_cast<std::size_t>(label[start]);
  in[seed] = true;
  std::uint64_t mb = touch_b[seed], mt = touch_t[seed];
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t c = 0; c < out.clusters; ++c) {
      if (in[c] || size[c] < cfg.min_cluster) continue;
      if ((touch_b[c] & mb) == 0 && (touch_t[c] & mt) == 0) continue;
      in[c] = true;
      mb |= touch_b[c];
      mt |= touch_t[c];
      ++out.merged;
      changed = true;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (label[i] >= 0 && in[static_cast<std::size_t>(label[i])]) out.object.push_back(scene[i]);
  }
  if (out.object.size() < cfg.min_points) out.object.clear();
  return out;
}

TEST_CASE("segmentation equals a brute-force reference (random blobs, bones, tips, hand points)") {
  std::mt19937 rng(77);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<std::byte> mem;
  EuclideanSegmenter seg;
  testing::InitInArena(mem, [&](Arena& a) { return seg.Init(a, 4000); });
  std::size_t merged_total = 0, object_total = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<Point> scene;
    const int blobs = 2 + static_cast<int>(rng() % 12);
    for (int b = 0; b < blobs; ++b) {
      const Eigen::Vector3f c(0.12f * u(rng), 0.12f * u(rng), 0.8f + 0.1f * u(rng));
      Blob(scene, c, 0.005f + 0.02f * std::fabs(u(rng)), 10 + static_cast<int>(rng() % 250), rng);
    }
    for (Point& p : scene) {
      if (rng() % 5 == 0) p.valid = kPointHand;
    }
    std::shuffle(scene.begin(), scene.end(), rng);
    std::vector<LinkSegment> bones;
    const int nb = static_cast<int>(rng() % 20);
    for (int b = 0; b < nb; ++b) {
      const Eigen::Vector3f a(0.12f * u(rng), 0.12f * u(rng), 0.75f + 0.1f * u(rng));
      bones.push_back({a, a + Eigen::Vector3f(0.04f * u(rng), 0.04f * u(rng), 0.02f * u(rng))});
    }
    if (nb > 0 && trial % 5 == 0) bones[0].a.z() = -0.1f;  // behind the camera: never touches
    std::vector<Eigen::Vector3f> tips;
    for (int t = 0; t < 4; ++t) tips.push_back(Eigen::Vector3f(0.12f * u(rng), 0.12f * u(rng), 0.78f + 0.05f * u(rng)));
    SegmentationHints h;
    h.seed = Eigen::Vector3f(0.05f * u(rng), 0.05f * u(rng), 0.8f);
    h.hand_segments = bones;
    h.fingertips = tips;
    SegmenterConfig cfg;
    cfg.tolerance = 0.004f + 0.006f * std::fabs(u(rng));
    cfg.touch_distance = 0.03f * std::fabs(u(rng));
    cfg.min_points = 20;
    seg.set_config(cfg);
    FixedVector<Point, 4000> obj;
    const Status st = seg.Segment(scene, h, obj);
    const Reference ref = ReferenceSegment(scene, h, cfg);
    CAPTURE(trial);
    CHECK(st.ok() == !ref.object.empty());
    CHECK(seg.clusters() == ref.clusters);
    REQUIRE(obj.size() == ref.object.size());
    CHECK(std::memcmp(obj.data(), ref.object.data(), obj.size() * sizeof(Point)) == 0);
    if (st.ok()) CHECK(seg.merged_clusters() == ref.merged);
    merged_total += ref.merged;
    object_total += ref.object.size();
  }
  CHECK(merged_total > 10);  // the links did merge clusters
  CHECK(object_total > 2000);
}

}  // namespace
}  // namespace gw
