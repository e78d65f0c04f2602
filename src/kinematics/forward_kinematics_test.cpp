#include "kinematics/forward_kinematics.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/alloc_counter.h"
#include "kinematics/hand_model.h"
#include "kinematics/shape_distance.h"

namespace gw {
namespace {

constexpr double kPi = M_PI;
const double kDeg5 = 5.0 * kPi / 180.0;

std::string ReadHand(const char* file) {
  std::ifstream f(std::string(GW_SOURCE_DIR) + "/board/hands/" + file);
  REQUIRE(f.good());
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

HandModel LoadAllegro() {
  HandModel m;
  REQUIRE(HandModel::Parse(ReadHand("allegro_hand_v4_right.urdf"), m).ok());
  const std::string_view tips[] = {"link_3.0_tip", "link_7.0_tip", "link_11.0_tip",
                                   "link_15.0_tip"};  // index, middle, ring, thumb
  REQUIRE(m.SetKeyLinks(tips, "palm").ok());
  return m;
}

HandModel LoadShadow() {
  HandModel m;
  REQUIRE(HandModel::Parse(ReadHand("shadow_hand_e_right.urdf"), m).ok());
  const std::string_view tips[] = {"ff_tip", "mf_tip", "rf_tip", "lf_tip", "th_tip"};
  REQUIRE(m.SetKeyLinks(tips, "palm").ok());
  return m;
}

HandModel ParseText(const char* urdf) {
  HandModel m;
  const Status s = HandModel::Parse(urdf, m);
  REQUIRE_MESSAGE(s.ok(), s.message());
  return m;
}

Eigen::Vector3f V(double x, double y, double z) {
  return Eigen::Vector3d(x, y, z).cast<float>();
}

// |a - b| <= tol (metres); prints both on failure.
void CheckNear(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float tol = 1e-5f) {
  CHECK_MESSAGE((a - b).norm() <= tol, "got (", a.x(), ", ", a.y(), ", ", a.z(), ") expected (",
                b.x(), ", ", b.y(), ", ", b.z(), ")");
}

// Sets actuated joint `name` in q.
void Set(const HandModel& m, std::vector<float>& q, std::string_view name, double v) {
  const int i = m.FindActuated(name);
  REQUIRE(i >= 0);
  q[static_cast<std::size_t>(i)] = static_cast<float>(v);
}

TEST_CASE("Allegro FK at zero angles matches hand-computed tips (md numbers)") {
  const HandModel m = LoadAllegro();
  std::vector<float> q(16, 0.0f);
  HandPose pose;
  int clamped = -1;
  REQUIRE(ForwardKinematics(m, q, Eigen::Isometry3f::Identity(), pose, &clamped).ok());
  // joint_12.0's range is 0.263..1.396, so 0 is clamped to 0.263; all other zeros are in range.
  CHECK(clamped == 1);
  REQUIRE(pose.fingertips.size() == 4);
  CheckNear(pose.palm, V(0, 0, 0));

  // Straight finger: joint-to-tip along the finger's z: L = 0.0164 + 0.054 + 0.0384 + 0.0267.
  const double L = 0.0164 + 0.054 + 0.0384 + 0.0267;  // 0.1355
  // Index base (0, 0.0435, -0.001542), rolled -5 deg about x: Rx(-5deg)(0,0,L) = (0, L sin5, L cos5)
  // -> (0, 0.0435 + 0.011810, -0.001542 + 0.134984) = (0, 0.055310, 0.133442).
  CheckNear(pose.fingertips[0], V(0, 0.0435 + L * std::sin(kDeg5), -0.001542 + L * std::cos(kDeg5)));
  CheckNear(pose.fingertips[0], V(0, 0.055310, 0.133442));
  // Middle base (0, 0, 0.0007), no roll -> (0, 0, 0.1362).
  CheckNear(pose.fingertips[1], V(0, 0, 0.0007 + L));
  // Ring base (0, -0.0435, -0.001542) rolled +5 deg: Rx(5deg)(0,0,L) = (0, -L sin5, L cos5).
  CheckNear(pose.fingertips[2], V(0, -0.0435 - L * std::sin(kDeg5), -0.001542 + L * std::cos(kDeg5)));

  // Thumb at joint_12.0 = 0.263 (axis -x), rest 0: tip = base + Rz(-90deg) Ry(-95deg) Rx(-0.263)
  // * ((-0.027, 0.005, 0.0399) + (0, 0, 0.0177 + 0.0514 + 0.0423)).
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-95.0 * kPi / 180.0, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(-0.263, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Vector3d thumb = Eigen::Vector3d(-0.0182, 0.019333, -0.045987) +
                                r * Eigen::Vector3d(-0.027, 0.005, 0.0399 + 0.0177 + 0.0514 + 0.0423);
  CheckNear(pose.fingertips[3], thumb.cast<float>());
  // Hand check of the unclamped geometry (joint_12.0 = 0 would give): Ry(-95)(-0.027,0.005,0.1513)
  // = (0.002353 - 0.150724, 0.005, -0.026897 - 0.013187); Rz(-90)(x,y,z) = (y, -x, z)
  // -> (0.005, 0.148371, -0.040084); + base = (-0.0132, 0.167704, -0.086071).
  const Eigen::Vector3d thumb0 = Eigen::Vector3d(-0.0182, 0.019333, -0.045987) +
                                 (Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(-95.0 * kPi / 180.0, Eigen::Vector3d::UnitY())) *
                                     Eigen::Vector3d(-0.027, 0.005, 0.1513);
  CHECK((thumb0 - Eigen::Vector3d(-0.0132, 0.167704, -0.086071)).norm() < 2e-6);

  // Every Allegro joint origin has an offset, so every joint yields a bone.
  CHECK(pose.segments.size() == 20);
  CHECK(pose.link_poses.size() == 21);
}

TEST_CASE("Allegro FK at non-zero angles: index J0 = 0.3, J1 = pi/2") {
  const HandModel m = LoadAllegro();
  std::vector<float> q(16, 0.0f);
  q[12] = 0.5f;                // keep the thumb in range
  q[0] = 0.3f;                 // joint_0.0, axis z of the rolled base frame
  q[1] = static_cast<float>(kPi / 2);  // joint_1.0, axis y: the rest of the finger turns to +x
  HandPose pose;
  int clamped = -1;
  REQUIRE(ForwardKinematics(m, q, Eigen::Isometry3f::Identity(), pose, &clamped).ok());
  CHECK(clamped == 0);
  // joint_1.0 sits at base + Rx(-5deg)(0, 0, 0.0164); beyond it Ry(pi/2) turns z into x, so the
  // remaining 0.054 + 0.0384 + 0.0267 = 0.1191 points along Rx(-5deg) Rz(0.3) e_x
  // = Rx(-5deg)(cos .3, sin .3, 0) = (cos .3, sin .3 cos5, -sin .3 sin5).
  const double l = 0.054 + 0.0384 + 0.0267;
  const double j1y = 0.0435 + 0.0164 * std::sin(kDeg5);
  const double j1z = -0.001542 + 0.0164 * std::cos(kDeg5);
  CheckNear(pose.fingertips[0], V(l * std::cos(0.3), j1y + l * std::sin(0.3) * std::cos(kDeg5),
                                  j1z - l * std::sin(0.3) * std::sin(kDeg5)));
  // The middle finger is untouched.
  CheckNear(pose.fingertips[1], V(0, 0, 0.0007 + 0.1355));
}

TEST_CASE("Shadow FK at zero angles matches hand-computed tips (md numbers)") {
  const HandModel m = LoadShadow();
  std::vector<float> q(24, 0.0f);
  HandPose pose;
  int clamped = -1;
  REQUIRE(ForwardKinematics(m, q, Eigen::Isometry3f::Identity(), pose, &clamped).ok());
  CHECK(clamped == 0);  // every Shadow range contains 0
  // Palm = forearm + WRJ2 (0, -0.010, 0.21301) + WRJ1 (0, 0, 0.034) = (0, -0.010, 0.24701).
  const Eigen::Vector3d palm(0, -0.010, 0.21301 + 0.034);
  CheckNear(pose.palm, palm.cast<float>());
  const double f = 0.045 + 0.025 + 0.026;  // J3->J2->J1->tip, straight along z: 0.096
  // FF: palm + (0.033, 0, 0.095 + 0.096) = (0.033, -0.010, 0.43801).
  CheckNear(pose.fingertips[0], (palm + Eigen::Vector3d(0.033, 0, 0.095 + f)).cast<float>());
  CheckNear(pose.fingertips[0], V(0.033, -0.010, 0.43801));
  // MF: palm + (0.011, 0, 0.099 + 0.096) = (0.011, -0.010, 0.44201).
  CheckNear(pose.fingertips[1], V(0.011, -0.010, 0.44201));
  // RF: palm + (-0.011, 0, 0.095 + 0.096).
  CheckNear(pose.fingertips[2], (palm + Eigen::Vector3d(-0.011, 0, 0.095 + f)).cast<float>());
  // LF: metacarpal frame at palm + (-0.033, 0, 0.02071), pitched Ry(-t), t = 0.9599:
  // Ry(-t)(x, 0, z) = (x cos t - z sin t, 0, x sin t + z cos t) with (x, z) = (0.05397275,
  // 0.03779463) -> (~0, 0, 0.065890); the knuckle's +t pitch straightens the finger: + (0, 0, 0.096).
  const double t = 0.9599;
  const double kx = 0.05397275 * std::cos(t) - 0.03779463 * std::sin(t);
  const double kz = 0.05397275 * std::sin(t) + 0.03779463 * std::cos(t);
  CHECK(std::abs(kx) < 1e-5);
  CHECK(kz == doctest::Approx(0.065890).epsilon(1e-4));
  CheckNear(pose.fingertips[3], (palm + Eigen::Vector3d(-0.033 + kx, 0, 0.02071 + kz + f)).cast<float>());
  // TH: base at palm + (0.034, -0.00858, 0.029) with R = Rz(-pi/2) Rx(-pi/4); R e_z =
  // Rz(-pi/2)(0, sin45, cos45) = (sin45, 0, cos45). Straight thumb 0.038 + 0.032 + 0.0275 = 0.0975
  // -> palm + (0.034 + 0.068943, -0.00858, 0.029 + 0.068943) = (0.102943, -0.01858, 0.344953).
  const double th = 0.038 + 0.032 + 0.0275;
  const double s45 = std::sqrt(0.5);
  CheckNear(pose.fingertips[4], (palm + Eigen::Vector3d(0.034 + th * s45, -0.00858, 0.029 + th * s45)).cast<float>());
  CheckNear(pose.fingertips[4], V(0.102943, -0.01858, 0.344953));
  // Zero-offset joints (FF/MF/RF/LF J3, THJ4, THJ2) give no bone: 29 joints - 6.
  CHECK(pose.segments.size() == 23);
}

TEST_CASE("Shadow FK at chosen non-zero angles") {
  const HandModel m = LoadShadow();
  const Eigen::Vector3d palm(0, -0.010, 0.24701);
  HandPose pose;
  SUBCASE("FFJ3 = 90 deg: axis x turns the finger's z into -y") {
    std::vector<float> q(24, 0.0f);
    Set(m, q, "rh_FFJ3", kPi / 2);
    REQUIRE(ForwardKinematics(m, q, Eigen::Isometry3f::Identity(), pose).ok());
    // Rx(90)(0, 0, 0.096) = (0, -0.096, 0): tip = palm + (0.033, -0.096, 0.095).
    CheckNear(pose.fingertips[0], (palm + Eigen::Vector3d(0.033, -0.096, 0.095)).cast<float>());
  }
  SUBCASE("THJ4 = 1 rad bends the thumb towards -y; THJ5 spins it about its own straight axis") {
    std::vector<float> q(24, 0.0f);
    Set(m, q, "rh_THJ5", 0.7);
    const Eigen::Vector3d th0 = palm + Eigen::Vector3d(0.034 + 0.0975 * std::sqrt(0.5), -0.00858,
                                                       0.029 + 0.0975 * std::sqrt(0.5));
    REQUIRE(ForwardKinematics(m, q, Eigen::Isometry3f::Identity(), pose).ok());
    CheckNear(pose.fingertips[4], th0.cast<float>());
    Set(m, q, "rh_THJ5", 0.0);
    Set(m, q, "rh_THJ4", 1.0);  // range 0..70 deg
    int clamped = -1;
    REQUIRE(ForwardKinematics(m, q, Eigen::Isometry3f::Identity(), pose, &clamped).ok());
    CHECK(clamped == 0);
    // In the thumb base Ry(1) e_z = sin1 e_x + cos1 e_z; with R = Rz(-90) Rx(-45):
    // R e_x = Rz(-90) e_x = (0, -1, 0) and R e_z = (sin45, 0, cos45).
    const double s45 = std::sqrt(0.5);
    const Eigen::Vector3d dir = std::sin(1.0) * Eigen::Vector3d(0, -1, 0) +
                                std::cos(1.0) * Eigen::Vector3d(s45, 0, s45);
    CheckNear(pose.fingertips[4],
              (palm + Eigen::Vector3d(0.034, -0.00858, 0.029) + 0.0975 * dir).cast<float>());
  }
  SUBCASE("WRJ1 = -0.5 rad tilts the palm about x at the palm origin") {
    std::vector<float> q(24, 0.0f);
    Set(m, q, "rh_WRJ1", -0.5);
    REQUIRE(ForwardKinematics(m, q, Eigen::Isometry3f::Identity(), pose).ok());
    CheckNear(pose.palm, palm.cast<float>());
    // Rx(-0.5)(0.011, 0, 0.195) = (0.011, 0.195 sin 0.5, 0.195 cos 0.5).
    CheckNear(pose.fingertips[1],
              (palm + Eigen::Vector3d(0.011, 0.195 * std::sin(0.5), 0.195 * std::cos(0.5))).cast<float>());
  }
}

const char* k2R = R"(<robot name="planar_2r">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="tip"/>
  <joint name="q1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>
  <joint name="q2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 0 2"/><limit lower="-3" upper="3"/></joint>
  <joint name="tip" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="0.2 0 0"/></joint>
</robot>)";

TEST_CASE("planar 2R arm matches the closed form x = l1 cos q1 + l2 cos(q1+q2)") {
  HandModel m = ParseText(k2R);
  const std::string_view tips[] = {"tip"};
  REQUIRE(m.SetKeyLinks(tips, "l2").ok());
  const double l1 = 0.3, l2 = 0.2;
  const double cases[][2] = {{0, 0}, {0.5, -1.2}, {kPi / 2, kPi / 2}, {-2.5, 2.9}, {1.0, 0.25}};
  for (const auto& c : cases) {
    const float q[2] = {static_cast<float>(c[0]), static_cast<float>(c[1])};
    HandPose pose;
    int clamped = -1;
    REQUIRE(ForwardKinematics(m, q, Eigen::Isometry3f::Identity(), pose, &clamped).ok());
    CHECK(clamped == 0);
    const double x = l1 * std::cos(c[0]) + l2 * std::cos(c[0] + c[1]);
    const double y = l1 * std::sin(c[0]) + l2 * std::sin(c[0] + c[1]);
    CheckNear(pose.fingertips[0], V(x, y, 0));
    CheckNear(pose.palm, V(l1 * std::cos(c[0]), l1 * std::sin(c[0]), 0));  // the elbow
    REQUIRE(pose.segments.size() == 2);
    CheckNear(pose.segments[0].a, V(0, 0, 0));
    CheckNear(pose.segments[1].b, V(x, y, 0));
  }
}

TEST_CASE("out-of-range values are clamped and counted; bad input is rejected") {
  const HandModel m = ParseText(k2R);
  HandPose pose;
  int clamped = -1;
  const float q[2] = {5.0f, -4.0f};  // clamp to 3 and -3
  REQUIRE(ForwardKinematics(m, q, Eigen::Isometry3f::Identity(), pose, &clamped).ok());
  CHECK(clamped == 2);
  CheckNear(pose.link_poses[static_cast<std::size_t>(m.FindLink("tip"))].translation(),
            V(0.3 * std::cos(3.0) + 0.2 * std::cos(0.0), 0.3 * std::sin(3.0), 0));
  REQUIRE(ForwardKinematics(m, q, Eigen::Isometry3f::Identity(), pose).ok());  // null counter

  const Eigen::Vector3f before = pose.link_poses[3].translation();
  clamped = 42;
  const float nan_q[2] = {0.1f, std::numeric_limits<float>::quiet_NaN()};
  const Status s = ForwardKinematics(m, nan_q, Eigen::Isometry3f::Identity(), pose, &clamped);
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(std::string(s.message()).find("q2") != std::string::npos);
  CHECK(clamped == 42);
  CHECK(pose.link_poses[3].translation() == before);
  const float inf_q[2] = {std::numeric_limits<float>::infinity(), 0.0f};
  CHECK(ForwardKinematics(m, inf_q, Eigen::Isometry3f::Identity(), pose).code() ==
        StatusCode::kInvalidArgument);

  const float three[3] = {0, 0, 0};
  const Status n = ForwardKinematics(m, three, Eigen::Isometry3f::Identity(), pose);
  CHECK(n.code() == StatusCode::kInvalidArgument);
  CHECK(std::string(n.message()).find("3 joint values, expected 2") != std::string::npos);

  Eigen::Isometry3f bad = Eigen::Isometry3f::Identity();
  bad.translation().x() = std::numeric_limits<float>::quiet_NaN();
  CHECK(ForwardKinematics(m, std::span<const float>(q, 2), bad, pose).code() ==
        StatusCode::kInvalidArgument);

  const HandModel empty;
  CHECK(ForwardKinematics(empty, {}, Eigen::Isometry3f::Identity(), pose).code() ==
        StatusCode::kFailedPrecondition);
}

TEST_CASE("CheckJointLimits: within the limits plus the margin passes, beyond it names the joint") {
  const HandModel m = ParseText(R"(<robot name="limits">
    <link name="base"/><link name="a"/><link name="b"/><link name="c"/>
    <joint name="rev" type="revolute"><parent link="base"/><child link="a"/>
      <axis xyz="0 0 1"/><limit lower="-0.5" upper="1.5"/></joint>
    <joint name="slide" type="prismatic"><parent link="a"/><child link="b"/>
      <axis xyz="1 0 0"/><limit lower="0" upper="0.02"/></joint>
    <joint name="spin" type="continuous"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/></joint>
  </robot>)");
  auto check = [&](float rev, float slide, float spin) {
    const float q[3] = {rev, slide, spin};
    return CheckJointLimits(m, q);
  };
  CHECK(check(0.0f, 0.01f, 0.0f).ok());
  CHECK(check(1.5f + 0.099f, 0.02f + 0.0049f, 1e6f).ok());     // inside the margins; continuous: any
  CHECK(check(-0.5f - 0.099f, -0.0049f, -1e6f).ok());
  Status s = check(1.5f + 0.101f, 0.0f, 0.0f);
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(std::string(s.message()) == "joint 0 (rev) = 1.601, beyond its limits [-0.5, 1.5] by more than 0.1");
  s = check(1e6f, 0.0f, 0.0f);
  CHECK(std::string(s.message()).find("joint 0 (rev) = 1e+06") == 0);
  s = check(0.0f, 0.0251f, 0.0f);  // 5 mm margin for a prismatic joint
  CHECK(std::string(s.message()).find("joint 1 (slide) = 0.0251, beyond its limits [0, 0.02] by more than 0.005") == 0);
  s = check(0.0f, 0.0f, std::numeric_limits<float>::quiet_NaN());
  CHECK(std::string(s.message()) == "joint 2 (spin) is not finite");
  const float two[2] = {0.0f, 0.0f};
  CHECK(std::string(CheckJointLimits(m, two).message()).find("2 joint values, expected 3") != std::string::npos);
}

TEST_CASE("origin rpy follows URDF: R = Rz(yaw) Ry(pitch) Rx(roll)") {
  const HandModel m = ParseText(R"(<robot name="rpy">
    <link name="base"/><link name="a"/><link name="a_off"/><link name="b"/><link name="b_off"/>
    <joint name="ja" type="fixed"><parent link="base"/><child link="a"/>
      <origin xyz="0.1 -0.2 0.3" rpy="0.3 -0.7 1.1"/></joint>
    <joint name="ja_off" type="fixed"><parent link="a"/><child link="a_off"/>
      <origin xyz="0.05 0.02 -0.04"/></joint>
    <joint name="jb" type="fixed"><parent link="base"/><child link="b"/>
      <origin rpy="1.5707963267948966 0 1.5707963267948966"/></joint>
    <joint name="jb_off" type="fixed"><parent link="b"/><child link="b_off"/>
      <origin xyz="0 0 1"/></joint>
  </robot>)");
  HandPose pose;
  REQUIRE(ForwardKinematics(m, {}, Eigen::Isometry3f::Identity(), pose).ok());
  const Eigen::Matrix3f expected = (Eigen::AngleAxisf(1.1f, Eigen::Vector3f::UnitZ()) *
                                    Eigen::AngleAxisf(-0.7f, Eigen::Vector3f::UnitY()) *
                                    Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitX()))
                                       .toRotationMatrix();
  const Eigen::Isometry3f& a = pose.link_poses[static_cast<std::size_t>(m.FindLink("a"))];
  CHECK(a.linear().isApprox(expected, 1e-6f));
  CheckNear(a.translation(), V(0.1, -0.2, 0.3));
  CheckNear(pose.link_poses[static_cast<std::size_t>(m.FindLink("a_off"))].translation(),
            V(0.1, -0.2, 0.3) + expected * V(0.05, 0.02, -0.04));
  // rpy (90, 0, 90 deg): Rz(90) Rx(90) e_z = Rz(90)(0, -1, 0) = (1, 0, 0). The reversed order
  // Rx(90) Rz(90) e_z would give (0, -1, 0).
  CheckNear(pose.link_poses[static_cast<std::size_t>(m.FindLink("b_off"))].translation(), V(1, 0, 0));
}

TEST_CASE("a mimic joint follows multiplier * clamped master + offset") {
  HandModel m = ParseText(R"(<robot name="mimic">
    <link name="base"/><link name="l1"/><link name="l2"/><link name="tip"/>
    <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
      <origin xyz="1 0 0"/><axis xyz="0 0 1"/><mimic joint="j1" multiplier="2" offset="0.1"/>
      <limit lower="-0.01" upper="0.01"/></joint>
    <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
      <axis xyz="0 0 1"/><limit lower="-1" upper="1"/></joint>
    <joint name="t" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="1 0 0"/></joint>
  </robot>)");
  const std::string_view tips[] = {"tip"};
  REQUIRE(m.SetKeyLinks(tips, "base").ok());
  REQUIRE(m.num_actuated() == 1);
  for (const double q1 : {0.0, 0.4, -0.8, 5.0}) {
    const double qc = std::clamp(q1, -1.0, 1.0);
    const double q2 = 2.0 * qc + 0.1;  // not clamped to j2's own (tiny) range
    const float q[1] = {static_cast<float>(q1)};
    HandPose pose;
    int clamped = -1;
    REQUIRE(ForwardKinematics(m, q, Eigen::Isometry3f::Identity(), pose, &clamped).ok());
    CHECK(clamped == (q1 > 1.0 ? 1 : 0));
    CheckNear(pose.fingertips[0], V(std::cos(qc) + std::cos(qc + q2), std::sin(qc) + std::sin(qc + q2), 0));
  }
}

TEST_CASE("prismatic joints translate along their axis") {
  const HandModel m = ParseText(R"(<robot name="slide">
    <link name="base"/><link name="slider"/>
    <joint name="s" type="prismatic"><parent link="base"/><child link="slider"/>
      <origin xyz="0.1 0 0" rpy="0 0 1.5707963267948966"/><axis xyz="1 0 0"/>
      <limit lower="0" upper="0.5"/></joint>
  </robot>)");
  HandPose pose;
  int clamped = -1;
  float q[1] = {0.3f};
  REQUIRE(ForwardKinematics(m, q, Eigen::Isometry3f::Identity(), pose, &clamped).ok());
  // The joint frame is yawed 90 deg, so its x axis is the parent's y: (0.1, 0.3, 0).
  CheckNear(pose.link_poses[1].translation(), V(0.1, 0.3, 0));
  q[0] = 0.7f;
  REQUIRE(ForwardKinematics(m, q, Eigen::Isometry3f::Identity(), pose, &clamped).ok());
  CHECK(clamped == 1);
  CheckNear(pose.link_poses[1].translation(), V(0.1, 0.5, 0));
}

// Independent slow reference: each link's pose by walking parent pointers up to the root, in
// double precision.
Eigen::Isometry3d SlowLinkPose(const HandModel& m, std::span<const float> q, int link) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  while (m.links()[static_cast<std::size_t>(link)].parent_joint >= 0) {
    const Joint& j = m.joints()[static_cast<std::size_t>(m.links()[static_cast<std::size_t>(link)].parent_joint)];
    double v = 0.0;
    if (j.actuated_index >= 0) v = std::clamp<double>(q[static_cast<std::size_t>(j.actuated_index)], j.lower, j.upper);
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (j.type == JointType::kRevolute || j.type == JointType::kContinuous) {
      motion.linear() = Eigen::AngleAxisd(v, j.axis.cast<double>()).toRotationMatrix();
    } else if (j.type == JointType::kPrismatic) {
      motion.translation() = j.axis.cast<double>() * v;
    }
    t = j.origin.cast<double>() * motion * t;
    link = j.parent_link;
  }
  return t;
}

TEST_CASE("FK equals a slow per-link reference at random angles, and camera_T_base is applied") {
  std::mt19937 rng(7);
  for (const HandModel& m : {LoadShadow(), LoadAllegro()}) {
    std::vector<float> q(m.num_actuated());
    Eigen::Isometry3f camera_T_base = Eigen::Isometry3f::Identity();
    camera_T_base.linear() =
        Eigen::AngleAxisf(2.1f, Eigen::Vector3f(0.3f, -1.0f, 0.5f).normalized()).toRotationMatrix();
    camera_T_base.translation() = Eigen::Vector3f(0.1f, -0.25f, 0.8f);
    for (int trial = 0; trial < 20; ++trial) {
      for (std::size_t i = 0; i < q.size(); ++i) {
        const Joint& j = m.joints()[static_cast<std::size_t>(m.actuated_joint(i))];
        std::uniform_real_distribution<float> u(j.lower - 0.2f, j.upper + 0.2f);  // some clamp
        q[i] = u(rng);
      }
      HandPose at_base, at_camera;
      REQUIRE(ForwardKinematics(m, q, Eigen::Isometry3f::Identity(), at_base).ok());
      REQUIRE(ForwardKinematics(m, q, camera_T_base, at_camera).ok());
      float bones_base = 0.0f, bones_camera = 0.0f, origins = 0.0f;
      for (std::size_t l = 0; l < m.links().size(); ++l) {
        const Eigen::Isometry3d ref = SlowLinkPose(m, q, static_cast<int>(l));
        CHECK(at_base.link_poses[l].matrix().cast<double>().isApprox(ref.matrix(), 1e-5));
        CheckNear(at_camera.link_poses[l].translation(), camera_T_base * at_base.link_poses[l].translation());
      }
      for (std::size_t t = 0; t < m.num_tips(); ++t) {
        CheckNear(at_camera.fingertips[t], camera_T_base * at_base.fingertips[t]);
      }
      CheckNear(at_camera.palm, camera_T_base * at_base.palm);
      // Revolute bones are rigid: lengths sum to the sum of joint-origin offsets, in any frame.
      for (const LinkSegment& s : at_base.segments) bones_base += (s.b - s.a).norm();
      for (const LinkSegment& s : at_camera.segments) bones_camera += (s.b - s.a).norm();
      for (const Joint& j : m.joints()) origins += j.origin.translation().norm();
      CHECK(bones_base == doctest::Approx(origins).epsilon(1e-4));
      CHECK(bones_camera == doctest::Approx(origins).epsilon(1e-4));
    }
  }
}

TEST_CASE("ForwardKinematics makes no allocation (Eigen malloc disallowed)") {
  const HandModel shadow = LoadShadow();
  const HandModel allegro = LoadAllegro();
  std::vector<float> qs(shadow.num_actuated(), 0.2f);
  std::vector<float> qa(allegro.num_actuated(), 0.3f);
  Eigen::Isometry3f camera_T_base = Eigen::Isometry3f::Identity();
  camera_T_base.translation() = Eigen::Vector3f(0, 0, 0.7f);
  HandPose pose;
  int clamped = 0;
  REQUIRE(ForwardKinematics(shadow, qs, camera_T_base, pose, &clamped).ok());  // warm-up
  bool all_ok = true;
  {
    Eigen::internal::set_is_malloc_allowed(false);
    alloc::Scope scope;
    for (int i = 0; i < 10; ++i) {
      all_ok = ForwardKinematics(shadow, qs, camera_T_base, pose, &clamped).ok() && all_ok;
      all_ok = ForwardKinematics(allegro, qa, camera_T_base, pose, &clamped).ok() && all_ok;
    }
    // The hand filter's steady-state use of the posed shapes.
    float nearest = 1e9f;
    const Eigen::Vector3f p(0.01f, 0.02f, 0.75f);
    for (const PosedShape& shape : pose.shapes) nearest = std::min(nearest, DistanceToShape(shape, p));
    const std::uint64_t n = scope.allocations();
    Eigen::internal::set_is_malloc_allowed(true);
    CHECK(n == 0);
    CHECK(nearest < 0.1f);
  }
  CHECK(all_ok);
  CHECK(pose.fingertips.size() == 4);
  CHECK(pose.shapes.size() == allegro.shapes().size());
  CHECK(pose.shapes.size() == 28);
}

// The posed shape i of `pose` is model shape i carried by its link: camera_T_shape =
// camera_T_link * link_T_shape, capsule ends at -+half_length along its z, sphere/box centred.
void CheckShapesAttached(const HandModel& m, const HandPose& pose) {
  REQUIRE(pose.shapes.size() == m.shapes().size());
  for (std::size_t i = 0; i < m.shapes().size(); ++i) {
    const LinkShape& ls = m.shapes()[i];
    const PosedShape& ps = pose.shapes[i];
    const Eigen::Isometry3f& camera_T_link = pose.link_poses[static_cast<std::size_t>(ls.link)];
    CHECK(ps.type == ls.type);
    CHECK(ps.camera_T_shape.matrix().isApprox((camera_T_link * ls.origin).matrix(), 1e-5f));
    // Back in the link frame the shape has not moved.
    const Eigen::Isometry3f link_T_camera = camera_T_link.inverse();
    const Eigen::Vector3f h(0, 0, ls.type == ShapeType::kCapsule ? ls.size.y() : 0.0f);
    CheckNear(link_T_camera * ps.a, ls.origin * (-h));
    CheckNear(link_T_camera * ps.b, ls.origin * h);
    if (ls.type == ShapeType::kBox) {
      CHECK(ps.half_extents.isApprox(ls.size));
      CHECK(ps.radius == 0.0f);
    } else {
      CHECK(ps.radius == ls.size.x());
      CHECK(ps.half_extents.isZero());
    }
  }
}

TEST_CASE("posed shapes follow their links at non-zero angles (the bone capsules stay attached)") {
  std::mt19937 rng(11);
  Eigen::Isometry3f camera_T_base = Eigen::Isometry3f::Identity();
  camera_T_base.linear() =
      Eigen::AngleAxisf(-1.1f, Eigen::Vector3f(1.0f, 0.4f, -0.2f).normalized()).toRotationMatrix();
  camera_T_base.translation() = Eigen::Vector3f(-0.05f, 0.1f, 0.6f);
  for (const HandModel& m : {LoadShadow(), LoadAllegro()}) {
    std::vector<float> q(m.num_actuated());
    for (int trial = 0; trial < 10; ++trial) {
      for (std::size_t i = 0; i < q.size(); ++i) {
        const Joint& j = m.joints()[static_cast<std::size_t>(m.actuated_joint(i))];
        q[i] = std::uniform_real_distribution<float>(j.lower, j.upper)(rng);
      }
      HandPose pose;
      REQUIRE(ForwardKinematics(m, q, camera_T_base, pose).ok());
      CheckShapesAttached(m, pose);
      // The board/hands bones: each FK segment has a capsule from its parent's origin to its
      // child's origin; each fingertip a sphere at the tip.
      for (const LinkSegment& seg : pose.segments) {
        int found = 0;
        for (const PosedShape& ps : pose.shapes) {
          if (ps.type == ShapeType::kCapsule && (ps.a - seg.a).norm() < 1e-5f &&
              (ps.b - seg.b).norm() < 1e-5f) {
            ++found;
          }
        }
        CHECK(found == 1);
      }
      for (const Eigen::Vector3f& tip : pose.fingertips) {
        int found = 0;
        for (const PosedShape& ps : pose.shapes) {
          if (ps.type == ShapeType::kSphere && (ps.a - tip).norm() < 1e-5f) ++found;
        }
        CHECK(found == 1);
      }
    }
  }

  // Hand-computed: Allegro index J0 = 0.3, J1 = pi/2 (as in the test above). The link_1.0 bone
  // runs from joint_1.0 for 0.054 along Rx(-5deg) Rz(0.3) e_x.
  const HandModel m = LoadAllegro();
  std::vector<float> q(16, 0.0f);
  q[12] = 0.5f;
  q[0] = 0.3f;
  q[1] = static_cast<float>(kPi / 2);
  HandPose pose;
  REQUIRE(ForwardKinematics(m, q, Eigen::Isometry3f::Identity(), pose).ok());
  const Eigen::Vector3d j1(0, 0.0435 + 0.0164 * std::sin(kDeg5), -0.001542 + 0.0164 * std::cos(kDeg5));
  const Eigen::Vector3d dir(std::cos(0.3), std::sin(0.3) * std::cos(kDeg5), -std::sin(0.3) * std::sin(kDeg5));
  const int link1 = m.FindLink("link_1.0");
  int n = 0;
  for (std::size_t i = 0; i < m.shapes().size(); ++i) {
    if (m.shapes()[i].link != link1) continue;
    ++n;
    const PosedShape& ps = pose.shapes[i];
    REQUIRE(ps.type == ShapeType::kCapsule);
    CheckNear(ps.a, j1.cast<float>());
    CheckNear(ps.b, (j1 + 0.054 * dir).cast<float>());
    CHECK(ps.radius == doctest::Approx(0.0095f));
    // A point 2 cm beside the middle of the bone is 2 cm - r from the capsule.
    const Eigen::Vector3d side = dir.cross(Eigen::Vector3d::UnitY()).normalized();
    const Eigen::Vector3f p = (j1 + 0.027 * dir + 0.02 * side).cast<float>();
    CHECK(DistanceToShape(ps, p) == doctest::Approx(0.02f - 0.0095f).epsilon(1e-4));
  }
  CHECK(n == 1);
}

TEST_CASE("a box on a revolute link is posed with the link") {
  const HandModel m = ParseText(R"(<robot name="r">
    <link name="base"/>
    <link name="paddle">
      <collision>
        <origin xyz="0.1 0 0" rpy="0 0 0.5"/>
        <geometry><box size="0.04 0.02 0.01"/></geometry>
      </collision>
    </link>
    <joint name="j" type="revolute">
      <parent link="base"/><child link="paddle"/>
      <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-3" upper="3"/>
    </joint>
  </robot>)");
  const std::vector<float> q = {0.7f};
  HandPose pose;
  REQUIRE(ForwardKinematics(m, q, Eigen::Isometry3f::Identity(), pose).ok());
  CheckShapesAttached(m, pose);
  REQUIRE(pose.shapes.size() == 1);
  const PosedShape& box = pose.shapes[0];
  CHECK(box.type == ShapeType::kBox);
  // Rz(0.7) about (0,0,0.2): the centre is at 0.1 (cos .7, sin .7, 0) + (0, 0, 0.2), the box's x
  // axis at angle 0.7 + 0.5 = 1.2.
  CheckNear(box.a, V(0.1 * std::cos(0.7), 0.1 * std::sin(0.7), 0.2));
  CheckNear(box.b, box.a);
  CheckNear(box.camera_T_shape.linear().col(0), V(std::cos(1.2), std::sin(1.2), 0), 1e-6f);
  CHECK(box.half_extents.isApprox(Eigen::Vector3f(0.02f, 0.01f, 0.005f)));
  // 3 cm beyond the box's +y face, measured along the posed box's y axis.
  const Eigen::Vector3f p = box.a + 0.04f * box.camera_T_shape.linear().col(1);
  CHECK(DistanceToShape(box, p) == doctest::Approx(0.03f).epsilon(1e-4));
  CHECK(DistanceToShape(box, box.a) == 0.0f);
}

// The finger links are what lies between the palm and the fingertips: not the palm, not the
// wrist / forearm above it, not a palm-surface leaf; the pose marks their bones and solids.
TEST_CASE("finger links: palm -> fingertip chains, marked on the posed bones and solids") {
  HandModel robotiq;
  REQUIRE(HandModel::Parse(ReadHand("robotiq_3f_gripper.urdf"), robotiq).ok());
  for (std::size_t i = 0; i < robotiq.links().size(); ++i) CHECK_FALSE(robotiq.finger_link(i));  // no key links yet
  const std::string_view tips3[] = {"finger_middle_tip", "finger_1_tip", "finger_2_tip"};
  REQUIRE(robotiq.SetKeyLinks(tips3, "palm_surface").ok());
  const HandModel shadow = LoadShadow(), allegro = LoadAllegro();
  struct Case {
    const HandModel* m;
    std::vector<std::string_view> fingers, not_fingers;
  };
  const Case cases[] = {
      {&shadow, {"ffknuckle", "ffproximal", "ffdistal", "ff_tip", "th_tip", "lf_tip"}, {"forearm", "wrist", "palm"}},
      {&allegro, {"link_0.0", "link_3.0_tip", "link_12.0", "link_15.0_tip"}, {"palm"}},
      {&robotiq, {"finger_1_link_0", "finger_1_link_3", "finger_middle_tip", "finger_2_tip"}, {"palm", "palm_surface"}},
  };
  for (const Case& c : cases) {
    CAPTURE(c.m->name());
    for (std::string_view l : c.fingers) {
      CAPTURE(l);
      CHECK(c.m->finger_link(static_cast<std::size_t>(c.m->FindLink(l))));
    }
    for (std::string_view l : c.not_fingers) {
      CAPTURE(l);
      CHECK_FALSE(c.m->finger_link(static_cast<std::size_t>(c.m->FindLink(l))));
    }
    CHECK_FALSE(c.m->finger_link(c.m->links().size()));
    std::vector<float> q(c.m->num_actuated(), 0.0f);
    HandPose pose;
    REQUIRE(ForwardKinematics(*c.m, q, Eigen::Isometry3f::Identity(), pose).ok());
    std::size_t finger_shapes = 0;
    for (std::size_t i = 0; i < pose.shapes.size(); ++i) {
      const LinkShape& ls = c.m->shapes()[i];
      CHECK(pose.shapes[i].link == ls.link);
      CHECK(pose.shapes[i].finger == c.m->finger_link(static_cast<std::size_t>(ls.link)));
      finger_shapes += pose.shapes[i].finger;
    }
    std::size_t k = 0;  // segments are the joints with a non-zero offset, in joint order
    for (const Joint& j : c.m->joints()) {
      if (j.origin.translation().norm() <= kMinSegmentLength) continue;
      REQUIRE(k < pose.segments.size());
      CHECK(pose.segments[k++].finger == c.m->finger_link(static_cast<std::size_t>(j.child_link)));
    }
    CHECK(k == pose.segments.size());
    MESSAGE(c.m->name() << ": " << finger_shapes << " of " << pose.shapes.size() << " solids on fingers");
  }
  // Only the chains to the chosen tips are fingers.
  const std::string_view th[] = {"th_tip"};
  HandModel one = shadow;
  REQUIRE(one.SetKeyLinks(th, "palm").ok());  // only the thumb's chain now
  CHECK_FALSE(one.finger_link(static_cast<std::size_t>(one.FindLink("ff_tip"))));
  CHECK(one.finger_link(static_cast<std::size_t>(one.FindLink("th_tip"))));
}

}  // namespace
}  // namespace gw
