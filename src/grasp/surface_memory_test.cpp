#include "grasp/surface_memory.h"

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "core/alloc_counter.h"

namespace gw {
namespace {

Point At(float x, float y, float z) {
  Point p;
  p.p = Eigen::Vector3f(x, y, z);
  p.valid = 1;
  return p;
}

// The independent reference: cells in a std::map keyed by floor(p / cell), brute-force nearest.
struct Reference {
  std::map<std::array<int, 3>, std::pair<Eigen::Vector3d, int>> cells;
  void Add(const std::vector<Point>& pts, const Eigen::Vector3f& c, float radius) {
    for (const Point& q : pts) {
      if (q.valid == 0 || (q.p - c).norm() > radius) continue;
      std::array<int, 3> k;
      for (int a = 0; a < 3; ++a) k[a] = static_cast<int>(std::floor(q.p[a] / kSurfaceCellSize));
      auto [it, added] = cells.try_emplace(k, Eigen::Vector3d::Zero(), 0);
      it->second.first += q.p.cast<double>();
      ++it->second.second;
    }
  }
  double Nearest(const Eigen::Vector3f& p) const {
    double best = 1e30;
    for (const auto& [k, c] : cells) {
      if (c.second >= kMinCellSamples) best = std::min(best, (c.first / c.second - p.cast<double>()).norm());
    }
    return best;
  }
};

TEST_CASE("a noisy plane averaged over frames: distances against a brute-force reference") {
  // The plane z = 0.8 m on a 1 mm grid, 8 frames of uniform ±1.5 mm depth noise.
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> noise(-0.0015f, 0.0015f);
  const Eigen::Vector3f centre(0.01f, -0.02f, 0.79f);
  SurfaceMemory m;
  Reference ref;
  for (int f = 0; f < 8; ++f) {
    std::vector<Point> pts;
    for (int i = -40; i <= 40; ++i) {
      for (int j = -40; j <= 40; ++j) {
        pts.push_back(At(0.01f + 0.001f * i, -0.02f + 0.001f * j, 0.8f + noise(rng)));
      }
    }
    pts.push_back(At(0.01f, -0.02f, 0.8f));
    pts.back().valid = 0;  // invalid points are skipped
    m.Add(pts, centre, 0.025f);
    ref.Add(pts, centre, 0.025f);
  }
  CHECK(m.dropped() == 0);
  CHECK(m.cells() == ref.cells.size());
  CHECK(m.cells() > 150);
  CHECK(m.cells() <= kSurfaceCells);
  std::uniform_real_distribution<float> u(-0.015f, 0.015f);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3f p = centre + Eigen::Vector3f(u(rng), u(rng), u(rng));
    CHECK(std::fabs(m.NearestDistance(p) - ref.Nearest(p)) < 1e-6);  // float vs double sums
  }
  // Analytic: a point h above the plane's middle is ~h from it (the cell means' noise is
  // ±1.5 mm / √(8 frames × ~9 points) ≈ 0.2 mm; the nearest of many cells is biased towards p).
  for (float h : {0.002f, 0.005f, 0.01f}) {
    const float d = m.NearestDistance(Eigen::Vector3f(0.01f, -0.02f, 0.8f - h));
    CHECK(d <= h + 0.0002f);
    CHECK(d >= h - 0.0006f);
  }
}

TEST_CASE("SurfaceDistance: a plane through the patch, signed, unbiased") {
  // The plane z = 0.8 m (normal towards the camera at the origin: −z) on a 1 mm grid, 10
  // frames of ±1.5 mm noise; and a second, tilted patch to check the normal against Eigen.
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> noise(-0.0015f, 0.0015f);
  SurfaceMemory m;
  for (int f = 0; f < 10; ++f) {
    std::vector<Point> pts;
    for (int i = -30; i <= 30; ++i) {
      for (int j = -30; j <= 30; ++j) pts.push_back(At(0.001f * i, 0.001f * j, 0.8f + noise(rng)));
    }
    m.Add(pts, Eigen::Vector3f(0.0f, 0.0f, 0.8f), 0.025f);
  }
  const Eigen::Vector3f eye = Eigen::Vector3f::Zero();
  std::uniform_real_distribution<float> lateral(-0.01f, 0.01f);
  double worst = 0.0, worst_nearest = 0.0, bias = 0.0, bias_nearest = 0.0;
  for (int i = 0; i < 50; ++i) {
    const float h = 0.002f + 0.0002f * static_cast<float>(i);
    const Eigen::Vector3f p(lateral(rng), lateral(rng), 0.8f - h);
    const float d = m.SurfaceDistance(p, eye);
    worst = std::max(worst, std::fabs(static_cast<double>(d - h)));
    worst_nearest = std::max(worst_nearest, static_cast<double>(h - m.NearestDistance(p)));
    bias += static_cast<double>(d - h) / 50.0;
    bias_nearest += static_cast<double>(m.NearestDistance(p) - h) / 50.0;
  }
  MESSAGE("plane vs truth: mean " << bias * 1e3 << " mm, worst " << worst * 1e3
                                   << " mm; nearest cell: mean " << bias_nearest * 1e3
                                   << " mm, under-reads by up to " << worst_nearest * 1e3 << " mm");
  CHECK(worst < 0.0004);  // a plane of ~40 averaged cells
  CHECK(std::fabs(bias) < 0.00005);
  CHECK(bias_nearest < -0.0001);  // the nearest cell is the biased one
  // Behind the surface (past it, away from the camera): negative... but never under the
  // nearest cell's distance, which is positive: a point 3 mm past reads +3 mm (unsigned).
  const Eigen::Vector3f past(0.0f, 0.0f, 0.803f);
  CHECK(m.SurfaceDistance(past, eye) == doctest::Approx(m.NearestDistance(past)));
  // Beside the patch's edge (4 cm off, level with the plane): the nearest-cell distance, not
  // the plane's extension (0).
  const Eigen::Vector3f beside(0.05f, 0.0f, 0.8f);
  CHECK(m.SurfaceDistance(beside, eye) > 0.02f);
  // Too few cells: kNone.
  SurfaceMemory sparse;
  const std::vector<Point> few = {At(0.0f, 0.0f, 0.8f), At(0.004f, 0.0f, 0.8f)};
  for (int f = 0; f < 5; ++f) sparse.Add(few, Eigen::Vector3f(0.0f, 0.0f, 0.8f), 0.05f);
  CHECK(sparse.SurfaceDistance(Eigen::Vector3f(0.0f, 0.0f, 0.79f), eye) == SurfaceMemory::kNone);
}

// The plane z = 0.8 m on a 1 mm grid, 10 frames of ±1.5 mm noise, without the points for which
// `hidden` is true (what a finger hid or the hand filter cut).
template <typename Hidden>
SurfaceMemory NoisyPlane(Hidden hidden) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> noise(-0.0015f, 0.0015f);
  SurfaceMemory m;
  for (int f = 0; f < 10; ++f) {
    std::vector<Point> pts;
    for (int i = -30; i <= 30; ++i) {
      for (int j = -30; j <= 30; ++j) {
        const float x = 0.001f * static_cast<float>(i), y = 0.001f * static_cast<float>(j);
        if (!hidden(x, y)) pts.push_back(At(x, y, 0.8f + noise(rng)));
      }
    }
    m.Add(pts, Eigen::Vector3f(0.0f, 0.0f, 0.8f), 0.04f);
  }
  return m;
}

