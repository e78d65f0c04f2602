#include "geometry/curvature.h"

#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "core/alloc_counter.h"
#include "testing/arena_init.h"

namespace {

struct Index {
  explicit Index(std::size_t max_points) {
    gw::testing::InitInArena(buffer, [&](gw::Arena& a) { return search.Init(a, max_points); });
  }
  std::vector<std::byte> buffer;
  gw::RadiusSearch search;
};

// Reference: covariance in double (two-pass) and Eigen's iterative QL solver (compute()).
double ReferenceCurvature(const std::vector<Eigen::Vector3f>& pts) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p.cast<double>();
  mean /= double(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) {
    const Eigen::Vector3d d = p.cast<double>() - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.compute(cov, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d l = es.eigenvalues();
  return l(0) / l.sum();
}

// Equal-area (Fibonacci) sampling of a sphere of radius R centred at c.
std::vector<gw::Point> FibonacciSphere(std::size_t n, double radius, const Eigen::Vector3d& c) {
  std::vector<gw::Point> pts(n);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * double(i) + 1.0) / double(n);
    const double rho = std::sqrt(1.0 - z * z);
    const double phi = golden * double(i);
    pts[i].p = (c + radius * Eigen::Vector3d(rho * std::cos(phi), rho * std::sin(phi), z))
                   .cast<float>();
    pts[i].valid = 1;
  }
  return pts;
}

// Exact PCA curvature of a uniformly dense spherical cap (radius R) cut by a ball of radius r
// centred on the sphere. With u = cos(theta) uniform on [1 - h, 1], h = r^2 / (2 R^2):
//   var_z = R^2 h^2 / 12,   var_x = var_y = R^2 / 2 * (h - h^2 / 3)
// so c = var_z / (var_z + 2 var_x) = (rho/48) / (1/2 - rho/16) with rho = r^2 / R^2, whose leading
// term is r^2 / (24 R^2).
double CapCurvature(double r, double radius) {
  const double rho = r * r / (radius * radius);
  return (rho / 48.0) / (0.5 - rho / 16.0);
}

double Rel(double got, double want) { return std::abs(got - want) / std::abs(want); }


TEST_CASE("ComputeCurvatureAt at a subset of the indexed points equals ComputeCurvature there") {
  std::mt19937 rng(21);
  std::uniform_real_distribution<float> u(-0.05f, 0.05f);
  std::normal_distribution<float> bump(0.0f, 0.002f);
  std::vector<gw::Point> pts(3000);
  for (gw::Point& p : pts) {
    const float x = u(rng), y = u(rng);
    p.p = Eigen::Vector3f(x, y, 1.0f + 4.0f * x * x + bump(rng));
    p.valid = 1;
  }
  std::vector<std::byte> mem(4 << 20);
  gw::Arena arena(mem);
  gw::RadiusSearch index;
  REQUIRE(index.Init(arena, pts.size()).ok());
  REQUIRE(index.Build(pts, 0.015f).ok());
  std::vector<float> all(pts.size());
  REQUIRE(gw::ComputeCurvature(index, 0.015f, 8, all, nullptr).ok());
  std::vector<gw::Point> queries;
  std::vector<std::size_t> which;
  for (std::size_t i = 0; i < pts.size(); i += 7) {
    queries.push_back(pts[i]);
    which.push_back(i);
  }
  gw::Point off;  // an invalid query gets NaN
  queries.push_back(off);
  std::vector<float> at(queries.size());
  std::size_t n_valid = 0;
  REQUIRE(gw::ComputeCurvatureAt(index, queries, 0.015f, 8, at, &n_valid).ok());
  for (std::size_t k = 0; k < which.size(); ++k) {
    if (std::isnan(all[which[k]])) {
      CHECK(std::isnan(at[k]));
    } else {
      CHECK(at[k] == all[which[k]]);
    }
  }
  CHECK(std::isnan(at.back()));
  CHECK(n_valid <= which.size());
  CHECK(gw::ComputeCurvatureAt(index, queries, 0.015f, 8, std::span(at).first(3), nullptr).code() ==
        gw::StatusCode::kInvalidArgument);
}

}  // namespace

