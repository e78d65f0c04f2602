#include "grasp/shape_features.h"

#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "core/alloc_counter.h"

namespace gw {
namespace {

// A regular grid over [-h, h] x [-b, b] (nx x ny samples) of the height field z(x, y), placed
// by `pose` (object -> camera).
template <typename F>
std::vector<Point> Grid(float h, float b, int nx, int ny, F z, const Eigen::Isometry3f& pose) {
  std::vector<Point> pts;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const float x = -h + 2.0f * h * static_cast<float>(i) / static_cast<float>(nx - 1);
      const float y = -b + 2.0f * b * static_cast<float>(j) / static_cast<float>(ny - 1);
      Point p;
      p.p = pose * Eigen::Vector3f(x, y, z(x, y));
      p.valid = kPointValid;
      pts.push_back(p);
    }
  }
  return pts;
}

// Camera looking down the object's +z axis from 0.8 m (the object frame's z is towards it).
Eigen::Isometry3f FacingPose() {
  Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
  t.linear() = Eigen::AngleAxisf(3.14159265f, Eigen::Vector3f::UnitX()).toRotationMatrix();
  t.translation() = Eigen::Vector3f(0.05f, -0.02f, 0.8f);
  return t;
}

}  // namespace

TEST_CASE("a flat plate has no bend, twist or thickness") {
  const auto pts = Grid(0.125f, 0.045f, 51, 19, [](float, float) { return 0.0f; }, FacingPose());
  ShapeFeatures f;
  REQUIRE(ComputeShapeFeatures(pts, Eigen::Vector3f::Zero(), f).ok());
  CHECK(f.points == pts.size());
  CHECK(std::fabs(f.values[0]) < 1e-3f);
  CHECK(std::fabs(f.values[1]) < 1e-3f);
  CHECK(f.values[2] < 1e-5f);
}

TEST_CASE("a plate bent by A at its ends: bend = twist = A/h^2, thickness^2 = var(A u^2)") {
  // The insole's mode: 25 cm plate, ends displaced by A = 3 mm towards the camera.
  const float h = 0.125f, b = 0.045f, amp = 0.003f;
  const int nx = 101, ny = 19;
  const auto pts = Grid(h, b, nx, ny, [&](float x, float) { return amp * (x / h) * (x / h); },
                        FacingPose());
  ShapeFeatures f;
  REQUIRE(ComputeShapeFeatures(pts, Eigen::Vector3f::Zero(), f).ok());
  // The quadric is exact: a3 = A/h², a4 = a5 = 0 (0.192 /m).
  CHECK(f.values[0] == doctest::Approx(amp / (h * h)).epsilon(1e-3));
  CHECK(f.values[1] == doctest::Approx(amp / (h * h)).epsilon(1e-3));
  // Discrete variance of A u² over the grid's u_i = −1 + 2i/(nx−1), by hand (the continuous
  // value A²·4/45 is the limit; 101 samples differ from it by ~2 %).
  double m1 = 0.0, m2 = 0.0;
  for (int i = 0; i < nx; ++i) {
    const double u = -1.0 + 2.0 * i / (nx - 1.0);
    m1 += amp * u * u;
    m2 += (amp * u * u) * (amp * u * u);
  }
  m1 /= nx;
  m2 /= nx;
  CHECK(f.values[2] == doctest::Approx(std::sqrt(m2 - m1 * m1)).epsilon(1e-3));
  CHECK(f.values[2] == doctest::Approx(std::sqrt(amp * amp * 4.0 / 45.0)).epsilon(0.03));
}

TEST_CASE("the sign of the bend follows the viewpoint; a rigid motion changes nothing") {
  const float h = 0.1f, amp = 0.004f;
  auto bent = [&](float x, float) { return amp * (x / h) * (x / h); };
  const auto a = Grid(h, 0.04f, 61, 17, bent, FacingPose());
  Eigen::Isometry3f moved = FacingPose();
  moved.prerotate(Eigen::AngleAxisf(0.3f, Eigen::Vector3f(0.2f, 1.0f, 0.1f).normalized()));
  moved.pretranslate(Eigen::Vector3f(-0.03f, 0.01f, 0.05f));
  moved.rotate(Eigen::AngleAxisf(0.7f, Eigen::Vector3f::UnitZ()));  // in-plane rotation
  const auto b = Grid(h, 0.04f, 61, 17, bent, moved);
  ShapeFeatures fa, fb, fc;
  REQUIRE(ComputeShapeFeatures(a, Eigen::Vector3f::Zero(), fa).ok());
  REQUIRE(ComputeShapeFeatures(b, Eigen::Vector3f::Zero(), fb).ok());
  // Ends towards the viewer: positive bend. Seen from behind the plate: the same magnitude, < 0.
  CHECK(fa.values[0] > 0.0f);
  for (int k = 0; k < kShapeFeatures; ++k) {
    CHECK(fb.values[static_cast<std::size_t>(k)] ==
          doctest::Approx(fa.values[static_cast<std::size_t>(k)]).epsilon(1e-3));
  }
  REQUIRE(ComputeShapeFeatures(a, Eigen::Vector3f(0.05f, -0.02f, 2.0f), fc).ok());
  CHECK(fc.values[0] == doctest::Approx(-fa.values[0]).epsilon(1e-3));
  CHECK(fc.values[1] == doctest::Approx(fa.values[1]).epsilon(1e-3));
}

