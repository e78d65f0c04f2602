#include "kinematics/shape_distance.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/alloc_counter.h"

namespace gw {
namespace {

Eigen::Isometry3f RandomPose(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
  t.linear() = Eigen::Quaternionf(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3f(0.1f * n(rng), 0.1f * n(rng), 0.5f + 0.1f * n(rng));
  return t;
}

// Shapes built directly (independently of ForwardKinematics) from a pose and local sizes.
PosedShape Capsule(const Eigen::Isometry3f& t, float r, float half_length) {
  PosedShape s;
  s.type = ShapeType::kCapsule;
  s.camera_T_shape = t;
  s.a = t * Eigen::Vector3f(0, 0, -half_length);
  s.b = t * Eigen::Vector3f(0, 0, half_length);
  s.radius = r;
  return s;
}
PosedShape Sphere(const Eigen::Isometry3f& t, float r) {
  PosedShape s;
  s.type = ShapeType::kSphere;
  s.camera_T_shape = t;
  s.a = s.b = t.translation();
  s.radius = r;
  return s;
}
PosedShape Box(const Eigen::Isometry3f& t, const Eigen::Vector3f& half) {
  PosedShape s;
  s.type = ShapeType::kBox;
  s.camera_T_shape = t;
  s.a = s.b = t.translation();
  s.half_extents = half;
  return s;
}

// Independent membership test in the shape's local frame (general inverse, no formulas shared
// with DistanceToShape); `half_length` is the capsule's.
bool InsideLocal(const PosedShape& s, float half_length, const Eigen::Vector3d& x) {
  switch (s.type) {
    case ShapeType::kCapsule: {
      const double z = std::clamp(x.z(), -static_cast<double>(half_length),
                                  static_cast<double>(half_length));
      return (x - Eigen::Vector3d(0, 0, z)).norm() <= s.radius;
    }
    case ShapeType::kSphere:
      return x.norm() <= s.radius;
    case ShapeType::kBox:
      return std::fabs(x.x()) <= s.half_extents.x() && std::fabs(x.y()) <= s.half_extents.y() &&
             std::fabs(x.z()) <= s.half_extents.z();
  }
  return false;
}

// Rejection-samples n points of the solid (camera frame) from its local bounding box.
std::vector<Eigen::Vector3d> SampleSolid(const PosedShape& s, float half_length, std::size_t n,
                                         std::mt19937& rng) {
  Eigen::Vector3d ext;
  if (s.type == ShapeType::kBox) {
    ext = s.half_extents.cast<double>();
  } else {
    ext = Eigen::Vector3d(s.radius, s.radius, s.radius + half_length);
  }
  const Eigen::Isometry3d t = s.camera_T_shape.cast<double>();
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  while (out.size() < n) {
    const Eigen::Vector3d x(ext.x() * u(rng), ext.y() * u(rng), ext.z() * u(rng));
    if (InsideLocal(s, half_length, x)) out.push_back(t * x);
  }
  return out;
}

// DistanceToShape against the nearest sample of the solid: never more than the nearest sample
// (the samples are in the solid), never less by more than `tol` (sampling density), and 0 exactly
// for points that the independent test finds inside.
void CheckAgainstBruteForce(const PosedShape& s, float half_length, float scale, float tol,
                            std::mt19937& rng) {
  const std::vector<Eigen::Vector3d> samples = SampleSolid(s, half_length, 60000, rng);
  const Eigen::Isometry3d shape_T_camera = s.camera_T_shape.cast<double>().inverse();
  std::normal_distribution<float> n(0.0f, scale);
  int inside = 0, outside = 0;
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3f p = s.camera_T_shape * Eigen::Vector3f(n(rng), n(rng), n(rng));
    double brute = 1e9;
    for (const Eigen::Vector3d& x : samples) brute = std::min(brute, (x - p.cast<double>()).norm());
    const float d = DistanceToShape(s, p);
    CHECK(d >= 0.0f);
    CHECK(d <= static_cast<float>(brute) + 1e-5f);
    CHECK(static_cast<float>(brute) - d <= tol);
    if (InsideLocal(s, half_length, shape_T_camera * p.cast<double>())) {
      ++inside;
      CHECK(d == 0.0f);
    } else {
      ++outside;
    }
  }
  // The query cloud covers both cases.
  CHECK(inside > 10);
  CHECK(outside > 100);
}

TEST_CASE("DistanceToShape equals brute-force distance to a sampled capsule, sphere and box") {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 3; ++trial) {
    CheckAgainstBruteForce(Capsule(RandomPose(rng), 0.015f, 0.03f), 0.03f, 0.04f, 2.5e-3f, rng);
    CheckAgainstBruteForce(Sphere(RandomPose(rng), 0.02f), 0.0f, 0.03f, 2.5e-3f, rng);
    CheckAgainstBruteForce(Box(RandomPose(rng), Eigen::Vector3f(0.02f, 0.03f, 0.01f)), 0.0f, 0.04f,
                           2.5e-3f, rng);
  }
  // Degenerate capsule (a == b) is a sphere.
  CheckAgainstBruteForce(Capsule(RandomPose(rng), 0.02f, 0.0f), 0.0f, 0.03f, 2.5e-3f, rng);
}

TEST_CASE("DistanceToShape analytic cases") {
  Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
  t.linear() = Eigen::AngleAxisf(0.5f * static_cast<float>(M_PI), Eigen::Vector3f::UnitX())
                   .toRotationMatrix();  // local z -> camera -y, local y -> camera z
  t.translation() = Eigen::Vector3f(1, 2, 3);
  const PosedShape cap = Capsule(t, 0.1f, 0.5f);  // axis from (1, 2.5, 3) to (1, 1.5, 3)
  CHECK(cap.a.isApprox(Eigen::Vector3f(1, 2.5f, 3)));
  CHECK(DistanceToShape(cap, Eigen::Vector3f(1.4f, 2.2f, 3)) == doctest::Approx(0.3f));  // side
  CHECK(DistanceToShape(cap, Eigen::Vector3f(1, 0.9f, 3)) == doctest::Approx(0.5f));     // beyond b
  CHECK(DistanceToShape(cap, Eigen::Vector3f(1.3f, 2.9f, 3)) == doctest::Approx(0.4f));  // 3-4-5 at a
  CHECK(DistanceToShape(cap, Eigen::Vector3f(1.05f, 2.0f, 3)) == 0.0f);

  const PosedShape sph = Sphere(t, 0.25f);
  CHECK(DistanceToShape(sph, Eigen::Vector3f(1, 2, 4)) == doctest::Approx(0.75f));
  CHECK(DistanceToShape(sph, Eigen::Vector3f(1, 2.1f, 3)) == 0.0f);

  // Box half extents (0.1, 0.2, 0.3) local; local y = camera z, local z = camera -y.
  const PosedShape box = Box(t, Eigen::Vector3f(0.1f, 0.2f, 0.3f));
  CHECK(DistanceToShape(box, Eigen::Vector3f(1, 2, 3.5f)) == doctest::Approx(0.3f));   // +y face
  CHECK(DistanceToShape(box, Eigen::Vector3f(1, 1.5f, 3)) == doctest::Approx(0.2f));   // +z face
  // Beyond the (+x, +y, -z) corner by (0.3, 0.4, 0.12) in box coordinates.
  const Eigen::Vector3f corner = t * Eigen::Vector3f(0.1f + 0.3f, 0.2f + 0.4f, -0.3f - 0.12f);
  CHECK(DistanceToShape(box, corner) == doctest::Approx(std::sqrt(0.09f + 0.16f + 0.0144f)));
  CHECK(DistanceToShape(box, t * Eigen::Vector3f(0.09f, -0.19f, 0.29f)) == 0.0f);
}

// Every point within `grow` of a solid, built as a point of the solid (sampled independently)
// plus an offset no longer than `grow`, lies inside ShapeBounds; a sphere's bounds are exact.
TEST_CASE("ShapeBounds holds every point within grow of the solid") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const float grow = 0.01f;
  for (int trial = 0; trial < 10; ++trial) {
    const float half_length = 0.03f;
    const PosedShape shapes[] = {Capsule(RandomPose(rng), 0.015f, half_length), Sphere(RandomPose(rng), 0.02f),
                                 Box(RandomPose(rng), Eigen::Vector3f(0.02f, 0.03f, 0.01f))};
    for (const PosedShape& shape : shapes) {
      Eigen::Vector3f lo, hi;
      ShapeBounds(shape, grow, &lo, &hi);
      for (const Eigen::Vector3d& x : SampleSolid(shape, half_length, 400, rng)) {
        Eigen::Vector3d d(unit(rng), unit(rng), unit(rng));
        d = d.normalized() * (grow * 0.999);
        const Eigen::Vector3f p = (x + d).cast<float>();
        CHECK((p.array() >= lo.array()).all());
        CHECK((p.array() <= hi.array()).all());
      }
    }
  }
  const PosedShape ball = Sphere(Eigen::Isometry3f(Eigen::Translation3f(0.1f, -0.2f, 0.6f)), 0.02f);
  Eigen::Vector3f lo, hi;
  ShapeBounds(ball, grow, &lo, &hi);
  CHECK(lo.isApprox(Eigen::Vector3f(0.07f, -0.23f, 0.57f)));
  CHECK(hi.isApprox(Eigen::Vector3f(0.13f, -0.17f, 0.63f)));
}

TEST_CASE("DistanceToShape makes no allocation") {
  std::mt19937 rng(5);
  const PosedShape shapes[] = {Capsule(RandomPose(rng), 0.01f, 0.02f), Sphere(RandomPose(rng), 0.01f),
                               Box(RandomPose(rng), Eigen::Vector3f(0.01f, 0.02f, 0.03f))};
  float sum = 0.0f;
  Eigen::internal::set_is_malloc_allowed(false);
  alloc::Scope scope;
  for (int i = 0; i < 100; ++i) {
    for (const PosedShape& s : shapes) sum += DistanceToShape(s, Eigen::Vector3f(0.001f * i, 0, 0.5f));
  }
  const std::uint64_t n = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(n == 0);
  CHECK(sum > 0.0f);
}

}  // namespace
}  // namespace gw
