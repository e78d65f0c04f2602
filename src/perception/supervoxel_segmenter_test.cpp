#include "perception/supervoxel_segmenter.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <span>
#include <tuple>
#include <vector>

#include "core/alloc_counter.h"
#include "geometry/voxel_grid.h"
#include "testing/arena_init.h"
#include "testing/says.h"

namespace gw {
namespace {

constexpr float kVoxel = 0.004f;
constexpr float kSeed = 0.02f;

SupervoxelConfig TestConfig() {
  SupervoxelConfig c;
  c.voxel_resolution = kVoxel;
  c.seed_resolution = kSeed;
  c.max_iterations = 20;
  return c;
}

SegmentationHints Seed(const Eigen::Vector3f& c) {
  SegmentationHints h;
  h.seed = c;
  return h;
}

Point Make(const Eigen::Vector3f& p, std::uint8_t r, std::uint8_t g, std::uint8_t b, std::uint8_t valid = kPointValid) {
  Point q;
  q.p = p;
  q.r = r;
  q.g = g;
  q.b = b;
  q.valid = valid;
  return q;
}

// Points on the rectangle o + s·u + t·v, s in [0, su), t in [0, sv), on a grid of `step` offset
// by half a step (no point on a cell boundary of an aligned grid), small jitter.
void Rect(std::vector<Point>& out, const Eigen::Vector3f& o, const Eigen::Vector3f& u, const Eigen::Vector3f& v,
          float su, float sv, float step, std::array<std::uint8_t, 3> rgb, std::mt19937* rng = nullptr,
          std::uint8_t valid = kPointValid) {
  std::uniform_real_distribution<float> jit(-0.0002f, 0.0002f);
  const int nu = static_cast<int>(std::lround(su / step)), nv = static_cast<int>(std::lround(sv / step));
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      Eigen::Vector3f p = o + ((static_cast<float>(i) + 0.5f) * step) * u + ((static_cast<float>(j) + 0.5f) * step) * v;
      if (rng != nullptr) p += Eigen::Vector3f(jit(*rng), jit(*rng), jit(*rng));
      out.push_back(Make(p, rgb[0], rgb[1], rgb[2], valid));
    }
  }
}

// The faces of an axis-aligned box a camera at the origin looking along +z sees when the box is
// below-right of it: the face towards the camera (z = lo.z) and the top (y = lo.y; y is down).
void Box(std::vector<Point>& out, const Eigen::Vector3f& lo, const Eigen::Vector3f& size, std::array<std::uint8_t, 3> rgb,
         std::mt19937& rng) {
  const float step = kVoxel / 2;
  Rect(out, lo, Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(), size.x(), size.y(), step, rgb, &rng);
  Rect(out, lo + Eigen::Vector3f(0, 0, step), Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitZ(), size.x(),
       size.z() - step, step, rgb, &rng);
}

using Key = std::tuple<std::int32_t, std::int32_t, std::int32_t>;

Key KeyOf(const Eigen::Vector3f& p, float r) {
  return {static_cast<std::int32_t>(std::floor(double{p.x()} / r)), static_cast<std::int32_t>(std::floor(double{p.y()} / r)),
          static_cast<std::int32_t>(std::floor(double{p.z()} / r))};
}

struct Setup {
  std::vector<std::byte> mem;
  SupervoxelSegmenter seg;
  explicit Setup(std::size_t max_points, const SupervoxelConfig& cfg = TestConfig()) {
    testing::InitInArena(mem, [&](Arena& a) { return seg.Init(a, max_points); });
    seg.set_config(cfg);
  }
};

