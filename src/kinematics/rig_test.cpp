#include "kinematics/rig.h"

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "core/alloc_counter.h"

namespace gw {
namespace {

std::array<float, 16> RowMajor(const Eigen::Matrix4f& m) {
  std::array<float, 16> a{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a[static_cast<std::size_t>(4 * r + c)] = m(r, c);
  return a;
}

bool Mentions(const Status& s, const char* what) {
  return std::string(s.message()).find(what) != std::string::npos;
}

TEST_CASE("FromRowMajor reads rows, not columns") {
  // Rotation of 90 deg about z plus translation (1, 2, 3), written row by row.
  const std::array<float, 16> m = {0, -1, 0, 1,  //
                                   1, 0, 0, 2,   //
                                   0, 0, 1, 3,   //
                                   0, 0, 0, 1};
  const Result<Eigen::Isometry3f> t = FromRowMajor(m);
  REQUIRE_MESSAGE(t.ok(), t.status().message());
  CHECK(t->translation().isApprox(Eigen::Vector3f(1, 2, 3)));
  // Rz(90) maps x to y: (1, 0, 0) -> (0, 1, 0), then + (1, 2, 3).
  CHECK((*t * Eigen::Vector3f(1, 0, 0)).isApprox(Eigen::Vector3f(1, 3, 3)));
  CHECK((*t * Eigen::Vector3f(0, 1, 0)).isApprox(Eigen::Vector3f(0, 2, 3)));
}

TEST_CASE("FromRowMajor round-trips a random rigid transform") {
  Eigen::Isometry3f ref = Eigen::Isometry3f::Identity();
  ref.linear() = Eigen::AngleAxisf(0.9f, Eigen::Vector3f(1, 2, -0.5f).normalized()).toRotationMatrix();
  ref.translation() = Eigen::Vector3f(-0.2f, 0.05f, 1.3f);
  const Result<Eigen::Isometry3f> t = FromRowMajor(RowMajor(ref.matrix()));
  REQUIRE(t.ok());
  CHECK(t->matrix().isApprox(ref.matrix(), 1e-6f));
}

TEST_CASE("FromRowMajor rejects non-rigid or malformed matrices") {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  SUBCASE("scaled rotation") {
    m(0, 0) = 1.001f;
    const Status s = FromRowMajor(RowMajor(m)).status();
    CHECK(s.code() == StatusCode::kInvalidArgument);
    CHECK_MESSAGE(Mentions(s, "orthonormal"), s.message());
  }
  SUBCASE("within tolerance is accepted") {
    m(0, 1) = 2e-5f;
    CHECK(FromRowMajor(RowMajor(m)).ok());
  }
  SUBCASE("reflection") {
    m(2, 2) = -1.0f;
    const Status s = FromRowMajor(RowMajor(m)).status();
    CHECK(s.code() == StatusCode::kInvalidArgument);
    CHECK_MESSAGE(Mentions(s, "det"), s.message());
  }
  SUBCASE("last row") {
    m(3, 0) = 0.5f;
    const Status s = FromRowMajor(RowMajor(m)).status();
    CHECK(s.code() == StatusCode::kInvalidArgument);
    CHECK_MESSAGE(Mentions(s, "last row"), s.message());
    m(3, 0) = 0.0f;
    m(3, 3) = 2.0f;
    CHECK_FALSE(FromRowMajor(RowMajor(m)).ok());
  }
  SUBCASE("non-finite") {
    m(1, 3) = std::numeric_limits<float>::infinity();
    const Status s = FromRowMajor(RowMajor(m)).status();
    CHECK_MESSAGE(Mentions(s, "(1,3)"), s.message());
  }
}

TEST_CASE("FromPositionQuaternion builds p -> R p + t and checks the quaternion") {
  // 90 deg about x: w = cos45, x = sin45 (Eigen constructor order is w, x, y, z).
  const float h = std::sqrt(0.5f);
  const Result<Eigen::Isometry3f> t =
      FromPositionQuaternion(Eigen::Vector3f(0.1f, 0.2f, 0.3f), Eigen::Quaternionf(h, h, 0, 0));
  REQUIRE(t.ok());
  // Rx(90) e_y = e_z.
  CHECK((*t * Eigen::Vector3f(0, 1, 0)).isApprox(Eigen::Vector3f(0.1f, 0.2f, 1.3f)));
  CHECK(t->linear().determinant() == doctest::Approx(1.0f));

  const Status s = FromPositionQuaternion(Eigen::Vector3f::Zero(), Eigen::Quaternionf(1, 1, 0, 0)).status();
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK_MESSAGE(Mentions(s, "norm"), s.message());
  CHECK_FALSE(FromPositionQuaternion(Eigen::Vector3f(0, std::nanf(""), 0), Eigen::Quaternionf::Identity()).ok());
  // A slightly denormalised quaternion is accepted and renormalised.
  const Result<Eigen::Isometry3f> n =
      FromPositionQuaternion(Eigen::Vector3f::Zero(), Eigen::Quaternionf(1.0005f, 0, 0, 0));
  REQUIRE(n.ok());
  CHECK(n->linear().isApprox(Eigen::Matrix3f::Identity()));
}

TEST_CASE("ComposeArmRig is Eq. 15: camera_T_robot * robot_T_endeffector * endeffector_T_base") {
  Eigen::Isometry3f camera_T_robot = Eigen::Isometry3f::Identity();
  camera_T_robot.translation() = Eigen::Vector3f(0, 0, 1);  // robot base 1 m in front
  Eigen::Isometry3f robot_T_ee = Eigen::Isometry3f::Identity();
  robot_T_ee.linear() = Eigen::AngleAxisf(static_cast<float>(M_PI / 2), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  robot_T_ee.translation() = Eigen::Vector3f(0.5f, 0, 0);
  Eigen::Isometry3f ee_T_base = Eigen::Isometry3f::Identity();
  ee_T_base.translation() = Eigen::Vector3f(0.1f, 0, 0);  // hand base 10 cm along the flange x
  const Eigen::Isometry3f camera_T_base = ComposeArmRig(camera_T_robot, robot_T_ee, ee_T_base);
  // The base origin: flange x is the robot's y after Rz(90): (0.5, 0.1, 0) + (0, 0, 1).
  CHECK(camera_T_base.translation().isApprox(Eigen::Vector3f(0.5f, 0.1f, 1.0f)));
  // A point 2 cm along the hand base's x also lands along the robot's y.
  CHECK((camera_T_base * Eigen::Vector3f(0.02f, 0, 0)).isApprox(Eigen::Vector3f(0.5f, 0.12f, 1.0f)));

  Eigen::internal::set_is_malloc_allowed(false);
  alloc::Scope scope;
  const Eigen::Isometry3f again = ComposeArmRig(camera_T_robot, robot_T_ee, ee_T_base);
  const std::uint64_t n = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(n == 0);
  CHECK(again.isApprox(camera_T_base));
}

}  // namespace
}  // namespace gw
