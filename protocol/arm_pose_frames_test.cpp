#include "protocol/arm_pose_frames.h"

#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>

#include "testing/says.h"

namespace gw::can {
namespace {

using ::gw::testing::Says;

ArmPose Pose(std::uint8_t counter, double x, double y, double z, double w, double qx, double qy, double qz) {
  ArmPose p;
  p.counter = counter;
  p.position[0] = x;
  p.position[1] = y;
  p.position[2] = z;
  p.orientation[0] = w;
  p.orientation[1] = qx;
  p.orientation[2] = qy;
  p.orientation[3] = qz;
  return p;
}

TEST_CASE("golden: position and orientation frames") {
  // x 0.5 m = 5000 = 0x1388, y -0.25 m = -2500 = 0xF63C, z 1 m = 10000 = 0x2710.
  // q = (0.5, 0.5, -0.5, 0.5): 0.5 * 8191 = 4095.5 -> 4096 (0x1000), -4096 (0x3000 in 14 bits),
  // packed at bits 8, 22, 36, 50.
  CanFrame p;
  CanFrame o;
  REQUIRE(EncodeArmPose(Pose(5, 0.5, -0.25, 1.0, 0.5, 0.5, -0.5, 0.5), 0x04C, 0x04D, p, o).ok());
  const std::uint8_t gp[8] = {0x05, 0x88, 0x13, 0x3C, 0xF6, 0x10, 0x27, 0x00};
  const std::uint8_t go[8] = {0x05, 0x00, 0x10, 0x00, 0x04, 0x00, 0x03, 0x40};
  for (int i = 0; i < 8; ++i) {
    CHECK(p.data[i] == gp[i]);
    CHECK(o.data[i] == go[i]);
  }
  CHECK(p.id == 0x04C);
  CHECK(o.id == 0x04D);
  // The identity: qw = 8191 = 0x1FFF at bit 8.
  REQUIRE(EncodeArmPose(Pose(5, 0, 0, 0, 1, 0, 0, 0), 0x04C, 0x04D, p, o).ok());
  const std::uint8_t gi[8] = {0x05, 0xFF, 0x1F, 0x00, 0x00, 0x00, 0x00, 0x00};
  for (int i = 0; i < 8; ++i) CHECK(o.data[i] == gi[i]);
}

TEST_CASE("round trip through the assembler, either order") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ArmPoseAssembler a;
  for (int k = 0; k < 300; ++k) {
    double q[4] = {u(rng), u(rng), u(rng), u(rng)};
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& c : q) c /= n;
    const ArmPose in = Pose(static_cast<std::uint8_t>(k), 3 * u(rng), 3 * u(rng), 3 * u(rng), q[0], q[1], q[2], q[3]);
    CanFrame pf;
    CanFrame of;
    REQUIRE(EncodeArmPose(in, 0x04C, 0x04D, pf, of).ok());
    ArmPose hp;
    ArmPose ho;
    REQUIRE(DecodeArmPosePosition(pf, 0x04C, hp).ok());
    REQUIRE(DecodeArmPoseOrientation(of, 0x04D, ho).ok());
    const bool position_first = (k % 2) == 0;
    Result<bool> r1 = position_first ? a.PushPosition(hp) : a.PushOrientation(ho);
    REQUIRE(r1.ok());
    CHECK_FALSE(*r1);
    Result<bool> r2 = position_first ? a.PushOrientation(ho) : a.PushPosition(hp);
    REQUIRE(r2.ok());
    REQUIRE(*r2);
    const ArmPose& out = a.pose();
    CHECK(out.counter == in.counter);
    for (int i = 0; i < 3; ++i) CHECK(std::abs(out.position[i] - in.position[i]) <= 0.5e-4 + 1e-9);
    for (int i = 0; i < 4; ++i) CHECK(std::abs(out.orientation[i] - in.orientation[i]) <= 2.0 / 8191.0);
  }
  CHECK(a.counters().completed == 300);
  CHECK(a.counters().lost_poses == 0);
}

TEST_CASE("torn pose, lost poses, bad frames") {
  ArmPoseAssembler a;
  CanFrame pf;
  CanFrame of;
  ArmPose h;
  REQUIRE(EncodeArmPose(Pose(1, 0.1, 0.2, 0.3, 1, 0, 0, 0), 0x04C, 0x04D, pf, of).ok());
  REQUIRE(DecodeArmPosePosition(pf, 0x04C, h).ok());
  REQUIRE(a.PushPosition(h).ok());
  REQUIRE(EncodeArmPose(Pose(2, 0.1, 0.2, 0.3, 1, 0, 0, 0), 0x04C, 0x04D, pf, of).ok());
  ArmPose h2;
  REQUIRE(DecodeArmPoseOrientation(of, 0x04D, h2).ok());
  const Result<bool> torn = a.PushOrientation(h2);  // orientation of pose 2 after position of 1
  CHECK(torn.status().code() == StatusCode::kDataLoss);
  CHECK(Says(torn.status(), "torn arm pose 1"));
  CHECK(a.counters().torn == 1);
  REQUIRE(DecodeArmPosePosition(pf, 0x04C, h).ok());
  REQUIRE(*a.PushPosition(h));
  REQUIRE(EncodeArmPose(Pose(6, 0, 0, 0, 1, 0, 0, 0), 0x04C, 0x04D, pf, of).ok());
  REQUIRE(DecodeArmPosePosition(pf, 0x04C, h).ok());
  REQUIRE(DecodeArmPoseOrientation(of, 0x04D, h2).ok());
  REQUIRE(a.PushPosition(h).ok());
  REQUIRE(*a.PushOrientation(h2));
  CHECK(a.counters().lost_poses == 3);  // 3, 4, 5

  CanFrame bad = pf;
  bad.data[7] = 1;
  CHECK(Says(DecodeArmPosePosition(bad, 0x04C, h), "reserved"));
  bad = pf;
  bad.len = 4;
  CHECK(Says(DecodeArmPosePosition(bad, 0x04C, h), "len 4"));
  CHECK(Says(DecodeArmPosePosition(pf, 0x04D, h), "expected 0x04D"));
  bad = of;
  bad.data[1] = 0;
  bad.data[2] = 0;  // qw = 0: |q| = 0
  CHECK(Says(DecodeArmPoseOrientation(bad, 0x04D, h), "norm"));
  CHECK(EncodeArmPose(Pose(0, 3.3, 0, 0, 1, 0, 0, 0), 0x04C, 0x04D, pf, of).code() == StatusCode::kInvalidArgument);
  CHECK(EncodeArmPose(Pose(0, 0, 0, 0, 2, 0, 0, 0), 0x04C, 0x04D, pf, of).code() == StatusCode::kInvalidArgument);
  CHECK(EncodeArmPose(Pose(0, NAN, 0, 0, 1, 0, 0, 0), 0x04C, 0x04D, pf, of).code() == StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace gw::can