TEST_CASE("PcaCurvature of a plane is ~0 and of degenerate sets NaN") {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-0.01f, 0.01f);
  const Eigen::Quaternionf rot = Eigen::Quaternionf(0.9f, 0.2f, -0.3f, 0.1f).normalized();
  const Eigen::Vector3f offset(0.3f, -0.2f, 1.2f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 500; ++i) pts.push_back(rot * Eigen::Vector3f(u(rng), u(rng), 0.0f) + offset);
  const float c = gw::PcaCurvature(pts);
  CHECK(c >= 0.0f);
  CHECK(c < 1e-6f);
  CHECK(std::isnan(gw::PcaCurvature(std::span(pts).first(2))));
  std::vector<Eigen::Vector3f> same(5, offset);
  CHECK(std::isnan(gw::PcaCurvature(same)));
  // An isotropic set (cube corners) has the maximum 1/3.
  std::vector<Eigen::Vector3f> cube;
  for (int i = 0; i < 8; ++i) cube.emplace_back(float(i & 1), float((i >> 1) & 1), float(i >> 2));
  CHECK(Rel(gw::PcaCurvature(cube), 1.0 / 3.0) < 1e-6);
}

TEST_CASE("PcaCurvature agrees with Eigen's iterative solver on random neighbourhoods") {
  std::mt19937 rng(17);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> scale(-4.0, 0.0);
  std::uniform_int_distribution<int> count(4, 300);  // 3 points are always coplanar (c = 0)
  double worst = 0.0;
  for (int trial = 0; trial < 500; ++trial) {
    // Anisotropic Gaussian blobs, axis scales from 1 cm down to 1 um, randomly rotated, 1 m away.
    const Eigen::Vector3d s(0.01, 0.01 * std::pow(10.0, scale(rng) / 2),
                            0.01 * std::pow(10.0, scale(rng)));
    const Eigen::Quaterniond q = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3d c(g(rng), g(rng), 1.0 + std::abs(g(rng)));
    std::vector<Eigen::Vector3f> pts;
    const int n = count(rng);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d local(s.x() * g(rng), s.y() * g(rng), s.z() * g(rng));
      pts.push_back((c + q * local).cast<float>());
    }
    const double want = ReferenceCurvature(pts);
    const double got = gw::PcaCurvature(pts);
    REQUIRE(want > 0.0);
    worst = std::max(worst, std::abs(got - want) / want);
  }
  CHECK(worst < 1e-6);
}

TEST_CASE("Curvature of a densely sampled sphere matches the spherical-cap formula") {
  const double radius = 0.05, r = 0.015;
  const double exact = CapCurvature(r, radius);          // 0.0037927
  const double leading = r * r / (24 * radius * radius);  // 0.00375 (1.1% below `exact`)
  const Eigen::Vector3d centre(0.1, -0.05, 0.8);

  // The leading-order term is 1.1% below the exact cap value: the analytic formulas agree to
  // O(r^2/R^2) as derived above.
  CHECK(Rel(leading, exact) < 0.015);
  CHECK(Rel(leading, exact) > 0.01);

  SUBCASE("PcaCurvature on exact ball neighbourhoods, 200k samples") {
    // ~4500 points per cap. The equal-area lattice reproduces the cap moments closely; the error
    // comes from the ragged rim of the ball cut (observed worst 0.2% over 37 query points).
    // Tolerance 0.75%: 4x headroom, yet tight enough that the leading-order approximation
    // (1.1% off) or a wrong constant in the derivation would fail.
    const std::vector<gw::Point> sphere = FibonacciSphere(200000, radius, centre);
    for (std::size_t k = 0; k < sphere.size(); k += 9973) {
      std::vector<Eigen::Vector3f> nb;
      for (const auto& p : sphere) {
        if ((p.p - sphere[k].p).squaredNorm() <= float(r * r)) nb.push_back(p.p);
      }
      CAPTURE(k);
      const double c = gw::PcaCurvature(nb);
      CHECK(Rel(c, exact) < 0.0075);
    }
  }
  SUBCASE("ComputeCurvature over the whole cloud, 40k samples") {
    // ~900 points per cap: the rim discretisation error grows (observed worst 0.4%); 1.5% tolerance
    // per point, 0.3% for the mean over all points. Every value must also
    // equal PcaCurvature of the brute-force neighbourhood (one-pass shifted accumulation vs
    // two-pass around the mean) to 1e-5 relative.
    const std::vector<gw::Point> sphere = FibonacciSphere(40000, radius, centre);
    Index idx(sphere.size());
    REQUIRE(idx.search.Build(sphere, float(r)).ok());
    std::vector<float> out(sphere.size());
    std::size_t n_valid = 0;
    REQUIRE(gw::ComputeCurvature(idx.search, float(r), 10, out, &n_valid).ok());
    CHECK(n_valid == sphere.size());
    double mean = 0;
    for (float c : out) mean += c;
    mean /= double(out.size());
    CHECK(Rel(mean, exact) < 0.003);
    for (std::size_t k = 0; k < sphere.size(); k += 997) {
      CAPTURE(k);
      CHECK(Rel(out[k], exact) < 0.015);
      std::vector<Eigen::Vector3f> nb;
      for (const auto& p : sphere) {
        if ((p.p - sphere[k].p).squaredNorm() <= float(r * r)) nb.push_back(p.p);
      }
      CHECK(Rel(out[k], gw::PcaCurvature(nb)) < 1e-5);
    }
  }
}

