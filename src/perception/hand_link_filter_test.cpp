#include "perception/hand_link_filter.h"

#include <doctest/doctest.h>

#include <random>
#include <vector>

#include "core/alloc_counter.h"
#include "kinematics/shape_distance.h"

namespace gw {
namespace {

TEST_CASE("segment distance: interior, end caps, degenerate segment") {
  const Eigen::Vector3f a(0, 0, 0), b(1, 0, 0);
  CHECK(SegmentDistanceSquared({0.5f, 2, 0}, a, b) == doctest::Approx(4.0f));
  CHECK(SegmentDistanceSquared({-1, 0, 0}, a, b) == doctest::Approx(1.0f));
  CHECK(SegmentDistanceSquared({2, 1, 0}, a, b) == doctest::Approx(2.0f));
  CHECK(SegmentDistanceSquared({0, 0, 3}, a, a) == doctest::Approx(9.0f));
}

TEST_CASE("hand points are marked, the rest are untouched") {
  HandPose pose;
  pose.palm = Eigen::Vector3f(0, 0, 1);
  pose.fingertips.push_back(Eigen::Vector3f(0.5f, 0.5f, 1));
  pose.segments.push_back({Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(0.1f, 0, 1)});
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.2f, 0.7f);
  FixedVector<Point, 2000> pts;
  std::vector<Eigen::Vector3f> expect;
  const float margin = 0.05f;
  for (int i = 0; i < 2000; ++i) {
    Point p;
    p.p = Eigen::Vector3f(u(rng), u(rng), 1.0f + 0.1f * u(rng));
    p.valid = 1;
    pts.push_back(p);
    // Independent check: distance to the sampled segment (fine sampling) and to the tip.
    float best = (p.p - pose.fingertips[0]).norm();
    for (int s = 0; s <= 1000; ++s) {
      Eigen::Vector3f q = pose.segments[0].a + (pose.segments[0].b - pose.segments[0].a) * (s / 1000.0f);
      best = std::min(best, (p.p - q).norm());
    }
    if (best > margin + 1e-4f) expect.push_back(p.p);
    else if (best > margin - 1e-4f) pts.pop_back();  // too close to the boundary to judge
  }
  const std::size_t before = pts.size();
  HandFilterConfig cfg;
  cfg.bone_radius = 0.03f;
  cfg.margin = 0.02f;  // bone_radius + margin = the 5 cm this test checks
  const std::size_t marked = MarkHandPoints(pose, cfg, pts);
  CHECK(marked == before - expect.size());
  std::vector<Eigen::Vector3f> kept;
  for (const Point& p : pts) {
    CHECK((p.valid == kPointValid || p.valid == kPointHand));
    if (p.valid == kPointValid) kept.push_back(p.p);
  }
  REQUIRE(kept.size() == expect.size());
  for (std::size_t i = 0; i < kept.size(); ++i) CHECK(kept[i] == expect[i]);
}

// The test MarkHandPoints makes, point by point over every solid (no culling), as the reference.
std::vector<std::uint8_t> BruteForceMarks(const std::vector<PosedShape>& body, float margin,
                                          const std::vector<Point>& pts) {
  std::vector<std::uint8_t> out;
  for (const Point& pt : pts) {
    std::uint8_t v = pt.valid;
    if (v != kPointInvalid) {
      for (const PosedShape& s : body) {
        float r = s.radius;
        if (s.type == ShapeType::kBox) r = s.half_extents.norm();
        const Eigen::Vector3f lo = s.a.cwiseMin(s.b).array() - (r + margin);
        const Eigen::Vector3f hi = s.a.cwiseMax(s.b).array() + (r + margin);
        if ((pt.p.array() < lo.array()).any() || (pt.p.array() > hi.array()).any()) continue;
        if (DistanceToShape(s, pt.p) <= margin) {
          v = kPointHand;
          break;
        }
      }
    }
    out.push_back(v);
  }
  return out;
}

TEST_CASE("hand points: same marks as testing every solid (random capsules, spheres, boxes)") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::size_t marked_total = 0, tested = 0;
  for (int trial = 0; trial < 40; ++trial) {
    HandPose pose;
    std::vector<PosedShape> body;
    const int shapes = 1 + static_cast<int>(rng() % 40);
    for (int k = 0; k < shapes; ++k) {
      PosedShape s;
      s.type = static_cast<ShapeType>(rng() % 3);
      s.a = Eigen::Vector3f(0.1f * u(rng), 0.1f * u(rng), 0.8f + 0.1f * u(rng));
      s.b = s.type == ShapeType::kCapsule ? Eigen::Vector3f(s.a + 0.04f * Eigen::Vector3f(u(rng), u(rng), u(rng))) : s.a;
      s.radius = s.type == ShapeType::kBox ? 0.0f : 0.005f + 0.01f * std::fabs(u(rng));
      if (s.type == ShapeType::kBox) {
        s.half_extents = Eigen::Vector3f(0.01f + 0.02f * std::fabs(u(rng)), 0.005f + 0.01f * std::fabs(u(rng)), 0.01f);
        s.camera_T_shape = Eigen::Translation3f(s.a) *
                           Eigen::AngleAxisf(3.0f * u(rng), Eigen::Vector3f(u(rng), u(rng), u(rng) + 2.0f).normalized());
      }
      pose.shapes.push_back(s);
      body.push_back(s);
    }
    std::vector<Point> pts(3000);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      pts[i].p = Eigen::Vector3f(0.15f * u(rng), 0.15f * u(rng), 0.8f + 0.15f * u(rng));
      pts[i].valid = i % 17 == 0 ? kPointInvalid : kPointValid;
    }
    // Points exactly on bounds and solid surfaces, where a cull could cut too much.
    for (std::size_t k = 0; k < body.size() && k < 100; ++k) {
      pts[k * 7].p = body[k].a + Eigen::Vector3f(body[k].radius + 0.008f, 0, 0);
      pts[k * 7 + 1].p = body[k].a.cwiseMin(body[k].b).array() - (body[k].radius + 0.008f);
    }
    const std::vector<std::uint8_t> want = BruteForceMarks(body, 0.008f, pts);
    FixedVector<Point, 3000> cloud;
    for (const Point& p : pts) cloud.push_back(p);
    HandFilterConfig cfg;
    cfg.margin = 0.008f;
    const std::size_t marked = MarkHandPoints(pose, cfg, cloud);
    std::size_t want_marked = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      CHECK(cloud[i].valid == want[i]);
      want_marked += want[i] == kPointHand;
    }
    CHECK(marked == want_marked);
    marked_total += marked;
    tested += pts.size();
  }
  CHECK(marked_total > tested / 40);  // the solids do hold points
  CHECK(marked_total < tested / 2);
}

TEST_CASE("hand points: marking allocates nothing") {
  HandPose pose;
  pose.palm = Eigen::Vector3f(0, 0, 1);
  pose.fingertips.push_back(Eigen::Vector3f(0.05f, 0, 1));
  pose.segments.push_back({Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(0.05f, 0, 1)});
  FixedVector<Point, 500> pts;
  for (int i = 0; i < 500; ++i) {
    Point p;
    p.p = Eigen::Vector3f(0.001f * static_cast<float>(i % 100) - 0.02f, 0.0001f * static_cast<float>(i), 1.0f);
    p.valid = kPointValid;
    pts.push_back(p);
  }
  Eigen::internal::set_is_malloc_allowed(false);
  alloc::Scope scope;
  const std::size_t marked = MarkHandPoints(pose, HandFilterConfig{}, pts);
  const auto allocations = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(allocations == 0);
  CHECK(marked > 0);
}

}  // namespace
}  // namespace gw