TEST_CASE("a spherical cap facing the viewer: bend = -1/R, twist = 0") {
  const float r = 0.5f;  // shallow cap (a 4 cm disc of it): the quadric is its Taylor expansion
  const auto pts = Grid(0.02f, 0.015f, 41, 31,
                        [&](float x, float y) { return std::sqrt(r * r - x * x - y * y) - r; },
                        FacingPose());
  ShapeFeatures f;
  REQUIRE(ComputeShapeFeatures(pts, Eigen::Vector3f::Zero(), f).ok());
  CHECK(f.values[0] == doctest::Approx(-1.0 / r).epsilon(2e-3));
  CHECK(std::fabs(f.values[1]) < 2e-3f);
}

TEST_CASE("thickness equals sqrt of the smallest covariance eigenvalue (Eigen reference)") {
  std::mt19937 rng(7);
  std::normal_distribution<float> n(0.0f, 0.0002f);
  auto pts = Grid(0.05f, 0.035f, 30, 20, [](float x, float y) { return 0.2f * x * y; },
                  FacingPose());
  for (Point& p : pts) p.p += Eigen::Vector3f(n(rng), n(rng), n(rng));
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Point& p : pts) c += p.p.cast<double>();
  c /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Point& p : pts) cov += (p.p.cast<double>() - c) * (p.p.cast<double>() - c).transpose();
  cov /= static_cast<double>(pts.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  ShapeFeatures f;
  REQUIRE(ComputeShapeFeatures(pts, Eigen::Vector3f::Zero(), f).ok());
  CHECK(f.values[2] == doctest::Approx(std::sqrt(es.eigenvalues()(0))).epsilon(1e-4));
  // z = 0.2·x·y is a pure twist: a4 = 0.2, a3 = a5 = 0 up to the noise (σ = 0.2 mm over
  // 600 points of a 10 x 7 cm patch: std(a3) = σ / sqrt(n·var(x²)) ≈ 0.011 /m).
  CHECK(std::fabs(f.values[0]) < 0.06f);
  CHECK(f.values[1] == doctest::Approx(0.2).epsilon(0.2));
}

TEST_CASE("invalid points are skipped; too few or degenerate sets are kUnavailable") {
  auto pts = Grid(0.05f, 0.03f, 10, 6, [](float, float) { return 0.0f; }, FacingPose());
  ShapeFeatures f;
  REQUIRE(ComputeShapeFeatures(pts, Eigen::Vector3f::Zero(), f).ok());
  for (std::size_t i = 0; i < 40; ++i) pts[i].valid = kPointInvalid;
  f.points = 99;
  CHECK(ComputeShapeFeatures(pts, Eigen::Vector3f::Zero(), f).code() == StatusCode::kUnavailable);
  CHECK(f.points == 99);  // untouched on error
  std::vector<Point> line;
  for (int i = 0; i < 50; ++i) {
    Point p;
    p.p = Eigen::Vector3f(0.001f * static_cast<float>(i), 0.0f, 0.8f);
    p.valid = kPointValid;
    line.push_back(p);
  }
  CHECK(ComputeShapeFeatures(line, Eigen::Vector3f::Zero(), f).code() == StatusCode::kUnavailable);
  line[3].p.x() = std::nanf("");
  CHECK(ComputeShapeFeatures(line, Eigen::Vector3f::Zero(), f).code() ==
        StatusCode::kInvalidArgument);
}

TEST_CASE("ComputeShapeFeatures allocates nothing") {
  const auto pts = Grid(0.1f, 0.04f, 40, 20, [](float x, float) { return x * x; }, FacingPose());
  ShapeFeatures f;
  Eigen::internal::set_is_malloc_allowed(false);
  alloc::Scope s;
  for (int i = 0; i < 10; ++i) REQUIRE(ComputeShapeFeatures(pts, Eigen::Vector3f::Zero(), f).ok());
  CHECK(s.allocations() == 0);
  Eigen::internal::set_is_malloc_allowed(true);
}

}  // namespace gw