TEST_CASE("ComputeCurvature: plane, min_neighbors, invalid points and n_valid") {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-0.05f, 0.05f);
  std::vector<gw::Point> cloud;
  for (int i = 0; i < 2000; ++i) {
    gw::Point p;
    p.p = Eigen::Vector3f(u(rng), u(rng), 0.0f);
    p.p.z() = 0.7f + 0.3f * p.p.y();  // tilted plane
    p.valid = 1;
    cloud.push_back(p);
  }
  // Three isolated points (1 neighbour each: themselves), one invalid, one pair.
  for (int i = 0; i < 3; ++i) {
    gw::Point p;
    p.p = Eigen::Vector3f(1.0f + float(i), 1.0f, 1.0f);
    p.valid = 1;
    cloud.push_back(p);
  }
  gw::Point bad;
  bad.p = Eigen::Vector3f(0.0f, 0.0f, 0.7f);
  bad.valid = 0;
  cloud.push_back(bad);
  Index idx(cloud.size());
  REQUIRE(idx.search.Build(cloud, 0.01f).ok());
  std::vector<float> out(cloud.size());
  std::size_t n_valid = 12345;
  REQUIRE(gw::ComputeCurvature(idx.search, 0.01f, 5, out, &n_valid).ok());
  std::size_t finite = 0, brute_ok = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    std::size_t nb = 0;
    for (const auto& p : cloud) nb += p.valid && (p.p - cloud[i].p).squaredNorm() <= 1e-4f;
    const bool expect = cloud[i].valid && nb >= 5;
    CHECK(std::isfinite(out[i]) == expect);
    brute_ok += expect;
    if (std::isfinite(out[i])) {
      ++finite;
      CHECK(out[i] < 1e-6f);
    }
  }
  CHECK(n_valid == finite);
  CHECK(n_valid == brute_ok);
  CHECK(n_valid >= 1900);
  CHECK(std::isnan(out[cloud.size() - 1]));
  // Raising min_neighbors above every neighbourhood size leaves nothing.
  REQUIRE(gw::ComputeCurvature(idx.search, 0.01f, 100000, out, &n_valid).ok());
  CHECK(n_valid == 0);
  REQUIRE(gw::ComputeCurvature(idx.search, 0.01f, 5, out, nullptr).ok());
  // Errors.
  CHECK(gw::ComputeCurvature(idx.search, 0.01f, 5, std::span(out).first(3), &n_valid).code() ==
        gw::StatusCode::kInvalidArgument);
  CHECK(gw::ComputeCurvature(idx.search, -1.0f, 5, out, &n_valid).code() ==
        gw::StatusCode::kInvalidArgument);
  CHECK(gw::ComputeCurvature(idx.search, NAN, 5, out, &n_valid).code() ==
        gw::StatusCode::kInvalidArgument);
}

TEST_CASE("Curvature steady state allocates nothing") {
  const std::vector<gw::Point> sphere = FibonacciSphere(5000, 0.05, Eigen::Vector3d(0, 0, 1));
  Index idx(sphere.size());
  std::vector<float> out(sphere.size());
  std::vector<Eigen::Vector3f> nb;
  for (int i = 0; i < 50; ++i) nb.push_back(sphere[i].p);
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope s;
  bool ok = true;
  std::size_t n_valid = 0;
  float c = 0;
  for (int k = 0; k < 2; ++k) {
    ok = ok && idx.search.Build(sphere, 0.01f).ok();
    ok = ok && gw::ComputeCurvature(idx.search, 0.01f, 5, out, &n_valid).ok();
    c += gw::PcaCurvature(nb);
  }
  const auto allocations = s.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(ok);
  CHECK(allocations == 0);
  CHECK(n_valid == sphere.size());
  CHECK(std::isfinite(c));
}
