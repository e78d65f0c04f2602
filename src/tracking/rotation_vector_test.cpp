#include "tracking/rotation_vector.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

using namespace gw;

TEST_CASE("rotation vector: exp and log against Eigen's AngleAxis") {
  const Eigen::Vector3d axes[] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(),
                                  Eigen::Vector3d(1.0, -2.0, 0.5).normalized()};
  for (const Eigen::Vector3d& axis : axes) {
    for (const double angle : {1e-9, 1e-3, 0.3, 1.5, 3.0}) {
      CAPTURE(angle);
      const Eigen::Quaterniond q = QuatFromRotationVector(angle * axis);
      const Eigen::Quaterniond ref(Eigen::AngleAxisd(angle, axis));
      CHECK(q.angularDistance(ref) < 1e-12);
      CHECK(std::abs(q.norm() - 1.0) < 1e-15);
      const Eigen::Vector3d w = RotationVectorOf(ref);
      CHECK((w - angle * axis).norm() < 1e-12 * std::max(1.0, angle));
    }
  }
}

TEST_CASE("rotation vector: q and -q give one vector; the angle stays in [0, pi]") {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.0, 1.0, 1.0).normalized();
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, axis));
  Eigen::Quaterniond neg = q;
  neg.coeffs() = -neg.coeffs();
  CHECK((RotationVectorOf(q) - RotationVectorOf(neg)).norm() < 1e-15);
  // A rotation by 1.5·π about axis is one by π/2 about -axis.
  const Eigen::Vector3d w = RotationVectorOf(Eigen::Quaterniond(Eigen::AngleAxisd(1.5 * std::numbers::pi, axis)));
  CHECK((w + 0.5 * std::numbers::pi * axis).norm() < 1e-12);
  CHECK(RotationVectorOf(Eigen::Quaterniond::Identity()).norm() == 0.0);
}