TEST_CASE("SurfaceDistance over a hole in the memory: the plane of the surface around it") {
  // A finger's shadow: nothing remembered within 15 mm of the axis. Without the fill the
  // distance is at least the nearest cell's, >= 11.5 mm here, whatever the height.
  const SurfaceMemory m = NoisyPlane([](float x, float y) { return x * x + y * y < 0.015f * 0.015f; });
  const Eigen::Vector3f eye = Eigen::Vector3f::Zero();
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> lateral(-0.003f, 0.003f);
  double worst = 0.0;
  for (int i = 0; i <= 19; ++i) {
    const float h = 0.0005f + 0.0005f * static_cast<float>(i);  // 0.5 .. 10 mm before the surface
    const Eigen::Vector3f p(lateral(rng), lateral(rng), 0.8f - h);
    REQUIRE(m.NearestDistance(p) > 0.0115f);
    worst = std::max(worst, std::fabs(static_cast<double>(m.SurfaceDistance(p, eye) - h)));
  }
  MESSAGE("over a 15 mm hole: worst " << worst * 1e3 << " mm");
  CHECK(worst < 0.0005);
  // Behind the surface (a fingertip on the far side of a thin plate whose near face this is):
  // not over the face, the nearest cell's distance.
  const Eigen::Vector3f behind(0.0f, 0.0f, 0.81f);
  CHECK(m.SurfaceDistance(behind, eye) == doctest::Approx(m.NearestDistance(behind)));
  CHECK(m.SurfaceDistance(behind, eye) > 0.015f);
}