// The reference checks of one labelling, from voxel keys alone (std::map, no hash):
// every supervoxel is one 26-connected set; every object voxel 26-adjacent to a labelled object
// voxel is labelled (nothing reachable is left out); the voxels equal a std::map voxelisation.
void CheckLabelling(const SupervoxelSegmenter& seg, const std::vector<Point>& scene) {
  std::map<Key, std::size_t> index;
  for (std::size_t i = 0; i < seg.voxels(); ++i) {
    const auto k = seg.voxel_key(i);
    index[{k.x, k.y, k.z}] = i;
  }
  std::map<Key, bool> ref;  // key -> holds a hand point
  for (const Point& p : scene) {
    if (p.valid == kPointInvalid) continue;
    ref[KeyOf(p.p, seg.config().voxel_resolution)] |= p.valid == kPointHand;
  }
  REQUIRE(ref.size() == seg.voxels());
  for (const auto& [k, hand] : ref) {
    REQUIRE(index.count(k) == 1);
    CHECK(seg.voxel_is_hand(index[k]) == hand);
  }
  auto for_neighbours = [&](std::size_t i, auto fn) {
    const auto k = seg.voxel_key(i);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          auto it = index.find({k.x + dx, k.y + dy, k.z + dz});
          if (it != index.end()) fn(it->second);
        }
  };
  std::vector<std::size_t> size(seg.supervoxels(), 0);
  std::size_t unlabelled = 0;
  for (std::size_t i = 0; i < seg.voxels(); ++i) {
    const std::uint32_t l = seg.voxel_label(i);
    if (seg.voxel_is_hand(i)) {
      CHECK(l == SupervoxelSegmenter::kNoLabel);
      continue;
    }
    if (l == SupervoxelSegmenter::kNoLabel) {
      ++unlabelled;
      for_neighbours(i, [&](std::size_t j) {
        if (!seg.voxel_is_hand(j)) CHECK(seg.voxel_label(j) == SupervoxelSegmenter::kNoLabel);
      });
      continue;
    }
    REQUIRE(l < seg.supervoxels());
    ++size[l];
  }
  CHECK(unlabelled == seg.unlabelled());
  // Each label: a BFS inside the label from one of its voxels reaches all of them.
  std::vector<bool> seen(seg.voxels(), false);
  for (std::size_t i = 0; i < seg.voxels(); ++i) {
    const std::uint32_t l = seg.voxel_label(i);
    if (l == SupervoxelSegmenter::kNoLabel || seen[i]) continue;
    std::vector<std::size_t> queue{i};
    seen[i] = true;
    for (std::size_t h = 0; h < queue.size(); ++h) {
      for_neighbours(queue[h], [&](std::size_t j) {
        if (!seen[j] && seg.voxel_label(j) == l) {
          seen[j] = true;
          queue.push_back(j);
        }
      });
    }
    CAPTURE(l);
    CHECK(queue.size() == size[l]);  // fails if label l had a second, unconnected piece
  }
}

std::vector<Point> TwoBoxScene(std::mt19937& rng) {
  std::vector<Point> scene;
  Box(scene, {0.0f, 0.0f, 0.6f}, {0.06f, 0.05f, 0.06f}, {200, 40, 40}, rng);    // the object
  Box(scene, {0.09f, 0.0f, 0.6f}, {0.05f, 0.05f, 0.05f}, {40, 40, 200}, rng);   // 3 cm away
  return scene;
}

// The same multiset of points, byte for byte, whatever their order.
bool SamePoints(std::span<const Point> x, std::span<const Point> y) {
  if (x.size() != y.size()) return false;
  auto less = [](const Point& a, const Point& b) { return std::memcmp(&a, &b, sizeof(Point)) < 0; };
  std::vector<Point> a(x.begin(), x.end()), b(y.begin(), y.end());
  std::sort(a.begin(), a.end(), less);
  std::sort(b.begin(), b.end(), less);
  return std::memcmp(a.data(), b.data(), a.size() * sizeof(Point)) == 0;
}

TEST_CASE("supervoxel: config validation names the field") {
  SupervoxelConfig c;
  CHECK(ValidateSupervoxelConfig(c).ok());
  c.seed_resolution = 0.001f;
  CHECK(std::strstr(ValidateSupervoxelConfig(c).message(), "seed_resolution") != nullptr);
  c = SupervoxelConfig{};
  c.normal_ring = 3;
  CHECK(std::strstr(ValidateSupervoxelConfig(c).message(), "normal_ring") != nullptr);
  c = SupervoxelConfig{};
  c.max_iterations = 0;
  CHECK(std::strstr(ValidateSupervoxelConfig(c).message(), "max_iterations") != nullptr);
  c = SupervoxelConfig{};
  c.spatial_weight = -1.0f;
  CHECK(std::strstr(ValidateSupervoxelConfig(c).message(), "spatial_weight") != nullptr);
  c = SupervoxelConfig{};
  c.voxel_resolution = 0.0f;
  CHECK(std::strstr(ValidateSupervoxelConfig(c).message(), "voxel_resolution") != nullptr);
}

