#include "perception/hand_link_filter.h"

#include <doctest/doctest.h>

#include <random>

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

}  // namespace
}  // namespace gw
