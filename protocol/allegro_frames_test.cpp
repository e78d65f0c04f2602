#include "protocol/allegro_frames.h"

#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>

namespace gw::can {
namespace {

constexpr double kPi = 3.14159265358979323846;
double CountsToRad(int counts) { return counts * 333.3 / 65536.0 * kPi / 180.0; }

TEST_CASE("golden: middle finger of hand 0, id 0x084, 4 x int16 LE") {
  // raw 4096, -4096, 0, 32767 -> 00 10 | 00 F0 | 00 00 | FF 7F
  const CanFrame f{0x084, 8, false, {0x00, 0x10, 0x00, 0xF0, 0x00, 0x00, 0xFF, 0x7F}};
  AllegroFingerPose p;
  REQUIRE(DecodeAllegroFingerPose(f, 0, p).ok());
  CHECK(p.finger == 1);
  CHECK(p.first_joint() == 4);  // joint_4.0 .. joint_7.0
  CHECK(p.joints[0] == doctest::Approx(CountsToRad(4096)).epsilon(1e-6));  // 20.83 deg
  CHECK(p.joints[0] == doctest::Approx(20.83125 * kPi / 180.0).epsilon(1e-6));
  CHECK(p.joints[1] == doctest::Approx(CountsToRad(-4096)).epsilon(1e-6));
  CHECK(p.joints[2] == 0.0f);
  CHECK(p.joints[3] == doctest::Approx(CountsToRad(32767)).epsilon(1e-6));  // ~166.6 deg
  CanFrame back;
  REQUIRE(EncodeAllegroFingerPose(p, 0, back).ok());
  CHECK(back.id == 0x084);
  for (int i = 0; i < 8; ++i) CHECK(back.data[i] == f.data[i]);
}

TEST_CASE("ids: (0x20 + finger) << 2 | hand_id; other hands' and foreign ids are rejected") {
  CHECK(AllegroFingerPoseId(0, 0) == 0x080);
  CHECK(AllegroFingerPoseId(3, 0) == 0x08C);
  CHECK(AllegroFingerPoseId(2, 1) == 0x089);
  CanFrame f{0x08D, 8, false, {}};  // thumb of hand 1
  AllegroFingerPose p;
  CHECK(DecodeAllegroFingerPose(f, 1, p).ok());
  CHECK(p.finger == 3);
  const Status s = DecodeAllegroFingerPose(f, 0, p);
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(std::string(s.message()).find("0x08D") != std::string::npos);
  f.id = 0x090;
  CHECK_FALSE(DecodeAllegroFingerPose(f, 0, p).ok());
  f.id = 0x080;
  f.extended = true;
  CHECK_FALSE(DecodeAllegroFingerPose(f, 0, p).ok());
  f.extended = false;
  f.len = 6;
  CHECK(std::string(DecodeAllegroFingerPose(f, 0, p).message()).find("len 6") != std::string::npos);
}

TEST_CASE("round trip within half a count; out-of-range encodes are rejected") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> angle(-2.9f, 2.9f);
  for (int trial = 0; trial < 500; ++trial) {
    AllegroFingerPose p;
    p.finger = static_cast<std::uint8_t>(rng() % 4);
    for (float& a : p.joints) a = angle(rng);
    const std::uint8_t hand = static_cast<std::uint8_t>(rng() % 4);
    CanFrame f;
    REQUIRE(EncodeAllegroFingerPose(p, hand, f).ok());
    AllegroFingerPose q;
    REQUIRE(DecodeAllegroFingerPose(f, hand, q).ok());
    CHECK(q.finger == p.finger);
    for (int k = 0; k < 4; ++k) CHECK(std::abs(q.joints[k] - p.joints[k]) <= CountsToRad(1) * 0.5 + 1e-6);
  }
  AllegroFingerPose p;
  CanFrame f;
  p.joints[2] = 3.0f;  // 171.9 deg > 166.6
  CHECK(EncodeAllegroFingerPose(p, 0, f).code() == StatusCode::kInvalidArgument);
  p.joints[2] = NAN;
  CHECK(EncodeAllegroFingerPose(p, 0, f).code() == StatusCode::kInvalidArgument);
  p.joints[2] = 0.0f;
  p.finger = 4;
  CHECK(EncodeAllegroFingerPose(p, 0, f).code() == StatusCode::kInvalidArgument);
}

TEST_CASE("AllegroJointState: URDF order, completes on the 4th distinct finger, counts overwrites") {
  AllegroJointState st;
  AllegroFingerPose p;
  for (int f = 0; f < 4; ++f) {
    p.finger = static_cast<std::uint8_t>(f);
    for (int k = 0; k < 4; ++k) p.joints[k] = static_cast<float>(4 * f + k) * 0.01f;
    CHECK(st.Apply(p) == (f == 3));
  }
  for (int j = 0; j < 16; ++j) CHECK(st.joints()[j] == doctest::Approx(j * 0.01f));
  CHECK(st.completed() == 1);
  p.finger = 2;
  CHECK_FALSE(st.Apply(p));
  CHECK_FALSE(st.Apply(p));  // ring again before the others: counted
  CHECK(st.overwritten() == 1);
}

}  // namespace
}  // namespace gw::can