TEST_CASE("supervoxel: the seeded box only; every supervoxel 26-connected; 0 allocations per Segment") {
  std::mt19937 rng(3);
  const std::vector<Point> scene = TwoBoxScene(rng);
  Setup s(scene.size());
  FixedVector<Point, 20000> obj;
  REQUIRE(s.seg.Segment(scene, Seed({0.03f, 0.0f, 0.6f}), obj).ok());
  std::size_t in_a = 0;
  for (const Point& p : scene) in_a += p.p.x() < 0.075f;
  CHECK(obj.size() == in_a);  // all of box A
  for (const Point& p : obj) CHECK(p.p.x() < 0.0605f);
  CHECK(s.seg.supervoxels() > 10);
  CHECK(s.seg.converged());
  CHECK(s.seg.rounds() >= 2);
  CHECK(s.seg.unlabelled() == 0);
  CHECK(s.seg.object_supervoxels() < s.seg.supervoxels());
  CheckLabelling(s.seg, scene);
  // No supervoxel spans both boxes.
  std::vector<int> side(s.seg.supervoxels(), -1);
  for (std::size_t i = 0; i < scene.size(); ++i) {
    const std::uint32_t l = s.seg.point_label(i);
    REQUIRE(l != SupervoxelSegmenter::kNoLabel);
    const int b = scene[i].p.x() > 0.075f;
    if (side[l] < 0) side[l] = b;
    CHECK(side[l] == b);
  }
  // The other box from its own seed.
  REQUIRE(s.seg.Segment(scene, Seed({0.11f, 0.0f, 0.6f}), obj).ok());
  CHECK(obj.size() == scene.size() - in_a);

  alloc::Scope scope;
  for (int i = 0; i < 5; ++i) REQUIRE(s.seg.Segment(scene, Seed({0.03f, 0.0f, 0.6f}), obj).ok());
  CHECK(scope.allocations() == 0);
  CHECK(obj.size() == in_a);

  // Errors: far seed, capacity, too small an object.
  CHECK(s.seg.Segment(scene, Seed({0, 0, 3}), obj).code() == StatusCode::kUnavailable);
  FixedVector<Point, 100> small;
  CHECK(s.seg.Segment(scene, Seed({0.03f, 0.0f, 0.6f}), small).code() == StatusCode::kResourceExhausted);
  CHECK(small.size() == 100);
  SupervoxelConfig c = TestConfig();
  c.min_points = scene.size();
  s.seg.set_config(c);
  CHECK(s.seg.Segment(scene, Seed({0.03f, 0.0f, 0.6f}), obj).code() == StatusCode::kUnavailable);
  std::vector<Point> too_many(scene.size() + 1, scene[0]);
  CHECK(s.seg.Segment(too_many, Seed({0.03f, 0.0f, 0.6f}), obj).code() == StatusCode::kResourceExhausted);
}

