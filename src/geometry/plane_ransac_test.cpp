#include "geometry/plane_ransac.h"

#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "core/alloc_counter.h"

namespace {

struct Scene {
  std::vector<gw::Point> pts;
  std::vector<bool> on_plane;  // generated on the plane (not an outlier)
  Eigen::Vector3f normal;  // oriented toward the origin
  float d;
};

// A 40 cm x 40 cm tilted table 0.9 m in front of the camera, Gaussian noise sigma (m), a fraction of
// uniform outliers in a 0.5 m box around it, and some invalid pixels.
Scene NoisyPlane(std::uint32_t seed, std::size_t n, float sigma, float outlier_fraction) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.2f, 0.2f);
  std::uniform_real_distribution<float> box(-0.25f, 0.25f);
  std::uniform_real_distribution<float> f01(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, sigma);
  const Eigen::Vector3f centre(0.05f, 0.1f, 0.9f);
  const Eigen::Vector3f nrm = Eigen::Vector3f(0.1f, -0.8f, -0.5f).normalized();
  const Eigen::Vector3f e1 = nrm.unitOrthogonal();
  const Eigen::Vector3f e2 = nrm.cross(e1);
  Scene s;
  s.normal = nrm;
  s.d = -nrm.dot(centre);
  if (s.d < 0) {
    s.normal = -s.normal;
    s.d = -s.d;
  }
  for (std::size_t i = 0; i < n; ++i) {
    gw::Point p;
    const bool outlier = f01(rng) < outlier_fraction;
    s.on_plane.push_back(!outlier);
    if (outlier) {
      p.p = centre + Eigen::Vector3f(box(rng), box(rng), box(rng));
    } else {
      p.p = centre + u(rng) * e1 + u(rng) * e2 + noise(rng) * nrm;
    }
    p.valid = f01(rng) < 0.1f ? 0 : 1;
    if (!p.valid && i % 2 == 0) p.p = Eigen::Vector3f::Zero();
    s.pts.push_back(p);
  }
  return s;
}

double AngleDeg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const double c = std::clamp(double(a.normalized().dot(b.normalized())), -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

}  // namespace

TEST_CASE("FitPlaneRansac recovers a noisy plane with 30% outliers") {
  for (std::uint32_t seed : {1u, 2u, 3u, 99u}) {
    CAPTURE(seed);
    const Scene s = NoisyPlane(seed, 5000, 0.002f, 0.3f);
    gw::RansacConfig cfg;
    cfg.threshold = 0.006f;
    cfg.seed = seed;
    std::size_t inliers = 0;
    const gw::Result<gw::Plane> r = gw::FitPlaneRansac(s.pts, cfg, &inliers);
    REQUIRE(r.ok());
    CHECK(r->normal.norm() == doctest::Approx(1.0).epsilon(1e-6));
    CHECK(AngleDeg(r->normal, s.normal) < 1.0);  // oriented the same way (toward the camera)
    CHECK(std::abs(r->d - s.d) < 0.002f);
    CHECK(r->d >= 0.0f);
    // Independent inlier count of the returned plane.
    std::size_t count = 0, n_in_truth = 0;
    for (const auto& p : s.pts) {
      if (!p.valid) continue;
      count += std::abs(r->normal.dot(p.p) + r->d) <= cfg.threshold;
      n_in_truth += std::abs(s.normal.dot(p.p) + s.d) <= cfg.threshold;
    }
    CHECK(std::abs(double(count) - double(inliers)) <= 2.0);  // float vs double evaluation
    CHECK(double(inliers) > 0.95 * double(n_in_truth));
    // Against the least-squares plane of the generated (truth-labelled) plane points, fitted with
    // Eigen's solver: the refit lands within 0.05 deg / 0.2 mm of it (observed), whereas the best
    // raw 3-point hypothesis is typically 0.2-1 deg off. The offset is measured at the centroid,
    // where it does not mix with the tilt.
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    std::size_t m = 0;
    for (std::size_t i = 0; i < s.pts.size(); ++i) {
      if (s.pts[i].valid && s.on_plane[i]) {
        mean += s.pts[i].p.cast<double>();
        ++m;
      }
    }
    mean /= double(m);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < s.pts.size(); ++i) {
      if (!s.pts[i].valid || !s.on_plane[i]) continue;
      const Eigen::Vector3d x = s.pts[i].p.cast<double>() - mean;
      cov += x * x.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    const Eigen::Vector3f ls = es.eigenvectors().col(0).cast<float>();
    CHECK(std::min(AngleDeg(ls, r->normal), AngleDeg(-ls, r->normal)) < 0.15);
    CHECK(std::abs(r->normal.cast<double>().dot(mean) + r->d) < 0.0005);
  }
}

