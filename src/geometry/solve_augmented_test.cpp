#include "geometry/solve_augmented.h"

#include <doctest/doctest.h>

#include <random>

#include <Eigen/Dense>

namespace gw {
namespace {

TEST_CASE("SolveAugmented: random systems of every size against Eigen's partial-pivot LU") {
  constexpr int kN = 7;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int m = 1 + trial % kN;
    Eigen::Matrix<double, kN, kN> A = Eigen::Matrix<double, kN, kN>::Identity();
    Eigen::Matrix<double, kN, 1> b = Eigen::Matrix<double, kN, 1>::Zero();
    double a[kN][kN + 1] = {};
    for (int r = 0; r < m; ++r) {
      for (int c = 0; c < m; ++c) A(r, c) = u(rng) + (r == c ? 2.0 : 0.0);
      b(r) = u(rng);
    }
    if (trial % 3 == 0 && m > 1) A(0, 0) = 0.0;  // the first pivot must come from another row
    for (int r = 0; r < m; ++r) {
      for (int c = 0; c < m; ++c) a[r][c] = A(r, c);
      a[r][m] = b(r);
    }
    double x[kN] = {};
    REQUIRE(SolveAugmented<kN>(a, m, 1e-300, x));
    const Eigen::Matrix<double, kN, 1> ref = A.partialPivLu().solve(b);
    for (int r = 0; r < m; ++r) CHECK(x[r] == doctest::Approx(ref(r)).epsilon(1e-9));
  }
}

TEST_CASE("SolveAugmented: singular at the given scale -> false, x untouched") {
  double a[3][4] = {{1, 2, 3, 1}, {2, 4, 6, 2}, {0, 1, 1, 3}};  // row 1 = 2 x row 0
  double x[3] = {7, 7, 7};
  CHECK_FALSE(SolveAugmented<3>(a, 3, 1e-12, x));
  CHECK(x[0] == 7.0);
  CHECK(x[2] == 7.0);
  // A tiny but regular system fails only when min_pivot says it is too small.
  double t1[2][3] = {{1e-10, 0, 1e-10}, {0, 1e-10, 2e-10}};
  double y[2] = {};
  CHECK(SolveAugmented<2>(t1, 2, 1e-300, y));
  CHECK(y[0] == doctest::Approx(1.0));
  CHECK(y[1] == doctest::Approx(2.0));
  double t2[2][3] = {{1e-10, 0, 1e-10}, {0, 1e-10, 2e-10}};
  CHECK_FALSE(SolveAugmented<2>(t2, 2, 1e-9, y));
  // m smaller than the capacity: only the leading block is read.
  double big[4][5] = {{2, 0, 9, 9, 4}, {0, 4, 9, 9, 8}, {9, 9, 9, 9, 9}, {9, 9, 9, 9, 9}};
  big[0][2] = 4;  // column m = 2 is b
  big[1][2] = 8;
  double z[4] = {};
  REQUIRE(SolveAugmented<4>(big, 2, 1e-300, z));
  CHECK(z[0] == 2.0);
  CHECK(z[1] == 2.0);
}

}  // namespace
}  // namespace gw