// A solid 12^3 block of voxels: an interior voxel has all 26 neighbours, the block 21.7 on
// average (34^3 − 12^3 ordered pairs over 12^3 voxels; counted here by brute force), more than
// the kMeanNeighbours (16) per point the lists hold; with twice the points' capacity they fit.
TEST_CASE("supervoxel: a solid block exceeds the adjacency capacity, and fits in twice the memory") {
  std::vector<Point> block;
  constexpr int kSide = 12;
  for (int x = 0; x < kSide; ++x)
    for (int y = 0; y < kSide; ++y)
      for (int z = 0; z < kSide; ++z)
        block.push_back(Make(Eigen::Vector3f((x + 0.5f) * kVoxel, (y + 0.5f) * kVoxel, 0.6f + (z + 0.5f) * kVoxel), 100, 100, 100));
  std::size_t adjacencies = 0;
  for (int x = 0; x < kSide; ++x)
    for (int y = 0; y < kSide; ++y)
      for (int z = 0; z < kSide; ++z)
        for (int d = 0; d < 27; ++d) {
          const int dx = d / 9 - 1, dy = d / 3 % 3 - 1, dz = d % 3 - 1;
          if (d == 13) continue;  // (0, 0, 0)
          adjacencies += (x + dx >= 0 && x + dx < kSide && y + dy >= 0 && y + dy < kSide && z + dz >= 0 && z + dz < kSide) ? 1 : 0;
        }
  REQUIRE(adjacencies > SupervoxelSegmenter::kMeanNeighbours * block.size());
  REQUIRE(adjacencies <= 2 * SupervoxelSegmenter::kMeanNeighbours * block.size());
  const Eigen::Vector3f centre(kSide * kVoxel / 2, kSide * kVoxel / 2, 0.6f);
  FixedVector<Point, 4000> obj;
  Setup tight(block.size());
  const Status s = tight.seg.Segment(block, Seed(centre), obj);
  CHECK(s.code() == StatusCode::kResourceExhausted);
  CHECK(testing::Says(s, "adjacencies"));
  Setup roomy(2 * block.size());
  REQUIRE(roomy.seg.Segment(block, Seed(centre), obj).ok());
  CHECK(roomy.seg.voxels() == block.size());
  CheckLabelling(roomy.seg, block);
}

TEST_CASE("supervoxel: the same frame twice and a permuted point order give identical labels") {
  std::mt19937 rng(11);
  std::vector<Point> scene = TwoBoxScene(rng);
  // Colour noise and a few points sharing voxels with others, so sums inside a voxel matter.
  std::uniform_int_distribution<int> noise(-20, 20);
  for (Point& p : scene) p.g = static_cast<std::uint8_t>(std::clamp(p.g + noise(rng), 0, 255));
  for (std::size_t i = 0; i < scene.size(); i += 7) {
    Point q = scene[i];
    q.p += Eigen::Vector3f(0.0003f, -0.0002f, 0.0001f);
    q.r = static_cast<std::uint8_t>(q.r / 2);
    scene.push_back(q);
  }
  Setup s(scene.size());
  FixedVector<Point, 30000> obj1, obj2, obj3;
  const SegmentationHints h = Seed({0.03f, 0.0f, 0.6f});
  REQUIRE(s.seg.Segment(scene, h, obj1).ok());
  std::vector<std::uint32_t> labels(scene.size());
  for (std::size_t i = 0; i < scene.size(); ++i) labels[i] = s.seg.point_label(i);
  const std::size_t count = s.seg.supervoxels(), rounds = s.seg.rounds();
  REQUIRE(s.seg.Segment(scene, h, obj2).ok());
  for (std::size_t i = 0; i < scene.size(); ++i) CHECK(s.seg.point_label(i) == labels[i]);
  REQUIRE(obj1.size() == obj2.size());
  CHECK(std::memcmp(obj1.data(), obj2.data(), obj1.size() * sizeof(Point)) == 0);

  std::vector<std::size_t> perm(scene.size());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
  for (int trial = 0; trial < 3; ++trial) {
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<Point> shuffled(scene.size());
    for (std::size_t i = 0; i < perm.size(); ++i) shuffled[i] = scene[perm[i]];
    REQUIRE(s.seg.Segment(shuffled, h, obj3).ok());
    CHECK(s.seg.supervoxels() == count);
    CHECK(s.seg.rounds() == rounds);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < perm.size(); ++i) differ += s.seg.point_label(i) != labels[perm[i]];
    CHECK(differ == 0);
    CHECK(SamePoints(obj1, obj3));  // the same object points, in the (permuted) scene order
  }
}

