#include "geometry/sym_eigen3.h"

#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <random>

#include "core/alloc_counter.h"

TEST_CASE("SymmetricEigen3 matches Eigen's iterative solver and is a decomposition") {
  std::mt19937 rng(8);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> e(-12.0, 0.0);
  double worst_value = 0, worst_residual = 0, worst_orth = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
    Eigen::Vector3d l(std::pow(10.0, e(rng)), std::pow(10.0, e(rng) / 3), 1.0);
    if (trial % 10 == 0) l(1) = l(0);        // repeated eigenvalue
    if (trial % 17 == 0) l = Eigen::Vector3d(0.5, 0.5, 0.5);  // multiple of identity
    const Eigen::Matrix3d r = q.toRotationMatrix();
    const Eigen::Matrix3d a = r * l.asDiagonal() * r.transpose();
    const gw::SymEigen3 got = gw::SymmetricEigen3(a);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.compute(a);
    const Eigen::Vector3d want = es.eigenvalues();
    CHECK(got.values(0) <= got.values(1));
    CHECK(got.values(1) <= got.values(2));
    for (int i = 0; i < 3; ++i) {
      // Absolute error relative to the norm: both solvers are backward stable.
      worst_value = std::max(worst_value, std::abs(got.values(i) - want(i)) / want(2));
    }
    worst_residual = std::max(worst_residual,
                              (a * got.vectors - got.vectors * got.values.asDiagonal()).norm());
    worst_orth = std::max(worst_orth,
                          (got.vectors.transpose() * got.vectors - Eigen::Matrix3d::Identity()).norm());
    CHECK((gw::SymmetricEigenvalues3(a) - got.values).norm() <= 1e-15);
  }
  CHECK(worst_value < 1e-14);
  CHECK(worst_residual < 1e-14);
  CHECK(worst_orth < 1e-14);
}

TEST_CASE("SymmetricEigen3 on diagonal and zero matrices, no allocation") {
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope s;
  const gw::SymEigen3 d = gw::SymmetricEigen3(Eigen::Vector3d(3.0, -1.0, 2.0).asDiagonal());
  const gw::SymEigen3 z = gw::SymmetricEigen3(Eigen::Matrix3d::Zero());
  const auto allocations = s.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(allocations == 0);
  CHECK(d.values == Eigen::Vector3d(-1.0, 2.0, 3.0));
  CHECK(std::abs(d.vectors.col(0).dot(Eigen::Vector3d::UnitY())) == 1.0);
  CHECK(z.values == Eigen::Vector3d::Zero());
}

TEST_CASE("SmallestEigenvector3: the eigenvector of the smallest eigenvalue, against the matrix's own construction") {
  std::mt19937 rng(21);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> e(-12.0, 0.0);
  std::uniform_real_distribution<double> scale(-8.0, 2.0);
  double worst_angle = 0, worst_residual = 0;
  int fallbacks_checked = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
    // λ_min, λ_mid, λ_max = s·(10^e0, 10^(e1/3), 1): planes (λ_min ≪ λ_mid), lines, blobs.
    const double s = std::pow(10.0, scale(rng));
    Eigen::Vector3d l(std::pow(10.0, e(rng)), std::pow(10.0, e(rng) / 3), 1.0);
    if (l(0) > l(1)) std::swap(l(0), l(1));
    bool degenerate = false;
    if (trial % 10 == 0) l(1) = l(0), degenerate = true;  // repeated smallest: any vector of the plane
    if (trial % 17 == 0) l = Eigen::Vector3d(0.5, 0.5, 0.5), degenerate = true;
    l *= s;
    const Eigen::Matrix3d r = q.toRotationMatrix();
    const Eigen::Matrix3d a = r * l.asDiagonal() * r.transpose();
    const Eigen::Vector3d v = gw::SmallestEigenvector3(a);
    REQUIRE(std::abs(v.norm() - 1.0) < 1e-12);
    // Backward: an eigenvector of λ_min (holds in the degenerate cases too, for any vector of
    // the eigenspace). Near a repeated root acos loses half the digits: λ_min is good to about
    // sqrt(ε)·spread ≈ 1.5e-8 of it, so the residual is too.
    const double residual = (a * v - l(0) * v).norm() / l(2);
    worst_residual = std::max(worst_residual, residual);
    CHECK(residual < 1e-7);
    if (!degenerate && l(1) - l(0) > 1e-6 * l(2)) {
      // Forward: the angle to the true direction is bounded by rounding over the gap.
      const double angle = std::acos(std::min(1.0, std::abs(v.dot(r.col(0)))));
      const double bound = 1e-9 * l(2) / (l(1) - l(0)) + 1e-7;
      worst_angle = std::max(worst_angle, angle / bound);
      CHECK(angle <= bound);
    } else {
      ++fallbacks_checked;
    }
  }
  CHECK(fallbacks_checked > 500);
  MESSAGE("worst residual " << worst_residual << ", worst angle / bound " << worst_angle);
}

TEST_CASE("SmallestEigenvector3: a planar patch's normal, diagonal matrices, no allocation") {
  // Covariance of a 1 cm disc (λ ~ 2.5e-5 m²) with 0.5 mm of noise along z (2.5e-7 m²).
  const Eigen::Matrix3d flat = Eigen::Vector3d(2.5e-5, 2.4e-5, 2.5e-7).asDiagonal();
  CHECK(std::abs(gw::SmallestEigenvector3(flat).z()) == doctest::Approx(1.0).epsilon(1e-12));
  const Eigen::Matrix3d d = Eigen::Vector3d(3.0, 1.0, 2.0).asDiagonal();
  CHECK(std::abs(gw::SmallestEigenvector3(d).y()) == doctest::Approx(1.0).epsilon(1e-12));
  gw::alloc::Scope scope;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < 100; ++i) sum += gw::SmallestEigenvector3(flat);
  CHECK(scope.allocations() == 0);
  CHECK(sum.norm() > 0.0);
}
