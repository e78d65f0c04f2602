#include "protocol/joint_frames.h"

#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "testing/says.h"

namespace gw::can {
namespace {

using ::gw::testing::Says;

std::vector<CanFrame> Encode(const std::vector<float>& joints, std::uint8_t counter) {
  std::vector<CanFrame> out(kMaxJointFrames);
  const Result<std::size_t> n = EncodeJointSample(joints, counter, 0x048, out);
  REQUIRE(n.ok());
  out.resize(*n);
  return out;
}

JointFrame Decode(const CanFrame& f) {
  JointFrame j;
  REQUIRE(DecodeJointFrame(f, 0x048, j).ok());
  return j;
}

TEST_CASE("golden: 4 joints, counter 7 -> 2 frames") {
  const auto frames = Encode({0.1f, -0.2f, 1.5f, 0.0001f}, 7);
  REQUIRE(frames.size() == 2);
  // 1000 = 0x03E8, -2000 = 0xF830, 15000 = 0x3A98, 1, then two "no joint" slots 0x8000.
  const std::uint8_t f0[8] = {0x07, 0x10, 0xE8, 0x03, 0x30, 0xF8, 0x98, 0x3A};
  const std::uint8_t f1[8] = {0x07, 0x11, 0x01, 0x00, 0x00, 0x80, 0x00, 0x80};
  for (int i = 0; i < 8; ++i) {
    CHECK(frames[0].data[i] == f0[i]);
    CHECK(frames[1].data[i] == f1[i]);
  }
  CHECK(frames[0].id == 0x048);
  CHECK(frames[0].len == 8);
  const JointFrame j1 = Decode(frames[1]);
  CHECK(j1.counter == 7);
  CHECK(j1.frame_index == 1);
  CHECK(j1.last_frame == 1);
  CHECK(j1.present == 1);
  CHECK(j1.joints[0] == doctest::Approx(0.0001f));
}

TEST_CASE("round trip of a 24-joint (Shadow hand) sample through the assembler") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-3.2f, 3.2f);
  JointSampleAssembler a;
  REQUIRE(a.Configure(24).ok());
  for (int s = 0; s < 300; ++s) {  // crosses the 255 -> 0 counter wrap
    std::vector<float> q(24);
    for (float& v : q) v = u(rng);
    const auto frames = Encode(q, static_cast<std::uint8_t>(s));
    REQUIRE(frames.size() == 8);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const Result<bool> r = a.Push(Decode(frames[i]));
      REQUIRE(r.ok());
      CHECK(*r == (i + 1 == frames.size()));
    }
    for (int j = 0; j < 24; ++j) CHECK(std::abs(a.joints()[j] - q[j]) <= 0.5e-4 + 1e-6);
  }
  CHECK(a.counters().completed == 300);
  CHECK(a.counters().lost_samples == 0);
  CHECK(a.counters().torn_samples == 0);
}

TEST_CASE("a torn sample is detected, counted and the new sample still completes") {
  JointSampleAssembler a;
  REQUIRE(a.Configure(7).ok());  // 3 frames
  const auto s1 = Encode({1, 2, 3, 0.1f, 0.2f, 0.3f, 0.7f}, 1);
  const auto s2 = Encode({-1, -2, -3, -0.1f, -0.2f, -0.3f, -0.7f}, 2);
  REQUIRE(a.Push(Decode(s1[0])).ok());
  REQUIRE(a.Push(Decode(s1[1])).ok());
  const Result<bool> torn = a.Push(Decode(s2[0]));  // s1's last frame never came
  CHECK(torn.status().code() == StatusCode::kDataLoss);
  CHECK(Says(torn.status(), "torn joint sample 1: 2 of 3 frames"));
  CHECK(a.counters().torn_samples == 1);
  CHECK(a.counters().frames_dropped == 2);
  CHECK(*a.Push(Decode(s2[1])) == false);
  const Result<bool> done = a.Push(Decode(s2[2]));
  REQUIRE(done.ok());
  CHECK(*done);
  CHECK(a.joints()[6] == doctest::Approx(-0.7f));
  CHECK(a.joints()[0] == doctest::Approx(-1.0f));
}