// The voxel order comes from a radix sort on the key relative to the scene's box while that fits
// 32 bits, else from a comparison sort on the full key: one stray point 30 m away on every axis
// (10^4 voxels per axis, 42 bits) takes the second path; the labels of every other point, and
// P^O, must not change, in any input order.
TEST_CASE("supervoxel: the radix and the comparison voxel order give the same labels") {
  std::mt19937 rng(12);
  std::vector<Point> scene = TwoBoxScene(rng);
  for (std::size_t i = 0; i < scene.size(); i += 5) {  // voxels of several points
    Point q = scene[i];
    q.p += Eigen::Vector3f(0.0004f, 0.0001f, -0.0003f);
    q.b = static_cast<std::uint8_t>(q.b / 3);
    scene.push_back(q);
  }
  const std::size_t n = scene.size();
  Setup s(n + 1);
  const SegmentationHints h = Seed({0.03f, 0.0f, 0.6f});
  FixedVector<Point, 30000> obj1, obj2;
  REQUIRE(s.seg.Segment(scene, h, obj1).ok());
  std::vector<std::uint32_t> labels(n);
  for (std::size_t i = 0; i < n; ++i) labels[i] = s.seg.point_label(i);
  const std::size_t unlabelled = s.seg.unlabelled();

  std::vector<Point> far = scene;
  far.push_back(Make({-30.0f, -30.0f, 30.0f}, 10, 10, 10));
  std::vector<std::size_t> perm(far.size());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
  for (int trial = 0; trial < 3; ++trial) {
    if (trial > 0) std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<Point> shuffled(far.size());
    for (std::size_t i = 0; i < perm.size(); ++i) shuffled[i] = far[perm[i]];
    REQUIRE(s.seg.Segment(shuffled, h, obj2).ok());
    CHECK(s.seg.unlabelled() == unlabelled + 1);  // the stray point: a voxel without a seed
    for (std::size_t i = 0; i < perm.size(); ++i) {
      if (perm[i] < n) CHECK(s.seg.point_label(i) == labels[perm[i]]);
    }
    CHECK(SamePoints(obj1, obj2));
  }
}

TEST_CASE("supervoxel: objects more than two voxels apart share no label and are not merged") {
  // Two cells are 26-adjacent when their indices differ by at most 1, so points up to 2 voxels
  // apart along an axis can be adjacent; a gap of 2.2 voxels never is.
  std::mt19937 rng(5);
  std::vector<Point> scene;
  const float gap = 2.2f * kVoxel;
  Rect(scene, {0.0f, 0.0f, 0.7f}, Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(), 0.05f, 0.05f, kVoxel / 2, {90, 90, 90}, &rng);
  Rect(scene, {0.05f + gap, 0.0f, 0.7f}, Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(), 0.05f, 0.05f, kVoxel / 2,
       {90, 90, 90}, &rng);  // same colour, same plane: only the gap separates them
  Setup s(scene.size());
  FixedVector<Point, 20000> obj;
  REQUIRE(s.seg.Segment(scene, Seed({0.02f, 0.02f, 0.7f}), obj).ok());
  CheckLabelling(s.seg, scene);
  std::vector<int> side(s.seg.supervoxels(), -1);
  for (std::size_t i = 0; i < scene.size(); ++i) {
    const std::uint32_t l = s.seg.point_label(i);
    REQUIRE(l != SupervoxelSegmenter::kNoLabel);
    const int b = scene[i].p.x() > 0.05f + 0.5f * gap;
    if (side[l] < 0) side[l] = b;
    CHECK(side[l] == b);
  }
  CHECK(obj.size() == scene.size() / 2);
  for (const Point& p : obj) CHECK(p.p.x() < 0.0505f);
  // Reference for the merge: the two are apart, so nothing of one is adjacent to the other.
  for (std::uint32_t a = 0; a < s.seg.supervoxels(); ++a)
    for (std::uint32_t b = 0; b < s.seg.supervoxels(); ++b)
      if (side[a] != side[b]) CHECK(!s.seg.adjacent(a, b));
}

