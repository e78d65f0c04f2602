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