TEST_CASE("duplicate frame, repeated sample, counter gap, wrong layout") {
  JointSampleAssembler a;
  REQUIRE(a.Configure(4).ok());
  const auto s5 = Encode({1, 2, 3, 0.4f}, 5);
  REQUIRE(a.Push(Decode(s5[0])).ok());
  const Result<bool> dup = a.Push(Decode(s5[0]));
  CHECK(Says(dup.status(), "duplicate frame 0"));
  CHECK(a.counters().duplicate_frames == 1);
  REQUIRE(*a.Push(Decode(s5[1])));
  // The same sample again: repeated, not returned.
  REQUIRE(a.Push(Decode(s5[0])).ok());
  CHECK(Says(a.Push(Decode(s5[1])).status(), "repeated"));
  CHECK(a.counters().repeated_samples == 1);
  // Sample 9 after 5: 3 lost.
  const auto s9 = Encode({1, 2, 3, 0.4f}, 9);
  REQUIRE(a.Push(Decode(s9[0])).ok());
  REQUIRE(*a.Push(Decode(s9[1])));
  CHECK(a.lost_before() == 3);
  CHECK(a.counters().lost_samples == 3);
  // A 5-joint sender while 4 are configured.
  const auto other = Encode({1, 2, 3, 0.4f, 0.5f}, 10);
  const Result<bool> r = a.Push(Decode(other[1]));
  CHECK(r.status().code() == StatusCode::kInvalidArgument);
  CHECK(a.counters().layout_errors == 1);
  JointSampleAssembler fresh;
  CHECK(fresh.Push(Decode(s9[0])).status().code() == StatusCode::kFailedPrecondition);
  CHECK(fresh.Configure(49).code() == StatusCode::kInvalidArgument);
}

TEST_CASE("decoder rejects bad frames with a reason") {
  JointFrame j;
  CanFrame f{0x048, 8, false, {0x07, 0x10, 0xE8, 0x03, 0x30, 0xF8, 0x98, 0x3A}};
  CHECK(DecodeJointFrame(f, 0x048, j).ok());
  CanFrame g = f;
  g.len = 7;
  CHECK(Says(DecodeJointFrame(g, 0x048, j), "len 7"));
  g = f;
  g.id = 0x049;
  CHECK(Says(DecodeJointFrame(g, 0x048, j), "expected 0x048"));
  g = f;
  g.extended = true;
  CHECK(Says(DecodeJointFrame(g, 0x048, j), "extended"));
  g = f;
  g.data[1] = 0x12;  // index 2 > last 1
  CHECK(Says(DecodeJointFrame(g, 0x048, j), "frame index 2 > last"));
  g = f;
  g.data[4] = 0x00;
  g.data[5] = 0x80;  // empty slot 1 in a non-last frame
  CHECK_FALSE(DecodeJointFrame(g, 0x048, j).ok());
  g = f;
  g.data[1] = 0x00;
  g.data[2] = 0x00;
  g.data[3] = 0x80;  // empty slot 0 then a joint
  CHECK(Says(DecodeJointFrame(g, 0x048, j), "after an empty slot"));
}

TEST_CASE("encoder errors: range, count, buffer") {
  std::vector<CanFrame> out(2);
  std::vector<CanFrame> big(17);
  CHECK(EncodeJointSample(std::vector<float>{3.3f}, 0, 0x048, out).status().code() == StatusCode::kInvalidArgument);
  CHECK(EncodeJointSample(std::vector<float>{NAN}, 0, 0x048, out).status().code() == StatusCode::kInvalidArgument);
  CHECK(EncodeJointSample(std::vector<float>{}, 0, 0x048, out).status().code() == StatusCode::kInvalidArgument);
  CHECK(EncodeJointSample(std::vector<float>(49), 0, 0x048, big).status().code() ==
        StatusCode::kInvalidArgument);
  CHECK(EncodeJointSample(std::vector<float>(7), 0, 0x048, out).status().code() == StatusCode::kResourceExhausted);
  CHECK(EncodeJointSample(std::vector<float>(48), 0, 0x048, big).ok());
}

}  // namespace
}  // namespace gw::can