TEST_CASE("supervoxel: count on a plane = area / R_seed^2 when aligned, within stated bounds when tilted") {
  // Aligned: a 16 x 12 cm rectangle on seed-cell boundaries, in the middle of a layer of cells:
  // exactly (16/2) x (12/2) = 48 cells, each fully covered, so each gives one kept seed.
  std::vector<Point> scene;
  Rect(scene, {0.0f, 0.0f, 0.71f}, Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(), 0.16f, 0.12f, kVoxel / 2, {100, 100, 100});
  Setup s(40000);
  FixedVector<Point, 40000> obj;
  REQUIRE(s.seg.Segment(scene, Seed({0.08f, 0.06f, 0.71f}), obj).ok());
  CHECK(s.seg.supervoxels() == 48);
  CHECK(obj.size() == scene.size());  // one connected plane
  CheckLabelling(s.seg, scene);

  // Tilted by 30 degrees about x (normal (0, -sin, cos)): the plane cuts about
  // A·(|n_x| + |n_y| + |n_z|)/R² = 1.37·A/R² cells, and the cells it only clips lack the
  // support. Stated bound: A/R² <= count <= 1.37·A/R² + the cells along the border.
  scene.clear();
  const float c = std::cos(0.5236f), sn = std::sin(0.5236f);
  const Eigen::Vector3f v(0.0f, c, sn);
  Rect(scene, {0.003f, 0.001f, 0.702f}, Eigen::Vector3f::UnitX(), v, 0.16f, 0.12f, kVoxel / 2, {100, 100, 100});
  REQUIRE(s.seg.Segment(scene, Seed({0.08f, 0.05f, 0.73f}), obj).ok());
  const double area_cells = 0.16 * 0.12 / (kSeed * kSeed);
  const double border = 2.0 * (0.16 + 0.12) / kSeed;
  MESSAGE("tilted plane: " << s.seg.supervoxels() << " supervoxels, A/R^2 = " << area_cells);
  CHECK(s.seg.supervoxels() >= area_cells);
  CHECK(s.seg.supervoxels() <= 1.37 * area_cells + border);
  CheckLabelling(s.seg, scene);
}

TEST_CASE("supervoxel: every voxel connected to a seed is labelled, however far from it") {
  // A plane with a one-voxel-wide strip running 30 cm away from it: the strip's cells lack the
  // support for a seed, so its voxels are up to 15 seed resolutions from the nearest seed (PCL's
  // fixed int(1.8·R_seed/R_voxel) - 1 layers stop after 8 voxels here). An isolated speck with
  // no seed stays unlabelled.
  std::vector<Point> scene;
  Rect(scene, {0.0f, 0.0f, 0.71f}, Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(), 0.06f, 0.06f, kVoxel / 2, {100, 100, 100});
  const int strip = 75;
  for (int i = 0; i < strip; ++i) scene.push_back(Make({0.06f + (static_cast<float>(i) + 0.5f) * kVoxel, 0.03f - 0.5f * kVoxel, 0.71f}, 100, 100, 100));
  scene.push_back(Make({-0.2f, 0.0f, 0.71f}, 100, 100, 100));
  SupervoxelConfig cfg = TestConfig();
  cfg.min_seed_support = 0.5f;  // 9.8 voxels within R_seed/2: a full cell has ~19, the strip 5
  Setup s(scene.size(), cfg);
  FixedVector<Point, 20000> obj;
  REQUIRE(s.seg.Segment(scene, Seed({0.03f, 0.03f, 0.71f}), obj).ok());
  CHECK(s.seg.supervoxels() == 9);
  CHECK(s.seg.unlabelled() == 1);  // the speck
  CHECK(s.seg.point_label(scene.size() - 1) == SupervoxelSegmenter::kNoLabel);
  for (int i = 0; i < strip; ++i) CHECK(s.seg.point_label(scene.size() - 2 - static_cast<std::size_t>(i)) != SupervoxelSegmenter::kNoLabel);
  CHECK(obj.size() == scene.size() - 1);
  CheckLabelling(s.seg, scene);
}