TEST_CASE("SurfaceDistance beside an edge: the nearest cell, not the plane's extension") {
  // A box's top face (z = 0.8 for x <= 0) and its side face (x = 0, from the top face down to
  // z = 0.84), both remembered; the part of the top face within 8 mm of the edge hidden. A
  // point 6 mm beyond the edge, level 5 mm above the top face: its foot on the top face's
  // plane is not surrounded by the top face (only one side of it is), so the distance is the
  // nearest cell's (the side face's, ~6 mm), not the plane's 5 mm.
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> noise(-0.0015f, 0.0015f);
  SurfaceMemory m;
  for (int f = 0; f < 10; ++f) {
    std::vector<Point> pts;
    for (int i = -30; i <= -8; ++i) {
      for (int j = -30; j <= 30; ++j) pts.push_back(At(0.001f * static_cast<float>(i), 0.001f * static_cast<float>(j), 0.8f + noise(rng)));
    }
    for (int k = 0; k <= 40; ++k) {
      for (int j = -30; j <= 30; ++j) pts.push_back(At(noise(rng), 0.001f * static_cast<float>(j), 0.8f + 0.001f * static_cast<float>(k)));
    }
    m.Add(pts, Eigen::Vector3f(0.0f, 0.0f, 0.8f), 0.04f);
  }
  const Eigen::Vector3f eye = Eigen::Vector3f::Zero();
  const Eigen::Vector3f beyond(0.006f, 0.0f, 0.795f);
  CHECK(m.SurfaceDistance(beyond, eye) >= m.NearestDistance(beyond));
  CHECK(m.SurfaceDistance(beyond, eye) > 0.0055f);
}

TEST_CASE("cells count from kMinCellSamples samples; outside the radius nothing is added") {
  SurfaceMemory m;
  const Eigen::Vector3f c(0.0f, 0.0f, 0.5f);
  const std::vector<Point> one = {At(0.0005f, 0.0005f, 0.5005f), At(0.2f, 0.0f, 0.5f)};
  for (int i = 0; i < kMinCellSamples - 1; ++i) m.Add(one, c, 0.05f);
  CHECK(m.cells() == 1);
  CHECK(m.NearestDistance(c) == SurfaceMemory::kNone);
  m.Add(one, c, 0.05f);
  CHECK(m.NearestDistance(c) == doctest::Approx(std::sqrt(3.0) * 0.0005).epsilon(1e-3));
  m.Clear();
  CHECK(m.cells() == 0);
  CHECK(m.NearestDistance(c) == SurfaceMemory::kNone);
}

TEST_CASE("a full table and out-of-range coordinates are counted, not lost silently") {
  SurfaceMemory m;
  std::vector<Point> pts;
  for (int i = 0; i < static_cast<int>(kSurfaceCells) + 100; ++i) {
    pts.push_back(At(kSurfaceCellSize * (static_cast<float>(i) + 0.5f), 0.0f, 0.0f));
  }
  pts.push_back(At(1e6f, 0.0f, 0.0f));
  m.Add(pts, Eigen::Vector3f::Zero(), 1e7f);
  CHECK(m.cells() == kSurfaceCells);
  CHECK(m.dropped() == 101);
  // Points of cells already held still add.
  const std::vector<Point> again = {pts[0], pts[0]};
  m.Add(again, Eigen::Vector3f::Zero(), 1.0f);
  CHECK(m.dropped() == 101);
  CHECK(m.NearestDistance(pts[0].p) < 1e-6f);
}

TEST_CASE("steady-state Add and NearestDistance allocate nothing") {
  SurfaceMemory m;
  std::vector<Point> pts;
  for (int i = 0; i < 100; ++i) pts.push_back(At(0.001f * i, 0.0f, 0.7f));
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope s;
  float d = 0.0f;
  for (int f = 0; f < 5; ++f) {
    m.Add(pts, Eigen::Vector3f(0.05f, 0.0f, 0.7f), 0.03f);
    d = m.NearestDistance(Eigen::Vector3f(0.05f, 0.004f, 0.7f));
  }
  CHECK(s.allocations() == 0);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(d == doctest::Approx(0.004).epsilon(0.1));
}

}  // namespace
}  // namespace gw