TEST_CASE("FitPlaneRansac is deterministic for a seed") {
  const Scene s = NoisyPlane(7, 3000, 0.003f, 0.3f);
  gw::RansacConfig cfg;
  cfg.iterations = 20;
  cfg.seed = 12345;
  std::size_t n1 = 0, n2 = 0;
  const auto a = gw::FitPlaneRansac(s.pts, cfg, &n1);
  const auto b = gw::FitPlaneRansac(s.pts, cfg, &n2);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK(a->normal == b->normal);
  CHECK(a->d == b->d);
  CHECK(n1 == n2);
  // Seed 0 works (mixed, not a stuck xorshift state).
  cfg.seed = 0;
  CHECK(gw::FitPlaneRansac(s.pts, cfg, nullptr).ok());
  // With one iteration different seeds pick different samples: the plane differs (before the
  // refit converges them to the same inliers it would be a coincidence for all to agree bitwise).
  cfg.iterations = 1;
  cfg.min_inliers = 0;
  int distinct = 0;
  gw::Plane first;
  for (std::uint32_t seed = 1; seed <= 8; ++seed) {
    cfg.seed = seed;
    const auto r = gw::FitPlaneRansac(s.pts, cfg, nullptr);
    if (!r.ok()) continue;
    if (seed == 1) first = *r;
    distinct += (r->normal != first.normal) ? 1 : 0;
  }
  CHECK(distinct > 0);
}

TEST_CASE("FitPlaneRansac degenerate inputs and bad config") {
  gw::RansacConfig cfg;
  std::size_t inliers = 77;
  // Fewer than 3 usable points.
  std::vector<gw::Point> two(5);
  two[0].valid = two[1].valid = 1;
  two[1].p = Eigen::Vector3f(1, 0, 0);
  CHECK(gw::FitPlaneRansac(two, cfg, &inliers).status().code() == gw::StatusCode::kUnavailable);
  CHECK(inliers == 0);
  CHECK(gw::FitPlaneRansac({}, cfg, nullptr).status().code() == gw::StatusCode::kUnavailable);
  // All points on a line: every sample is collinear.
  std::vector<gw::Point> line(200);
  for (std::size_t i = 0; i < line.size(); ++i) {
    line[i].p = Eigen::Vector3f(0.01f * float(i), 0.02f * float(i), 1.0f);
    line[i].valid = 1;
  }
  CHECK(gw::FitPlaneRansac(line, cfg, &inliers).status().code() == gw::StatusCode::kUnavailable);
  // A clean plane with fewer inliers than min_inliers.
  const Scene s = NoisyPlane(5, 40, 0.0f, 0.0f);
  CHECK(gw::FitPlaneRansac(s.pts, cfg, &inliers).status().code() == gw::StatusCode::kUnavailable);
  CHECK(inliers > 20);  // reported even though below min_inliers (50)
  cfg.min_inliers = 10;
  CHECK(gw::FitPlaneRansac(s.pts, cfg, &inliers).ok());
  // Bad config.
  gw::RansacConfig bad;
  bad.iterations = 0;
  CHECK(gw::FitPlaneRansac(s.pts, bad, nullptr).status().code() == gw::StatusCode::kInvalidArgument);
  bad = gw::RansacConfig{};
  for (float t : {0.0f, -0.01f, NAN, INFINITY}) {
    bad.threshold = t;
    CHECK(gw::FitPlaneRansac(s.pts, bad, nullptr).status().code() ==
          gw::StatusCode::kInvalidArgument);
  }
}

TEST_CASE("FitPlaneRansac steady state allocates nothing") {
  const Scene s = NoisyPlane(3, 4000, 0.002f, 0.3f);
  gw::RansacConfig cfg;
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope scope;
  bool ok = true;
  std::size_t inliers = 0;
  for (int i = 0; i < 3; ++i) ok = ok && gw::FitPlaneRansac(s.pts, cfg, &inliers).ok();
  const auto allocations = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(ok);
  CHECK(allocations == 0);
  CHECK(inliers > 1000);
}