TEST_CASE("supervoxel: hand points are never in the object; a finger across the object bridges with bridge_hand") {
  std::mt19937 rng(9);
  std::vector<Point> scene;
  // Two strips of one face, 1.5 cm apart (a finger in front hides the gap), and a finger.
  Rect(scene, {0.0f, 0.0f, 0.7f}, Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(), 0.04f, 0.06f, kVoxel / 2, {150, 150, 60}, &rng);
  Rect(scene, {0.055f, 0.0f, 0.7f}, Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(), 0.04f, 0.06f, kVoxel / 2, {150, 150, 60}, &rng);
  const std::size_t face = scene.size();
  // Finger: a 2.3 cm wide band at the face's depth, overlapping each strip by 4 mm.
  Rect(scene, {0.036f, 0.01f, 0.7f}, Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(), 0.023f, 0.02f, kVoxel / 2, {220, 180, 160},
       &rng, kPointHand);
  // Another object the finger does not touch.
  Rect(scene, {0.0f, 0.09f, 0.7f}, Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(), 0.04f, 0.03f, kVoxel / 2, {150, 150, 60}, &rng);
  Setup s(scene.size());
  FixedVector<Point, 20000> obj;
  REQUIRE(s.seg.Segment(scene, Seed({0.047f, 0.02f, 0.7f}), obj).ok());
  CheckLabelling(s.seg, scene);
  std::size_t hand_voxels = 0;
  for (std::size_t i = 0; i < s.seg.voxels(); ++i) hand_voxels += s.seg.voxel_is_hand(i);
  CHECK(hand_voxels > 20);
  for (const Point& p : obj) {
    CHECK(p.valid == kPointValid);
    CHECK(p.p.y() < 0.07f);  // not the other object
  }
  // Both strips, minus the points that share a voxel with a finger point.
  std::size_t face_kept = 0;
  for (std::size_t i = 0; i < face; ++i) face_kept += s.seg.point_label(i) != SupervoxelSegmenter::kNoLabel;
  CHECK(face_kept < face);
  CHECK(face_kept > face * 9 / 10);
  CHECK(obj.size() == face_kept);

  SupervoxelConfig c = TestConfig();
  c.bridge_hand = false;
  s.seg.set_config(c);
  REQUIRE(s.seg.Segment(scene, Seed({0.02f, 0.02f, 0.7f}), obj).ok());
  for (const Point& p : obj) CHECK(p.p.x() < 0.0405f);  // the left strip alone
  CHECK(obj.size() > 100);
}

TEST_CASE("supervoxel: strips a finger bone lies across merge through the bone (seen from the camera)") {
  // The finger is 1.5 cm in front of the face: its voxels (if any were seen) would not be
  // 26-adjacent to the face's, so only the link rule can join the strips.
  std::mt19937 rng(12);
  std::vector<Point> scene;
  Rect(scene, {0.0f, 0.0f, 0.7f}, Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(), 0.04f, 0.06f, kVoxel / 2, {150, 150, 60}, &rng);
  Rect(scene, {0.055f, 0.0f, 0.7f}, Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(), 0.04f, 0.06f, kVoxel / 2, {150, 150, 60}, &rng);
  Rect(scene, {0.0f, 0.09f, 0.7f}, Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(), 0.04f, 0.03f, kVoxel / 2, {150, 150, 60}, &rng);
  std::size_t in_strips = 0;
  for (const Point& p : scene) in_strips += p.p.y() < 0.07f;
  const LinkSegment bone{Eigen::Vector3f(0.02f, 0.03f, 0.685f), Eigen::Vector3f(0.075f, 0.03f, 0.685f)};
  SegmentationHints h = Seed({0.02f, 0.02f, 0.7f});
  h.hand_segments = std::span(&bone, 1);
  Setup s(scene.size());
  FixedVector<Point, 20000> obj;
  REQUIRE(s.seg.Segment(scene, h, obj).ok());
  CHECK(obj.size() == in_strips);  // both strips, not the third rectangle (touches no link)
  CHECK(s.seg.touch_merged() >= 1);
  for (const Point& p : obj) CHECK(p.p.y() < 0.07f);
  // No link reach: the seeded strip alone.
  SupervoxelConfig c = TestConfig();
  c.touch_distance = 0.0f;
  s.seg.set_config(c);
  REQUIRE(s.seg.Segment(scene, h, obj).ok());
  CHECK(s.seg.touch_merged() == 0);
  for (const Point& p : obj) CHECK(p.p.x() < 0.0405f);
  // A bone behind the face (farther from the camera than touch_distance) touches nothing.
  const LinkSegment behind{Eigen::Vector3f(0.02f, 0.03f, 0.75f), Eigen::Vector3f(0.075f, 0.03f, 0.75f)};
  h.hand_segments = std::span(&behind, 1);
  s.seg.set_config(TestConfig());
  REQUIRE(s.seg.Segment(scene, h, obj).ok());
  for (const Point& p : obj) CHECK(p.p.x() < 0.0405f);
}

// A 640x480 depth-like scene: rays from a pinhole camera hit a table at 0.8 m and three boxes;
// the points within 0.15 m of the workspace centre, voxelised at a 2 mm leaf as the pipeline does.
TEST_CASE("supervoxel: benchmark on a 640x480-like scene" * doctest::skip(true)) {
  const Intrinsics k;
  std::vector<Point> cloud;
  const Eigen::Vector3f centre(0.0f, 0.05f, 0.7f);
  struct Aabb {
    Eigen::Vector3f lo, hi;
    std::array<std::uint8_t, 3> rgb;
  };
  const Aabb boxes[] = {{{-0.04f, 0.0f, 0.65f}, {0.03f, 0.10f, 0.72f}, {200, 30, 30}},
                        {{0.05f, 0.04f, 0.66f}, {0.10f, 0.10f, 0.72f}, {30, 200, 30}},
                        {{-0.12f, 0.06f, 0.7f}, {-0.07f, 0.10f, 0.76f}, {30, 30, 200}}};
  std::mt19937 rng(1);
  std::normal_distribution<float> noise(0.0f, 0.0008f);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3f d((static_cast<float>(u) - k.cx) / k.fx, (static_cast<float>(v) - k.cy) / k.fy, 1.0f);
      float t = d.y() > 0 ? 0.10f / d.y() : INFINITY;  // table: y = 0.10 (y down)
      std::array<std::uint8_t, 3> rgb = {120, 110, 90};
      for (const Aabb& b : boxes) {
        float t0 = 0.0f, t1 = INFINITY;
        for (int a = 0; a < 3; ++a) {
          const float lo = b.lo[a] / d[a], hi = b.hi[a] / d[a];
          t0 = std::max(t0, std::min(lo, hi));
          t1 = std::min(t1, std::max(lo, hi));
        }
        if (t0 <= t1 && t0 < t) {
          t = t0;
          rgb = b.rgb;
        }
      }
      if (!std::isfinite(t)) continue;
      const Eigen::Vector3f p = d * (t + noise(rng));
      if ((p - centre).norm() > 0.15f || p.y() > 0.098f) continue;  // crop; the table removed
      cloud.push_back(Make(p, rgb[0], rgb[1], rgb[2]));
    }
  }
  std::vector<std::byte> vmem;
  VoxelGrid grid;
  testing::InitInArena(vmem, [&](Arena& a) { return grid.Init(a, cloud.size()); });
  std::vector<Point> vstore(cloud.size());
  SpanVector<Point> voxels(std::span<Point>(vstore.data(), vstore.size()));
  REQUIRE(grid.Filter(cloud, 0.002f, voxels).ok());
  SupervoxelConfig cfg;
  cfg.voxel_resolution = 0.002f;
  Setup s(voxels.size(), cfg);
  FixedVector<Point, 60000> obj;
  REQUIRE(s.seg.Segment(voxels.span(), Seed({-0.005f, 0.0f, 0.65f}), obj).ok());
  const int reps = 20;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) REQUIRE(s.seg.Segment(voxels.span(), Seed({-0.005f, 0.0f, 0.65f}), obj).ok());
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / reps;
  std::printf("supervoxel bench: %zu crop points, %zu voxels, %zu supervoxels, %zu rounds (converged %d), object %zu points "
              "in %zu supervoxels: %.0f us per Segment\n",
              cloud.size(), s.seg.voxels(), s.seg.supervoxels(), s.seg.rounds(), s.seg.converged() ? 1 : 0, obj.size(),
              s.seg.object_supervoxels(), us);
}

}  // namespace
}  // namespace gw
